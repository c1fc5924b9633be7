"""Simulated users, the paper's §VII user and one who feels Fa, at three paces.

The paper's simulated user walks a path at a fixed speed and ignores the
planner. A person holding a haptic arm feels the pseudo-force Fa the
planner sends back (§V-A) and is pulled back when they run ahead of the
tree: `SimulatedUser(leash=D)` walks back along the path while |Fa| > D.
Both are stepped inside the native loop (same seed, same tree). This
prints, for each pace, the iterations and seconds each user needs on the
labyrinth, with every path checked (run: python examples/06_simulated_users.py).
"""

import numpy as np

import irrt

problem = irrt.Problem.load("labyrinth")
path, ext = problem.user_paths["success"], problem.maximum_extent
planner = irrt.IRRT(sampler="irrt", sigma=0.01 * ext)
print(f"{'walk':>9} {'user':>8} {'solved':>7} {'median it':>10} {'median s':>9}")
for iterations in (5000, 2000, 1000):
    for leash in (None, 0.03 * ext):
        user = irrt.SimulatedUser(path, speed=problem.path_length(path) / iterations, jitter=0.002 * ext, leash=leash)
        runs = [irrt.plan(problem, planner, user=user, seed=s, max_iterations=200_000) for s in range(1, 6)]
        assert all(problem.validate_path(r.path).valid for r in runs if r.solved)
        solved = [r for r in runs if r.solved]
        its = np.median([r.iterations for r in solved]) if solved else float("nan")
        secs = np.median([r.time_s for r in solved]) if solved else float("nan")
        name = "no leash" if leash is None else "leash"
        print(f"{iterations:>6} it {name:>8} {len(solved):>5}/5 {its:>10.0f} {secs:>9.3f}")
