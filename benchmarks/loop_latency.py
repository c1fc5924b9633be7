"""The two loops at once: latency and interference (issue: I-RRT benchmark 2).

With a tree of `--nodes` nodes (an SE(3) bar above a solid plate with the
goal beneath it, so the session never ends by solving; the tree is grown by
I-RRT around a still user), measures:
1. `set_user` → first sample using it, in planner iterations (the planner
   stamps every user write with its iteration count and reports, for the
   last write, how many iterations completed before it was used);
2. the cost of one `feedback()` call from Python (µs);
3. planner iterations/s with a Python thread calling `set_user` at 1 kHz,
   against the rate without it (alternating windows, so tree growth affects
   both alike).

    .venv/bin/python benchmarks/loop_latency.py [--nodes 100000] [--window 1.0] [--rounds 3]
"""

from __future__ import annotations

import argparse
import statistics
import threading
import time

import numpy as np

import irrt
from irrt.geometry import box


def rate(session: irrt.Session, seconds: float) -> float:
    a = session.feedback()["iteration"]
    t0 = time.perf_counter()
    time.sleep(seconds)
    b = session.feedback()["iteration"]
    return (b - a) / (time.perf_counter() - t0)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--nodes", type=int, default=100_000)
    ap.add_argument("--window", type=float, default=1.0)
    ap.add_argument("--rounds", type=int, default=3)
    args = ap.parse_args()
    problem = irrt.Problem.from_arrays(
        space="se3", bounds_low=(-8, -8, -8), bounds_high=(8, 8, 8),
        robot=box((-0.4, -0.4, -2.0), (0.4, 0.4, 2.0)), environment=box((-8, -8, -0.4), (8, 8, 0.4)),
        start=(0, 0, -5, 0, 0, 0, 1), goal=(0, 0, 5, 0, 0, 0, 1), name="sealed-plate",
    )
    home = problem.start.copy()
    session = irrt.Session(problem, irrt.IRRT(sampler="irrt", sigma=2.0), seed=1, max_iterations=10**12).start()
    session.set_user(home, np.zeros(6))
    t0 = time.perf_counter()
    while session.feedback()["nodes"] < args.nodes:
        time.sleep(0.05)
    print(f"tree: {session.feedback()['nodes']:,} nodes grown in {time.perf_counter() - t0:.1f} s")

    # 1. set_user -> first use, in iterations
    latencies = []
    rng = np.random.default_rng(0)
    for _ in range(200):
        q = home.copy()
        q[:3] += rng.normal(0, 0.5, 3)
        session.set_user(q)
        for _ in range(10_000):
            fb = session.feedback()
            if fb["q_user"] is not None and np.allclose(fb["q_user"], q):
                break
        latencies.append(fb["user_latency_iterations"])
    session.set_user(home, np.zeros(6))
    # 1 = the write landed while an iteration ran, and the next one used it.
    print(f"set_user -> first sample using it: at most {max(latencies)} iteration(s) later "
          f"(mean {statistics.mean(latencies):.2f} over {len(latencies)} moves)")

    # 2. feedback() cost
    n = 20_000
    t = time.perf_counter()
    for _ in range(n):
        session.feedback()
    per = (time.perf_counter() - t) / n
    print(f"feedback() call: {per * 1e6:.1f} µs (mean of {n:,})")

    # 3. interference of a 1 kHz device thread
    stop = threading.Event()

    still = np.zeros(6)

    def device() -> None:
        # The same user state as in the quiet windows, re-sent at 1 kHz: what
        # is measured is the cost of the loop machinery (writes, version
        # checks, copies, the L_near refresh each write triggers), not a
        # change of what the planner samples.
        next_t = time.perf_counter()
        while not stop.is_set():
            session.set_user(home, still)
            next_t += 0.001
            time.sleep(max(0.0, next_t - time.perf_counter()))

    quiet, busy, calls = [], [], []
    for _ in range(args.rounds):
        quiet.append(rate(session, args.window))
        stop.clear()
        th = threading.Thread(target=device)
        th.start()
        busy.append(rate(session, args.window))
        stop.set()
        th.join()
    print(f"planner iterations/s: {statistics.median(quiet):,.0f} without the device thread, "
          f"{statistics.median(busy):,.0f} with set_user at 1 kHz "
          f"({100 * statistics.median(busy) / statistics.median(quiet):.0f} %), nodes now {session.feedback()['nodes']:,}")
    session.stop()
    session.wait(10)


if __name__ == "__main__":
    main()
