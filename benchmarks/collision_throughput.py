"""Collision checks/s: irrt vs OMPL + FCL on the same states, with identical verdicts.

Every shared problem (default: all 13), two state sets each:

- **uniform**: `--states` uniform states in the cfg's bounds (irrt's sampler, a fixed seed);
- **near-contact**: as many states within about 1e-6 of the extent of contact, half
  free and half colliding: from pairs of uniform states (one free, one colliding)
  the position is bisected, the first state's rotation kept, until the two sides
  are that close — where bounding-volume traversals go deepest;
- **motions**: as many states along short motions, checked in order as a
  planner checks a motion: 20 states each from a uniform state a tenth of
  the way towards the next one (position interpolated, rotation kept) —
  consecutive queries near one another.

Both sets are written in .path layout and read back, so both tools check the
very same numbers; the peer checks them with `--states` (checks/s timed inside
the tool, after a warm-up), irrt on one thread (timed around the native batch
call, after a warm-up); each figure is the best of `--repeats` passes, the
tools alternating pass by pass, both pinned to one core (`--cpu`, see
`peer.pin_to_core`). Validity =
in bounds and collision-free for both; `agree` is the share of identical verdicts.
The ratio is irrt's rate over the peer's, measured in the same run; the last
line is the worst ratio. `--near-path SIGMA` adds the older third set: states
jittered about the problem's stored .path (where one exists).

    .venv/bin/python benchmarks/collision_throughput.py [--states N] [--problems 3D/Home.cfg ...]
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time
from pathlib import Path

import numpy as np

import irrt
from irrt.io.pathfile import read_path, write_path
from peer import (
    HERE,
    OMPLAPP,
    PROBLEMS,
    add_cpu_option,
    peer_states,
    pin_to_core,
    require_omplapp,
    use_peer,
)

#: Bisection steps of the near-contact states: the gap halves each step.
BISECTIONS = 20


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


def near_contact_states(problem: irrt.Problem, count: int, seed: int) -> np.ndarray:
    """`count` states at contact (see the module doc), alternately just free and just colliding."""
    dims = 2 if problem.space == "se2" else 3
    free_side: list[np.ndarray] = []
    hit_side: list[np.ndarray] = []
    have, round_ = 0, 0
    while have < count and round_ < 20:
        pool = problem.sample_uniform(4 * count, seed + 1000 * round_)
        round_ += 1
        ok = problem.is_collision_free(pool, threads=1)
        free, hit = pool[ok], pool[~ok]
        k = min(len(free), len(hit))
        if k == 0:
            continue
        a, b = free[:k].copy(), free[:k].copy()
        b[:, :dims] = hit[:k, :dims]  # a's rotation at the colliding position
        keep = ~problem.is_collision_free(b, threads=1)
        a, b = a[keep], b[keep]
        for _ in range(BISECTIONS):
            mid = a.copy()
            mid[:, :dims] = 0.5 * (a[:, :dims] + b[:, :dims])
            mid_free = problem.is_collision_free(mid, threads=1)
            a[mid_free] = mid[mid_free]
            b[~mid_free] = mid[~mid_free]
        free_side.append(a)
        hit_side.append(b)
        have += len(a)
    if have == 0:
        return problem.sample_uniform(count, seed)  # nothing collides (or nothing is free)
    a, b = np.concatenate(free_side)[: count // 2], np.concatenate(hit_side)[: count - count // 2]
    out = np.empty((len(a) + len(b), a.shape[1]))
    out[0::2][: len(a)] = a
    out[1::2][: len(b)] = b
    return out


def motion_states(problem: irrt.Problem, count: int, seed: int) -> np.ndarray:
    """`count` states along short motions (see the module doc), in checking order."""
    per = 20
    ends = problem.sample_uniform(count // per + 2, seed)
    dims = 2 if problem.space == "se2" else 3
    t = np.linspace(0.0, 0.1, per)
    out = np.repeat(ends[:-1], per, axis=0)
    step = (ends[1:, :dims] - ends[:-1, :dims])[:, None, :] * t[None, :, None]
    out[:, :dims] += step.reshape(-1, dims)
    return out[:count]


def irrt_checks_per_s(problem: irrt.Problem, states: np.ndarray) -> tuple[float, np.ndarray]:
    """One timed pass (after a warm-up, as the peer does): checks/s and the verdicts."""
    problem.is_valid(states[:200], threads=1)
    t0 = time.perf_counter()
    verdicts = problem.is_valid(states, threads=1)
    return len(states) / (time.perf_counter() - t0), verdicts


def stored_path(cfg: Path) -> Path | None:
    """The stored OMPL.app solution, else one cached by irrt_claim.py --make-paths."""
    candidates = (cfg.with_suffix(".path"), HERE / ".cache" / f"{cfg.stem}.path")
    return next((p for p in candidates if p.exists()), None)


def state_sets(
    problem: irrt.Problem, cfg: Path, args: argparse.Namespace
) -> list[tuple[str, np.ndarray]]:
    sets = [
        ("uniform", problem.sample_uniform(args.states, args.seed)),
        ("near-contact", near_contact_states(problem, args.states, args.seed)),
        ("motions", motion_states(problem, args.states, args.seed)),
    ]
    if args.near_path is not None:
        stored = stored_path(cfg)
        if stored is not None:
            path = read_path(stored, problem.space)
            sets.append(
                (
                    "near-path",
                    near_path_states(problem, path, args.states, args.near_path, args.seed),
                )
            )
    return sets


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--states", type=int, default=20_000)
    ap.add_argument("--problems", nargs="*", default=PROBLEMS)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument(
        "--near-path",
        type=float,
        metavar="SIGMA",
        help="also states near the problem's stored .path (jitter SIGMA x extent)",
    )
    ap.add_argument("--repeats", type=int, default=5, help="timing: best of N passes (each tool)")
    add_cpu_option(ap)
    args = ap.parse_args()
    pin_to_core(args.cpu)
    require_omplapp()
    have_peer = use_peer()
    load = os.getloadavg()
    print(
        f"collision checks/s, one thread each, both on core {args.cpu}; "
        f"load average {load[0]:.2f} {load[1]:.2f}"
    )
    print(
        f"{'problem':<22} {'states':<12} {'count':>6} {'colliding':>9} {'peer checks/s':>14} "
        f"{'irrt checks/s':>14} {'ratio':>6} {'agree':>8}"
    )
    worst: tuple[float, str] | None = None
    with tempfile.TemporaryDirectory() as tmp:
        sf, of = Path(tmp) / "states.path", Path(tmp) / "verdicts.txt"
        for rel in args.problems:
            cfg = OMPLAPP / rel
            problem = irrt.Problem.from_cfg(cfg)
            for label, states in state_sets(problem, cfg, args):
                write_path(sf, states)
                states = read_path(sf, problem.space)  # both tools see the file's numbers
                # best of `--repeats` passes each, the tools alternating pass by pass so that
                # background load falls on both alike
                ours_rate, runs = 0.0, []
                for _ in range(args.repeats):
                    rate, ours = irrt_checks_per_s(problem, states)
                    ours_rate = max(ours_rate, rate)
                    if have_peer:
                        runs.append(peer_states(cfg, sf, of))
                line = f"{cfg.stem:<22} {label:<12} {len(states):>6} {1 - ours.mean():>9.3f}"
                if have_peer:
                    peer = max(runs, key=lambda r: r.checks_per_s)
                    agree = np.mean(np.asarray(peer.valid) == ours)
                    ratio = ours_rate / peer.checks_per_s
                    if worst is None or ratio < worst[0]:
                        worst = (ratio, f"{cfg.stem} {label}")
                    line += f" {peer.checks_per_s:>14,.0f} {ours_rate:>14,.0f} {ratio:>6.2f} {100 * agree:>7.3f}%"
                else:
                    line += f" {'-':>14} {ours_rate:>14,.0f} {'-':>6} {'-':>8}"
                print(line, flush=True)
    if worst is not None:
        print(f"worst ratio: {worst[0]:.2f} ({worst[1]})")


if __name__ == "__main__":
    main()
