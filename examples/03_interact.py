"""The interactive viewer from Python (what `irrt interact labyrinth --device autopilot` runs).

Opens the viser viewer on http://127.0.0.1:8080, lets the autopilot guide
I-RRT for a minute, then closes the session and prints the trace files
(run: python examples/03_interact.py, and open the URL in a browser).
"""

import os

import irrt
from irrt.viewer import AppConfig, InteractiveApp

SMOKE = os.environ.get("IRRT_EXAMPLE_BUDGET") == "smoke"  # tests/test_examples.py: small budgets

problem = irrt.load("labyrinth")
config = AppConfig(
    problem=problem,
    planner=irrt.IRRT(sampler="irrt"),
    device="autopilot",
    port=0 if SMOKE else 8080,  # 0: any free port
    record_dir="traces",
)
with InteractiveApp(config) as app:
    print("open", app.url)
    app.wait(3.0 if SMOKE else 60.0)
print("traces:", app.trace_paths)
