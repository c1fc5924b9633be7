"""Fixed cost of a solve: irrt.plan() with a one-iteration budget, per shared problem.

For each problem (loaded once, as a user holding a Problem would), `--calls`
calls of ``irrt.plan(problem, planner, seed=i, max_iterations=1)``: the whole
Python-to-native round trip of one solve that stops after its first iteration —
argument checks, the planner's set-up (trees, nearest-neighbour indexes,
buffers), the start and goal checks, one iteration, and the Result handed
back. Printed: the median and 90th percentile of the calling thread's CPU
time per call (the planner runs in it, GIL released; CPU time because the
machine may be shared), the median wall time, and the native planner's own
median (``Result.time_s``, set-up and iteration inside the core), so the rest
is the binding's; `tree B` is what the trees hold at the end
(``Result.tree_bytes``: the fixed room allocated per solve). Target < 1 ms.
For comparison, `load ms`: ``Problem.from_cfg`` (meshes read, trees of
bounding boxes built), paid once per problem, not per solve.

    .venv/bin/python benchmarks/fixed_cost.py [--calls 300] [--planner rrtconnect]
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np

import irrt
from peer import OMPLAPP, PROBLEMS, require_omplapp


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--calls", type=int, default=300)
    ap.add_argument("--planner", default="rrtconnect", choices=["rrt", "rrtconnect"])
    ap.add_argument("--problems", nargs="*", default=PROBLEMS)
    args = ap.parse_args()
    require_omplapp()
    load = os.getloadavg()
    print(f"fixed cost of plan(..., max_iterations=1), {args.planner}, {args.calls} calls each; "
          f"load average {load[0]:.2f} {load[1]:.2f}")  # fmt: skip
    print(f"{'problem':<22} {'median ms':>9} {'p90 ms':>7} {'wall ms':>7} {'native ms':>9} {'tree B':>9} "
          f"{'load ms':>8}")  # fmt: skip
    worst = 0.0
    for rel in args.problems:
        t0 = time.perf_counter()
        problem = irrt.Problem.from_cfg(OMPLAPP / rel)
        load_ms = 1e3 * (time.perf_counter() - t0)
        irrt.plan(problem, args.planner, seed=0, max_iterations=1)  # warm-up
        cpu, wall, native = [], [], []
        tree_bytes = 0
        for i in range(args.calls):
            t0, w0 = time.thread_time(), time.perf_counter()
            r = irrt.plan(problem, args.planner, seed=i, max_iterations=1)
            cpu.append(time.thread_time() - t0)
            wall.append(time.perf_counter() - w0)
            native.append(r.time_s)
            tree_bytes = r.tree_bytes or 0
        med = 1e3 * float(np.median(cpu))
        worst = max(worst, med)
        print(f"{(OMPLAPP / rel).stem:<22} {med:>9.3f} {1e3 * float(np.percentile(cpu, 90)):>7.3f} "
              f"{1e3 * float(np.median(wall)):>7.3f} {1e3 * float(np.median(native)):>9.3f} {tree_bytes:>9,} "
              f"{load_ms:>8.1f}", flush=True)  # fmt: skip
    print(f"largest median: {worst:.3f} ms")


if __name__ == "__main__":
    main()
