"""A live I-RRT session driven from Python: the two loops of the paper's Fig. 1 without a browser.

The planner runs in its own native thread; this script is the interaction
loop: it moves the user along the scene's "success" path at 60 Hz through a
UserLink (which gives Fu from the velocity and records the trace) and prints
what the planner sends back (run: python examples/02_session.py).
"""

import os
import time

import numpy as np

import irrt
from irrt.devices import UserLink
from irrt.devices.metric import PathCursor
from irrt.trace import TraceWriter, read_trace

SMOKE = os.environ.get("IRRT_EXAMPLE_BUDGET") == "smoke"  # tests/test_examples.py: small budgets
SECONDS = 5 if SMOKE else 60
REPLAY_ITERATIONS = 200_000 if SMOKE else 2_000_000

problem = irrt.load("labyrinth")
cursor = PathCursor(problem, problem.user_paths["success"])
link = UserLink(problem)
recorder = TraceWriter(
    "example.trace", {"problem": problem.name, "space": problem.space, "seed": 0}
)
with irrt.Session(
    problem, irrt.IRRT(sampler="irrt"), seed=0, time_limit=SECONDS
).start() as session:
    link.attach(session, recorder)
    t0 = time.monotonic()
    while not session.finished and time.monotonic() - t0 < SECONDS:
        s = 2.0 * (time.monotonic() - t0)  # 2 C-space units per second along the path
        fa = link.submit(cursor.state_at(s))
        fb = session.feedback()
        if int(60 * (time.monotonic() - t0)) % 30 == 0:
            print(
                f"{fb['elapsed_s']:6.2f} s  {fb['nodes']:7d} nodes  |Fa| {np.linalg.norm(fa):.3f}  {fb['extensions']}"
            )
        time.sleep(1 / 60)
    link.detach()
    recorder.close({"solved": session.feedback()["solved"]})
    result = session.result()
print("solved:", result is not None and result.solved)
trace = read_trace("example.trace", problem)
print(f"recorded {len(trace)} samples; replaying them by iterations:")
replay = irrt.plan(
    problem,
    irrt.IRRT(sampler="irrt"),
    user=trace.user("iterations"),
    seed=0,
    max_iterations=REPLAY_ITERATIONS,
)
print(f"replay: solved={replay.solved} at iteration {replay.iterations}")
