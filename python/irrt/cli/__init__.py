"""The ``irrt`` command line: one module per command, each with ``add_parser`` and ``run``.

Every command has ``--help``. Bad input (a missing mesh, a malformed cfg, an
unknown planner, NaN, ...) prints one line naming the file and the field and
exits with code 2; ``irrt validate`` exits 1 for an invalid path.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from irrt.cli import analysis, bench, gltf, interact, plan, scene, validate
from irrt.cli.args import EXIT_BAD_INPUT, EXIT_FAILURE, EXIT_INTERRUPTED, Parser
from irrt.errors import InputError, IrrtError

__all__ = ["EXIT_BAD_INPUT", "EXIT_FAILURE", "EXIT_INTERRUPTED", "build_parser", "main"]

COMMANDS = (plan, validate, scene, bench, analysis, interact, gltf)


def build_parser() -> argparse.ArgumentParser:
    parser = Parser(prog="irrt", description="Interactive motion planning (I-RRT) for CAD scenes.")
    sub = parser.add_subparsers(dest="command", required=True)
    for command in COMMANDS:
        command.add_parser(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return int(args.run(args))
    except InputError as e:
        print(f"irrt: error: {e}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except IrrtError as e:
        print(f"irrt: error: {e}", file=sys.stderr)
        return EXIT_FAILURE
    except KeyboardInterrupt:
        print("irrt: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED


if __name__ == "__main__":
    sys.exit(main())
