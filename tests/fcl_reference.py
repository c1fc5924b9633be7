"""An independent collision query with python-fcl (FCL's OBBRSS trees), for tests."""

from __future__ import annotations

import fcl
import numpy as np
from scipy.spatial.transform import Rotation


def _model(vertices: np.ndarray, triangles: np.ndarray) -> fcl.BVHModel:
    m = fcl.BVHModel()
    m.beginModel(len(vertices), len(triangles))
    m.addSubModel(np.asarray(vertices, dtype=np.float64), np.asarray(triangles, dtype=np.int32))
    m.endModel()
    return m


def rotation_of(state: np.ndarray, space: str) -> tuple[np.ndarray, np.ndarray]:
    if space == "se2":
        c, s = np.cos(state[2]), np.sin(state[2])
        return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]), np.array(
            [state[0], state[1], 0.0]
        )
    # OMPL's (x, y, z, w), scalar last, as scipy's (normalised by scipy).
    r = Rotation.from_quat(np.asarray(state[3:7], dtype=np.float64)).as_matrix()
    return r, np.asarray(state[:3], dtype=np.float64)


class FclChecker:
    """Robot-vs-environment collision with FCL, on the same triangles irrt uses."""

    def __init__(self, problem) -> None:
        rv, rt = problem.robot_mesh
        ev, et = problem.env_mesh
        self.space = problem.space
        self.robot = fcl.CollisionObject(_model(rv, rt), fcl.Transform())
        self.env = fcl.CollisionObject(_model(ev, et), fcl.Transform())
        self.low, self.high = (np.asarray(b) for b in problem.bounds)

    def collides(self, state: np.ndarray) -> bool:
        r, t = rotation_of(state, self.space)
        self.robot.setTransform(fcl.Transform(r, t))
        return fcl.collide(self.robot, self.env, fcl.CollisionRequest(), fcl.CollisionResult()) > 0

    def distance(self, state: np.ndarray) -> float:
        """FCL's minimum distance (default request: exact, OBBRSS); non-positive when colliding."""
        r, t = rotation_of(state, self.space)
        self.robot.setTransform(fcl.Transform(r, t))
        return float(
            fcl.distance(self.robot, self.env, fcl.DistanceRequest(), fcl.DistanceResult())
        )

    def in_bounds(self, state: np.ndarray) -> bool:
        k = len(self.low)
        p = state[:k]
        ok = bool(np.all(p >= self.low) and np.all(p <= self.high))
        if self.space == "se2":
            ok = ok and -np.pi <= state[2] <= np.pi
        return ok

    def is_valid(self, state: np.ndarray) -> bool:
        return self.in_bounds(state) and not self.collides(state)

    def path_is_valid(self, problem, path: np.ndarray) -> bool:
        """Every state, and every motion sampled at the problem's resolution (OMPL's
        segment count, per component), is free — collisions decided by FCL."""
        if not all(self.is_valid(s) for s in path):
            return False
        for a, b in zip(path[:-1], path[1:]):
            n = problem.native.segment_count(a, b)
            for i in range(1, n):
                if not self.is_valid(problem.native.interpolate(a, b, i / n)):
                    return False
        return True
