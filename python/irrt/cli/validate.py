"""`irrt validate`: check every state and motion of a .path file."""

from __future__ import annotations

import argparse
import json

EXIT_INVALID = 1


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "validate",
        help="check every state and motion of a .path file",
        description="Exit 0 when the path is valid, 1 when it is not (naming the first bad index).",
    )
    p.add_argument("problem")
    p.add_argument("path", metavar="PATHFILE")
    p.add_argument("--json", action="store_true")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from irrt.io.pathfile import read_path
    from irrt.resolve import load

    problem = load(args.problem)
    path = read_path(args.path, problem.space)
    check = problem.validate_path(path)
    if args.json:
        print(
            json.dumps(
                {
                    "valid": check.valid,
                    "index": check.index,
                    "kind": check.kind,
                    "states": len(path),
                }
            )
        )
    else:
        print(f"{args.path}: {len(path)} states, {check.describe()}")
    return 0 if check.valid else EXIT_INVALID
