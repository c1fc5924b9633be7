"""Collision checks/s: irrt vs OMPL + FCL on the same 20,000 states, with identical verdicts.

Each problem: 20,000 uniform states in the cfg's bounds (irrt's sampler, a
fixed seed), written in .path layout; the peer checks them with `--states`
(its checks/s timed inside the tool, after a warm-up), irrt checks the same
states on one thread (timed around the native batch call, after a warm-up).
Validity = in bounds and collision-free for both.

    .venv/bin/python benchmarks/collision_throughput.py [--states N] [--problems 3D/alpha-1.5.cfg ...]
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import numpy as np

import irrt
from irrt.io.pathfile import write_path
from peer import OMPLAPP, peer_states, require_omplapp, use_peer

DEFAULT = ["2D/Maze_planar.cfg", "3D/alpha-1.5.cfg", "3D/cubicles.cfg", "3D/Apartment.cfg"]


def irrt_checks_per_s(problem: irrt.Problem, states: np.ndarray, repeats: int) -> tuple[float, np.ndarray]:
    problem.is_valid(states[:200], threads=1)  # warm-up, as the peer does
    best = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        verdicts = problem.is_valid(states, threads=1)
        best = min(best, time.perf_counter() - t0)
    return len(states) / best, verdicts


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--states", type=int, default=20_000)
    ap.add_argument("--problems", nargs="*", default=DEFAULT)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--repeats", type=int, default=3, help="irrt timing: best of N passes")
    args = ap.parse_args()
    require_omplapp()
    have_peer = use_peer()
    print(f"{'problem':<16} {'states':>7} {'colliding':>9} {'peer checks/s':>14} {'irrt checks/s':>14} {'ratio':>6} {'agreement':>10}")
    with tempfile.TemporaryDirectory() as tmp:
        for rel in args.problems:
            cfg = OMPLAPP / rel
            problem = irrt.Problem.from_cfg(cfg)
            states = problem.sample_uniform(args.states, args.seed)
            ours_rate, ours = irrt_checks_per_s(problem, states, args.repeats)
            line = f"{cfg.stem:<16} {len(states):>7} {1 - ours.mean():>9.3f}"
            if have_peer:
                sf, of = Path(tmp) / "states.path", Path(tmp) / "verdicts.txt"
                write_path(sf, states)
                peer = peer_states(cfg, sf, of)
                agree = np.mean(np.asarray(peer.valid) == ours)
                line += f" {peer.checks_per_s:>14,.0f} {ours_rate:>14,.0f} {ours_rate / peer.checks_per_s:>6.2f} {100 * agree:>9.3f}%"
            else:
                line += f" {'-':>14} {ours_rate:>14,.0f} {'-':>6} {'-':>10}"
            print(line, flush=True)


if __name__ == "__main__":
    main()
