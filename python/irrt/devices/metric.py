"""The C-space arithmetic the interaction loop needs, in Python.

Devices work in poses (position + rotation); the planner in states and in
*metric tangent vectors* (``crates/irrt-core/src/interactive/metric.rs``):
translation, then the rotation scaled by the robot's radius ``r`` so a
vector's length is how far it moves the robot's points — SE(2)
``(dx, dy, r·dθ)``, SE(3) ``(dx, dy, dz, r·ω)`` with ω the rotation vector in
the body frame of the first state. ``Fu`` goes to the
planner and ``Fa`` comes back in these coordinates, so the devices need the
same ``log``/``retract`` as the native core; they are a few lines here, so
the loop does not cross into native code for every device sample.
"""

from __future__ import annotations

import math
from collections import deque

import numpy as np

from irrt.problem import Problem

#: ``Fu`` from positions: the displacement over this horizon at the user's
#: velocity (seconds) — the native core's ``FU_HORIZON_SECONDS``.
FU_HORIZON_SECONDS = 0.5


def quat_mul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Hamilton product of (x, y, z, w) quaternions."""
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return np.array(
        [
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
            aw * bw - ax * bx - ay * by - az * bz,
        ]
    )


def quat_exp(w: np.ndarray) -> np.ndarray:
    """(x, y, z, w) quaternion of the rotation vector ``w``."""
    theta = float(np.linalg.norm(w))
    k = math.sin(0.5 * theta) / theta if theta > 1e-8 else 0.5 - theta * theta / 48.0
    return np.array([k * w[0], k * w[1], k * w[2], math.cos(0.5 * theta)])


def quat_log(q: np.ndarray) -> np.ndarray:
    """Rotation vector of the (x, y, z, w) quaternion ``q``, on the shorter side."""
    v, w = (-q[:3], -q[3]) if q[3] < 0 else (q[:3], q[3])
    s = float(np.linalg.norm(v))
    k = 2.0 * math.atan2(s, w) / s if s > 1e-8 else 2.0 / w
    return k * v


def wrap_angle(a: float) -> float:
    """``a`` in [-π, π)."""
    return (a + math.pi) % (2.0 * math.pi) - math.pi


class Metric:
    """``log``/``retract`` in metric tangent coordinates and pose conversions for one problem.

    The rotation scale is the robot's radius (:attr:`Problem.robot_radius`),
    as the native core's metric: a rotation counts as the displacement of the
    robot's points. Without a robot it is read off the native distance
    (``w`` for SE(2), ``w/2`` for SE(3)), so there is no second source of truth.
    """

    def __init__(self, problem: Problem) -> None:
        self.space = problem.space
        self.state_len = problem.state_len
        self.dimension = 3 if self.space == "se2" else 6
        radius = problem.robot_radius
        if radius is not None and radius > 0:
            rot = float(radius)
        elif self.space == "se2":
            rot = problem.native.distance(np.zeros(3), np.array([0.0, 0.0, 1.0]))
        else:
            a = np.array([0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0])
            b = np.array(
                [0.0, 0.0, 0.0, 0.0, 0.0, math.sin(0.25), math.cos(0.25)]
            )  # 0.5 rad about z
            rot = problem.native.distance(a, b) / 0.5
        self.rotation_scale = (
            rot if rot > 0 else 1.0
        )  # as metric.rs: keep a zero weight at unit scale

    # -------------------------------------------------------------- tangent
    def log(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """The metric tangent vector at ``a`` that ``retract`` takes to ``b``."""
        if self.space == "se2":
            return np.array(
                [b[0] - a[0], b[1] - a[1], self.rotation_scale * wrap_angle(b[2] - a[2])]
            )
        qa_conj = np.array([-a[3], -a[4], -a[5], a[6]])
        rel = quat_mul(qa_conj, np.asarray(b[3:7], dtype=np.float64))
        return np.concatenate([np.asarray(b[:3]) - a[:3], self.rotation_scale * quat_log(rel)])

    def retract(self, a: np.ndarray, v: np.ndarray) -> np.ndarray:
        """``a`` moved by the metric tangent vector ``v`` (rotation in ``a``'s body frame)."""
        if self.space == "se2":
            return np.array(
                [a[0] + v[0], a[1] + v[1], wrap_angle(a[2] + v[2] / self.rotation_scale)]
            )
        q = quat_mul(
            np.asarray(a[3:7], dtype=np.float64), quat_exp(np.asarray(v[3:6]) / self.rotation_scale)
        )
        return np.concatenate([np.asarray(a[:3]) + v[:3], q / np.linalg.norm(q)])

    def rotate_world(self, a: np.ndarray, omega_world: np.ndarray) -> np.ndarray:
        """``a`` rotated by the world-frame rotation vector ``omega_world`` (radians) about its own origin."""
        if self.space == "se2":
            return np.array([a[0], a[1], wrap_angle(a[2] + float(omega_world[2]))])
        q = quat_mul(
            quat_exp(np.asarray(omega_world, dtype=np.float64)),
            np.asarray(a[3:7], dtype=np.float64),
        )
        return np.concatenate([np.asarray(a[:3], dtype=np.float64), q / np.linalg.norm(q)])

    # ---------------------------------------------------------------- poses
    def pose(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(position xyz, rotation wxyz) of state ``q``, as viser wants them (SE(2) at z = 0)."""
        if self.space == "se2":
            h = 0.5 * float(q[2])
            return np.array([q[0], q[1], 0.0]), np.array([math.cos(h), 0.0, 0.0, math.sin(h)])
        return np.array(q[:3], dtype=np.float64), np.array(
            [q[6], q[3], q[4], q[5]], dtype=np.float64
        )

    def state(self, position: np.ndarray, wxyz: np.ndarray) -> np.ndarray:
        """The state of a pose; SE(2) keeps x, y and the yaw of the rotated x axis."""
        w, x, y, z = (float(c) for c in wxyz)
        if self.space == "se2":
            yaw = math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
            return np.array([float(position[0]), float(position[1]), wrap_angle(yaw)])
        n = math.sqrt(w * w + x * x + y * y + z * z) or 1.0
        return np.array(
            [position[0], position[1], position[2], x / n, y / n, z / n, w / n], dtype=np.float64
        )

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
