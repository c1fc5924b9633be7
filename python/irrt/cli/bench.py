"""`irrt bench`: planners × problems × runs into OMPL's benchmark log format, plus a terminal table."""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from irrt.cli.args import number


def add_parser(sub: argparse._SubParsersAction) -> None:
    from irrt.interactive import CLOCKS

    p = sub.add_parser(
        "bench",
        help="benchmark planners; writes OMPL's benchmark log (Planner Arena)",
        description=(
            "Runs every planner on every problem RUNS times and writes OMPL's benchmark log format, which "
            "OMPL's ompl_benchmark_statistics.py turns into a Planner Arena database. Planners: rrt, rrtconnect, "
            "irrt, with options after a colon, e.g. irrt:sampler=mag,sigma=0.5,speed=0.001,jitter=0.05,leash=0.5 (an I-RRT with a user "
            "path needs a speed, C-space distance per iteration). --user-trace replays a user recorded by "
            "`irrt interact` (docs/trace.md) for the irrt specs without path=, as `irrt plan --user-trace` does. "
            "Run r uses seed --seed + r."
        ),
    )
    p.add_argument(
        "problems", nargs="+", metavar="PROBLEM", help="built-in scene names, .toml or .cfg files"
    )
    p.add_argument("--planners", action="append", required=True, metavar="SPEC[,SPEC...]",
                   help="rrt, rrtconnect, irrt[:key=value,...] (repeatable)")  # fmt: skip
    p.add_argument(
        "--runs", type=number(int, positive=True), default=10, help="runs per planner (default 10)"
    )
    p.add_argument(
        "--time-limit",
        type=number(float, positive=True),
        default=None,
        help="seconds per run (default 10)",
    )
    p.add_argument(
        "--max-iterations",
        type=number(int, positive=True),
        default=None,
        help="iteration budget per run",
    )
    p.add_argument(
        "--user-path", metavar="NAME|FILE", help="simulated user path for irrt specs without path="
    )
    p.add_argument(
        "--user-speed",
        type=number(float, positive=True),
        help="user speed for irrt specs without speed=",
    )
    p.add_argument(
        "--user-trace",
        metavar="FILE",
        help="a recorded user trace for irrt specs without path= (docs/trace.md)",
    )
    p.add_argument(
        "--user-clock",
        choices=CLOCKS,
        help="replay --user-trace by iterations (default: deterministic) or seconds",
    )
    p.add_argument("--seed", type=number(int), default=0, help="seed of run 0 (default 0)")
    p.add_argument("--workers", type=number(int, positive=True), default=1,
                   help="concurrent runs (default 1: OMPL runs one at a time, for comparable timings)")  # fmt: skip
    p.add_argument("--log", type=Path, metavar="FILE",
                   help="OMPL benchmark log to write (several problems: FILE.<problem>.log each)")  # fmt: skip
    p.set_defaults(run=run)


def log_paths(log: Path, names: list[str]) -> dict[str, Path]:
    """One log per problem (OMPL's statistics script reads one experiment per file)."""
    if len(names) == 1:
        return {names[0]: log}
    stem, suffix = (log.stem, log.suffix) if log.suffix else (log.name, ".log")
    return {n: log.with_name(f"{stem}.{Path(n).stem}{suffix}") for n in names}


