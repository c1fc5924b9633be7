"""The ``viewer`` device: the browser's transform gizmo, plus keys for small steps.

The viewer calls :meth:`ViewerDevice.set_pose` from the gizmo's drag
callback and :meth:`ViewerDevice.nudge` from its hotkeys; the device thread
samples the latest pose at ``rate_hz`` (60 Hz, a mouse's rate), and ``Fu``
is the velocity (DESIGN.md §3: a position-only device). The browser is the
device: when its last tab closes (:meth:`browser_left`) the pose stays
where it was (so ``Fu`` falls to zero), the loss is logged and shown, and a
browser that connects again (:meth:`browser_joined`) is "reconnected".
"""

from __future__ import annotations

import math
import threading

import numpy as np

from irrt.devices.base import TickerDevice
from irrt.devices.metric import Metric


class ViewerDevice(TickerDevice):
    """The user's pose as the browser's gizmo sets it."""

    name = "viewer"
    gives_force = False

    def __init__(
        self, metric: Metric, start: np.ndarray, *, rate_hz: float = 60.0, step: float = 0.5
    ) -> None:
        super().__init__(rate_hz)
        self.metric = metric
        self._lock = threading.Lock()
        self._q = np.array(start, dtype=np.float64)
        #: Translation of one key press (scene units); rotations turn by 5°.
        self.step = float(step)
        self.rotation_step = math.radians(5.0)
        self.moves = 0
        self._browsers: set[int] = set()

    @property
    def pose(self) -> np.ndarray:
        with self._lock:
            return self._q.copy()

    def set_pose(self, q: np.ndarray) -> None:
        """The gizmo moved (any thread)."""
        with self._lock:
            self._q = np.array(q, dtype=np.float64)
            self.moves += 1

    def nudge(self, axis: str, sign: float) -> np.ndarray:
        """One key press: ``axis`` in x, y, z (world translation) or roll, pitch, yaw (world rotation)."""
        with self._lock:
            q = self._q
            if axis in ("x", "y", "z"):
                if axis == "z" and self.metric.space == "se2":
                    return q.copy()
                q = q.copy()
                q["xyz".index(axis)] += sign * self.step
            else:
                if self.metric.space == "se2" and axis != "yaw":
                    return q.copy()
                omega = np.zeros(3)
                omega[("roll", "pitch", "yaw").index(axis)] = sign * self.rotation_step
                q = self.metric.rotate_world(q, omega)
            self._q = q
            self.moves += 1
            return q.copy()

    def browser_joined(self, client_id: int) -> None:
        """A browser connected (viser's on_client_connect)."""
        with self._lock:
            self._browsers.add(client_id)
        self.presence.back("reconnected (a browser is connected again)")

    def browser_left(self, client_id: int) -> None:
        """A browser disconnected; with none left, the user's input is lost."""
        with self._lock:
            self._browsers.discard(client_id)
            none_left = not self._browsers
        if none_left:
            self.presence.lost("the last browser disconnected")

    def tick(self, now: float) -> tuple[np.ndarray, None]:
        with self._lock:
            return self._q.copy(), None

    def status(self) -> str:
        return f"viewer gizmo · {self.moves} moves" + self.presence.describe()
