"""RRT against the dynamic-domain RRT (`ddrrt`), with adapted and with fixed radii, problem by
problem: why `ddrrt` is a planner of its own and not RRT's default.

Seed by seed, the three run one after the other on one core (`--cpu`), so that the VM's
slow spells fall on all alike; RRT's default extension (`to-obstacle`) unless `--extend ompl`.
Printed per problem and planner: solved runs, the censored median time (unsolved = the limit),
the median of the validity checks, and the median time over RRT's. Every path is checked with
`validate_path`.

    .venv/bin/python benchmarks/dynamic_domain.py [--runs 20] [--time-limit 30] [--cpu 0]
        [--extend to-obstacle] [--problems 2D/BugTrap_planar.cfg slot ...]
"""

from __future__ import annotations

import argparse
import statistics
import tempfile

import irrt
from irrt_claim import load_case
from peer import PROBLEMS, add_cpu_option, pin_to_core, require_omplapp
from stats import censored_bound, fmt_bound, solved_count

DEFAULT_PROBLEMS = [
    "2D/BugTrap_planar.cfg",
    "2D/Maze_planar.cfg",
    "2D/UniqueSolutionMaze.cfg",
    "2D/Barriers.cfg",
    "3D/cubicles.cfg",
    "slot",
    "keyhole",
]


def variants(extend: str) -> dict[str, irrt.RrtConfig]:
    rrt = irrt.RrtConfig(extend=extend)
    adapted = rrt.replace(dynamic_domain=True)
    return {
        "RRT": rrt,
        f"DD-RRT (alpha {adapted.domain_alpha:g})": adapted,
        "DD-RRT (fixed radii)": adapted.replace(domain_alpha=0.0),
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--runs", type=int, default=20)
    ap.add_argument("--time-limit", type=float, default=30.0)
    ap.add_argument("--extend", default="to-obstacle", choices=["to-obstacle", "ompl"])
    ap.add_argument("--problems", nargs="+", default=DEFAULT_PROBLEMS,
                    help=f"shared .cfg files (of {', '.join(PROBLEMS)}) or scene names")  # fmt: skip
    add_cpu_option(ap)
    args = ap.parse_args()
    require_omplapp()
    pin_to_core(args.cpu)
    configs = variants(args.extend)
    print(
        f"# {args.runs} seeds, {args.time_limit:g} s limit, core {args.cpu}, extend {args.extend}"
    )
    print("| problem | planner | solved | median s | median checks | / RRT |")
    print("|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as tmp:
        for rel in args.problems:
            case = load_case(rel, tmp, with_path=False)
            times: dict[str, list[float | None]] = {name: [] for name in configs}
            checks: dict[str, list[int]] = {name: [] for name in configs}
            for seed in range(1, args.runs + 1):
                for name, config in configs.items():
                    r = irrt.plan(case.problem, config, seed=seed, time_limit=args.time_limit)
                    if r.solved:
                        check = case.problem.validate_path(r.path)
                        assert check.valid, f"{rel} {name} seed {seed}: {check.describe()}"
                    times[name].append(r.time_s if r.solved else None)
                    checks[name].append(r.checks)
            base = censored_bound(times["RRT"], args.time_limit)
            for name in configs:
                m = censored_bound(times[name], args.time_limit)
                rel_time = f"{m[0] / base[0]:.2f}" if m and base and base[0] else "-"
                print(f"| {case.name} | {name} | {solved_count(times[name])}/{args.runs} | "
                      f"{fmt_bound(m)} | {statistics.median(checks[name]):.0f} | {rel_time} |",
                      flush=True)  # fmt: skip


if __name__ == "__main__":
    main()
