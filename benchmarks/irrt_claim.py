"""The paper's claim, measured: a guiding user against the best automatic planner of the same run.

For each problem: I-RRT guided by a simulated user who follows a path with
jitter, against every automatic planner measured in this run on the same
seeds 1..runs and time limit (`automatic.py`): irrt's RRT, RRT-Connect and
I-RRT with no user (the guided runs' own `irrt.IRRT` config, whose
extensions keep the free part up to the obstacle), and the OMPL + FCL peer's
RRT, RRT-Connect, KPIECE, BKPIECE, LBKPIECE, EST, SBL and PRM. A user's
benefit is the best of them over I-RRT. To bound the cost, a peer planner
first runs `--screen` seeds; one that solves none of them is reported as
`0/N screened` and run no further (irrt's planners always get every seed).

Problems are OMPL.app `.cfg` files (relative to the shared folder) or
built-in scene names (their `success` user path; the peer runs on the
scene's `irrt scene export`). For a `.cfg`, the user path is the problem's
stored OMPL.app `.path` when there is one; bugtrap's is the demonstration
`bugtrap_demonstration.py` builds from the geometry; otherwise a path
computed once by irrt's planners with a long budget (`--make-paths`, cached
in `benchmarks/.cache/`, never committed) stands in for the person's
demonstration. The user walks it in `--traverse` planner iterations
(deterministic clock; one row per value: how fast the user may move before
the tree cannot follow) and/or `--walk-seconds` wall seconds (a person's
pace).

One rule for every problem, in units of the robot's size (`robot_size`):
jitter `--jitter` × size (Gaussian); σ the `irrt.IRRT` default unless
`--sigma` × size is given. Two users walk each path (`--leash`): `none`
ignores the planner (the paper's §VII user); `F` feels `Fa` and walks back
along the path while `|Fa|` exceeds F × size (the paper's haptic feedback,
§V-A; `irrt.SimulatedUser(leash=...)`).

Medians are censored (an unsolved run counts as the time limit, stats.py);
speed-up = the best automatic censored median / I-RRT's, `>` a lower bound
when the best solves half the runs or fewer (`<` an upper bound when I-RRT
does). A second table gives every automatic planner's cell per problem.
Every solved irrt path is checked with `validate_path`.

`--out F.json` writes every run (tool, planner, problem, seed, solved,
time_s, config); `--auto-from F.json ...` reuses the automatic runs of
earlier `--out` files (or of `planners.py --out`) with the same time limit,
so only the guided runs are made when only the user changes.
`--automatic-only` runs the automatic set alone (no user path needed);
`--skip-irrt-nouser` leaves the no-user I-RRT out of it.

`--planners irrt irrt-connect` guides I-RRT and/or I-RRT-Connect (`irrt.IRRTConnect`,
`--authority`): one row each. With no user I-RRT-Connect is irrt's RRT-Connect
(extensions to the obstacle) step for step, which the automatic set holds.

    .venv/bin/python benchmarks/irrt_claim.py [--runs 10] [--time-limit 30] [--screen 3] [--traverse 1000 2000 5000]
        [--walk-seconds 10] [--jitter 0.01] [--sigma F] [--leash none 0.03] [--problems 3D/alpha-1.5.cfg labyrinth ...]
        [--out runs.json] [--auto-from runs.json ...] [--automatic-only] [--skip-irrt-nouser] [--progress]
        [--planners irrt irrt-connect] [--authority 0.5]
"""

from __future__ import annotations

import argparse
import tempfile
from dataclasses import dataclass
from pathlib import Path

import irrt
import numpy as np
from automatic import (
    Run,
    RunStore,
    check_solution,
    irrt_config_dict,
    print_automatic_head,
    print_automatic_row,
    run_automatic,
    run_cell,
)
from bugtrap_demonstration import demonstration
from irrt.io.pathfile import read_path, write_path
from peer import OMPLAPP, require_omplapp, use_peer
from stats import censored_bound

DEFAULT = [
    "3D/Twistycool.cfg",
    "3D/alpha-1.5.cfg",
    "3D/Home.cfg",
    "3D/Abstract.cfg",
    "3D/bugtrap.cfg",
    "labyrinth",
    "silencer",
    "analysis",
]
CACHE = Path(__file__).resolve().parent / ".cache"


