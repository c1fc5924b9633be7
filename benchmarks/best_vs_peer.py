"""irrt's best automatic planner against the peer's best, problem by problem (issue: the fastest
automatic planner for rigid parts, "Best automatic planner against the peer's best").

On every shared OMPL.app problem and built-in scene (default: all), seeds 1..runs, one time
limit, censored medians (unsolved = the limit):

- irrt: RRT and RRT-Connect in both extension modes (`to-obstacle`, the default, and `ompl`),
  the I-RRT with no user (`irrt.IRRT()` defaults), whose extensions keep their free part, and
  KPIECE (OMPL's KPIECE1 rules, `irrt.plan(..., "kpiece")`), and the dynamic-domain RRT
  (`irrt.plan(..., "ddrrt")`: RRT that rejects samples outside its nodes' domains);
- the OMPL + FCL peer: RRT, RRT-Connect, KPIECE, BKPIECE, LBKPIECE, EST, SBL, PRM.

Seed by seed every planner runs once, so background load falls on all alike, all on one
core (`--cpu`, see `peer.pin_to_core`). A peer planner,
or an irrt `ompl`-mode variant, irrt's KPIECE or DD-RRT, that solves none of the first `--screen` seeds is not run
further (`0/N screened`); irrt's default planners get every seed. Every irrt path is checked
with `validate_path`.

Printed per problem: the best of each tool (lowest censored median, more solved runs breaking
ties), the ratio irrt / peer, and the issue's two targets:
- `<=0.1x`: irrt's best at most 0.1x the peer's best, where the peer's best needs over 0.1 s
  (`n/a` below that; `yes*` when the peer's best is only a lower bound, so the ratio is an
  upper bound);
- `solves`: irrt's best solves at least as many runs as the peer planner solving most.

The full table of every planner follows. `--out` keeps every run (after each seed) and
`--peer-from` reuses the peer's stored runs (of this script or `irrt_claim.py`; irrt's planners
are always run anew, unless `--reuse-irrt`, which serves to print stored runs' tables again).

`--two-threads` adds irrt's RRT-Connect on two threads in both extension modes (`threads=2`,
the one-core pin lifted for these runs only) and five columns: irrt's best with those allowed,
its ratio to the peer's best (whose planners use one core) and the 0.1x target on it, the
peer's best raced on two cores: per peer planner the median over every pair of
seeds of the faster of the two (what OMPL's `ParallelPlan` gets from two instances at once,
assuming the two do not slow each other), the lowest of these. The last column is the same
two cores for both tools: irrt's best on two cores (its two-thread runs, or a one-thread
planner raced the same way, whichever is lower) over the peer's best raced.

    .venv/bin/python benchmarks/best_vs_peer.py [--runs 10] [--time-limit 30] [--screen 3]
        [--problems 2D/Maze_planar.cfg labyrinth ...] [--out runs.json] [--peer-from runs.json]
        [--two-threads] [--reuse-irrt]
"""

from __future__ import annotations

import argparse
import itertools
import os
import statistics
import tempfile

import irrt
from automatic import (
    NAMES,
    TWO_THREADS,
    Automatic,
    RunStore,
    planner_label,
    run_automatic,
)
from irrt_claim import load_case
from peer import (
    PEER_PLANNERS,
    PROBLEMS,
    add_cpu_option,
    peer_binary,
    pin_to_core,
    require_omplapp,
)
from stats import solved_count

SCENES = ["slot", "keyhole", "labyrinth", "silencer", "analysis", "peg", "peg-slide"]
IRRT_PLANNERS = [
    "rrt",
    "rrt-ompl",
    "rrtconnect",
    "rrtconnect-ompl",
    "irrt-nouser",
    "kpiece",
    "ddrrt",
]
#: The issue asks for 0.1x only where the peer's best needs more than this.
TARGET_FLOOR_S = 0.1
TARGET_RATIO = 0.1


def best_of(auto: Automatic, tool: str, two_threads: bool = False) -> tuple[str, str] | None:
    """`tool`'s best planner: on one thread, or with the two-thread runs allowed."""
    sub = Automatic(
        {
            p: t
            for p, t in auto.times.items()
            if p[0] == tool and (two_threads or p[1] not in TWO_THREADS)
        },
        auto.screened,
        auto.limit,
    )
    return sub.best()


def race_of_two(times: list[float | None], limit: float) -> float:
    """The median over every pair of seeds of the faster run (unsolved = the limit)."""
    t = [limit if x is None else x for x in times]
    return statistics.median(min(a, b) for a, b in itertools.combinations(t, 2))


def raced_best(auto: Automatic, tool: str) -> float | None:
    """`tool`'s lowest one-thread median raced on two cores (see `race_of_two`); None when
    every planner of it was screened."""
    raced = [
        race_of_two(t, auto.limit)
        for p, t in auto.times.items()
        if p[0] == tool and p[1] not in TWO_THREADS and p not in auto.screened and len(t) > 1
    ]
    return min(raced, default=None)


def two_thread_cells(auto: Automatic) -> list[str]:
    """irrt's best with two threads allowed, its ratio to the peer's best, the 0.1x target, the
    peer's best raced on two cores, and irrt's best on two cores over that."""
    mine, theirs = best_of(auto, "irrt", two_threads=True), best_of(auto, "peer")
    if mine is None or theirs is None or not solved_count(auto.times[mine]):
        return ["-"] * 5
    cells = [f"{planner_label(*mine)} {auto.cell(mine)}", *verdicts(auto, mine)[:2]]
    raced = raced_best(auto, "peer")
    if raced is None or not solved_count(auto.times[theirs]):
        return cells + ["-", "-"]  # the peer solves nothing: no race to compare with
    two = [b[0] for p in TWO_THREADS if ("irrt", p) in auto.times
           if (b := auto.bound(("irrt", p))) is not None and b[1]]  # fmt: skip
    mine_raced = raced_best(auto, "irrt")
    mine_2 = min(two + ([] if mine_raced is None else [mine_raced]), default=None)
    return cells + [f"{raced:.3f}", "-" if mine_2 is None else f"{mine_2 / raced:.3f}"]


