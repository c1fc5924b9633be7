"""Simulated users, the paper's §VII user and one who feels Fa, at three paces, against no user.

The paper's simulated user walks a path at a fixed speed and ignores the
planner. A person holding a haptic arm feels the pseudo-force Fa the
planner sends back (§V-A) and is pulled back when they run ahead of the
tree: `SimulatedUser(leash=D)` walks back along the path while |Fa| > D.
Jitter and leash are displacements of the robot, here in units of its
radius (`Problem.robot_radius`); σ is irrt's default. Both users are
stepped inside the native loop (same seed, same tree). This prints, for
each pace, the iterations and seconds each user needs on the labyrinth,
and the same planner with no user — the baseline a user must beat — with
every path checked (run: python examples/06_simulated_users.py).
"""

import os

import numpy as np

import irrt

SMOKE = os.environ.get("IRRT_EXAMPLE_BUDGET") == "smoke"  # tests/test_examples.py: small budgets
SEEDS = range(1, 2) if SMOKE else range(1, 6)
PACES = (1000,) if SMOKE else (5000, 2000, 1000)

problem = irrt.load("labyrinth")
path, size = problem.user_paths["success"], problem.robot_radius
planner = irrt.IRRT()  # the irrt sampler, default σ


def report(label: str, runs: list) -> None:
    assert all(problem.validate_path(r.path).valid for r in runs if r.solved)
    solved = [r for r in runs if r.solved]
    its = np.median([r.iterations for r in solved]) if solved else float("nan")
    secs = np.median([r.time_s for r in solved]) if solved else float("nan")
    print(f"{label:>18} {len(solved):>5}/{len(runs)} {its:>10.0f} {secs:>9.3f}")


print(f"{'user':>18} {'solved':>7} {'median it':>10} {'median s':>9}")
report("no user", [irrt.plan(problem, planner, seed=s, max_iterations=200_000) for s in SEEDS])
for iterations in PACES:
    for leash in (None, 1.0 * size):
        user = irrt.SimulatedUser(
            path, speed=problem.path_length(path) / iterations, jitter=0.01 * size, leash=leash
        )
        runs = [
            irrt.plan(problem, planner, user=user, seed=s, max_iterations=200_000) for s in SEEDS
        ]
        report(f"{iterations} it, {'no leash' if leash is None else 'leash'}", runs)