def robot_size(problem: irrt.Problem) -> float:
    """The length the user's jitter, σ and the leash are given in: the robot's radius
    (`Problem.robot_radius`), or 5 % of the space's maximum extent for a problem without one."""
    radius = getattr(problem, "robot_radius", None)
    return float(radius) if radius else 0.05 * problem.maximum_extent


@dataclass
class Case:
    """One problem of the benchmark: its irrt problem, the .cfg the peer runs, the user path."""

    rel: str  # as given: a .cfg relative to the shared folder, or a scene name
    name: str
    problem: irrt.Problem
    cfg: Path
    path: np.ndarray | None
    origin: str


def load_case(
    rel: str,
    tmp: str,
    with_path: bool = True,
    make_paths: bool = False,
    budget: float = 300.0,
) -> Case:
    """The problem `rel` (a scene is exported to a .cfg under `tmp` for the peer), with its user path."""
    if rel.endswith(".cfg"):
        cfg = OMPLAPP / rel
        problem = irrt.Problem.from_cfg(cfg)
        path, origin = user_path(cfg, problem, make_paths, budget) if with_path else (None, "-")
        return Case(rel, cfg.stem, problem, cfg, path, origin)
    scene = irrt.load_scene(rel)
    problem = scene.problem()
    cfg = Path(irrt.scene.export_ompl(scene, Path(tmp) / rel).cfg)
    # The scene's demonstration: 'success' or 'user' where it has one, else its first path.
    name = next((n for n in ("success", "user") if n in problem.user_paths), None)
    name = name or next(iter(problem.user_paths), None)
    if not with_path or name is None:
        return Case(rel, rel, problem, cfg, None, "-")
    return Case(rel, rel, problem, cfg, problem.user_paths[name], f"scene's '{name}' path")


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
    # Seeds 100+ (never the benchmark's 1..runs); the no-user I-RRT is the
    # fastest automatic planner on these problems, simplified as a person's
    # demonstration would be.
    for seed in range(100, 105):
        for planner in (irrt.IRRT(), "rrtconnect"):
            r = irrt.plan(problem, planner, seed=seed, time_limit=budget, simplify=True)
            if r.solved:
                CACHE.mkdir(exist_ok=True)
                write_path(cached, r.path)
                name = planner if isinstance(planner, str) else "no-user I-RRT"
                return r.path, f"computed by {name} seed {seed} in {r.time_s:.1f} s"
    return None, "no path found"


def irrt_config(
    case: Case, sampler: str, sigma: float | None, authority: float | None = None
) -> irrt.IRRT:
    """The I-RRT of the guided runs (and of the no-user automatic one): σ = `sigma` × robot size, or the
    default; with `authority`, I-RRT-Connect's."""
    config = irrt.IRRT(
        sampler=sampler,
        sigma=None if sigma is None else sigma * robot_size(case.problem),
    )
    return config if authority is None else config.replace(connect=True, authority=authority)


def simulated_user(
    case: Case, duration: float, clock: str, jitter: float, leash: float | None
) -> irrt.SimulatedUser:
    """The user walking `case.path` in `duration` (iterations or seconds), with jitter and leash × robot size."""
    size = robot_size(case.problem)
    return irrt.SimulatedUser(
        case.path,
        speed=case.problem.path_length(case.path) / duration,
        clock=clock,
        jitter=jitter * size,
        leash=None if leash is None else leash * size,
    )


def walk_share(m: tuple[float, bool] | None, duration: float, clock: str) -> str:
    """For a walk on the seconds clock, where along it the median guided run (censored
    median `m`) solved: a median near the share of the path at its hardest passage means the
    walk, not the planner, set the time. Empty for walks on the iterations clock."""
    if clock != "seconds" or m is None or not m[1]:
        return ""
    return f"solved at {m[0] / duration:.2f} of the walk; "


