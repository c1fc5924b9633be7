"""`irrt plan`: plan a path for a problem."""

from __future__ import annotations

import argparse
import json

from irrt.cli.args import number


def add_parser(sub: argparse._SubParsersAction) -> None:
    from irrt.planning import PLANNERS

    p = sub.add_parser("plan", help="plan a path for a problem", description="Plan from start to goal.")
    p.add_argument("problem", help="an OMPL.app .cfg file or a built-in scene name (irrt scene list)")
    p.add_argument("--planner", choices=PLANNERS, default="rrtconnect")
    p.add_argument("--seed", type=number(int), default=0)
    p.add_argument("--time-limit", type=number(float, positive=True), default=None, help="seconds (default 30)")
    p.add_argument("--max-iterations", type=number(int, positive=True), default=None)
    p.add_argument("--range", type=number(float, positive=True), default=None, help="longest motion added at once")
    p.add_argument("--goal-bias", type=number(float, unit=True), default=None, help="RRT only (default 0.05)")
    p.add_argument("--simplify", action="store_true", help="shortcut the path (re-validated)")
    p.add_argument("--path-out", metavar="FILE", help="write the path in OMPL's .path layout")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from irrt.planning import plan
    from irrt.problem import Problem

    problem = Problem.load(args.problem)
    time_limit = args.time_limit
    if time_limit is None and args.max_iterations is None:
        time_limit = 30.0
    result = plan(
        problem,
        args.planner,
        seed=args.seed,
        time_limit=time_limit,
        max_iterations=args.max_iterations,
        range=args.range,
        goal_bias=args.goal_bias,
        simplify=args.simplify,
    )
    if args.path_out and result.solved:
        from irrt.io.pathfile import write_path

        write_path(args.path_out, result.path)
    if args.json:
        print(json.dumps(result.to_json()))
    else:
        _print_result(problem.name, result)
    return 0


def _print_result(name: str, result) -> None:
    from rich.console import Console
    from rich.table import Table

    table = Table(title=f"{result.planner} on {name}", show_header=False)
    rows = [
        ("solved", str(result.solved)),
        ("status", result.status),
        ("time", f"{result.time_s:.4f} s"),
        ("iterations", str(result.iterations)),
        ("nodes", str(result.nodes)),
        ("validity checks", str(result.checks)),
        ("path states", str(len(result.path))),
        ("path length", "-" if result.path_length is None else f"{result.path_length:.4f}"),
    ]
    for k, v in rows:
        table.add_row(k, v)
    Console().print(table)
