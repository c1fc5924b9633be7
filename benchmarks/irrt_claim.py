"""The paper's claim, measured: a guiding user makes narrow passages easy.

On narrow-passage problems where automatic RRT-Connect struggles, I-RRT with
a simulated user following a path (with jitter) against RRT-Connect — irrt's
and the OMPL + FCL peer's — over the same seeds and time limit: success and
median time.

Problems are OMPL.app `.cfg` files (relative to the shared folder) or
built-in scene names (their `success` user path; the peer runs on the
scene's `irrt scene export`). For a `.cfg`, the user path is the problem's
stored OMPL.app `.path` when there is one;
otherwise a path computed once by irrt's own planners with a long budget
(`--make-paths`, cached in `benchmarks/.cache/`, never committed) stands in
for the person's demonstration. The simulated user walks it in `--traverse`
planner iterations (deterministic clock) with Gaussian jitter of
`--jitter` × the space's extent; σ = `--sigma` × the extent.

    .venv/bin/python benchmarks/irrt_claim.py [--runs 10] [--time-limit 30] [--problems 3D/alpha-1.5.cfg ...]
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

import irrt
from irrt.io.pathfile import read_path, write_path
from peer import OMPLAPP, peer_benchmark, require_omplapp, use_peer
from stats import fmt, median_solved as med, solved_count

DEFAULT = ["3D/Twistycool.cfg", "3D/alpha-1.5.cfg", "3D/Home.cfg", "3D/Abstract.cfg", "3D/bugtrap.cfg",
           "labyrinth", "silencer", "analysis"]
CACHE = Path(__file__).resolve().parent / ".cache"


def user_path(cfg: Path, problem: irrt.Problem, make: bool, budget: float):
    stored = cfg.with_suffix(".path")
    if stored.exists():
        return read_path(stored, problem.space), "stored .path"
    cached = CACHE / f"{cfg.stem}.path"
    if cached.exists():
        return read_path(cached, problem.space), "computed (cached)"
    if not make:
        return None, "no stored path (run with --make-paths)"
    for seed in range(3):
        for planner in ("rrtconnect", "rrt"):
            r = irrt.plan(problem, planner, seed=seed, time_limit=budget, simplify=True)
            if r.solved:
                CACHE.mkdir(exist_ok=True)
                write_path(cached, r.path)
                return r.path, f"computed by {planner} seed {seed} in {r.time_s:.0f} s"
    return None, "no path found"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=10)
    ap.add_argument("--time-limit", type=float, default=30.0)
    ap.add_argument("--problems", nargs="*", default=DEFAULT)
    ap.add_argument("--sampler", default="irrt")
    ap.add_argument("--sigma", type=float, default=0.005, help="σ as a fraction of the maximum extent")
    ap.add_argument("--jitter", type=float, default=0.002, help="user jitter as a fraction of the maximum extent")
    ap.add_argument("--traverse", type=float, default=5000, help="iterations the user takes to walk the path")
    ap.add_argument("--make-paths", action="store_true", help="compute missing user paths (long)")
    ap.add_argument("--path-budget", type=float, default=300.0, help="seconds per attempt for --make-paths")
    ap.add_argument("--no-peer", action="store_true")
    args = ap.parse_args()
    require_omplapp()
    have_peer = use_peer(args.no_peer)
    print(f"user: {args.sampler} sampler, sigma {args.sigma} x extent, jitter {args.jitter} x extent, "
          f"path walked in {args.traverse:.0f} iterations; {args.runs} seeds, {args.time_limit} s limit")
    print(f"{'problem':<12} {'I-RRT ok':>9} {'med s':>7} {'RRTC ok':>8} {'med s':>7} {'peer ok':>8} {'med s':>7} {'speed-up':>9}  user path")
    tmp = tempfile.TemporaryDirectory()
    for rel in args.problems:
        if rel.endswith(".cfg"):
            cfg = OMPLAPP / rel
            problem = irrt.Problem.from_cfg(cfg)
            path, origin = user_path(cfg, problem, args.make_paths, args.path_budget)
        else:  # a built-in scene
            scene = irrt.Scene.load(rel)
            problem = scene.problem()
            name = "success" if "success" in problem.user_paths else "user"
            path, origin = problem.user_paths[name], f"scene's '{name}' path"
            cfg = Path(scene.export_ompl(Path(tmp.name) / rel).cfg)
        ext = problem.maximum_extent
        guided: list[float | None] = []
        if path is not None:
            user = irrt.SimulatedUser(path, speed=problem.path_length(path) / args.traverse, jitter=args.jitter * ext)
            cfg_irrt = irrt.IRRT(sampler=args.sampler, sigma=args.sigma * ext)
            for s in range(args.runs):
                r = irrt.plan(problem, cfg_irrt, user=user, seed=s + 1, time_limit=args.time_limit)
                if r.solved:
                    assert problem.validate_path(r.path).valid
                guided.append(r.time_s if r.solved else None)
        auto, peer_times = [], []
        for s in range(args.runs):  # irrt and the peer alternate, so load falls on both alike
            r = irrt.plan(problem, "rrtconnect", seed=s + 1, time_limit=args.time_limit)
            auto.append(r.time_s if r.solved else None)
            if have_peer:
                (p,) = peer_benchmark(cfg, "rrtconnect", 1, args.time_limit, s + 1)
                peer_times.append(p.time_s if p.solved else None)
        line = (f"{cfg.stem:<12} {f'{solved_count(guided)}/{len(guided)}':>9} {fmt(med(guided)):>7} "
                f"{f'{solved_count(auto)}/{args.runs}':>8} {fmt(med(auto)):>7}")
        best = med(auto)
        if have_peer:
            pt = med(peer_times)
            line += f" {f'{solved_count(peer_times)}/{len(peer_times)}':>8} {fmt(pt):>7}"
            best = min([x for x in (best, pt) if x is not None], default=None)
        g = med(guided)
        line += f" {(f'{best / g:.0f}x' if best and g else '-'):>9}  {origin}"
        print(line, flush=True)


if __name__ == "__main__":
    main()
