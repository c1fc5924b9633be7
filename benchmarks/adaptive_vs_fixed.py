"""Parameters adapted to the user against fixed ones, for three simulated users.

The paper's §VII conclusion: sampler, σ and the user's speed "should be
adapted for each case" — tracking for fast, precise users, a uniform
component for inexperienced ones. `irrt.IRRT(adaptive=True)` measures the
user online (speed, wobble, penetration, lead over the tree) and sets σ, the
uniform-shot period and α (crates/irrt-core/src/interactive/adaptive.rs).

Users (the paper's §VII user, no leash, on irrt_claim.py's user paths):
- fast and precise: walks the path in 1000 iterations, jitter 0.5 % of the robot's size;
- slow and precise: 10000 iterations, jitter 0.5 %;
- fast and imprecise: 1000 iterations, jitter 5 %.

Fixed settings: σ ∈ {0.02, 0.05 (the default), 0.2} × the robot's size ×
uniform period bound x_max ∈ {20 (the default), 5}, α = 0.5; "default" is
`irrt.IRRT()`. Adaptive starts from the default. Seeds 1..runs, each run
to `--max-iterations`; cells are solved/runs and the censored median of
planner **iterations** (unsolved = the budget; `>x` when half or more are
unsolved): iterations do not depend on the machine's load, and the
adaptive mode's own cost per iteration (one collision check of `q_user`)
is small beside an extension's. Per
user and problem: every setting's cell, the best fixed one, adaptive's
ratio to it (target ≤ 1.2) and to the default (target < 1 for two users of
three). Every solved path is checked with `validate_path`.

    .venv/bin/python benchmarks/adaptive_vs_fixed.py [--runs 10] [--max-iterations 300000]
        [--problems labyrinth 3D/Twistycool.cfg 3D/bugtrap.cfg] [--out runs.json]
"""

from __future__ import annotations

import argparse
import tempfile

import irrt
from automatic import Run, RunStore, check_solution
from irrt_claim import load_case, robot_size, simulated_user
from peer import require_omplapp
from stats import median_censored, solved_count


def cell(runs: list[float | None], budget: int) -> str:
    """solved/runs and the censored median of iterations (`>budget` when half or more are unsolved)."""
    m = median_censored(runs, float(budget))
    return f"{solved_count(runs)}/{len(runs)} " + (f"{m:.0f}" if m is not None else f">{budget}")


USERS = {
    "fast+precise": (1000.0, 0.005),
    "slow+precise": (10000.0, 0.005),
    "fast+imprecise": (1000.0, 0.05),
}
SIGMAS = (0.02, 0.05, 0.2)
PERIODS = (20, 5)


def settings(size: float) -> dict[str, irrt.IRRT]:
    out = {"default": irrt.IRRT()}
    for s in SIGMAS:
        for x in PERIODS:
            out[f"s{s:g} x{x}"] = irrt.IRRT(sigma=s * size, uniform_period_max=x)
    out["adaptive"] = irrt.IRRT(adaptive=True)
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=10)
    ap.add_argument("--max-iterations", type=int, default=300_000)
    ap.add_argument(
        "--problems", nargs="+", default=["labyrinth", "3D/Twistycool.cfg", "3D/bugtrap.cfg"]
    )
    ap.add_argument("--out", help="write every run to this JSON file")
    args = ap.parse_args()
    require_omplapp()
    L = args.max_iterations
    store = RunStore(float(L))
    tmp = tempfile.TemporaryDirectory()
    print(
        f"{args.runs} seeds, {L} iterations each; cells: solved/runs and censored median iterations"
    )
    for rel in args.problems:
        case = load_case(rel, tmp.name)
        if case.path is None:
            print(f"{case.name}: no user path ({case.origin})")
            continue
        configs = settings(robot_size(case.problem))
        print(f"\n{case.name} (robot size {robot_size(case.problem):.3g})")
        print(
            f"{'user':<15} "
            + " ".join(f"{k:>15}" for k in configs)
            + f" {'best fixed':>12} {'ad/best':>8} {'ad/def':>7}"
        )
        for name, (traverse, jitter) in USERS.items():
            user = simulated_user(case, traverse, "iterations", jitter, None)
            medians, cells = {}, []
            for label, cfg in configs.items():
                times: list[float | None] = []
                for seed in range(1, args.runs + 1):
                    r = irrt.plan(case.problem, cfg, user=user, seed=seed, max_iterations=L)
                    check_solution(case, r, f"{label} seed {seed}")
                    store.add(
                        Run(
                            "irrt",
                            f"irrt {label} {name}",
                            case.rel,
                            seed,
                            r.solved,
                            float(r.iterations),
                            r.checks,
                            {},
                        )
                    )
                    times.append(float(r.iterations) if r.solved else None)
                store.write(args.out)
                medians[label] = median_censored(times, L)
                cells.append(f"{cell(times, L):>15}")
            fixed = {k: v for k, v in medians.items() if k != "adaptive" and v is not None}
            best = min(fixed, key=lambda k: fixed[k]) if fixed else None
            ad = medians["adaptive"]
            to_best = f"{ad / fixed[best]:.2f}" if best and ad is not None else "-"
            to_def = (
                f"{ad / medians['default']:.2f}" if ad is not None and medians["default"] else "-"
            )
            print(
                f"{name:<15} " + " ".join(cells) + f" {best or '-':>12} {to_best:>8} {to_def:>7}",
                flush=True,
            )


if __name__ == "__main__":
    main()
