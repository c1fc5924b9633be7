"""RRT-Connect on two threads against one (issue: the fastest automatic planner, item 5).

For each problem, seeds 1..runs: irrt's RRT-Connect with its defaults
(`to-obstacle` extensions, balanced trees) on `threads = 1` and on
`threads = 2` (`irrt.plan(problem, "rrtconnect", threads=T)`: both trees
grown at once from two threads, each on its own copy of them,
`planner/mirrored_trees.rs`), one time limit,
the two alternating seed by seed so load falls on both alike. Printed per
problem: solved runs, the censored median time (unsolved = the limit), the
iterations per second (all runs' iterations over all runs' time), and the
ratios one thread / two threads of the censored median time (the issue's
target: at least 1.7 where one thread takes more than 1 s) and of the
iterations per second. Every solved path is checked by `validate_path`.
The second thread needs an idle core: on a loaded machine the ratios only
show how much of one was free.

    .venv/bin/python benchmarks/rrtconnect_threads.py [--runs 10] [--first-seed 1]
        [--time-limit 30] [--problems 3D/Home.cfg silencer ...] [--out runs.json]

`--out` writes every run (problem, threads, seed, solved, time, iterations), so runs of
other seeds (`--first-seed`) can be pooled.
"""

from __future__ import annotations

import argparse
import json
import os
import tempfile

import irrt
from automatic import check_solution
from irrt_claim import load_case
from peer import PROBLEMS, require_omplapp
from stats import censored_bound, fmt_bound, solved_count

SCENES = ["slot", "keyhole", "labyrinth", "silencer", "analysis", "peg", "peg-slide"]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=10)
    ap.add_argument("--first-seed", type=int, default=1)
    ap.add_argument("--time-limit", type=float, default=30.0)
    ap.add_argument("--out", help="write every run to this JSON file")
    ap.add_argument("--problems", nargs="*", default=PROBLEMS + SCENES)
    args = ap.parse_args()
    if any(p.endswith(".cfg") for p in args.problems):
        require_omplapp()
    print(
        f"# {args.runs} seeds, {args.time_limit:g} s limit, load average {os.getloadavg()[0]:.2f}"
    )
    print("| problem | 1 thread | 2 threads | time 1 / 2 | it/s 1 / 2 |")
    print("|---|---|---|---|---|")
    runs: list[dict[str, object]] = []
    with tempfile.TemporaryDirectory() as tmp:
        for rel in args.problems:
            case = load_case(rel, tmp, with_path=False)
            times: dict[int, list[float | None]] = {1: [], 2: []}
            its, spent = {1: 0, 2: 0}, {1: 0.0, 2: 0.0}
            for seed in range(args.first_seed, args.first_seed + args.runs):
                for threads in (1, 2):
                    r = irrt.plan(case.problem, "rrtconnect", seed=seed, time_limit=args.time_limit,
                                  threads=threads)  # fmt: skip
                    check_solution(case, r, f"{threads} threads, seed {seed}")
                    runs.append({"problem": rel, "threads": threads, "seed": seed, "solved": r.solved,
                                 "time_s": r.time_s, "iterations": r.iterations})  # fmt: skip
                    times[threads].append(r.time_s if r.solved else None)
                    its[threads] += r.iterations
                    spent[threads] += r.time_s
            m = {t: censored_bound(times[t], args.time_limit) for t in (1, 2)}
            rate = {t: its[t] / max(spent[t], 1e-9) for t in (1, 2)}
            cells = [
                f"{solved_count(times[t])}/{args.runs}, {fmt_bound(m[t])} s, {rate[t]:,.0f} it/s"
                for t in (1, 2)
            ]
            ratio = (
                "-" if m[1] is None or m[2] is None or not m[2][0] else f"{m[1][0] / m[2][0]:.2f}"
            )
            print(
                f"| {case.name} | {cells[0]} | {cells[1]} | {ratio} | {rate[2] / rate[1]:.2f} |",
                flush=True,
            )
    if args.out:
        with open(args.out, "w") as f:
            json.dump({"time_limit": args.time_limit, "runs": runs}, f, indent=1)


if __name__ == "__main__":
    main()
