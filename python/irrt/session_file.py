"""Saved sessions (docs/session-format.md): what :meth:`irrt.Session.save` writes besides the native state, and how
:meth:`irrt.Session.load` finds the parameters and the user again (and :func:`irrt.load_session` the problem).

The native layer writes and checks the file (header, problem fingerprint, checksum, the complete planner and
user-model state); this module adds the ``meta`` text — JSON naming the problem (its name and source, so
``irrt.load_session(path)`` can load it again), the irrt version and when it was saved — and turns the saved
parameters back into :class:`irrt.IRRT` and :class:`irrt.SimulatedUser` / :class:`irrt.UserTrace`.
"""

from __future__ import annotations

import datetime as _dt
import json
import os
from typing import Any

from irrt import _core
from irrt.errors import SessionFileError
from irrt.problem import Problem

#: The file extension irrt uses for saved sessions.
SUFFIX = ".irrts"


def meta_text(problem: Problem, extra: dict[str, Any] | None = None) -> str:
    """The JSON ``meta`` of a saved session: the problem's name, source and space, irrt's version, the time."""
    meta = {
        "problem": problem.name,
        "source": problem.source,
        "space": problem.space,
        "irrt": _core.__version__,
        "saved_at": _dt.datetime.now().astimezone().isoformat(timespec="seconds"),
        **(extra or {}),
    }
    return json.dumps(meta)


def meta_of(saved: _core.NativeSavedSession) -> dict[str, Any]:
    """The ``meta`` JSON of a file, or {} when it has none (a file written by the Rust API alone)."""
    try:
        meta = json.loads(saved.meta) if saved.meta else {}
    except ValueError:
        return {}
    return meta if isinstance(meta, dict) else {}


def read(path: str | os.PathLike[str]) -> _core.NativeSavedSession:
    """Reads and decodes a session file (SessionFileError naming it when unusable)."""
    return _core.NativeSavedSession.read(os.fspath(path))


def problem_source(saved: _core.NativeSavedSession) -> str:
    """The problem spec a file names (a built-in scene, or the .cfg / .toml file it came from) for
    :func:`irrt.load`; a SessionFileError when it names none that can be loaded here."""
    meta = meta_of(saved)
    source = str(meta.get("source", ""))
    spec = source.removeprefix("builtin:")
    if source.startswith("builtin:") or (spec and os.path.exists(spec)):
        return spec
    named = f" '{saved.label}'" if saved.label else ""
    raise SessionFileError(
        f"saved for problem{named} from {source or 'an unknown source'}, which cannot be loaded here: give the problem",
        file=saved.path,
        kind="problem",
    )


def user_of(saved: _core.NativeSavedSession) -> Any:
    """The saved simulated user as an :class:`irrt.SimulatedUser` / :class:`irrt.UserTrace`, or None (a live user)."""
    from irrt.interactive import SimulatedUser, UserTrace

    u = saved.user()
    if u is None:
        return None
    if u["kind"] == "path":
        return SimulatedUser(
            u["path"],
            speed=u["speed"],
            clock=u["clock"],
            jitter=u["jitter"],
            fu_horizon=u["fu_horizon"],
        )
    return UserTrace(u["times"], u["states"], fu=u["fu"], clock=u["clock"])
