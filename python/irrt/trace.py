"""User traces: what a person did in an interactive session, to replay it later.

Every ``irrt interact`` session writes one (docs/trace.md has the format):
the user's ``q_user`` and ``Fu`` at the device's rate, each stamped with the
wall time since the session started *and* the planner iteration at that
moment, plus the problem, the I-RRT parameters and the seed. Replayed by
``irrt plan PROBLEM --planner irrt --user-trace FILE`` as an
:class:`irrt.UserTrace` — by seconds (as it happened) or by iterations
(deterministic: the same trace, seed and parameters give the same tree), so
one person's guidance becomes a reproducible benchmark case.

The file is text: two header lines, then one sample a line, written as the
session runs (a crash loses at most the last buffered lines). A still user
is not written at 1 kHz: a run of identical samples keeps only its first and
last rows, which replays identically under linear interpolation.
"""

from __future__ import annotations

import datetime as _dt
import json
import math
import os
import threading
from dataclasses import dataclass, field
from typing import Any, TextIO

import numpy as np

from irrt.errors import InputError

MAGIC = "# irrt-trace"
VERSION = 1
_LAYOUT = {"se2": ("x", "y", "theta"), "se3": ("x", "y", "z", "qx", "qy", "qz", "qw")}
_FU = {
    "se2": ("fu_x", "fu_y", "fu_theta"),
    "se3": ("fu_x", "fu_y", "fu_z", "fu_rx", "fu_ry", "fu_rz"),
}


def columns(space: str) -> list[str]:
    """The data columns of a trace of ``space``."""
    return ["t", "iteration", *_LAYOUT[space], *_FU[space]]


@dataclass
class Trace:
    """A trace read back: ``times`` (s), ``iterations``, ``states`` (n, len), ``fu`` (n, dim)."""

    header: dict[str, Any]
    times: np.ndarray
    iterations: np.ndarray
    states: np.ndarray
    fu: np.ndarray
    footer: dict[str, Any] | None = None
    #: The adaptive mode's values over the session (``# adapted`` lines):
    #: dicts with ``t``, ``iteration``, ``sigma``, ``alpha``, ``uniform_period_max``
    #: and what it measured (``precision``, ``user_speed``, ``user_wobble``, ...).
    adapted: list[dict[str, Any]] = field(default_factory=list)

    @property
    def space(self) -> str:
        return str(self.header["space"])

    def __len__(self) -> int:
        return len(self.times)

    def user(self, clock: str = "iterations"):
        """The :class:`irrt.UserTrace` that replays this trace by ``clock``."""
        from irrt.users import CLOCKS, UserTrace

        if clock not in CLOCKS:
            raise InputError(
                f"unknown clock {clock!r} (known: {', '.join(CLOCKS)})", field="--user-clock"
            )
        times = self.iterations.astype(np.float64) if clock == "iterations" else self.times
        return UserTrace(times=times, states=self.states, fu=self.fu, clock=clock)


