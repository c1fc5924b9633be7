"""What a user costs I-RRT-Connect, and what a second core buys (issue: I-RRT-Connect).

For each problem, seeds 1..runs, one time limit, every run in this process:

- `RRT-Connect`, `RRT`, `I-RRT no user`: irrt's automatic planners (their
  defaults), one thread: the set a still user is measured against;
- `no user`: I-RRT-Connect with no user, one thread (RRT-Connect step for step);
- `still user`: a simulated user standing at the path's start (speed ~0, the
  same jitter as a moving one: a hand resting on a device), one thread;
- `walk Ns, 1 thread` / `2 threads`: the user walking the path in `--walk-seconds`.

It prints the censored median time (unsolved = the limit), the median
iterations and the iterations per second (all runs' iterations over all
runs' time), and, per problem, the still user's time over RRT-Connect's (the
computer's share is RRT-Connect step for step) and over the best automatic
planner's (the issue's target: within 10 %, i.e. at most 1.10), and the
two-thread walk over the one-thread one (iterations/s ratio and median-time
ratio). User paths and the robot size rule are `irrt_claim.py`'s. Every
solved path is checked with `validate_path`.

    .venv/bin/python benchmarks/irrt_connect_cost.py [--runs 10] [--time-limit 30] [--walk-seconds 10]
        [--problems 3D/Twistycool.cfg labyrinth ...] [--make-paths]
"""

from __future__ import annotations

import argparse
import statistics
import tempfile

import irrt
from automatic import check_solution
from irrt_claim import load_case, robot_size
from peer import require_omplapp
from stats import censored_bound, fmt_bound

PROBLEMS = ["3D/Twistycool.cfg", "3D/Home.cfg", "3D/Abstract.cfg", "3D/alpha-1.5.cfg", "labyrinth"]


def run_row(case, label: str, runs: int, limit: float, walk: float, jitter: float):
    """(times with None for unsolved, iterations) of one row's runs."""
    times: list[float | None] = []
    iterations: list[int] = []
    size = robot_size(case.problem)
    for seed in range(1, runs + 1):
        if label == "RRT-Connect":
            r = irrt.plan(case.problem, "rrtconnect", seed=seed, time_limit=limit)
        elif label == "RRT":
            r = irrt.plan(case.problem, "rrt", seed=seed, time_limit=limit)
        elif label == "I-RRT no user":
            r = irrt.plan(case.problem, irrt.IRRT(), seed=seed, time_limit=limit)
        else:
            user = None
            threads = 2 if label.endswith("2 threads") else 1
            if label != "no user":
                seconds = 1e12 if label == "still user" else walk
                speed = case.problem.path_length(case.path) / seconds
                user = irrt.SimulatedUser(
                    case.path, speed=speed, clock="seconds", jitter=jitter * size
                )
            r = irrt.plan(
                case.problem,
                irrt.IRRTConnect(),
                user=user,
                seed=seed,
                time_limit=limit,
                threads=threads,
            )
        check_solution(case, r, f"{label} seed {seed}")
        times.append(r.time_s if r.solved else None)
        iterations.append(r.iterations)
    return times, iterations


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=10)
    ap.add_argument("--time-limit", type=float, default=30.0)
    ap.add_argument("--walk-seconds", type=float, default=10.0)
    ap.add_argument(
        "--jitter", type=float, default=0.01, help="× the robot's size (irrt_claim.py's rule)"
    )
    ap.add_argument("--problems", nargs="*", default=PROBLEMS)
    ap.add_argument(
        "--make-paths",
        action="store_true",
        help="compute missing user paths (irrt_claim.py's cache)",
    )
    args = ap.parse_args()
    if any(p.endswith(".cfg") for p in args.problems):
        require_omplapp()
    walk = f"walk {args.walk_seconds:g} s"
    automatic = ["RRT-Connect", "RRT", "I-RRT no user"]
    labels = automatic + ["no user", "still user", f"{walk}, 1 thread", f"{walk}, 2 threads"]
    print(
        f"# {args.runs} seeds, {args.time_limit:g} s limit; censored median s | median iterations | iterations/s"
    )
    print(
        "| problem | "
        + " | ".join(labels)
        + " | still / RRT-Connect | still / best automatic | 2 / 1 threads: it/s, time |"
    )
    print("|---" * (len(labels) + 4) + "|")
    with tempfile.TemporaryDirectory() as tmp:
        for rel in args.problems:
            case = load_case(rel, tmp, make_paths=args.make_paths)
            if case.path is None:
                raise SystemExit(f"{rel}: {case.origin}")
            cells, medians, rates = [], {}, {}
            for label in labels:
                times, its = run_row(
                    case, label, args.runs, args.time_limit, args.walk_seconds, args.jitter
                )
                m = censored_bound(times, args.time_limit)
                spent = sum(args.time_limit if t is None else t for t in times)
                medians[label], rates[label] = m, sum(its) / spent
                cells.append(
                    f"{fmt_bound(m)} s, {statistics.median(its):.0f} it, {rates[label]:,.0f}/s"
                )
            still = medians["still user"][0] / medians["RRT-Connect"][0]  # type: ignore[index]
            best = min(automatic, key=lambda k: medians[k][0])  # type: ignore[index]
            still_best = medians["still user"][0] / medians[best][0]  # type: ignore[index]
            one, two = medians[f"{walk}, 1 thread"], medians[f"{walk}, 2 threads"]
            rate = rates[f"{walk}, 2 threads"] / rates[f"{walk}, 1 thread"]
            print(
                f"| {case.name} | " + " | ".join(cells) + f" | {still:.2f} | {still_best:.2f} "
                f"({best}) | {rate:.2f}, "
                f"{one[0] / two[0]:.2f}× |",  # type: ignore[index]
                flush=True,
            )


if __name__ == "__main__":
    main()
