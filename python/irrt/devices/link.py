"""Where a device's samples meet the planner: :class:`UserLink`.

``submit(q, fu)`` writes the user's state into the running
:class:`irrt.Session`, records it in the session's trace (with the wall time
and the planner iteration at that moment) and returns ``Fa``. A device that
gives positions only gets ``Fu`` from its velocity here, and that ``Fu`` is
passed to the planner explicitly, so the trace holds exactly the ``Fu`` the
planner used and a replay sees the same user.

The link outlives planner runs: the viewer's "reset tree" attaches a new
session (and a new trace file) without restarting the device.
"""

from __future__ import annotations

import math
import threading
import time
from dataclasses import dataclass

import numpy as np

from irrt._core import Feedback
from irrt.devices.metric import Metric, VelocityForce, wrap_angle
from irrt.errors import InputError, IrrtError
from irrt.problem import Problem
from irrt.trace import TraceWriter


@dataclass(frozen=True)
class LinkSample:
    """The last sample that reached the planner."""

    t: float
    iteration: int
    q: np.ndarray
    fu: np.ndarray
    fa: np.ndarray
    nodes: int = 0
    solved: bool = False
    paused: bool = False


class UserLink:
    """Device → planner (``set_user``), planner → device (``Fa``), and the trace recorder."""

    def __init__(self, problem: Problem, metric: Metric | None = None) -> None:
        self.problem = problem
        self.metric = metric or Metric(problem)
        self._lock = threading.Lock()
        self._session = None
        self._recorder: TraceWriter | None = None
        #: Write the adaptive mode's values into the trace (set for an adaptive run).
        self.record_adapted = False
        self._t0 = time.monotonic()
        self._velocity = VelocityForce(self.metric)
        self.latest: LinkSample | None = None
        self.samples = 0
        self.rejected = 0
        self.failure: str | None = None
        self._rate_window: list[float] = []

    # ------------------------------------------------------------ sessions
    def attach(self, session, recorder: TraceWriter | None = None) -> None:
        """Feeds ``session`` from now on (times restart at 0); the previous recorder is the caller's to close."""
        with self._lock:
            self._session = session
            self._recorder = recorder
            self._t0 = time.monotonic()
            self._velocity.reset()
            self.failure = None
            last = self.latest
        if last is not None:  # the new tree starts with the user where they are
            self.submit(last.q, None)

    def detach(self) -> TraceWriter | None:
        """Stops feeding the session; returns its recorder (to be closed by the caller)."""
        with self._lock:
            recorder, self._recorder, self._session = self._recorder, None, None
        return recorder

    @property
    def elapsed_s(self) -> float:
        return time.monotonic() - self._t0

    # ------------------------------------------------------------- samples
    def normalize(self, q: np.ndarray) -> np.ndarray:
        """``q`` as a finite state of the problem's width (angle wrapped, quaternion unit), else InputError."""
        q = np.array(q, dtype=np.float64).reshape(-1)
        if q.shape[0] != self.metric.state_len or not np.all(np.isfinite(q)):
            raise InputError(f"expected {self.metric.state_len} finite values", field="q_user")
        if self.metric.space == "se2":
            q[2] = wrap_angle(q[2])
        else:
            with np.errstate(over="ignore"):
                n = float(np.linalg.norm(q[3:]))
            if not math.isfinite(n):  # a huge quaternion's squares overflow: normalise it scaled
                q[3:] /= np.max(np.abs(q[3:]))
                n = float(np.linalg.norm(q[3:]))
            if n < 1e-9:
                raise InputError("zero quaternion", field="q_user")
            q[3:] /= n
        return q

    def submit(
        self, q: np.ndarray, fu: np.ndarray | None = None, *, now: float | None = None
    ) -> np.ndarray:
        """Gives the planner the user's state; returns ``Fa`` (zeros before the planner has a user).

        ``fu``: the device's own force (metric tangent, ``dimension`` values),
        or None to use the velocity. Raises InputError for a malformed sample.
        """
        now = time.monotonic() if now is None else now
        q = self.normalize(q)
        d = self.metric.dimension
        if fu is not None:
            fu = np.array(fu, dtype=np.float64).reshape(-1)
            if fu.shape[0] != d or not np.all(np.isfinite(fu)):
                raise InputError(f"expected {d} finite values", field="fu")
        with self._lock:
            session, recorder = self._session, self._recorder
            with np.errstate(
                over="ignore", invalid="ignore"
            ):  # a non-finite velocity is refused just below
                fu_used = fu if fu is not None else self._velocity.update(now, q)
                if fu is not None:
                    self._velocity.update(
                        now, q
                    )  # keep the history for a later position-only sample
            if not np.all(
                np.isfinite(fu_used)
            ):  # a jump too far for the velocity (finite poses can overflow it)
                self._velocity.reset()
                raise InputError("the velocity to this state is not finite", field="q_user")
            iteration, fa = 0, np.zeros(d)
            fb: Feedback | None = None  # the planner's feedback, once there is one
            if session is not None and self.failure is None:
                try:
                    session.set_user(q, fu_used)
                    fb = session.feedback()
                    iteration, fa = int(fb["iteration"]), np.asarray(fb["fa"], dtype=np.float64)
                except InputError:  # the sample, not the planner, is at fault: the caller drops it
                    raise
                except IrrtError as e:  # the planner thread failed: keep the device alive, show why
                    self.failure = str(e)
            t = now - self._t0
            if recorder is not None and self.failure is None:
                recorder.append(t, iteration, q, fu_used)
                if fb is not None and self.record_adapted:
                    recorder.adapted(t, iteration, fb.adapted.to_dict())
            self.latest = LinkSample(
                t=t,
                iteration=iteration,
                q=q,
                fu=fu_used,
                fa=fa,
                nodes=int(fb["nodes"]) if fb else 0,
                solved=bool(fb["solved"]) if fb else False,
                paused=bool(fb["paused"]) if fb else False,
            )
            self.samples += 1
            w = self._rate_window
            w.append(now)
            if len(w) > 256:
                del w[:128]
        return fa

    def rate_hz(self) -> float:
        """Samples per second over the last second (or what the window holds)."""
        with self._lock:
            w = list(self._rate_window)
        if len(w) < 2:
            return 0.0
        now = time.monotonic()
        recent = [t for t in w if now - t <= 1.0]
        if len(recent) >= 2:
            return (len(recent) - 1) / max(recent[-1] - recent[0], 1e-6)
        return 0.0
