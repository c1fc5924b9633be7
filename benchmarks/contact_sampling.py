"""Contact sampling against the sampler without it, with and without a user (issue: contact).

For each problem, seeds 1..runs, one time limit: I-RRT (or `--planner
irrt-connect`, one thread) with the `mag+cs` sampler and with `contact`
(`mag+cs` with every other shot moved onto the obstacles' surface; with no
user, around the most blocked nodes; a pressing user's blocked extensions
slide: crates/irrt-core/src/interactive/contact_sampler.rs,
planner/slide.rs), each with no user and
with the simulated user of `irrt_claim.py` walking the problem's path in
`--traverse` planner iterations (deterministic), jitter 1 % of the robot's
size. It prints solved/runs and the censored median time (unsolved = the
limit) per cell, and the median iterations; and the best automatic planner
on the same seeds (`automatic.run_automatic`: irrt's RRT, RRT-Connect and
no-user I-RRT, and the OMPL + FCL peer's planners when the peer is built).
Every solved path is checked with `validate_path`.

    .venv/bin/python benchmarks/contact_sampling.py [--runs 10] [--time-limit 10] [--traverse 2000]
        [--problems 3D/bugtrap.cfg silencer peg] [--sigma S] [--planner irrt-connect]
"""

from __future__ import annotations

import argparse
import statistics
import tempfile

import irrt
from automatic import RunStore, check_solution, run_automatic
from irrt_claim import load_case, robot_size
from peer import require_omplapp, use_peer
from stats import censored_bound, fmt_bound, solved_count

SAMPLERS = ("mag+cs", "contact")


def cell(case, sampler: str, user: bool, args) -> str:
    """`solved/runs median s, median it` of one sampler with or without the user."""
    times: list[float | None] = []
    iterations: list[int] = []
    size = robot_size(case.problem)
    for seed in range(1, args.runs + 1):
        sim = None
        if user:
            speed = case.problem.path_length(case.path) / args.traverse
            sim = irrt.SimulatedUser(case.path, speed=speed, clock="iterations", jitter=0.01 * size)
        make = irrt.IRRTConnect if args.planner == "irrt-connect" else irrt.IRRT
        r = irrt.plan(
            case.problem,
            make(sampler=sampler, sigma=args.sigma),
            user=sim,
            seed=seed,
            time_limit=args.time_limit,
            threads=1,
        )
        check_solution(case, r, f"{sampler} seed {seed}")
        times.append(r.time_s if r.solved else None)
        iterations.append(r.iterations)
    m = censored_bound(times, args.time_limit)
    return f"{solved_count(times)}/{args.runs} {fmt_bound(m)} s, {statistics.median(iterations):.0f} it"


def best_automatic(case, args, have_peer: bool) -> str:
    """The best of the automatic set (`automatic.run_automatic`: irrt's RRT, RRT-Connect, the
    no-user I-RRT and the peer's planners) on the same seeds and limit, and its cell."""
    auto = run_automatic(case, irrt.IRRT(sigma=args.sigma), RunStore(args.time_limit), args.runs,
                         3, have_peer)  # fmt: skip
    best = auto.best()
    return "-" if best is None else f"{auto.best_label()}: {auto.cell(best)} s"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=10)
    ap.add_argument("--time-limit", type=float, default=10.0)
    ap.add_argument(
        "--traverse", type=float, default=2000.0, help="iterations the user takes to walk the path"
    )
    ap.add_argument("--problems", nargs="*", default=["3D/bugtrap.cfg", "silencer", "peg"])
    ap.add_argument("--sigma", type=float, default=None,
                    help="σ in the problem's units (default: irrt.IRRT's; the peg scenes want about 0.02)")  # fmt: skip
    ap.add_argument("--planner", choices=("irrt", "irrt-connect"), default="irrt",
                    help="the interactive planner (one thread)")  # fmt: skip
    args = ap.parse_args()
    if any(p.endswith(".cfg") for p in args.problems):
        require_omplapp()
    heads = [f"{s}, {who}" for who in ("no user", f"user {args.traverse:g} it") for s in SAMPLERS]
    heads.append("best automatic")
    sigma = "default σ" if args.sigma is None else f"σ {args.sigma:g}"
    print(
        f"# {args.planner}, {sigma}, {args.runs} seeds, {args.time_limit:g} s limit; solved/runs, censored median, median iterations"
    )
    have_peer = use_peer()
    print("| problem | " + " | ".join(heads) + " |")
    print("|---" * (len(heads) + 1) + "|")
    with tempfile.TemporaryDirectory() as tmp:
        for rel in args.problems:
            case = load_case(rel, tmp)
            cells = [cell(case, s, user, args) for user in (False, True) for s in SAMPLERS]
            cells.append(best_automatic(case, args, have_peer))
            print(f"| {case.name} | " + " | ".join(cells) + " |", flush=True)


if __name__ == "__main__":
    main()
