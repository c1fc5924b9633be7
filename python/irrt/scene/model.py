"""The :class:`Scene`: robot and obstacle parts, space, bounds, start, goal, user paths.

A scene is the editable description of a problem (what a ``.toml`` scene
file holds, what the built-in scenes are made of); :meth:`Scene.problem`
turns it into the native :class:`~irrt.problem.Problem` the planners run on,
after checking what the native core does not: start and goal inside the
bounds and collision-free, user paths of the right width. The modules above
this one read and write it: :mod:`~irrt.scene.tomlfile` (``.toml`` files),
:mod:`~irrt.scene.export` (OMPL.app problems), :mod:`~irrt.scene.render` (PNGs).
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from irrt.errors import InputError, InvalidStateError, in_file
from irrt.geometry import merge
from irrt.geometry.primitives import TriangleMesh
from irrt.limits import MIN_RESOLUTION
from irrt.scene.cadframe import CadFrame
from irrt.scene.parts import Part

if TYPE_CHECKING:
    from irrt.problem import Problem

#: State width per space (irrt's layout: x y theta / x y z qx qy qz qw).
STATE_LEN = {"se2": 3, "se3": 7}
LAYOUT = {"se2": "x y theta", "se3": "x y z qx qy qz qw"}


def state_pose(state: np.ndarray, space: str) -> tuple[np.ndarray, np.ndarray]:
    """(R, t) of a state: the robot's vertex v is at R @ v + t."""
    from irrt.geometry import matrix_from_quaternion

    if space == "se2":
        c, s = math.cos(state[2]), math.sin(state[2])
        return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]), np.array(
            [state[0], state[1], 0.0]
        )
    return matrix_from_quaternion(state[3:7]), np.asarray(state[:3], dtype=np.float64)


