"""Soak: a 1,000,000-node SE(3) tree, its memory per node and its speed (reliability: bounded resources).

Uniform RRT (goal bias 0) on a generated SE(3) scene — a 0.5-unit cube in a
20-unit box whose goal sits inside a closed cage — so no run ends by
solving: each stops at its node budget (``max_nodes``). For each milestone
N (default 10k, 100k, 1M) it runs, each run in a fresh process so one
run's freed memory cannot hide the next one's:

- **RSS/node**: (peak resident memory during the run - resident memory just
  before it) / N, from ``/proc/self/statm`` sampled every 20 ms by a Python
  thread while the planner runs natively without the GIL;
- **tree B/node**: the trees' own byte count (``Result.tree_bytes``:
  states, parents and the k-d forest, with the vectors' spare capacity) / N;
- **model B/node**: the peak bytes per node a ``max_memory_mb`` budget
  assumes (``irrt.planning.memory_node_budget``), for comparison;
- **it/s N/10→N**: the run to N/10 with the same seed is the exact prefix
  of the run to N (the planner is deterministic), so
  (iterations(N) - iterations(N/10)) / (cpu(N) - cpu(N/10)) is the rate
  while the tree grows from N/10 to N nodes, per second of the planner
  process's CPU time (differences of wall times drown in a shared
  machine's load); **mean it/s** is the whole run's, per wall-clock second.
  Each run is repeated (``--repeats``, default 3) and its median CPU time
  taken: the 10k row's window lasts about 0.1 s, which one disturbance
  on a shared machine moves by a third.

    .venv/bin/python benchmarks/soak.py [--milestones 10000,100000,1000000] [--seed 1] [--repeats 3]

Timings depend on the machine's load; the load average is printed with them.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import threading
import time

import irrt
from irrt.geometry.primitives import box, merge
from irrt.planning import memory_node_budget

PAGE = os.sysconf("SC_PAGE_SIZE")


def caged_goal() -> irrt.Problem:
    """A free 20-unit SE(3) box; the goal is inside a closed 3-unit cage (walls 0.2 thick), so unreachable."""
    lo, hi, t = 5.5, 8.5, 0.2
    walls = [
        box((lo, lo, lo), (lo + t, hi, hi)), box((hi - t, lo, lo), (hi, hi, hi)),
        box((lo, lo, lo), (hi, lo + t, hi)), box((lo, hi - t, lo), (hi, hi, hi)),
        box((lo, lo, lo), (hi, hi, lo + t)), box((lo, lo, hi - t), (hi, hi, hi)),
    ]  # fmt: skip
    return irrt.Problem.from_arrays(
        space="se3", bounds_low=(-10, -10, -10), bounds_high=(10, 10, 10), robot=box((-0.25,) * 3, (0.25,) * 3),
        environment=merge(walls), start=(-7, -7, -7, 0, 0, 0, 1), goal=(7, 7, 7, 0, 0, 0, 1), name="caged-goal",
    )  # fmt: skip


def resident_bytes() -> int:
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * PAGE


def one_run(nodes: int, seed: int) -> dict:
    """Grows the tree to ``nodes`` in this process; what the parent tabulates."""
    problem = caged_goal()
    peak, done = [0], threading.Event()

    def sample() -> None:
        while not done.is_set():
            peak[0] = max(peak[0], resident_bytes())
            done.wait(0.02)

    before = resident_bytes()
    sampler = threading.Thread(target=sample, daemon=True)
    sampler.start()
    cpu = time.process_time()
    r = irrt.plan(
        problem, "rrt", seed=seed, goal_bias=0.0, max_nodes=nodes, max_iterations=100 * nodes
    )
    cpu = time.process_time() - cpu
    done.set()
    sampler.join()
    assert r.status == "node_limit" and r.nodes == nodes, (r.status, r.nodes)
    return {"nodes": r.nodes, "iterations": r.iterations, "time_s": r.time_s, "cpu_s": cpu, "rss_bytes": peak[0] - before,
            "tree_bytes": r.tree_bytes, "model_bytes": memory_node_budget(problem, "rrt", 1.0)[1]}  # fmt: skip


def run_in_child(nodes: int, seed: int) -> dict:
    out = subprocess.run([sys.executable, __file__, "--one", str(nodes), "--seed", str(seed)], check=True,
                         capture_output=True, text=True)  # fmt: skip
    return json.loads(out.stdout)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument(
        "--milestones", default="10000,100000,1000000", help="node counts, comma-separated"
    )
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument(
        "--repeats", type=int, default=3, help="runs of each milestone; the median CPU time is kept"
    )
    ap.add_argument(
        "--one", type=int, default=None, help=argparse.SUPPRESS
    )  # a child process's single run
    args = ap.parse_args()
    if args.one is not None:
        print(json.dumps(one_run(args.one, args.seed)))
        return
    milestones = [int(m) for m in args.milestones.split(",")]
    load0 = os.getloadavg()
    t0 = time.monotonic()
    print(f"soak: uniform RRT, SE(3) caged-goal scene, seed {args.seed}; load average {load0[0]:.2f} {load0[1]:.2f} "
          f"{load0[2]:.2f} on {os.cpu_count()} cores", flush=True)  # fmt: skip
    header = f"{'nodes':>9} {'iterations':>10} {'time s':>8} {'mean it/s':>9} {'it/s N/10→N':>11} " \
             f"{'RSS B/node':>10} {'tree B/node':>11} {'model B/node':>12}"  # fmt: skip
    print(header, flush=True)
    runs = {}
    for n in sorted({m // 10 for m in milestones} | set(milestones)):
        tries = sorted(
            (run_in_child(n, args.seed) for _ in range(max(1, args.repeats))),
            key=lambda r: r["cpu_s"],
        )
        runs[n] = tries[
            len(tries) // 2
        ]  # the median by CPU time (the runs are the same run: one seed)
    for n in milestones:
        before, at = runs[n // 10], runs[n]
        rate = (at["iterations"] - before["iterations"]) / (at["cpu_s"] - before["cpu_s"])
        print(f"{n:>9,} {at['iterations']:>10,} {at['time_s']:>8.2f} {at['iterations'] / at['time_s']:>9,.0f} "
              f"{rate:>11,.0f} {at['rss_bytes'] / n:>10.1f} {at['tree_bytes'] / n:>11.1f} {at['model_bytes']:>12}",
              flush=True)  # fmt: skip
    load1 = os.getloadavg()
    print(
        f"soak: {time.monotonic() - t0:.0f} s in all; load average now {load1[0]:.2f} {load1[1]:.2f} {load1[2]:.2f}"
    )


if __name__ == "__main__":
    main()
