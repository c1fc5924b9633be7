"""The ``spacemouse`` device: a 3Dconnexion SpaceMouse over HID, through ``pyspacemouse``.

A SpaceMouse is a *velocity* device: its six axes (each in [-1, 1]) say
how fast to move, not where to be. The device integrates them into the
user's pose at ``rate_hz`` — translation along the world axes at up to
``max_speed`` scene units per second, rotation about the world axes at up to
``max_turn`` rad/s (SE(2): x, y and yaw only), clamped to the bounds — and
sends the commanded velocity as ``Fu`` (in metric tangent coordinates, times
the native ``FU_HORIZON_SECONDS``), since that is what the user is pushing.
A small dead zone keeps a resting hand from drifting.

``pyspacemouse`` is an optional extra (``pip install 'irrt[spacemouse]'``);
anything with ``read()`` returning an object with ``x y z roll pitch yaw``
attributes, and ``close()``, can stand in for it (the tests use a fake HID
device under the real library, and a scripted reader).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, Protocol

import numpy as np

from irrt.devices.base import TickerDevice
from irrt.devices.metric import FU_HORIZON_SECONDS, Metric
from irrt.errors import InputError

INSTALL_HINT = "pip install 'irrt[spacemouse]'"


class Reader(Protocol):
    """What the device needs of a SpaceMouse: pyspacemouse's ``SpaceMouseDevice`` has it."""

    def read(self) -> Any: ...

    def close(self) -> None: ...


def open_spacemouse(device: str | None = None) -> Reader:
    """The first connected SpaceMouse (or the one named), or one clear InputError."""
    try:
        import pyspacemouse
    except ImportError:
        raise InputError(
            f"the spacemouse device needs the optional package pyspacemouse ({INSTALL_HINT})",
            field="--device",
        ) from None
    try:
        return pyspacemouse.open(
            device=device, nonblocking=True, axis_convention=pyspacemouse.AxisConvention.HID_Z_UP
        )
    except Exception as e:  # pyspacemouse raises RuntimeError/ValueError/OSError for a missing device or HID library
        raise InputError(
            f"no SpaceMouse found ({e}); is it plugged in, is the HID library installed "
            "(apt-get install libhidapi-hidraw0) and is /dev/hidraw* readable?",
            field="--device",
        ) from None


def dead_zone(v: np.ndarray, width: float) -> np.ndarray:
    """Axis values with ``|v| < width`` at zero and the rest rescaled to reach ±1 again."""
    a = np.clip(np.abs(v), 0.0, 1.0)
    return np.sign(v) * np.clip((a - width) / (1.0 - width), 0.0, 1.0)


class SpaceMouseDevice(TickerDevice):
    """The user's pose, driven by a SpaceMouse's velocity."""

    name = "spacemouse"
    gives_force = True

    def __init__(
        self,
        metric: Metric,
        start: np.ndarray,
        bounds: tuple[list[float], list[float]],
        *,
        reader: Reader | None = None,
        opener: Callable[[], Reader] | None = None,
        rate_hz: float = 100.0,
        max_speed: float = 1.0,
        max_turn: float = 1.0,
        deadzone: float = 0.05,
        reconnect_s: float = 2.0,
    ) -> None:
        super().__init__(rate_hz)
        self.metric = metric
        self._opener = opener or open_spacemouse
        self.reader = (
            reader if reader is not None else self._opener()
        )  # InputError when none is plugged in
        self.q = np.array(start, dtype=np.float64)
        self.low = np.array(bounds[0], dtype=np.float64)
        self.high = np.array(bounds[1], dtype=np.float64)
        self.max_speed = float(max_speed)
        self.max_turn = float(max_turn)
        self.deadzone = float(deadzone)
        self.reconnect_s = reconnect_s
        self._last: float | None = None
        self._retry_at = 0.0
        self.connected = True

    def command(self, state: Any) -> tuple[np.ndarray, np.ndarray]:
        """World-frame (velocity xyz, angular velocity xyz) commanded by a reader state."""
        axes = dead_zone(
            np.array(
                [state.x, state.y, state.z, state.roll, state.pitch, state.yaw], dtype=np.float64
            ),
            self.deadzone,
        )
        v, w = axes[:3] * self.max_speed, axes[3:] * self.max_turn
        if self.metric.space == "se2":
            v[2], w[0], w[1] = 0.0, 0.0, 0.0
        return v, w

    def fu(self, v: np.ndarray, w: np.ndarray) -> np.ndarray:
        """The commanded velocity as a metric tangent vector at ``q``, times the horizon."""
        s = self.metric.rotation_scale
        if self.metric.space == "se2":
            return FU_HORIZON_SECONDS * np.array([v[0], v[1], s * w[2]])
        x, y, z, qw = self.q[3:7]
        # body-frame angular velocity: R(q)^T w
        r = np.array(
            [
                [1 - 2 * (y * y + z * z), 2 * (x * y - qw * z), 2 * (x * z + qw * y)],
                [2 * (x * y + qw * z), 1 - 2 * (x * x + z * z), 2 * (y * z - qw * x)],
                [2 * (x * z - qw * y), 2 * (y * z + qw * x), 1 - 2 * (x * x + y * y)],
            ]
        )
        return FU_HORIZON_SECONDS * np.concatenate([v, s * (r.T @ w)])

    def _reconnect(self, now: float) -> bool:
        if now < self._retry_at:
            return False
        self._retry_at = now + self.reconnect_s
        try:
            self.reader = self._opener()
        except InputError as e:
            self.last_error = e.message
            return False
        self.connected, self._last = True, None
        self.presence.back("reconnected (SpaceMouse found again)")
        return True

    def tick(self, now: float) -> tuple[np.ndarray, np.ndarray] | None:
        if not self.connected and not self._reconnect(now):
            return None
        try:
            state = self.reader.read()
        except Exception as e:  # unplugged mid-session: hold the pose, no push, retry later
            self.connected = False
            self.last_error = f"SpaceMouse read failed ({type(e).__name__}: {e}); retrying every {self.reconnect_s:g} s"
            self.presence.lost(self.last_error)
            self._retry_at = now + self.reconnect_s
            try:
                self.reader.close()
            except Exception:
                pass
            return self.q.copy(), np.zeros(
                self.metric.dimension
            )  # the last pose, and the user no longer pushes
        dt = (
            0.0 if self._last is None else min(now - self._last, 0.1)
        )  # a stalled thread must not jump the pose
        self._last = now
        v, w = self.command(state)
        q = self.q.copy()
        n = len(self.low)
        q[:n] = np.clip(q[:n] + v[:n] * dt, self.low, self.high)
        if np.any(w):
            q = self.metric.rotate_world(q, w * dt)
        self.q = q
        return q.copy(), self.fu(v, w)

    def stop(self) -> None:
        super().stop()
        try:
            self.reader.close()
        except Exception:
            pass

    def status(self) -> str:
        if not self.connected:
            return f"spacemouse · disconnected ({self.last_error}); holding the last user state"
        return (
            f"spacemouse · {self.max_speed:.3g} units/s, {self.max_turn:.3g} rad/s"
            + self.presence.describe()
        )
