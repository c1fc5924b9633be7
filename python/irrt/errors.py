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
        super().__init__(f"{where}: {message}" if where else message)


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

    def __init__(self, message: str, *, file: str | None = None, field: str | None = None, kind: str = "corrupt"):
        super().__init__(message, file=file, field=field)
        self.kind = kind


class PlannerError(IrrtError, RuntimeError):
    """The planner failed (e.g. its native thread panicked)."""