def run(args: argparse.Namespace) -> int:
    from irrt import interrupt
    from irrt.cli.args import EXIT_INTERRUPTED
    from irrt.errors import InputError
    from irrt.experiments import bench as b
    from irrt.experiments import bench_user
    from irrt.experiments import omplog
    from irrt.experiments.pool import LocalPool
    from irrt.experiments.runner import load_problem

    planners = b.parse_planners(args.planners)
    time_limit = args.time_limit if args.time_limit is not None or args.max_iterations else 10.0
    names = list(dict.fromkeys(args.problems))
    problems = {n: load_problem(n) for n in names}
    users = {spec: b.user_of(spec, args.user_path, args.user_speed) for spec in planners}
    traced = _traced_specs(args, planners, users)
    if args.user_speed is not None and not any(path for path, _ in users.values()):
        raise InputError(
            "--user-speed needs an irrt planner with a user path (--user-path or path=)",
            field="--user-speed",
        )
    clock = args.user_clock or "iterations"
    blocks: dict[tuple[str, b.PlannerSpec], b.Block] = {}
    tasks = []
    for n, problem in problems.items():
        for spec in planners:
            path, speed = users[spec]
            if path is not None:
                from irrt.resolve import user_path

                user_path(problem, path)  # fail before any run, not in a worker
            common = b.common_properties(problem, spec, path, speed)
            if spec in traced:
                bench_user.trace_user(
                    n, args.user_trace, clock
                )  # a bad trace fails here, not in a worker
                common = bench_user.trace_properties(common, args.user_trace, clock)
            blocks[(n, spec)] = b.Block(spec, common)
            for r in range(args.runs):
                task = (n, spec, r, args.seed + r, time_limit, args.max_iterations, path, speed)
                tasks.append(
                    bench_user.TraceTask(*task, args.user_trace, clock)
                    if spec in traced
                    else b.BenchTask(*task)
                )
    if args.log is not None and args.log.parent and not args.log.parent.exists():
        raise InputError("no such directory", file=str(args.log.parent), field="--log")
    started = time.monotonic()
    spent: dict[str, float] = dict.fromkeys(names, 0.0)

    def collect() -> (
        None
    ):  # in a helper thread: Ctrl-C stops it after the finished runs (irrt.interrupt)
        for done, (task, props) in enumerate(
            LocalPool(args.workers).run(bench_user.execute, tasks), 1
        ):
            blocks[(task.problem, task.planner)].runs[task.run] = props
            spent[task.problem] += props["time REAL"]
            print(b.progress_line(done, len(tasks), task, props), file=sys.stderr, flush=True)

    interrupt.run(collect)
    wall = time.monotonic() - started
    if args.log is not None:
        for n, log_path in log_paths(args.log, names).items():
            problem = problems[n]
            setup = "\n".join(f"{k}: {v}" for k, v in problem.describe().items())
            setup += "\n\nProperties of benchmarked planners:\n" + "\n".join(
                f"{blocks[(n, s)].planner.ompl_name}: "
                + ", ".join(f"{k}={v}" for k, v in blocks[(n, s)].common.items())
                for s in planners
            )
            exp = omplog.experiment_for(
                "_".join(problem.name.split()),  # the statistics script keeps the name's last word only
                [omplog.PlannerRuns(s.ompl_name, blocks[(n, s)].common, blocks[(n, s)].ordered()) for s in planners],
                time_limit=time_limit or 0.0, runs=args.runs, seed=args.seed,
                total_time=spent[n] if len(names) > 1 else wall, setup=setup,
                parameters={"max_iterations INTEGER": args.max_iterations or 0},
            )  # fmt: skip
            omplog.write_log(log_path, exp)
            print(f"wrote {log_path}")
    labels = {
        s: s.label + (f" + trace {Path(args.user_trace).name} ({clock})" if s in traced else "")
        for s in planners
    }
    _print_table(names, planners, blocks, b.summarize, labels)
    if interrupt.requested():
        done = sum(len(block.runs) for block in blocks.values())
        print(f"irrt: interrupted: {done} of {len(tasks)} runs finished" + (" and are in the log" if args.log else ""),
              file=sys.stderr)  # fmt: skip
        return EXIT_INTERRUPTED
    return 0


def _traced_specs(args: argparse.Namespace, planners, users) -> set:
    """The irrt specs that --user-trace guides (those without a path= of their own); checks the options."""
    from irrt.errors import InputError

    if args.user_trace is None:
        if args.user_clock is not None:
            raise InputError(
                "--user-clock needs --user-trace (user paths run on the iteration clock)",
                field="--user-clock",
            )
        return set()
    if args.user_path is not None or args.user_speed is not None:
        raise InputError(
            "--user-trace replays a recorded user: drop --user-path/--user-speed",
            field="--user-trace",
        )
    traced = {s for s in planners if s.kind in ("irrt", "irrt-connect") and users[s][0] is None}
    if not traced:
        raise InputError(
            "--user-trace needs an irrt planner without a path= of its own", field="--user-trace"
        )
    return traced


def _print_table(names, planners, blocks, summarize, labels) -> None:
    from rich.console import Console
    from rich.table import Table

    def f(x: float | None, fmt: str) -> str:
        return "-" if x is None else format(x, fmt)

    table = Table(
        title="irrt bench (times in s; medians of iterations, tree states, solution length)"
    )
    for col in (
        "problem",
        "planner",
        "solved",
        "mean time",
        "median time",
        "iterations",
        "states",
        "length",
    ):
        left = col in ("problem", "planner")
        table.add_column(
            col, justify="left" if left else "right", overflow="fold" if left else "ellipsis"
        )
    for n in names:
        for spec in planners:
            s = summarize(blocks[(n, spec)].ordered())
            table.add_row(
                n, labels[spec], f"{s['solved']}/{s['runs']}", f(s["mean_time"], ".4f"), f(s["median_time"], ".4f"),
                f(s["median_iterations"], ".0f"), f(s["median_states"], ".0f"), f(s["median_length"], ".3f"),
            )  # fmt: skip
    console = Console()
    if (
        not console.is_terminal
    ):  # a log or a pipe: no reason to fold the planner labels at 80 columns
        console = Console(width=max(console.width, 140))
    console.print(table)
