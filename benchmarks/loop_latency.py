"""The two loops at once: latency and interference (issue: I-RRT benchmark 2).

With a tree of `--nodes` nodes (an SE(3) bar above a solid plate with the
goal beneath it, so the session never ends by solving; the tree is grown by
I-RRT around a still user), measures:
1. `set_user` → first sample using it, in planner iterations (the planner
   stamps every user write with its iteration count and reports, for the
   last write, how many iterations completed before it was used);
2. the cost of one `feedback()` call from Python (µs);
3. planner iterations/s with a Python thread calling `set_user` at 1 kHz,
   against the rate without it, and (control) with a thread that wakes at
   1 kHz and sends nothing: on a 2-vCPU VM the wake-ups alone cost the
   planner's core; the difference to the control is irrt's own cost
   (alternating windows, so tree growth affects all three alike).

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
        space="se3",
        bounds_low=(-8, -8, -8),
        bounds_high=(8, 8, 8),
        robot=box((-0.4, -0.4, -2.0), (0.4, 0.4, 2.0)),
        environment=box((-8, -8, -0.4), (8, 8, 0.4)),
        start=(0, 0, -5, 0, 0, 0, 1),
        goal=(0, 0, 5, 0, 0, 0, 1),
        name="sealed-plate",
    )
    home = problem.start.copy()
    session = irrt.Session(
        problem, irrt.IRRT(sampler="irrt", sigma=2.0), seed=1, max_iterations=10**12
    ).start()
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
    print(
        f"set_user -> first sample using it: at most {max(latencies)} iteration(s) later "
        f"(mean {statistics.mean(latencies):.2f} over {len(latencies)} moves)"
    )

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

    def device(send: bool) -> None:
        # The same user state as in the quiet windows, re-sent at 1 kHz: what
        # is measured is the cost of the loop machinery (writes, version
        # checks, copies), not a change of what the planner samples. With
        # send=False the thread wakes at 1 kHz and does nothing: the control
        # that shows what a waking thread alone costs on this machine.
        next_t = time.perf_counter()
        while not stop.is_set():
            if send:
                session.set_user(home, still)
            next_t += 0.001
            time.sleep(max(0.0, next_t - time.perf_counter()))

    quiet, idle, busy = [], [], []
    for _ in range(args.rounds):
        quiet.append(rate(session, args.window))
        for send, out in ((False, idle), (True, busy)):
            stop.clear()
            th = threading.Thread(target=device, args=(send,))
            th.start()
            out.append(rate(session, args.window))
            stop.set()
            th.join()
    q, i, b = (statistics.median(x) for x in (quiet, idle, busy))
    print(
        f"planner iterations/s: {q:,.0f} without the device thread, {b:,.0f} with set_user at 1 kHz "
        f"({100 * b / q:.0f} %); control, a thread waking at 1 kHz that sends nothing: {i:,.0f} "
        f"({100 * i / q:.0f} %); nodes now {session.feedback()['nodes']:,}"
    )
    session.stop()
    session.wait(10)


if __name__ == "__main__":
    main()
