"""The C-space arithmetic the interaction loop needs, from the native core.

Devices work in poses (position + rotation); the planner in states and in
*metric tangent vectors* (``crates/irrt-core/src/interactive/metric.rs``):
translation, then the rotation scaled by the robot's radius ``r`` so a
vector's length is how far it moves the robot's points — SE(2)
``(dx, dy, r·dθ)``, SE(3) ``(dx, dy, dz, r·ω)`` with ω the rotation vector in
the body frame of the first state. ``Fu`` goes to the planner and ``Fa``
comes back in these coordinates, so ``log`` and ``retract`` here are the
core's own (``NativeProblem.metric_log`` / ``metric_retract``): one
implementation, bit for bit the planner's.
"""

from __future__ import annotations

import math
from collections import deque

import numpy as np
from scipy.spatial.transform import Rotation

from irrt import _core
from irrt.problem import Problem

#: ``Fu`` from positions: the displacement over this horizon at the user's
#: velocity (seconds) — the native core's ``FU_HORIZON_SECONDS``.
FU_HORIZON_SECONDS = _core.FU_HORIZON_SECONDS


def _f64(x: np.ndarray) -> np.ndarray:
    return np.ascontiguousarray(x, dtype=np.float64).reshape(-1)


def _rotation(q: np.ndarray, *, scalar_first: bool = False) -> Rotation:
    """scipy's rotation of a quaternion, normalised; a zero one (a device's "no rotation") is the identity."""
    return (
        Rotation.identity() if not np.any(q) else Rotation.from_quat(q, scalar_first=scalar_first)
    )


def wrap_angle(a: float) -> float:
    """``a`` in [-π, π)."""
    return (a + math.pi) % (2.0 * math.pi) - math.pi


class Metric:
    """``log``/``retract`` in metric tangent coordinates and pose conversions for one problem.

    The rotation scale is the core's (``NativeProblem.metric_scale``): the
    robot's radius (:attr:`Problem.robot_radius`), so a rotation counts as
    the displacement of the robot's points; without a robot, the distance's
    weight (``w`` for SE(2), ``w/2`` for SE(3)).
    """

    def __init__(self, problem: Problem) -> None:
        self.native = problem.native
        self.space = problem.space
        self.state_len = problem.state_len
        self.dimension = 3 if self.space == "se2" else 6
        self.rotation_scale = float(self.native.metric_scale[-1])

    # -------------------------------------------------------------- tangent
    def log(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """The metric tangent vector at ``a`` that ``retract`` takes to ``b``."""
        return self.native.metric_log(_f64(a), _f64(b))

    def retract(self, a: np.ndarray, v: np.ndarray) -> np.ndarray:
        """``a`` moved by the metric tangent vector ``v`` (rotation in ``a``'s body frame)."""
        return self.native.metric_retract(_f64(a), _f64(v))

    def rotate_world(self, a: np.ndarray, omega_world: np.ndarray) -> np.ndarray:
        """``a`` rotated by the world-frame rotation vector ``omega_world`` (radians) about its own origin."""
        if self.space == "se2":
            return np.array([a[0], a[1], wrap_angle(a[2] + float(omega_world[2]))])
        turned = Rotation.from_rotvec(_f64(omega_world)) * Rotation.from_quat(_f64(a[3:7]))
        return np.concatenate([np.asarray(a[:3], dtype=np.float64), turned.as_quat()])

    # ---------------------------------------------------------------- poses
    def pose(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(position xyz, rotation wxyz) of state ``q``, as viser wants them (SE(2) at z = 0)."""
        if self.space == "se2":
            turn = Rotation.from_rotvec([0.0, 0.0, float(q[2])])
            return np.array([q[0], q[1], 0.0]), turn.as_quat(scalar_first=True)
        return np.array(q[:3], dtype=np.float64), _rotation(_f64(q[3:7])).as_quat(scalar_first=True)

    def state(self, position: np.ndarray, wxyz: np.ndarray) -> np.ndarray:
        """The state of a pose; SE(2) keeps x, y and the yaw of the rotated x axis."""
        r = _rotation(_f64(wxyz), scalar_first=True)
        if self.space == "se2":
            x_axis = r.as_matrix()[:, 0]
            yaw = math.atan2(x_axis[1], x_axis[0])
            return np.array([float(position[0]), float(position[1]), wrap_angle(yaw)])
        return np.concatenate([_f64(position)[:3], r.as_quat()])

    def translation(self, v: np.ndarray) -> np.ndarray:
        """The translation part of a tangent vector as xyz (SE(2): z = 0)."""
        return (
            np.array([v[0], v[1], 0.0])
            if self.space == "se2"
            else np.asarray(v[:3], dtype=np.float64)
        )


class VelocityForce:
    """``Fu`` of a device that gives positions only: its velocity times the horizon.

    The velocity is taken over a short ``window`` (not between two samples):
    a browser delivers gizmo poses in bursts, and a per-sample difference
    would flicker between zero and a spike. With the user still, ``Fu``
    falls to zero once the window has passed.
    """

    def __init__(
        self, metric: Metric, window_s: float = 0.1, horizon_s: float = FU_HORIZON_SECONDS
    ) -> None:
        self.metric = metric
        self.window_s = window_s
        self.horizon_s = horizon_s
        self._history: deque[tuple[float, np.ndarray]] = deque()

    def reset(self) -> None:
        self._history.clear()

    def update(self, t: float, q: np.ndarray) -> np.ndarray:
        h = self._history
        h.append((t, np.array(q, dtype=np.float64)))
        while len(h) > 2 and t - h[1][0] >= self.window_s:
            h.popleft()
        t0, q0 = h[0]
        dt = t - t0
        if dt <= 0:
            return np.zeros(self.metric.dimension)
        return self.metric.log(q0, q) * (self.horizon_s / dt)


class PathCursor:
    """A path parametrised by C-space arc length, with the native distance and interpolation.

    Shared by the autopilot (which walks a user path) and the viewer's path
    playback (which animates the solution), so both move as the planner measures.
    """

    def __init__(self, problem: Problem, path: np.ndarray) -> None:
        self.native = problem.native
        self.path = np.ascontiguousarray(path, dtype=np.float64)
        seg = [self.native.distance(a, b) for a, b in zip(self.path[:-1], self.path[1:])]
        self.cumulative = np.concatenate([[0.0], np.cumsum(seg)])
        self.length = float(self.cumulative[-1])

    def state_at(self, s: float) -> np.ndarray:
        """The state at arc length ``s``, clamped to the path."""
        s = min(max(float(s), 0.0), self.length)
        i = int(np.searchsorted(self.cumulative, s, side="right")) - 1
        if i >= len(self.path) - 1:
            return self.path[-1].copy()
        span = self.cumulative[i + 1] - self.cumulative[i]
        t = 0.0 if span <= 0 else (s - self.cumulative[i]) / span
        return np.asarray(self.native.interpolate(self.path[i], self.path[i + 1], float(t)))
