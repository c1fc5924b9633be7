"""irrt's exceptions.

Every error a user can cause by bad input is an :class:`InputError` naming the
file and the field, so the CLI can print one clear line and exit with code 2.
Errors raised by the native core are mapped onto these classes by
``irrt._core`` (see ``crates/irrt-py/src/errors.rs``).
"""

from __future__ import annotations


class IrrtError(Exception):
    """Base class of irrt's errors."""


class InputError(IrrtError, ValueError):
    """Bad input: ``file`` and ``field`` say where, ``message`` what."""

    def __init__(self, message: str, *, file: str | None = None, field: str | None = None):
        self.file = file
        self.field = field
        self.message = message
        where = ": ".join(p for p in (file, field) if p)
        super().__init__(printable(f"{where}: {message}" if where else message))


def printable(text: str) -> str:
    """``text`` with control characters escaped (``\\n``, ``\\x00``, ``\\x1b``): an error stays one line,
    and a crafted file name cannot send terminal escapes."""
    return "".join(c if c.isprintable() else repr(c)[1:-1] for c in text)


def in_file(e: InputError, file: str) -> InputError:
    """``e`` (same class, field and message) as raised by reading ``file``: for errors of the native
    core, which knows values but not the file they came from."""
    return type(e)(e.message, file=file, field=e.field)


class MeshError(InputError):
    """A mesh file that cannot be read or used."""


class InvalidStateError(InputError):
    """A start or goal state outside the bounds or in collision."""


class SessionFileError(InputError):
    """A saved session (docs/session-format.md) that cannot be used; ``file`` names it.

    ``kind`` says why: ``"io"`` (cannot be read or written), ``"format"``
    (not a session file), ``"version"`` (a newer format), ``"corrupt"``
    (truncated or damaged), ``"problem"`` (saved for another problem).
    """

    def __init__(
        self,
        message: str,
        *,
        file: str | None = None,
        field: str | None = None,
        kind: str = "corrupt",
    ):
        super().__init__(message, file=file, field=field)
        self.kind = kind


class PlannerError(IrrtError, RuntimeError):
    """The planner failed (e.g. its native thread panicked)."""
