"""The session's output folder: every file the viewer writes goes there, under a sanitised name.

``irrt interact --out DIR`` (default ``sessions/PROBLEM-YYYYmmdd-HHMMSS``, a
new folder per session) holds the trace of each planner run, the saved
sessions and the exported ``.path`` files. Names come from the problem
(its ``name``, which a ``.cfg`` or ``.toml`` file sets) or from the panel's
"file name" field, i.e. from the browser: :func:`safe_name` keeps letters,
digits, ``-``, ``_`` and inner dots and replaces the rest, so ``../x``,
``/etc/passwd`` or ``C:\\x`` become plain names; :meth:`OutputFolder.file`
then checks that the resolved path (symbolic links followed) is inside the
folder and refuses it otherwise.
"""

from __future__ import annotations

import datetime as _dt
import os
import re

from irrt.errors import InputError

_UNSAFE = re.compile(r"[^A-Za-z0-9._-]+")
MAX_NAME = 120


def safe_name(text: str, default: str = "irrt") -> str:
    """``text`` as a plain file name: no separators, no leading dots, at most :data:`MAX_NAME` characters."""
    name = _UNSAFE.sub("_", text).strip("._-")[:MAX_NAME].strip("._-")
    return name or default


def stamp() -> str:
    return _dt.datetime.now().strftime("%Y%m%d-%H%M%S")


def default_folder(problem_name: str) -> str:
    """``sessions/PROBLEM-YYYYmmdd-HHMMSS``: a new folder for each session."""
    return os.path.join("sessions", f"{safe_name(problem_name, 'problem')}-{stamp()}")


class OutputFolder:
    """One folder (created on first write); :meth:`file` gives a path inside it for any name."""

    def __init__(self, path: str) -> None:
        self.path = os.path.abspath(path)

    def file(self, name: str, suffix: str) -> str:
        """``FOLDER/<safe name><suffix>`` (the folder created); InputError if it would resolve outside the folder."""
        try:
            os.makedirs(self.path, exist_ok=True)
        except OSError as e:
            raise InputError(
                f"cannot create the output folder: {e.strerror or e}", file=self.path
            ) from None
        path = os.path.join(self.path, safe_name(name) + suffix)
        root = os.path.realpath(self.path)
        if (
            os.path.dirname(os.path.realpath(path)) != root
        ):  # e.g. a symbolic link planted in the folder
            raise InputError("resolves outside the session's output folder", file=path)
        return path

    def __str__(self) -> str:
        return self.path
