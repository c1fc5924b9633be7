"""Collision checks/s: irrt vs OMPL + FCL on the same 20,000 states, with identical verdicts.

Each problem: 20,000 uniform states in the cfg's bounds (irrt's sampler, a
fixed seed), written in .path layout; the peer checks them with `--states`
(its checks/s timed inside the tool, after a warm-up), irrt checks the same
states on one thread (timed around the native batch call, after a warm-up);
each tool's figure is the best of `--repeats` passes.
Validity = in bounds and collision-free for both. `--near-path 0.01` takes the
states near the problem's stored .path instead (near-contact states, where
bounding-volume traversals go deep), e.g. on Twistycool or alpha-1.5.

    .venv/bin/python benchmarks/collision_throughput.py [--states N] [--problems 3D/alpha-1.5.cfg ...]
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import numpy as np

import irrt
from irrt.io.pathfile import read_path, write_path
from peer import HERE, OMPLAPP, peer_states, require_omplapp, use_peer

DEFAULT = ["2D/Maze_planar.cfg", "3D/alpha-1.5.cfg", "3D/cubicles.cfg", "3D/Apartment.cfg"]


def near_path_states(
    problem: irrt.Problem, path: np.ndarray, count: int, sigma: float, seed: int
) -> np.ndarray:
    """`count` states near `path`: points along it, positions jittered by `sigma` × the
    extent, angles by `sigma` × π — the near-contact states a planner mostly checks
    in a narrow passage (uniform states are mostly far from or deep in obstacles)."""
    rng = np.random.default_rng(seed)
    seg = rng.integers(0, len(path) - 1, count)
    t = rng.random(count)[:, None]
    q = (1 - t) * path[seg] + t * path[seg + 1]
    ext = problem.maximum_extent
    if problem.space == "se2":
        q[:, :2] += rng.normal(0, sigma * ext, (count, 2))
        q[:, 2] = (q[:, 2] + rng.normal(0, sigma * np.pi, count) + np.pi) % (2 * np.pi) - np.pi
    else:
        q[:, :3] += rng.normal(0, sigma * ext, (count, 3))
        q[:, 3:] += rng.normal(0, sigma, (count, 4))
        q[:, 3:] /= np.linalg.norm(q[:, 3:], axis=1, keepdims=True)
    lo, hi = problem.bounds
    n = len(lo)
    q[:, :n] = np.clip(q[:, :n], lo, hi)
    return q


def irrt_checks_per_s(
    problem: irrt.Problem, states: np.ndarray, repeats: int
) -> tuple[float, np.ndarray]:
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
    ap.add_argument(
        "--near-path",
        type=float,
        metavar="SIGMA",
        help="states near the problem's stored .path (jitter SIGMA x extent) instead of uniform",
    )
    ap.add_argument("--repeats", type=int, default=3, help="timing: best of N passes (each tool)")
    args = ap.parse_args()
    require_omplapp()
    have_peer = use_peer()
    print(
        f"{'problem':<16} {'states':>7} {'colliding':>9} {'peer checks/s':>14} {'irrt checks/s':>14} {'ratio':>6} {'agreement':>10}"
    )
    with tempfile.TemporaryDirectory() as tmp:
        for rel in args.problems:
            cfg = OMPLAPP / rel
            problem = irrt.Problem.from_cfg(cfg)
            if args.near_path is not None:
                # the stored OMPL.app solution, else one cached by irrt_claim.py --make-paths
                stored = next(
                    (
                        p
                        for p in (cfg.with_suffix(".path"), HERE / ".cache" / f"{cfg.stem}.path")
                        if p.exists()
                    ),
                    None,
                )
                if stored is None:
                    print(f"{cfg.stem:<16} no stored or cached .path: skipped")
                    continue
                path = read_path(stored, problem.space)
                states = near_path_states(problem, path, args.states, args.near_path, args.seed)
            else:
                states = problem.sample_uniform(args.states, args.seed)
            ours_rate, ours = irrt_checks_per_s(problem, states, args.repeats)
            line = f"{cfg.stem:<16} {len(states):>7} {1 - ours.mean():>9.3f}"
            if have_peer:
                sf, of = Path(tmp) / "states.path", Path(tmp) / "verdicts.txt"
                write_path(sf, states)
                # best of `--repeats` runs for the peer as for irrt: under load a single timing is noisy
                runs = [peer_states(cfg, sf, of) for _ in range(args.repeats)]
                peer = max(runs, key=lambda r: r.checks_per_s)
                agree = np.mean(np.asarray(peer.valid) == ours)
                line += f" {peer.checks_per_s:>14,.0f} {ours_rate:>14,.0f} {ours_rate / peer.checks_per_s:>6.2f} {100 * agree:>9.3f}%"
            else:
                line += f" {'-':>14} {ours_rate:>14,.0f} {'-':>6} {'-':>10}"
            print(line, flush=True)


if __name__ == "__main__":
    main()
