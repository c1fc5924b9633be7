"""The ``autopilot`` device: a simulated user following one of the scene's named user paths.

So the demo shows the Fig. 1 loop with nobody at the keyboard. It moves
along the path at ``speed`` C-space distance units per wall-clock second
(settable live from the viewer's panel), interpolated with the native
space's distance and interpolation, and stops at the end. It goes through
the same :class:`UserLink` as a person would, so the session records it and
the viewer shows it. ``Fu`` is its velocity, as for any position device.
With a ``leash`` it feels the ``Fa`` the link returns, as a person holding
a haptic arm would, and walks back along the path while ``|Fa|`` exceeds
the leash (the rule of the native simulated user, ``SimulatedUser(leash=)``).
"""

from __future__ import annotations

import threading

import numpy as np

from irrt.devices.base import TickerDevice
from irrt.devices.metric import PathCursor
from irrt.errors import InputError
from irrt.problem import Problem


class AutopilotDevice(TickerDevice):
    """Follows ``path`` (n, state_len) at ``speed`` units per second."""

    name = "autopilot"
    gives_force = False

    def __init__(self, problem: Problem, path: np.ndarray, speed: float, *, rate_hz: float = 60.0, path_name: str = "",
                 leash: float | None = None) -> None:  # fmt: skip
        super().__init__(rate_hz)
        self.problem = problem
        self.path = problem.as_states(path, "autopilot path")
        if len(self.path) < 1:
            raise InputError("the user path is empty", field="--autopilot-path")
        self.path_name = path_name
        self.cursor = PathCursor(problem, self.path)
        self.length = self.cursor.length
        self._lock = threading.Lock()
        self._s = 0.0
        self._last: float | None = None
        self.speed = speed
        if leash is not None and not (np.isfinite(leash) and leash > 0):
            raise InputError(f"must be a positive number, got {leash}", field="--autopilot-leash")
        self.leash = leash
        self.running = True

    @property
    def speed(self) -> float:
        return self._speed

    @speed.setter
    def speed(self, value: float) -> None:
        if not (np.isfinite(value) and value >= 0):
            raise InputError(f"must be a non-negative number, got {value}", field="autopilot speed")
        self._speed = float(value)

    @property
    def progress(self) -> float:
        """Fraction of the path covered, in [0, 1]."""
        return 1.0 if self.length == 0 else min(self._s / self.length, 1.0)

    def restart(self) -> None:
        with self._lock:
            self._s, self._last = 0.0, None

    def state_at(self, s: float) -> np.ndarray:
        """The path's state at arc length ``s`` (clamped to the path)."""
        return self.cursor.state_at(s)

    def pulled_back(self) -> bool:
        """On a leash and the last ``Fa`` pulls harder than it."""
        return (
            self.leash is not None
            and self.fa.size > 0
            and float(np.linalg.norm(self.fa)) > self.leash
        )

    def tick(self, now: float) -> tuple[np.ndarray, None]:
        with self._lock:
            if self._last is not None and self.running:
                step = self._speed * (now - self._last) * (-1.0 if self.pulled_back() else 1.0)
                self._s = min(max(self._s + step, 0.0), self.length)
            self._last = now
            s = self._s
        return self.state_at(s), None

    def status(self) -> str:
        name = f" '{self.path_name}'" if self.path_name else ""
        state = (
            "done"
            if self.progress >= 1.0
            else (
                "pulled back"
                if self.pulled_back() and self.running
                else ("running" if self.running else "held")
            )
        )
        return f"autopilot{name} · {100 * self.progress:.0f} % · {self._speed:.3g}/s · {state}"