class TraceWriter:
    """Appends samples to a trace file; thread-safe, cheap per sample (buffered text).

    ``append`` is called by the interaction loop at the device's rate. The
    file is flushed at most every ``flush_s`` seconds of trace time and on
    ``close``, which also writes the footer line.
    """

    def __init__(
        self, path: str | os.PathLike[str], header: dict[str, Any], *, flush_s: float = 1.0
    ) -> None:
        self.path = os.fspath(path)
        space = header["space"]
        if space not in _LAYOUT:
            raise InputError(f"unknown space {space!r}", field="space")
        self._n, self._d = len(_LAYOUT[space]), len(_FU[space])
        full = {
            "format": "irrt-trace",
            "version": VERSION,
            **header,
            "state_len": self._n,
            "dimension": self._d,
            "columns": columns(space),
            "created": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
        }
        parent = os.path.dirname(self.path)
        try:
            if parent:
                os.makedirs(parent, exist_ok=True)
            self._fh: TextIO | None = open(self.path, "w", encoding="utf-8")
        except OSError as e:
            raise InputError(f"cannot write the trace file: {e}", file=self.path) from None
        self._fh.write(f"{MAGIC} {VERSION}\n# {json.dumps(full, sort_keys=True)}\n")
        self._lock = threading.Lock()
        self._held: str | None = None  # the last row of a run of identical samples, not yet written
        self._last_values: tuple[float, ...] | None = None
        self._last_flush = -math.inf
        self._flush_s = flush_s
        self.samples = 0
        self.rows = 0
        self._last_adapted: tuple[float, tuple[Any, ...]] | None = None

    def append(self, t: float, iteration: int, q: np.ndarray, fu: np.ndarray) -> None:
        values = tuple(float(v) for v in q) + tuple(float(v) for v in fu)
        if len(values) != self._n + self._d:
            raise InputError(
                f"expected {self._n} state and {self._d} Fu values", field="trace sample"
            )
        row = f"{float(t)!r} {int(iteration)} " + " ".join(repr(v) for v in values) + "\n"
        with self._lock:
            if self._fh is None:
                return
            self.samples += 1
            if values == self._last_values:
                self._held = row  # still: keep only the last row of the run
                return
            if self._held is not None:
                self._fh.write(self._held)
                self.rows += 1
                self._held = None
            self._fh.write(row)
            self.rows += 1
            self._last_values = values
            if t - self._last_flush >= self._flush_s:
                self._fh.flush()
                self._last_flush = t

    def adapted(
        self, t: float, iteration: int, values: dict[str, Any], every_s: float = 1.0
    ) -> None:
        """Records the adaptive mode's values (a ``# adapted {json}`` line; readers of
        samples skip it), at most once every ``every_s`` seconds and only when they changed."""
        key = tuple(round(float(v), 4) for v in values.values())
        with self._lock:
            if self._fh is None:
                return
            last = self._last_adapted
            if last is not None and (t - last[0] < every_s or last[1] == key):
                return
            self._last_adapted = (t, key)
            row = {
                "t": float(t),
                "iteration": int(iteration),
                **{k: float(v) for k, v in values.items()},
            }
            self._fh.write(f"# adapted {json.dumps(row, sort_keys=True)}\n")

    def close(self, footer: dict[str, Any] | None = None) -> None:
        with self._lock:
            if self._fh is None:
                return
            if self._held is not None:
                self._fh.write(self._held)
                self.rows += 1
                self._held = None
            end = {"samples": self.samples, "rows": self.rows, **(footer or {})}
            self._fh.write(f"# end {json.dumps(end, sort_keys=True)}\n")
            self._fh.close()
            self._fh = None


