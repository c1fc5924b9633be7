"""Simulated users for I-RRT: :class:`SimulatedUser` follows a path, :class:`UserTrace` replays a recording.

Both are built into the native user models when a run starts (``native(problem)``); a saved session
gives them back (:func:`irrt.session_file.user_of`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from irrt import _core
from irrt.errors import InputError
from irrt.problem import Problem

#: The core's user-clock names.
CLOCKS = _core.CLOCKS


@dataclass(frozen=True)
class SimulatedUser:
    """A user following ``path`` at ``speed`` C-space distance per iteration
    (``clock="iterations"``, deterministic) or per second (``"seconds"``),
    with Gaussian ``jitter`` (metric units); the user stops at the end.

    ``leash`` (metric units): the user feels the planner's ``Fa`` and walks
    back along the path while ``|Fa|`` exceeds it, then leads on — a person
    pulled back by the haptic pseudo-force (paper §V-A) neither runs ahead
    of a stuck tree nor waits for it forever. ``None``: ignores ``Fa``."""

    path: np.ndarray
    speed: float
    clock: str = "iterations"
    jitter: float = 0.0
    fu_horizon: float | None = None
    leash: float | None = None

    def native(self, problem: Problem) -> _core.NativeUserPath:
        if self.clock not in CLOCKS:
            raise InputError(
                f"unknown clock {self.clock!r} (known: {', '.join(CLOCKS)})", field="user_clock"
            )
        path = problem.as_states(self.path, "user_path")
        return _core.NativeUserPath(
            path,
            speed=float(self.speed),
            clock=self.clock,
            jitter=float(self.jitter),
            fu_horizon=self.fu_horizon,
            leash=None if self.leash is None else float(self.leash),
        )


@dataclass(frozen=True)
class UserTrace:
    """A recorded user replayed: ``times`` (seconds, or planner iterations
    with ``clock="iterations"``), ``states`` (n, state_len) and optionally
    ``fu`` (n, dimension); interpolated between samples, still after the last."""

    times: np.ndarray
    states: np.ndarray
    fu: np.ndarray | None = None
    clock: str = "seconds"

    def native(self, problem: Problem) -> _core.NativeUserTrace:
        if self.clock not in CLOCKS:
            raise InputError(
                f"unknown clock {self.clock!r} (known: {', '.join(CLOCKS)})", field="user_clock"
            )
        states = problem.as_states(self.states, "user_trace")
        times = np.ascontiguousarray(self.times, dtype=np.float64).reshape(-1)
        fu = None if self.fu is None else np.ascontiguousarray(self.fu, dtype=np.float64)
        return _core.NativeUserTrace(times, states, fu, clock=self.clock)
