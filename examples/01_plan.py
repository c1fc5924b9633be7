"""Plan a path on a built-in scene and check it (run: python examples/01_plan.py).

The slot: RRT-Connect solves it alone in about a second (the labyrinth it cannot, in minutes:
that is the scene I-RRT's user is for, examples/02_session.py).
"""

import sys

import irrt

problem = irrt.load("slot")
result = irrt.plan(problem, "rrtconnect", seed=1, time_limit=30, simplify=True)
if not result.solved:
    sys.exit(f"not solved in {result.time_s:.1f} s ({result.iterations} iterations)")
print(
    f"solved in {result.time_s:.3f} s, {len(result.path)} states, length {result.path_length:.2f}"
)
assert problem.validate_path(result.path).valid