def read_trace(path: str | os.PathLike[str], problem=None) -> Trace:
    """A trace file, checked line by line (and against ``problem``'s space and state width).

    Every defect is one :class:`InputError` naming the file and the line.
    """
    name = os.fspath(path)
    try:
        with open(name, encoding="utf-8") as fh:
            lines = fh.read().split("\n")
    except FileNotFoundError:
        raise InputError("no such trace file", file=name) from None
    except (OSError, UnicodeDecodeError) as e:
        raise InputError(f"cannot read the trace file: {e}", file=name) from None
    if not lines or not lines[0].startswith(MAGIC):
        raise InputError(
            f"not an irrt trace (the first line must be '{MAGIC} {VERSION}')",
            file=name,
            field="line 1",
        )
    try:
        version = int(lines[0][len(MAGIC) :].strip())
    except ValueError:
        raise InputError("unreadable format version", file=name, field="line 1") from None
    if version != VERSION:
        raise InputError(
            f"trace format version {version}; this irrt reads version {VERSION}",
            file=name,
            field="line 1",
        )
    if len(lines) < 2 or not lines[1].startswith("# "):
        raise InputError("missing the header line", file=name, field="line 2")
    try:
        header = json.loads(lines[1][2:])
    except json.JSONDecodeError as e:
        raise InputError(f"the header is not JSON: {e.msg}", file=name, field="line 2") from None
    space = header.get("space") if isinstance(header, dict) else None
    if space not in _LAYOUT:
        raise InputError(f"unknown space {space!r} in the header", file=name, field="line 2")
    n, d = len(_LAYOUT[space]), len(_FU[space])
    if header.get("state_len", n) != n or header.get("dimension", d) != d:
        raise InputError(
            f"state_len/dimension do not match space {space}", file=name, field="line 2"
        )
    if problem is not None and (problem.space != space or problem.state_len != n):
        raise InputError(
            f"a trace of a {space} problem ({n} values a state) cannot guide this {problem.space} problem "
            f"({problem.state_len} values a state)",
            file=name,
            field="space",
        )
    rows: list[list[float]] = []
    footer = None
    adapted: list[dict[str, Any]] = []
    for number, line in enumerate(lines[2:], start=3):
        text = line.strip()
        if not text:
            continue
        if text.startswith("#"):
            if text.startswith("# end "):
                footer = _json_or_none(text[6:])
            elif text.startswith("# adapted "):
                row = _json_or_none(text[10:])
                if row is not None:
                    adapted.append(row)
            continue
        tokens = text.split()
        where = f"line {number}"
        if len(tokens) != 2 + n + d:
            raise InputError(
                f"expected {2 + n + d} numbers ({' '.join(columns(space))}), found {len(tokens)}",
                file=name,
                field=where,
            )
        try:
            values = [float(t) for t in tokens]
        except ValueError:
            raise InputError("not a number", file=name, field=where) from None
        if not all(math.isfinite(v) for v in values):
            raise InputError("not a finite number", file=name, field=where)
        if values[1] < 0 or values[1] != int(values[1]):
            raise InputError("the iteration must be a non-negative integer", file=name, field=where)
        if rows and (values[0] < rows[-1][0] or values[1] < rows[-1][1]):
            raise InputError("time and iteration must not decrease", file=name, field=where)
        rows.append(values)
    if not rows:
        raise InputError("the trace has no samples", file=name)
    a = np.array(rows, dtype=np.float64)
    states = np.ascontiguousarray(a[:, 2 : 2 + n])
    if space == "se3":
        norms = np.linalg.norm(states[:, 3:], axis=1)
        if np.any(norms < 1e-6):
            raise InputError(
                "a zero quaternion", file=name, field=f"line {3 + int(np.argmax(norms < 1e-6))}"
            )
        states[:, 3:] /= norms[:, None]
    return Trace(
        header=header,
        times=np.ascontiguousarray(a[:, 0]),
        iterations=a[:, 1].astype(np.int64),
        states=states,
        fu=np.ascontiguousarray(a[:, 2 + n :]),
        footer=footer,
        adapted=adapted,
    )


def _json_or_none(text: str) -> dict[str, Any] | None:
    try:
        value = json.loads(text)
    except json.JSONDecodeError:
        return None
    return value if isinstance(value, dict) else None


def load_user(problem, path: str | os.PathLike[str], clock: str = "iterations"):
    """The :class:`irrt.UserTrace` of a trace file for ``problem`` (for ``irrt plan`` and ``irrt bench``)."""
    return read_trace(path, problem).user(clock)


@dataclass
class TraceHeader:
    """What a session writes in a trace's header (beside the format fields)."""

    problem: str
    source: str
    space: str
    seed: int
    planner: dict[str, Any]
    device: str
    rate_hz: float
    fu_source: str
    extra: dict[str, Any] = field(default_factory=dict)

    def as_dict(self) -> dict[str, Any]:
        return {
            "problem": self.problem,
            "source": self.source,
            "space": self.space,
            "seed": self.seed,
            "planner": self.planner,
            "device": self.device,
            "rate_hz": self.rate_hz,
            "fu_source": self.fu_source,
            **self.extra,
        }
