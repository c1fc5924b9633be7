"""irrt's exceptions.

Every error a user can cause by bad input is an :class:`InputError` naming the
file and the field, so the CLI can print one clear line and exit with code 2.
The classes are defined once, natively (``crates/irrt-py/src/errors.rs``),
where the core's errors are mapped onto them; this module re-exports them::

    IrrtError(Exception)
    ├── InputError(IrrtError, ValueError)   file, field, message
    │   ├── MeshError
    │   ├── InvalidStateError
    │   └── SessionFileError                 + kind: io, format, version, corrupt, problem
    └── PlannerError(IrrtError, RuntimeError)
"""

from __future__ import annotations

from irrt._core import (
    InputError,
    InvalidStateError,
    IrrtError,
    MeshError,
    PlannerError,
    SessionFileError,
    printable,
)

__all__ = [
    "InputError",
    "InvalidStateError",
    "IrrtError",
    "MeshError",
    "PlannerError",
    "SessionFileError",
    "in_file",
    "printable",
]


def in_file(e: InputError, file: str) -> InputError:
    """``e`` (same class, field and message) as raised by reading ``file``: for errors of the native
    core, which knows values but not the file they came from."""
    return type(e)(e.message, file=file, field=e.field)
