"""Distance queries/s: irrt vs FCL (the OMPL + FCL peer's `--distance`) on the same states, one
thread, with identical distances; and the rate of irrt's tolerance query.

Each problem, two kinds of states: `uniform` (irrt's sampler in the cfg's bounds, a fixed seed)
and `near` (near contact: the free ones among 10x as many uniform states whose distance is
smallest, the poses where a distance query descends deepest). The peer computes FCL's OBBRSS
`distance()` on them (`--distance FILE OUT`, timed inside the tool after a warm-up); irrt
computes `Problem.distance` on one thread (timed around the native batch call after a
warm-up); each figure is the best of `--repeats` passes. `agree` is the largest relative
difference over the separated states (FCL reports no depth for colliding ones: irrt's 0 is
checked against FCL's non-positive value). `tol/s` is `Problem.clearance_ok(states, d)` at d =
the median distance (the early-exit query).

`--contact`: time per contact-force evaluation (`Problem.contact_force`, one state per call, so
the figures include Python's call overhead) on near-contact free states of alpha-1.5 and the
built-in silencer: the band is the 2nd percentile of uniform free states' distances, the states
those within it; each state is evaluated once per pass, `--repeats` passes, and its time is its
median over them (so that one disturbed call does not make a tail); p50 / p99 / max over the
states of the calling thread's CPU time in microseconds (target p99 < 200 us, a 1 kHz haptic
loop), and the wall-clock p99, which on a loaded machine also counts the time the thread was
preempted.

    .venv/bin/python benchmarks/distance_throughput.py [--states N] [--problems 3D/alpha-1.5.cfg ...]
    .venv/bin/python benchmarks/distance_throughput.py --contact
"""

from __future__ import annotations

import argparse
import re
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np

import irrt
from irrt.io.pathfile import write_path
from peer import OMPLAPP, peer_binary, require_omplapp, use_peer

DEFAULT = ["3D/alpha-1.5.cfg", "3D/cubicles.cfg", "3D/Home.cfg", "3D/Apartment.cfg"]


def peer_distances(cfg: Path, states_file: Path, out_file: Path) -> tuple[float, np.ndarray]:
    binary = peer_binary()
    assert binary is not None
    p = subprocess.run([str(binary), str(cfg), "--distance", str(states_file), str(out_file)],
                       capture_output=True, text=True, check=True)  # fmt: skip
    m = re.search(r"distances_per_s=([0-9.]+)", p.stdout)
    if m is None:
        raise RuntimeError(f"unexpected peer output: {p.stdout!r} {p.stderr!r}")
    return float(m.group(1)), np.array([float(v) for v in out_file.read_text().split()])


def timed(f, repeats: int):
    best, out = float("inf"), None
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = f()
        best = min(best, time.perf_counter() - t0)
    return best, out


def state_sets(problem: irrt.Problem, count: int, seed: int) -> dict[str, np.ndarray]:
    uniform = problem.sample_uniform(count, seed)
    pool = problem.sample_uniform(10 * count, seed + 1)
    d = problem.distance(pool, threads=1)[0]
    free = np.flatnonzero(d > 0)
    near = pool[free[np.argsort(d[free])[:count]]]
    return {"uniform": uniform, "near": near}


def contact_latency(problem: irrt.Problem, count: int, seed: int, passes: int) -> str:
    pool = problem.sample_uniform(50 * count, seed)
    d = problem.distance(pool, threads=1)[0]
    band = float(np.percentile(d[d > 0], 2))
    near = pool[(d > 0) & (d < band)][:count]
    gain, saturation = 1.0 / band, 1.0  # full force at contact
    for s in near[:10]:  # the first calls warm the caches
        problem.contact_force(s, band, gain, saturation)
    cpu, wall = np.zeros((passes, len(near))), np.zeros((passes, len(near)))
    for k in range(passes):
        for i, s in enumerate(near):
            t0, w0 = time.thread_time_ns(), time.perf_counter_ns()
            problem.contact_force(s, band, gain, saturation)
            cpu[k, i] = (time.thread_time_ns() - t0) / 1000.0
            wall[k, i] = (time.perf_counter_ns() - w0) / 1000.0
    # Each state's median over the passes: one preempted or disturbed call does not make a tail.
    t, w = np.median(cpu, axis=0), np.median(wall, axis=0)
    return (f"{problem.name:<12} {len(near):>6} {band:>10.4g} {np.percentile(t, 50):>8.1f} "
            f"{np.percentile(t, 99):>8.1f} {t.max():>8.1f} {np.percentile(w, 99):>12.1f}")  # fmt: skip


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--states", type=int, default=2000)
    ap.add_argument("--problems", nargs="*", default=DEFAULT)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--repeats", type=int, default=3, help="timing: best of N passes (each tool)")
    ap.add_argument("--contact", action="store_true", help="contact-force latency instead")
    args = ap.parse_args()
    require_omplapp()
    if args.contact:
        print(
            f"{'problem':<12} {'states':>6} {'band':>10} {'p50 us':>8} {'p99 us':>8} {'max us':>8}"
        )
        for problem in (irrt.Problem.from_cfg(OMPLAPP / "3D/alpha-1.5.cfg"), irrt.load("silencer")):
            print(contact_latency(problem, args.states, args.seed, args.repeats), flush=True)
        return
    have_peer = use_peer()
    print(f"{'problem':<12} {'states':<8} {'n':>6} {'free':>5} {'FCL dist/s':>11} {'irrt dist/s':>12} "
          f"{'ratio':>6} {'max rel diff':>12} {'irrt tol/s':>11}")  # fmt: skip
    with tempfile.TemporaryDirectory() as tmp:
        for rel in args.problems:
            cfg = OMPLAPP / rel
            problem = irrt.Problem.from_cfg(cfg)
            for kind, states in state_sets(problem, args.states, args.seed).items():
                problem.distance(states[:100], threads=1)  # warm-up (builds the RSS trees)
                secs, (d, _, _) = timed(lambda: problem.distance(states, threads=1), args.repeats)
                rate = len(states) / secs
                tol = float(np.median(d[d > 0])) if np.any(d > 0) else 1.0
                tsecs, _ = timed(lambda: problem.clearance_ok(states, tol, threads=1), args.repeats)
                free = d > 0
                line = f"{cfg.stem:<12} {kind:<8} {len(states):>6} {free.mean():>5.2f}"
                if have_peer:
                    sf, of = Path(tmp) / "states.path", Path(tmp) / "distances.txt"
                    write_path(sf, states)
                    runs = [peer_distances(cfg, sf, of) for _ in range(args.repeats)]
                    peer_rate = max(r[0] for r in runs)
                    theirs = runs[0][1]
                    sep = theirs > 0
                    rel_diff = np.abs(d[sep] - theirs[sep]) / theirs[sep]
                    worst = float(rel_diff.max()) if rel_diff.size else 0.0
                    if not np.array_equal(sep, free):
                        worst = float("inf")  # a pose separated for one and not the other
                    line += f" {peer_rate:>11,.0f} {rate:>12,.0f} {rate / peer_rate:>6.2f} {worst:>12.1e}"
                else:
                    line += f" {'-':>11} {rate:>12,.0f} {'-':>6} {'-':>12}"
                line += f" {len(states) / tsecs:>11,.0f}"
                print(line, flush=True)


if __name__ == "__main__":
    main()
