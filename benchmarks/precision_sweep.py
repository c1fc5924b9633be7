"""How precise must the user be? Guided I-RRT at three user jitters, per problem.

For each problem (irrt_claim.py's list and user paths): I-RRT guided by the
paper's user (no leash) who walks the path in `--traverse` iterations
(default 2000) with Gaussian jitter of 0.5 %, 1 % and 2 % of the robot's
size (`--jitters`, × `irrt_claim.robot_size`), seeds 1..runs (at least 10),
the same I-RRT config as irrt_claim.py (σ the `irrt.IRRT` default unless
`--sigma` × size). Printed per problem and jitter: solved/runs and the
censored median (unsolved = time limit; `>x` when half or more are
unsolved, then a lower bound). Every solved path is checked with
`validate_path`. The user, the I-RRT config and the runs are irrt_claim.py's
(`simulated_user`, `irrt_config`, `guided_runs`); `--out F.json` keeps
every run in its format.

    .venv/bin/python benchmarks/precision_sweep.py [--runs 10] [--time-limit 30] [--traverse 2000]
        [--jitters 0.005 0.01 0.02] [--sigma F] [--problems 3D/alpha-1.5.cfg labyrinth ...] [--out sweep.json]
"""

from __future__ import annotations

import argparse
import tempfile

from automatic import RunStore, run_cell
from irrt_claim import (
    add_user_args,
    guided_runs,
    irrt_config,
    load_case,
    robot_size,
    simulated_user,
    walks,
)
from peer import require_omplapp

MIN_RUNS = 10


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_user_args(ap, [2000])
    ap.add_argument(
        "--jitters",
        type=float,
        nargs="+",
        default=[0.005, 0.01, 0.02],
        help="user jitters × the robot's size",
    )
    ap.add_argument("--out", help="write every run to this JSON file")
    args = ap.parse_args()
    if args.runs < MIN_RUNS:
        ap.error(f"--runs must be at least {MIN_RUNS}")
    require_omplapp()
    L = args.time_limit
    store = RunStore(L)
    paces = walks(args.traverse, args.walk_seconds)
    sigma = "irrt.IRRT default" if args.sigma is None else f"{args.sigma} x robot size"
    print(
        f"guided I-RRT ({args.sampler} sampler, sigma {sigma}), user without leash; "
        f"{args.runs} seeds, {L} s limit; solved/runs and censored median s per jitter (x robot size)"
    )
    heads = " ".join(f"{f'jitter {j:g}':>13}" for j in args.jitters)
    print(f"{'problem':<12} {'walk':>8} {heads}  user path")
    tmp = tempfile.TemporaryDirectory()
    for rel in args.problems:
        case = load_case(rel, tmp.name, True, args.make_paths, args.path_budget)
        if case.path is None:
            print(f"{case.name:<12} {'-':>8} {'-':>13}  {case.origin}", flush=True)
            continue
        cfg_irrt = irrt_config(case, args.sampler, args.sigma)
        origin = f"{case.origin}; robot size {robot_size(case.problem):.3g}"
        for label, duration, clock in paces:
            cells = []
            for jitter in args.jitters:
                user = simulated_user(case, duration, clock, jitter, None)
                times = guided_runs(case, cfg_irrt, user, args.runs, L, store)
                store.write(args.out)
                cells.append(f"{run_cell(times, L):>13}")
            print(f"{case.name:<12} {label:>8} {' '.join(cells)}  {origin}", flush=True)


if __name__ == "__main__":
    main()
