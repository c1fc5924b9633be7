"""`irrt analysis`: the paper's §VII sweep (Fig. 9) in one resumable command."""

from __future__ import annotations

import argparse
from pathlib import Path

from irrt import _core
from irrt.cli.args import number


def add_parser(sub: argparse._SubParsersAction) -> None:
    from irrt.experiments import grid as g

    p = sub.add_parser(
        "analysis",
        help="the paper's sampler x sigma x user-speed sweep (Fig. 9), resumable",
        description=(
            "Runs I-RRT with a simulated user on the scene's user path for every sampler, sigma and user speed, "
            "stores each run as it finishes in DIR/results.sqlite and DIR/results.csv, and writes DIR/fig9.png "
            "and DIR/summary.md. Restarted with the same --out and parameters it runs only what is missing "
            "(after a Ctrl-C, too: the stored runs are kept, the figures drawn from them, the exit code is 130). "
            "User speeds are C-space distance per planner iteration (deterministic for a seed)."
        ),
    )
    p.add_argument(
        "--scene", default="analysis", help="built-in scene, .toml or .cfg (default: analysis)"
    )
    p.add_argument(
        "--user-path",
        default="user",
        metavar="NAME|FILE",
        help="the simulated user's path (default: user)",
    )
    p.add_argument(
        "--samplers",
        default=",".join(g.DEFAULT_SAMPLERS),
        help="comma-separated (default: %(default)s)",
    )
    p.add_argument(
        "--sigmas",
        default=",".join(f"{s:g}" for s in g.DEFAULT_SIGMAS),
        help="default: %(default)s",
    )
    p.add_argument(
        "--speeds",
        default=",".join(f"{s:g}" for s in g.DEFAULT_SPEEDS),
        help="default: %(default)s",
    )
    p.add_argument(
        "--runs",
        type=number(int, positive=True),
        default=None,
        help=f"per point (default {g.DEFAULT_RUNS})",
    )
    p.add_argument("--time-limit", type=number(float, positive=True), default=None,
                   help=f"seconds per run (default {g.DEFAULT_TIME_LIMIT:g})")  # fmt: skip
    p.add_argument(
        "--max-iterations",
        type=number(int, positive=True),
        default=None,
        help="iteration budget per run",
    )
    defaults = _core.IrrtConfig()
    p.add_argument("--alpha", type=number(float, unit=True), default=defaults.alpha,
                   help=f"user share of Fr (default {defaults.alpha:g})")  # fmt: skip
    p.add_argument("--p", type=number(int, positive=True), default=defaults.p,
                   help=f"nodes in Fa's centre of mass (default {defaults.p})")  # fmt: skip
    p.add_argument(
        "--seed",
        type=number(int),
        default=0,
        help="base seed; run seeds derive from it (default 0)",
    )
    p.add_argument(
        "--workers",
        type=number(int, positive=True),
        default=None,
        help="local processes (default: cores)",
    )
    p.add_argument(
        "--ray",
        metavar="ADDRESS",
        default=None,
        help="run as Ray tasks on this cluster (HOST:PORT or auto)",
    )
    p.add_argument(
        "--out", type=Path, default=None, help="results directory (default: irrt-analysis[-quick])"
    )
    p.add_argument("--quick", action="store_true",
                   help=f"preset: {g.QUICK_RUNS} runs, {g.QUICK_TIME_LIMIT:g} s limit (< 10 min on 2 cores)")  # fmt: skip
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument("--planner", choices=("irrt", "irrt-connect"), default="irrt",
                   help="irrt (the paper's Fig. 9) or irrt-connect (the same user and samplers on two trees, "
                   "one thread)")  # fmt: skip
    p.set_defaults(run=run)


def grid_from_args(args: argparse.Namespace):
    """The :class:`~irrt.experiments.grid.Grid` the arguments describe (InputError on an empty or bad grid)."""
    from irrt.experiments import grid as g

    quick = args.quick
    runs = args.runs if args.runs is not None else (g.QUICK_RUNS if quick else g.DEFAULT_RUNS)
    limit = (
        args.time_limit
        if args.time_limit is not None
        else (g.QUICK_TIME_LIMIT if quick else g.DEFAULT_TIME_LIMIT)
    )
    samplers = tuple(s.strip() for s in args.samplers.split(",") if s.strip())
    return g.Grid(
        scene=args.scene,
        user_path=args.user_path,
        samplers=samplers,
        sigmas=g.parse_list(args.sigmas, float, "--sigmas"),
        speeds=g.parse_list(args.speeds, float, "--speeds"),
        runs=runs,
        time_limit=limit,
        max_iterations=args.max_iterations,
        alpha=args.alpha,
        p=args.p,
        seed=args.seed,
        planner=args.planner,
    )


def executor_from_args(args: argparse.Namespace):
    from irrt.experiments.pool import LocalPool

    if args.ray is not None:
        from irrt.experiments.ray_cluster import RayExecutor

        return RayExecutor(args.ray)
    return LocalPool(args.workers)


def run(args: argparse.Namespace) -> int:
    import sys

    from irrt import interrupt
    from irrt.cli.args import EXIT_INTERRUPTED
    from irrt.experiments.sweep import check_out_dir, prepare, run_sweep

    grid = prepare(grid_from_args(args))
    out = args.out or Path("irrt-analysis-quick" if args.quick else "irrt-analysis")
    check_out_dir(
        out, grid
    )  # before connecting anywhere: a refused sweep leaves the results untouched
    executor = executor_from_args(args)
    where = executor.describe()
    try:  # Ctrl-C ends the sweep after the rows already stored, then the figures are drawn from them
        report = interrupt.run(
            lambda: run_sweep(grid, out, executor, progress=not args.no_progress)
        )
    finally:
        executor.close()
    rate = "" if report.ran == 0 else f" ({report.runs_per_minute:.1f} runs/min on {where})"
    print(f"{report.ran} runs in {report.wall_s:.1f} s{rate}; {report.skipped} were already stored; "
          f"{report.total}/{grid.size} in {out / 'results.sqlite'}")  # fmt: skip
    print(f"wrote {report.figure}, {report.summary}, {report.csv}")
    if interrupt.requested():
        print(f"irrt: interrupted: {report.total}/{grid.size} runs are stored in {out / 'results.sqlite'}; "
              f"run the same command again to resume (it runs only the {grid.size - report.total} missing)",
              file=sys.stderr)  # fmt: skip
        return EXIT_INTERRUPTED
    return 0
