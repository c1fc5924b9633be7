"""What the commands share: the parser, its argument types and the exit codes.

The parser reports a usage error in one line (exit code 2) and remembers which options the command
line gave (:func:`given`): ``--resume`` refuses an option given explicitly, even at its default.
"""

from __future__ import annotations

import argparse
import math
from typing import Any

EXIT_FAILURE = 1
EXIT_BAD_INPUT = 2
EXIT_INTERRUPTED = 130

#: The namespace attribute holding the dest names of the options the command line gave.
_GIVEN = "given_options"


class _Store(argparse.Action):
    """argparse's ``store`` action, which also notes the option as given."""

    def __call__(
        self,
        parser: argparse.ArgumentParser,
        namespace: argparse.Namespace,
        values: Any,
        option_string: str | None = None,
    ) -> None:
        self.store(parser, namespace, values, option_string)
        vars(namespace).setdefault(_GIVEN, set()).add(self.dest)

    def store(self, parser: Any, namespace: argparse.Namespace, values: Any, option: Any) -> None:
        setattr(namespace, self.dest, values)


class Flag(_Store, argparse.BooleanOptionalAction):
    """``--x / --no-x``, noted as given like a stored option."""

    def store(self, parser: Any, namespace: argparse.Namespace, values: Any, option: Any) -> None:
        argparse.BooleanOptionalAction.__call__(self, parser, namespace, values, option)


class Parser(argparse.ArgumentParser):
    """argparse, but a usage error is one line (and exit code 2), not the whole usage block; options
    stored with the default action are noted as given (subcommands' parsers are of this class too)."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self.register("action", None, _Store)
        self.register("action", "store", _Store)

    def error(self, message: str) -> None:  # type: ignore[override]
        self.exit(EXIT_BAD_INPUT, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def given(args: argparse.Namespace) -> set[str]:
    """The dest names of the options the command line gave (parsed by :class:`Parser`)."""
    return set(getattr(args, _GIVEN, ()))


def number(kind: type, *, positive: bool = False, unit: bool = False, nonnegative: bool = False):
    """An argparse type that rejects NaN/inf and, optionally, non-positive, negative or non-[0, 1]
    values."""

    def parse(text: str):
        try:
            value = kind(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
        if isinstance(value, float) and not math.isfinite(value):
            raise argparse.ArgumentTypeError(f"must be finite, got {text}")
        if positive and value <= 0:
            raise argparse.ArgumentTypeError(f"must be positive, got {text}")
        if unit and not 0 <= value <= 1:
            raise argparse.ArgumentTypeError(f"must be in [0, 1], got {text}")
        if (kind is int or nonnegative) and value < 0:
            raise argparse.ArgumentTypeError(f"must be non-negative, got {text}")
        return value

    return parse


def port(text: str) -> int:
    """An argparse type: a TCP/UDP port, 0 (any free one) to 65535."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a port number: {text!r}") from None
    if not 0 <= value <= 65535:
        raise argparse.ArgumentTypeError(f"must be a port from 0 to 65535, got {text}")
    return value