@dataclass(eq=False)
class Scene:
    """A planning scene. States use irrt's layout; ``bounds_*`` cover x, y (and z for SE(3)).

    ``rotation_weight`` None means OMPL's default (SE(2) 0.5, SE(3) 1.0);
    ``resolution`` is the motion-validation step as a fraction of the space's
    maximum extent (OMPL's ``longest_valid_segment_fraction``, default 1 %).
    ``source`` is the scene file (or ``builtin:NAME``) that errors name; ``cad`` is set for a
    scene made from a CAD assembly (:class:`~irrt.scene.cadframe.CadFrame`: its unit and frame).
    :func:`irrt.load_scene` resolves a name or a file to one.
    """

    name: str
    space: str
    bounds_low: tuple[float, ...]
    bounds_high: tuple[float, ...]
    start: np.ndarray
    goal: np.ndarray
    robot: list[Part]
    obstacles: list[Part]
    user_paths: dict[str, np.ndarray] = field(default_factory=dict)
    description: str = ""
    rotation_weight: float | None = None
    resolution: float = 0.01
    goal_threshold: float = 1e-6
    source: str = "<scene>"
    cad: CadFrame | None = None
    _cache: dict[str, Any] = field(default_factory=dict, init=False, repr=False, compare=False)

    # ------------------------------------------------------------------ from a cfg
    @classmethod
    def from_cfg(cls, path: str | os.PathLike[str]) -> Scene:
        """An OMPL.app ``.cfg`` problem as a scene (to render, save or re-export it).

        The meshes become inline ``triangles`` parts exactly as OMPL.app sets
        them up (the robot already re-centred on its assimp vertex mean), so
        the scene's verdicts are the cfg's.
        """
        from irrt.io.cfg import load_cfg_geometry, read_cfg
        from irrt.scene.parts import triangles_part

        cfg = read_cfg(path)
        rv, rt, ev, et, _centre = load_cfg_geometry(cfg)
        return cls(
            name=cfg.name,
            space=cfg.space,
            bounds_low=tuple(float(v) for v in cfg.bounds_low),
            bounds_high=tuple(float(v) for v in cfg.bounds_high),
            start=np.array(cfg.start),
            goal=np.array(cfg.goal),
            robot=[triangles_part(rv, rt, name=os.path.basename(cfg.robot_mesh_path))],
            obstacles=[triangles_part(ev, et, name=os.path.basename(cfg.world_mesh_path))],
            goal_threshold=cfg.threshold,
            source=os.fspath(path),
        )

    # ------------------------------------------------------------------ geometry
    @property
    def state_len(self) -> int:
        return STATE_LEN[self.space]

    @property
    def dof(self) -> int:
        return 3 if self.space == "se2" else 6

    def robot_mesh(self) -> TriangleMesh:
        """All robot parts in the robot frame (cached)."""
        if "robot" not in self._cache:
            self._cache["robot"] = merge([p.mesh() for p in self.robot])
        return self._cache["robot"]

    def environment_mesh(self) -> TriangleMesh:
        """All obstacles in the world frame (cached)."""
        if "env" not in self._cache:
            self._cache["env"] = merge([p.mesh() for p in self.obstacles])
        return self._cache["env"]

    # ------------------------------------------------------------------ problem
    def problem(self) -> Problem:
        """The native problem (cached), after checking start, goal and user paths.

        Raises InputError naming :attr:`source` and the field: ``start`` or
        ``goal`` out of bounds or in collision, ``user_paths.NAME`` of the
        wrong width or non-finite.
        """
        if "problem" in self._cache:
            return self._cache["problem"]
        from irrt.problem import Problem

        self.check_shape()
        robot, env = self.robot_mesh(), self.environment_mesh()
        if not len(robot[1]):
            raise InputError("the robot has no parts", file=self.source, field="robot")
        try:
            problem = Problem.from_arrays(
                space=self.space,
                bounds_low=self.bounds_low,
                bounds_high=self.bounds_high,
                robot=robot,
                environment=env,
                start=self.start,
                goal=self.goal,
                name=self.name,
                source=self.source,
                rotation_weight=self.rotation_weight,
                resolution=self.resolution,
                goal_threshold=self.goal_threshold,
                user_paths=self.user_paths,
            )
        except InputError as e:  # the native core's errors name the value, not the file
            raise in_file(e, self.source) from None
        for key in ("start", "goal"):
            state = getattr(problem, key)  # as the native problem normalised it (a unit quaternion)
            if not problem.native.is_valid(state.reshape(1, -1))[0]:
                what = self._out_of_bounds(state)
                raise InvalidStateError(what or "is in collision", file=self.source, field=key)
        self._cache["problem"] = problem
        return problem

    def check_shape(self) -> None:
        """Sizes and values of bounds, start, goal, weights and user paths (InputError naming the field)."""
        src, n, k = self.source, self.state_len, 2 if self.space == "se2" else 3
        if not isinstance(self.space, str) or self.space not in STATE_LEN:
            raise InputError(f"must be 'se2' or 'se3', got {self.space!r}", file=src, field="space")
        for key in ("bounds_low", "bounds_high"):
            v = getattr(self, key)
            if len(v) != k or not all(math.isfinite(x) for x in v):
                raise InputError(
                    f"needs {k} finite numbers for {self.space}",
                    file=src,
                    field=key.replace("_", "."),
                )
        for a, (lo, hi) in zip("xyz", zip(self.bounds_low, self.bounds_high)):
            if not lo < hi:
                raise InputError(
                    f"low {lo} is not below high {hi} on {a}", file=src, field="bounds"
                )
        for key in ("start", "goal"):
            v = np.asarray(getattr(self, key), dtype=np.float64)
            if v.shape != (n,) or not np.all(np.isfinite(v)):
                raise InputError(
                    f"needs {n} finite numbers ({LAYOUT[self.space]})", file=src, field=key
                )
            if (
                self.space == "se3" and not math.hypot(*v[3:]) > 1e-9
            ):  # hypot: no overflow for a huge one
                raise InputError("quaternion must not be zero", file=src, field=key)
        if self.rotation_weight is not None and not (
            math.isfinite(self.rotation_weight) and self.rotation_weight >= 0
        ):
            raise InputError(
                f"must be a finite number >= 0, got {self.rotation_weight}",
                file=src,
                field="rotation_weight",
            )
        if not (math.isfinite(self.resolution) and MIN_RESOLUTION <= self.resolution <= 1):
            raise InputError(
                f"must be in [{MIN_RESOLUTION:g}, 1], got {self.resolution}",
                file=src,
                field="resolution",
            )
        if not (math.isfinite(self.goal_threshold) and self.goal_threshold >= 0):
            raise InputError(
                f"must be a finite number >= 0, got {self.goal_threshold}",
                file=src,
                field="goal_threshold",
            )
        for name, path in self.user_paths.items():
            p = np.asarray(path)
            if p.ndim != 2 or p.shape[1] != n or len(p) < 1:
                raise InputError(f"expected rows of {n} values ({LAYOUT[self.space]}), got shape {p.shape}",
                                 file=src, field=f"user_paths.{name}")  # fmt: skip
            if not np.all(np.isfinite(p)):
                raise InputError("contains NaN or infinity", file=src, field=f"user_paths.{name}")

    def _out_of_bounds(self, state: np.ndarray) -> str | None:
        k = len(self.bounds_low)
        for i, a in enumerate("xyz"[:k]):
            if not self.bounds_low[i] <= state[i] <= self.bounds_high[i]:
                return f"{a} = {state[i]} is outside the bounds [{self.bounds_low[i]}, {self.bounds_high[i]}]"
        if self.space == "se2" and not -math.pi <= state[2] < math.pi:
            return f"theta = {state[2]} is outside [-pi, pi)"
        return None

    def describe(self) -> dict[str, Any]:
        return {
            "name": self.name,
            "space": self.space,
            "dof": self.dof,
            "description": self.description,
            "robot_parts": len(self.robot),
            "obstacles": len(self.obstacles),
            "user_paths": {k: len(v) for k, v in self.user_paths.items()},
            "source": self.source,
        }
