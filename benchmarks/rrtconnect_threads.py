"""RRT-Connect on two threads against one (issue: the fastest automatic planner, item 5).

For each problem, seeds 1..runs: irrt's RRT-Connect with its defaults
(`to-obstacle` extensions, balanced trees) on `threads = 1` and on
`threads = 2` (`irrt.plan(problem, "rrtconnect", threads=T)`: both trees
grown at once from two threads, each on its own copy of them,
`planner/mirrored_trees.rs`), one time limit,
the two alternating seed by seed so load falls on both alike. Printed per
problem: solved runs, the censored median time (unsolved = the limit), the
iterations per second (all runs' iterations over all runs' time), and the
ratio one thread / two threads of the censored median time (the issue's
target: at least 1.7 where one thread takes more than 1 s), the ratio two /
one of the iterations per second, and the ratio two / one of the median
iterations to a solution (an unsolved run counting as the most): the time
ratio is about the second over the third. Every solved path is checked by `validate_path`.
The second thread needs an idle core: on a loaded machine the ratios only
show how much of one was free.

    .venv/bin/python benchmarks/rrtconnect_threads.py [--runs 10] [--first-seed 1]
        [--time-limit 30] [--problems 3D/Home.cfg silencer ...] [--out runs.json]
    .venv/bin/python benchmarks/rrtconnect_threads.py --from a.json b.json

`--out` writes every run (problem, threads, seed, solved, time, iterations), so runs of
other seeds (`--first-seed`) can be pooled: `--from` prints the table of stored runs.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import statistics
import tempfile

import irrt
from automatic import check_solution
from irrt_claim import load_case
from peer import PROBLEMS, require_omplapp
from stats import censored_bound, fmt_bound, solved_count

SCENES = ["slot", "keyhole", "labyrinth", "silencer", "analysis", "peg", "peg-slide"]


def row(name: str, runs: list[dict], limit: float) -> str:
    """One problem's table row from its runs (both thread counts)."""
    by = {t: [r for r in runs if r["threads"] == t] for t in (1, 2)}
    times = {t: [r["time_s"] if r["solved"] else None for r in by[t]] for t in (1, 2)}
    m = {t: censored_bound(times[t], limit) for t in (1, 2)}
    rate = {
        t: sum(r["iterations"] for r in by[t]) / max(sum(r["time_s"] for r in by[t]), 1e-9)
        for t in (1, 2)
    }
    # Iterations to a solution, an unsolved run counting as more than any solved one.
    its = {
        t: statistics.median(r["iterations"] if r["solved"] else math.inf for r in by[t])
        for t in (1, 2)
    }
    cells = [
        f"{solved_count(times[t])}/{len(by[t])}, {fmt_bound(m[t])} s, {rate[t]:,.0f} it/s"
        for t in (1, 2)
    ]
    ratio = "-" if m[1] is None or m[2] is None or not m[2][0] else f"{m[1][0] / m[2][0]:.2f}"
    its_ratio = f"{its[2] / its[1]:.2f}" if math.isfinite(its[1] + its[2]) else "-"
    return f"| {name} | {cells[0]} | {cells[1]} | {ratio} | {rate[2] / rate[1]:.2f} | {its_ratio} |"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=10)
    ap.add_argument("--first-seed", type=int, default=1)
    ap.add_argument("--time-limit", type=float, default=30.0)
    ap.add_argument("--out", help="write every run to this JSON file")
    ap.add_argument("--problems", nargs="*", default=PROBLEMS + SCENES)
    ap.add_argument(
        "--from", dest="stored", nargs="+", metavar="RUNS.json",
        help="print the table of these files' runs (pooled; nothing is run)",
    )  # fmt: skip
    args = ap.parse_args()
    header = "| problem | 1 thread | 2 threads | time 1 / 2 | it/s 2 / 1 | iterations 2 / 1 |\n" + (
        "|---" * 6 + "|"
    )
    if args.stored:
        docs = [json.load(open(f)) for f in args.stored]
        limits = {d["time_limit"] for d in docs}
        if len(limits) != 1:
            raise SystemExit(f"--from: the files have different time limits {sorted(limits)}")
        limit = limits.pop()
        pooled = [r for d in docs for r in d["runs"]]
        print(f"# {len(args.stored)} files, {limit:g} s limit\n{header}")
        for name in dict.fromkeys(r["problem"] for r in pooled):
            short = os.path.splitext(os.path.basename(name))[0]  # as load_case names it
            print(row(short, [r for r in pooled if r["problem"] == name], limit))
        return
    if any(p.endswith(".cfg") for p in args.problems):
        require_omplapp()
    print(
        f"# {args.runs} seeds, {args.time_limit:g} s limit, load average {os.getloadavg()[0]:.2f}"
    )
    print(header)
    runs: list[dict[str, object]] = []
    with tempfile.TemporaryDirectory() as tmp:
        for rel in args.problems:
            case = load_case(rel, tmp, with_path=False)
            mine: list[dict] = []
            for seed in range(args.first_seed, args.first_seed + args.runs):
                for threads in (1, 2):
                    r = irrt.plan(case.problem, "rrtconnect", seed=seed, time_limit=args.time_limit,
                                  threads=threads)  # fmt: skip
                    check_solution(case, r, f"{threads} threads, seed {seed}")
                    mine.append({"problem": rel, "threads": threads, "seed": seed, "solved": r.solved,
                                 "time_s": r.time_s, "iterations": r.iterations})  # fmt: skip
            runs += mine
            print(row(case.name, mine, args.time_limit), flush=True)
    if args.out:
        with open(args.out, "w") as f:
            json.dump({"time_limit": args.time_limit, "runs": runs}, f, indent=1)


if __name__ == "__main__":
    main()
