"""The ``irrt`` command line: one module per command, each with ``add_parser`` and ``run``.

Every command has ``--help``. Bad input (a missing mesh, a malformed cfg, an
unknown planner, NaN, ...) prints one line naming the file and the field and
exits with code 2; ``irrt validate`` exits 1 for an invalid path.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from irrt.cli import analysis, bench, interact, plan, scene, validate
from irrt.errors import InputError, IrrtError

EXIT_FAILURE = 1
EXIT_BAD_INPUT = 2
EXIT_INTERRUPTED = 130

COMMANDS = (plan, validate, scene, bench, analysis, interact)


class _Parser(argparse.ArgumentParser):
    """argparse, but a usage error is one line (and exit code 2), not the whole usage block."""

    def error(self, message: str) -> None:  # type: ignore[override]
        self.exit(EXIT_BAD_INPUT, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="irrt", description="Interactive motion planning (I-RRT) for CAD scenes.")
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
