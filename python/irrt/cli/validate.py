"""`irrt validate`: check every state and motion of a .path file."""

from __future__ import annotations

import argparse
import json
from typing import Any

from irrt.cli.args import number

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
    p.add_argument("--clearance", type=number(float, nonnegative=True), default=None, metavar="D",
                   help="also report the path's minimum clearance (states and motions) and the first "
                        "state closer than D to the environment; exit 1 if any is")  # fmt: skip
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from irrt.io.pathfile import read_path
    from irrt.resolve import load

    problem = load(args.problem)
    path = read_path(args.path, problem.space)
    check = problem.validate_path(path)
    out: dict[str, Any] = {
        "valid": check.valid,
        "index": check.index,
        "kind": check.kind,
        "states": len(path),
    }
    close = False
    if args.clearance is not None:
        from irrt.clearance import path_clearance

        profile = path_clearance(problem, path)
        out["clearance"] = profile.to_json(args.clearance)
        close = profile.first_state_closer(args.clearance) is not None
        close = close or profile.first_motion_closer(args.clearance) is not None
    if args.json:
        print(json.dumps(out))
    else:
        print(f"{args.path}: {len(path)} states, {check.describe()}")
        if args.clearance is not None:
            print(_describe_clearance(profile, args.clearance))
    return 0 if check.valid and not close else EXIT_INVALID


def _describe_clearance(profile, d: float) -> str:
    state, motion = profile.first_state_closer(d), profile.first_motion_closer(d)
    line = f"minimum clearance {profile.minimum:.6g}"
    if state is not None:
        line += f"; state {state} is closer than {d:g} ({profile.states[state]:.6g})"
    elif motion is not None:
        line += f"; motion {motion} -> {motion + 1} comes closer than {d:g}"
    else:
        line += f" >= {d:g}"
    return line
