"""Plan a path on a built-in scene and check it (run: python examples/01_plan.py)."""

import irrt

problem = irrt.load("labyrinth")
result = irrt.plan(problem, "rrtconnect", seed=1, time_limit=30, simplify=True)
print(
    f"solved={result.solved} in {result.time_s:.3f} s, {len(result.path)} states, length {result.path_length:.2f}"
)
assert problem.validate_path(result.path).valid