def guided_runs(
    case: Case,
    cfg_irrt: irrt.IRRT,
    user: irrt.SimulatedUser,
    runs: int,
    limit: float,
    store: RunStore | None = None,
    threads: int = 1,
) -> list[float | None]:
    """I-RRT guided by `user`, seeds 1..runs: times (None = unsolved); each run added to `store`.
    `threads`: I-RRT-Connect's."""
    threads = threads if cfg_irrt.connect else 1
    config = {
        **irrt_config_dict(cfg_irrt),
        **({"threads": threads} if cfg_irrt.connect else {}),
        "user": {
            "speed": user.speed,
            "clock": user.clock,
            "jitter": user.jitter,
            "leash": user.leash,
        },
    }
    times: list[float | None] = []
    for seed in range(1, runs + 1):
        r = irrt.plan(
            case.problem, cfg_irrt, user=user, seed=seed, time_limit=limit, threads=threads
        )
        check_solution(case, r, f"guided I-RRT seed {seed}")
        if store is not None:
            store.add(
                Run(
                    "irrt",
                    "irrt-connect-guided" if cfg_irrt.connect else "irrt-guided",
                    case.rel,
                    seed,
                    r.solved,
                    r.time_s,
                    r.checks,
                    config,
                )
            )
        times.append(r.time_s if r.solved else None)
    return times


def walks(traverse: list[float], walk_seconds: list[float]) -> list[tuple[str, float, str]]:
    """(label, duration, clock) of each user pace."""
    return [(f"{t:.0f} it", t, "iterations") for t in traverse] + [
        (f"{t:g} s", t, "seconds") for t in walk_seconds
    ]


def add_user_args(ap: argparse.ArgumentParser, traverse: list[float]) -> None:
    """The options irrt_claim.py and precision_sweep.py share."""
    ap.add_argument("--runs", type=int, default=10, help="seeds 1..runs")
    ap.add_argument("--time-limit", type=float, default=30.0)
    ap.add_argument("--problems", nargs="*", default=DEFAULT)
    ap.add_argument("--sampler", default="irrt")
    ap.add_argument(
        "--sigma",
        type=float,
        default=None,
        help="σ × the robot's size (default: irrt.IRRT's default)",
    )
    ap.add_argument(
        "--traverse",
        type=float,
        nargs="*",
        default=traverse,
        help="iterations the user takes to walk the path",
    )
    ap.add_argument(
        "--walk-seconds",
        type=float,
        nargs="*",
        default=[],
        help="also walk the path in this many wall seconds (a person's pace; clock=seconds)",
    )
    ap.add_argument("--make-paths", action="store_true", help="compute missing user paths (long)")
    ap.add_argument(
        "--path-budget",
        type=float,
        default=300.0,
        help="seconds per attempt for --make-paths",
    )