def verdicts(auto: Automatic, mine: tuple[str, str] | None = None) -> tuple[str, str, str]:
    """(ratio irrt/peer, the 0.1x target, the solves target) of one problem's runs, for irrt's
    best on one thread or the planner `mine`."""
    mine, theirs = mine or best_of(auto, "irrt"), best_of(auto, "peer")
    if mine is None or theirs is None:
        return "-", "-", "-"
    mb, tb = auto.bound(mine), auto.bound(theirs)
    if mb is None or tb is None:
        return "-", "-", "-"
    (m, _), (t, t_exact) = mb, tb
    most = max(solved_count(auto.times[p]) for p in auto.times if p[0] == "peer")
    solves = "yes" if solved_count(auto.times[mine]) >= most else "NO"
    if solved_count(auto.times[theirs]) == 0:
        return "-", "n/a (peer 0)", solves
    r = m / t
    if t <= TARGET_FLOOR_S:
        target = "n/a"
    else:
        target = ("yes" if r <= TARGET_RATIO else "NO") + ("" if t_exact else "*")
    return f"{r:.3f}", target, solves


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=10, help="seeds 1..runs")
    ap.add_argument("--time-limit", type=float, default=30.0)
    ap.add_argument(
        "--screen",
        type=int,
        default=3,
        help="drop a non-default planner that solves none of these seeds",
    )
    ap.add_argument("--problems", nargs="*", default=PROBLEMS + SCENES)
    ap.add_argument("--out", help="write every run to this JSON file (after each seed)")
    ap.add_argument(
        "--peer-from", nargs="*", default=[], help="reuse the peer's runs of these files"
    )
    ap.add_argument("--progress", action="store_true", help="one line per run on stderr")
    ap.add_argument(
        "--reuse-irrt", action="store_true", help="also reuse irrt's runs of --peer-from"
    )
    ap.add_argument(
        "--two-threads",
        action="store_true",
        help="also run irrt's RRT-Connect on two threads (both extension modes)",
    )
    add_cpu_option(ap)
    args = ap.parse_args()
    pin_to_core(args.cpu)
    if any(p.endswith(".cfg") for p in args.problems):
        require_omplapp()
    if peer_binary() is None:
        raise SystemExit("best_vs_peer.py: the peer tool is not built (make peer)")
    store = RunStore(args.time_limit, args.peer_from)
    if not args.reuse_irrt:
        store.runs = {k: r for k, r in store.runs.items() if r.tool == "peer"}
    cfg_irrt = irrt.IRRT()
    print(
        f"# {args.runs} seeds, {args.time_limit:g} s limit, screen {args.screen}, "
        f"core {args.cpu}, load average {os.getloadavg()[0]:.2f}; censored medians s"
    )
    planners = IRRT_PLANNERS + (list(TWO_THREADS) if args.two_threads else [])
    head = "| problem | irrt's best | peer's best | irrt / peer | <=0.1x | solves |"
    if args.two_threads:
        head += (
            " irrt's best, 2 threads | / peer | <=0.1x | peer raced on 2 cores"
            " | irrt on 2 cores / peer raced |"
        )
    print(head)
    print("|---" * head.count(" | ") + "|---|")
    results: list[tuple[str, Automatic]] = []
    with tempfile.TemporaryDirectory() as tmp:
        for rel in args.problems:
            case = load_case(rel, tmp, with_path=False)
            auto = run_automatic(
                case, cfg_irrt, store, args.runs, args.screen, True, args.out, args.progress,
                irrt_planners=planners,
            )  # fmt: skip
            results.append((case.name, auto))
            cells = []
            for tool in ("irrt", "peer"):
                b = best_of(auto, tool)
                if b is None:
                    cells.append("-")
                elif solved_count(auto.times[b]) == 0:  # the "best" of planners that all failed
                    cells.append("none solves")
                else:
                    cells.append(f"{planner_label(*b)} {auto.cell(b)}")
            cells += verdicts(auto)
            if args.two_threads:
                cells += two_thread_cells(auto)
            print(f"| {case.name} | " + " | ".join(cells) + " |", flush=True)
    print()
    cols = [("irrt", p) for p in planners] + [("peer", p) for p in PEER_PLANNERS]
    short = {
        "rrtconnect": "RRTC",
        "irrt-nouser": "I-RRT0",
        "rrt-ompl": "RRT/o",
        "rrtconnect-ompl": "RRTC/o",
        "rrtconnect-2t": "RRTC x2",
        "rrtconnect-ompl-2t": "RRTC/o x2",
    }
    print(
        "RRTC = RRT-Connect, /o = OMPL's all-or-nothing extension, I-RRT0 = I-RRT with no user"
        + (", x2 = on two threads" if args.two_threads else "")
    )
    print(
        "| problem | " + " | ".join(f"{t} {short.get(p, NAMES.get(p, p))}" for t, p in cols) + " |"
    )
    print("|---|" + "---|" * len(cols))
    for name, auto in results:
        print(
            f"| {name} | "
            + " | ".join(auto.cell(p) if p in auto.times else "-" for p in cols)
            + " |"
        )


if __name__ == "__main__":
    main()
