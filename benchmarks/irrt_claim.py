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
planner iterations (deterministic clock; several values give one row each:
how fast the user may move before the tree cannot follow), and/or in
`--walk-seconds` wall seconds (a person's pace: a hand guides a CAD part
through a passage in seconds, not in the milliseconds 5000 iterations
take), with Gaussian
jitter of `--jitter` × the space's extent; σ = `--sigma` × the extent
(except where PRECISION below says otherwise, printed in the row).

Two users walk each path (`--leash`): one who ignores the planner (the
paper's §VII user, `none`), and one on a leash of F × the extent who feels
`Fa` and is pulled back along the path while `|Fa|` exceeds it (the
paper's haptic feedback, §V-A; `irrt.SimulatedUser(leash=...)`).

bugtrap has no stored path and no planner finds one; its user path is the
demonstration `bugtrap_demonstration.py` builds from the geometry (rod
turned along the funnel and pushed out), as a person would show it.

Medians are censored (an unsolved run counts as the time limit, see
stats.py); when an automatic planner solves half the runs or fewer its
median is "> limit" and the speed-up is a lower bound (printed with ">").
`--auto-from F.json` reuses the RRT-Connect runs of `planners.py --out F.json`
(same seeds 1..runs, same limit) instead of re-running them.

    .venv/bin/python benchmarks/irrt_claim.py [--runs 10] [--time-limit 30] [--traverse 5000 2000] [--walk-seconds 10]
        [--problems 3D/alpha-1.5.cfg labyrinth ...] [--leash none 0.03] [--auto-from runs.json ...]
"""

from __future__ import annotations

import argparse
import json
import tempfile
from pathlib import Path

import irrt
from irrt.io.pathfile import read_path, write_path
from bugtrap_demonstration import demonstration
from peer import OMPLAPP, peer_benchmark, require_omplapp, use_peer
from stats import fmt, median_censored, solved_count

DEFAULT = ["3D/Twistycool.cfg", "3D/alpha-1.5.cfg", "3D/Home.cfg", "3D/Abstract.cfg", "3D/bugtrap.cfg",
           "labyrinth", "silencer", "analysis"]
CACHE = Path(__file__).resolve().parent / ".cache"
# (σ, jitter) × extent where the common values do not fit the passage:
# bugtrap's funnel neck leaves the rod 0.26 of clearance (0.3 % of the
# extent, 2.5° of tilt), and the common values (σ 0.9, jitter 0.18, and
# twice that in radians of rotation in the metric) never put a sample in
# it. At jitter 0.001 × extent (10° of rotation) the tree still loses the
# user in 1–6 runs of 10; at 0.0005 (5°) it follows. `--precision` overrides.
PRECISION = {"bugtrap": (0.0005, 0.0005)}


def precision_arg(text: str) -> tuple[str, tuple[float, float]]:
    name, _, values = text.partition("=")
    sigma, jitter = (float(v) for v in values.split(","))
    return name, (sigma, jitter)


def user_path(cfg: Path, problem: irrt.Problem, make: bool, budget: float):
    stored = cfg.with_suffix(".path")
    if stored.exists():
        return read_path(stored, problem.space), "stored .path"
    if cfg.stem == "bugtrap":
        return demonstration(cfg)[0], "demonstration (bugtrap_demonstration.py)"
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


def automatic(rel: str, problem: irrt.Problem, cfg: Path, args, have_peer: bool, reuse: dict):
    """RRT-Connect times (None = unsolved) of irrt and the peer, seeds 1..runs."""
    key = f"{rel} rrtconnect"  # a scene's runs (made on its exported .cfg) are stored under its name
    if key in reuse:
        runs = [r for r in reuse[key] if r["seed"] <= args.runs]
        pick = lambda tool: [r["time_s"] if r["solved"] else None for r in runs if r["tool"] == tool]  # noqa: E731
        return pick("irrt"), pick("peer") if have_peer else []
    auto, peer_times = [], []
    for s in range(args.runs):  # irrt and the peer alternate, so load falls on both alike
        r = irrt.plan(problem, "rrtconnect", seed=s + 1, time_limit=args.time_limit)
        auto.append(r.time_s if r.solved else None)
        if have_peer:
            (p,) = peer_benchmark(cfg, "rrtconnect", 1, args.time_limit, s + 1)
            peer_times.append(p.time_s if p.solved else None)
    return auto, peer_times


def cell(times: list, limit: float) -> str:
    m = median_censored(times, limit)
    return f"{solved_count(times)}/{len(times)}".rjust(7) + " " + (fmt(m) if m is not None else f">{limit:.0f}").rjust(7)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=10)
    ap.add_argument("--time-limit", type=float, default=30.0)
    ap.add_argument("--problems", nargs="*", default=DEFAULT)
    ap.add_argument("--sampler", default="irrt")
    ap.add_argument("--sigma", type=float, default=0.01, help="σ as a fraction of the maximum extent")
    ap.add_argument("--jitter", type=float, default=0.002, help="user jitter as a fraction of the maximum extent")
    ap.add_argument("--traverse", type=float, nargs="*", default=[5000], help="iterations the user takes to walk the path")
    ap.add_argument("--walk-seconds", type=float, nargs="*", default=[],
                    help="also walk the path in this many wall seconds (a person's pace; clock=seconds)")
    ap.add_argument("--make-paths", action="store_true", help="compute missing user paths (long)")
    ap.add_argument("--path-budget", type=float, default=300.0, help="seconds per attempt for --make-paths")
    ap.add_argument("--precision", type=precision_arg, nargs="*", default=[], metavar="NAME=SIGMA,JITTER",
                    help="σ and jitter (× extent) for one problem, e.g. bugtrap=0.0005,0.001")
    ap.add_argument("--leash", nargs="+", default=["none", "0.03"],
                    help="users: 'none' ignores Fa; F walks back while |Fa| > F x extent")
    ap.add_argument("--auto-from", nargs="*", default=[], help="RRT-Connect runs from `planners.py --out` (files are merged)")
    ap.add_argument("--no-peer", action="store_true")
    args = ap.parse_args()
    PRECISION.update(dict(args.precision))
    require_omplapp()
    have_peer = use_peer(args.no_peer)
    reuse = {}
    for f in args.auto_from:
        saved = json.loads(Path(f).read_text())
        assert saved["time_limit"] == args.time_limit, f"{f} was run with another time limit"
        reuse.update(saved["runs"])
    L = args.time_limit
    print(f"user: {args.sampler} sampler, sigma {args.sigma} x extent, jitter {args.jitter} x extent unless the row "
          f"says; {args.runs} seeds, {L} s limit; medians censored at the limit")
    print(f"{'problem':<12} {'walk':>8} {'leash':>6} {'I-RRT':>15} {'RRTC irrt':>15} {'RRTC peer':>15} {'speed-up':>9}  user path")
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
        if path is None:  # nothing to guide with: the automatic runs would compare with nothing
            print(f"{cfg.stem:<12} {'-':>8} {'-':>6} {'-':>15} {'-':>15} {'-':>15} {'-':>9}  {origin}", flush=True)
            continue
        sigma, jitter = PRECISION.get(cfg.stem, (args.sigma, args.jitter))
        if cfg.stem in PRECISION:
            origin += f"; sigma {sigma}, jitter {jitter} x extent"
        users = [(name, None if name == "none" else float(name) * ext) for name in args.leash]
        auto, peer_times = automatic(rel, problem, cfg, args, have_peer, reuse)
        bests = [m for m in (median_censored(auto, L), median_censored(peer_times, L) if have_peer else None)
                 if m is not None]
        best, bound = (min(bests), "") if bests else (L, ">")
        walks = [(f"{t:.0f} it", t, "iterations") for t in args.traverse]
        walks += [(f"{t:g} s", t, "seconds") for t in args.walk_seconds]
        for (label, duration, clock), (leash_name, leash) in ((w, u) for u in users for w in walks):
            user = irrt.SimulatedUser(path, speed=problem.path_length(path) / duration, clock=clock,
                                      jitter=jitter * ext, leash=leash)
            cfg_irrt = irrt.IRRT(sampler=args.sampler, sigma=sigma * ext)
            guided: list[float | None] = []
            for s in range(args.runs):
                r = irrt.plan(problem, cfg_irrt, user=user, seed=s + 1, time_limit=L)
                if r.solved:
                    assert problem.validate_path(r.path).valid
                guided.append(r.time_s if r.solved else None)
            g = median_censored(guided, L)
            speed = f"{bound}{best / g:.{0 if best >= 10 * g else 1}f}x" if g else "-"
            line = f"{cfg.stem:<12} {label:>8} {leash_name:>6} {cell(guided, L)} {cell(auto, L)} "
            line += f"{cell(peer_times, L) if have_peer else '-':>15} {speed:>9}  {origin}"
            print(line, flush=True)


if __name__ == "__main__":
    main()