def speedup(best: tuple[float, bool] | None, guided: tuple[float, bool] | None) -> str:
    """best / guided censored medians: exact, `>` (best only a lower bound), `<` (guided one), or '-'."""
    if best is None or guided is None or not guided[0] or not (best[1] or guided[1]):
        return "-"
    r = best[0] / guided[0]
    return (
        f"{'' if best[1] and guided[1] else '>' if guided[1] else '<'}{r:.{0 if r >= 10 else 1}f}x"
    )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_user_args(ap, [1000, 2000, 5000])
    ap.add_argument("--jitter", type=float, default=0.01, help="user jitter × the robot's size")
    ap.add_argument(
        "--leash",
        nargs="+",
        default=["none", "0.03"],
        help="users: 'none' ignores Fa; F walks back while |Fa| > F × the robot's size",
    )
    ap.add_argument(
        "--screen",
        type=int,
        default=3,
        help="seeds a peer planner runs first; one that solves none of them runs no further (0: no screening)",
    )
    ap.add_argument("--out", help="write every run to this JSON file (after each seed)")
    ap.add_argument(
        "--auto-from",
        nargs="*",
        default=[],
        help="reuse the automatic runs of earlier --out files",
    )
    ap.add_argument(
        "--automatic-only",
        action="store_true",
        help="run only the automatic set (and write --out)",
    )
    ap.add_argument(
        "--skip-irrt-nouser",
        action="store_true",
        help="leave the no-user I-RRT out of the automatic set",
    )
    ap.add_argument(
        "--progress",
        action="store_true",
        help="one line per new automatic run on stderr",
    )
    ap.add_argument("--no-peer", action="store_true")
    ap.add_argument("--planners", nargs="+", default=["irrt"], choices=["irrt", "irrt-connect"])
    ap.add_argument("--authority", type=float, default=irrt.IRRT().authority, help="irrt-connect's")
    ap.add_argument("--threads", type=int, nargs="+", default=[1],
                    help="irrt-connect's threads: one row per value")  # fmt: skip
    args = ap.parse_args()
    require_omplapp()
    have_peer = use_peer(args.no_peer)
    store = RunStore(args.time_limit, args.auto_from)
    L = args.time_limit
    nouser = not args.skip_irrt_nouser
    auto_set = (
        "irrt RRT, RRT-Connect"
        + (", I-RRT no user" if nouser else "")
        + (", the peer's 8" if have_peer else "")
    )
    print(
        f"{args.runs} seeds, {L} s limit, medians censored at the limit; automatic set: {auto_set}; "
        f"'screened': a peer planner that solved none of the first {args.screen} seeds, not run further"
    )
    if not args.automatic_only:
        sigma = "irrt.IRRT default" if args.sigma is None else f"{args.sigma} x robot size"
        print(
            f"user: {args.sampler} sampler, sigma {sigma}, jitter {args.jitter} x robot size, "
            f"leash {' / '.join(args.leash)} (x robot size)"
        )
        print(
            f"{'problem':<12} {'walk':>8} {'leash':>6} {'planner':>15} {'guided':>13} {'best automatic':>32} "
            f"{'speed-up':>9}  user path"
        )
    tmp = tempfile.TemporaryDirectory()
    table: list[tuple[str, object]] = []
    cols = print_automatic_head(have_peer, nouser) if args.automatic_only else None
    for rel in args.problems:
        case = load_case(rel, tmp.name, not args.automatic_only, args.make_paths, args.path_budget)
        cfg_irrt = irrt_config(case, args.sampler, args.sigma)
        # Nothing to guide with: no row, and no automatic runs to compare with nothing.
        if case.path is None and not args.automatic_only:
            print(
                f"{case.name:<12} {'-':>8} {'-':>6} {'-':>15} {'-':>13} {'-':>32} {'-':>9}  {case.origin}",
                flush=True,
            )
            continue
        auto = run_automatic(
            case,
            cfg_irrt if nouser else None,
            store,
            args.runs,
            args.screen,
            have_peer,
            args.out,
            args.progress,
        )
        table.append((case.name, auto))
        if args.automatic_only:
            print_automatic_row(case.name, auto, cols)
            continue
        best = auto.best()
        best_cell = f"{auto.best_label()} {auto.cell(best)}" if best else "-"
        origin = f"{case.origin}; robot size {robot_size(case.problem):.3g}"
        for leash_name in args.leash:
            leash = None if leash_name == "none" else float(leash_name)
            for label, duration, clock in walks(args.traverse, args.walk_seconds):
                user = simulated_user(case, duration, clock, args.jitter, leash)
                rows = [
                    (n, t)
                    for n in args.planners
                    for t in (args.threads if n == "irrt-connect" else [1])
                ]
                for name, threads in rows:
                    authority = args.authority if name == "irrt-connect" else None
                    cfg = irrt_config(case, args.sampler, args.sigma, authority)
                    guided = guided_runs(case, cfg, user, args.runs, L, store, threads)
                    store.write(args.out)
                    median = censored_bound(guided, L)
                    speed = speedup(auto.bound(best) if best else None, median)
                    shown = f"{name}/{threads}t" if name == "irrt-connect" else name
                    print(
                        f"{case.name:<12} {label:>8} {leash_name:>6} {shown:>15} {run_cell(guided, L):>13} "
                        f"{best_cell:>32} {speed:>9}  {walk_share(median, duration, clock)}{origin}",
                        flush=True,
                    )
    store.write(args.out)
    if not args.automatic_only and table:
        print("\nevery automatic planner (solved/runs, censored median s)")
        cols = print_automatic_head(have_peer, nouser)
        for name, auto in table:
            print_automatic_row(name, auto, cols)


if __name__ == "__main__":
    main()
