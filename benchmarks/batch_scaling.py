"""Batched validity on two cores against one: Problem.is_valid and Problem.check_motions.

For each shared problem: `--states` uniform states (irrt's sampler, a fixed
seed) checked with ``is_valid(states, threads=T)``, and `--motions` motions,
each from a uniform state a tenth of the way towards another (the space's
interpolation: RRT-sized steps), checked with ``check_motions(from, to,
threads=T)``. Each is timed (wall clock, best of `--repeats`) at T = 1 and
T = `--threads`; printed are both rates and their ratio (target >= 1.8 on 2
cores), and the verdicts are checked identical. The ratio needs idle cores:
on a loaded machine it only shows how much of the second core was free, so
`cpu` gives the process CPU time per query at T threads over that at 1
(load-independent: 1.00 means the threads add no work, and the chunked
split keeps them equally busy, so on idle cores the ratio is T / cpu).

    .venv/bin/python benchmarks/batch_scaling.py [--threads 2] [--problems 3D/Home.cfg ...]
"""

from __future__ import annotations

import argparse
import os
import time
from collections.abc import Callable

import numpy as np

import irrt
from peer import OMPLAPP, PROBLEMS, require_omplapp


def best_rate(
    call: Callable[[], np.ndarray], count: int, repeats: int
) -> tuple[float, float, np.ndarray]:
    """(queries per wall second, best of `repeats`; process CPU seconds per pass; verdicts)."""
    call()  # warm-up: per-thread buffers, caches
    best, cpu, out = float("inf"), float("inf"), None
    for _ in range(repeats):
        t0, c0 = time.perf_counter(), time.process_time()
        out = call()
        best = min(best, time.perf_counter() - t0)
        cpu = min(cpu, time.process_time() - c0)
    assert out is not None
    return count / best, cpu, out


def motions(problem: irrt.Problem, count: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    a = problem.sample_uniform(count, seed)
    b = problem.sample_uniform(count, seed + 1)
    to = np.array([problem.native.interpolate(x, y, 0.1) for x, y in zip(a, b)])
    return a, to


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--states", type=int, default=40_000)
    ap.add_argument("--motions", type=int, default=4_000)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--problems", nargs="*", default=PROBLEMS)
    args = ap.parse_args()
    require_omplapp()
    load = os.getloadavg()
    t = args.threads
    print(
        f"batched checks, 1 thread vs {t}, on {os.cpu_count()} cores; load average {load[0]:.2f} {load[1]:.2f}"
    )
    print(f"{'problem':<22} {'states/s x1':>12} {f'x{t}':>12} {'ratio':>6} {'cpu':>5} "
          f"{'motions/s x1':>12} {f'x{t}':>12} {'ratio':>6} {'cpu':>5}")  # fmt: skip
    worst = [float("inf"), float("inf")]
    for rel in args.problems:
        problem = irrt.Problem.from_cfg(OMPLAPP / rel)
        states = problem.sample_uniform(args.states, args.seed)
        s1, sc1, v1 = best_rate(
            lambda: problem.is_valid(states, threads=1), len(states), args.repeats
        )
        sn, scn, vn = best_rate(
            lambda: problem.is_valid(states, threads=t), len(states), args.repeats
        )
        a, b = motions(problem, args.motions, args.seed)
        m1, mc1, w1 = best_rate(
            lambda: problem.check_motions(a, b, threads=1), len(a), args.repeats
        )
        mn, mcn, wn = best_rate(
            lambda: problem.check_motions(a, b, threads=t), len(a), args.repeats
        )
        assert np.array_equal(v1, vn) and np.array_equal(w1, wn), "verdicts depend on the threads"
        worst = [min(worst[0], sn / s1), min(worst[1], mn / m1)]
        print(f"{(OMPLAPP / rel).stem:<22} {s1:>12,.0f} {sn:>12,.0f} {sn / s1:>6.2f} {scn / sc1:>5.2f} "
              f"{m1:>12,.0f} {mn:>12,.0f} {mn / m1:>6.2f} {mcn / mc1:>5.2f}", flush=True)  # fmt: skip
    load = os.getloadavg()
    print(f"worst ratio: is_valid {worst[0]:.2f}, check_motions {worst[1]:.2f}; "
          f"load average now {load[0]:.2f} {load[1]:.2f}")  # fmt: skip


if __name__ == "__main__":
    main()
