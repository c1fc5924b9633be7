"""Problems: a space, a robot mesh, an environment mesh, start and goal.

One state layout everywhere: ``x y theta`` for SE(2), ``x y z qx qy qz qw``
for SE(3). A :class:`Problem` comes from arrays or from an OMPL.app ``.cfg``
file (interpreted exactly as OMPL.app does, see :mod:`irrt.io.cfg`); it knows
nothing of scenes, which build theirs from arrays (:meth:`irrt.Scene.problem`).
:func:`irrt.load` resolves a scene name or a file to a problem.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from irrt import _core
from irrt.errors import InputError, in_file
from irrt.limits import MIN_RESOLUTION


#: Outcome of validating a path (the native ``irrt._core.PathCheck``): ``valid``, else the first bad
#: ``index`` and its ``kind`` (``"out_of_bounds"``, ``"collision"``, or ``"motion"`` from ``index`` to
#: ``index + 1``); ``describe()`` says it in one line.
PathCheck = _core.PathCheck


@dataclass
class Problem:
    """A rigid-body planning problem backed by the native engine."""

    native: _core.NativeProblem
    name: str
    source: str
    #: Planner options from the problem file, e.g. ``{"rrt": {"range": "10"}}``.
    planner_options: dict[str, dict[str, str]] = field(default_factory=dict)
    robot_mesh: tuple[np.ndarray, np.ndarray] | None = None
    env_mesh: tuple[np.ndarray, np.ndarray] | None = None
    #: Named user paths (for simulated users), as (n, state_len) arrays.
    user_paths: dict[str, np.ndarray] = field(default_factory=dict)

    # ------------------------------------------------------------ building
    @classmethod
    def from_arrays(
        cls,
        *,
        space: str,
        bounds_low: Any,
        bounds_high: Any,
        robot: tuple[np.ndarray, np.ndarray],
        environment: tuple[np.ndarray, np.ndarray],
        start: Any,
        goal: Any,
        name: str = "problem",
        source: str = "<arrays>",
        rotation_weight: float | None = None,
        resolution: float = 0.01,
        goal_threshold: float = 1e-6,
        planner_options: dict[str, dict[str, str]] | None = None,
        user_paths: dict[str, np.ndarray] | None = None,
    ) -> Problem:
        rv, rt = (
            np.ascontiguousarray(robot[0], dtype=np.float64),
            np.ascontiguousarray(robot[1], dtype=np.int64),
        )
        ev, et = (
            np.ascontiguousarray(environment[0], dtype=np.float64),
            np.ascontiguousarray(environment[1], dtype=np.int64),
        )
        native = _core.NativeProblem(
            space,
            [float(v) for v in bounds_low],
            [float(v) for v in bounds_high],
            rv,
            rt,
            ev,
            et,
            [float(v) for v in start],
            [float(v) for v in goal],
            rotation_weight=rotation_weight,
            resolution=resolution,
            goal_threshold=goal_threshold,
        )
        return cls(
            native=native,
            name=name,
            source=source,
            planner_options=dict(planner_options or {}),
            robot_mesh=(rv, rt),
            env_mesh=(ev, et),
            user_paths=dict(user_paths or {}),
        )

    @classmethod
    def from_cfg(cls, path: str | os.PathLike[str]) -> Problem:
        """An OMPL.app ``.cfg`` problem, with OMPL.app's semantics."""
        from irrt.io.cfg import load_cfg_geometry, read_cfg

        cfg = read_cfg(path)
        rv, rt, ev, et, _centre = load_cfg_geometry(cfg)
        # OMPL.app passes unknown [problem] keys to SpaceInformation's
        # parameters; this one sets the motion-validation resolution.
        raw = cfg.extra.get("longest_valid_segment_fraction")
        try:
            resolution = 0.01 if raw is None else float(raw)
        except ValueError:
            raise InputError(
                f"not a number: {raw!r}",
                file=str(path),
                field="problem.longest_valid_segment_fraction",
            ) from None
        if not MIN_RESOLUTION <= resolution <= 1.0:
            raise InputError(f"must be in [{MIN_RESOLUTION:g}, 1], got {raw}", file=str(path),
                             field="problem.longest_valid_segment_fraction")  # fmt: skip
        try:
            return cls.from_arrays(
                space=cfg.space,
                bounds_low=cfg.bounds_low,
                bounds_high=cfg.bounds_high,
                robot=(rv, rt),
                environment=(ev, et),
                start=cfg.start,
                goal=cfg.goal,
                name=cfg.name,
                source=str(path),
                goal_threshold=cfg.threshold,
                resolution=resolution,
                planner_options=cfg.planner_options,
            )
        except InputError as e:  # the native core's errors name the value, not the file
            raise in_file(e, str(path)) from None

    # ------------------------------------------------------------ properties
    @property
    def space(self) -> str:
        return self.native.space

    @property
    def state_len(self) -> int:
        return self.native.state_len

    @property
    def start(self) -> np.ndarray:
        return self.native.start

    @property
    def goal(self) -> np.ndarray:
        return self.native.goal

    @property
    def bounds(self) -> tuple[list[float], list[float]]:
        return self.native.bounds_low, self.native.bounds_high

    @property
    def maximum_extent(self) -> float:
        return self.native.maximum_extent

    @property
    def robot_radius(self) -> float | None:
        """The robot's radius about its frame's origin (SE(2): about its z axis); None without a robot.

        I-RRT measures a rotation by how far it moves the robot's points
        (angle × this radius), so σ, jitter and the leash are displacements."""
        return self.native.robot_radius

    @property
    def fingerprint(self) -> str:
        """What identifies the problem (space, bounds, meshes, start, goal; docs/session-format.md): a saved
        session resumes only on the problem of the same fingerprint."""
        return self.native.fingerprint

    # ------------------------------------------------------------ queries
    def as_states(self, states: Any, what: str = "states") -> np.ndarray:
        """A (n, state_len) float64 array, or an InputError naming ``what``."""
        arr = np.asarray(states, dtype=np.float64)
        if arr.ndim == 1:
            arr = arr.reshape(1, -1)
        if arr.ndim != 2 or arr.shape[1] != self.state_len:
            raise InputError(
                f"expected rows of {self.state_len} values ({self.layout()}), got shape {arr.shape}",
                field=what,
            )
        if not np.all(np.isfinite(arr)):
            raise InputError("contains NaN or infinity", field=what)
        return np.ascontiguousarray(arr)

    def layout(self) -> str:
        return "x y theta" if self.space == "se2" else "x y z qx qy qz qw"

    def is_valid(self, states: Any, threads: int | None = None) -> np.ndarray:
        """In bounds and collision-free, per row (batched over ``threads``, default all cores; GIL released)."""
        return self.native.is_valid(self.as_states(states), threads=threads)

    def check_motions(
        self, from_states: Any, to_states: Any, threads: int | None = None
    ) -> np.ndarray:
        """Per row pair: ``from_states[i]`` valid and the motion to ``to_states[i]`` valid at the
        validation resolution (batched over ``threads``, default all cores; GIL released)."""
        a = self.as_states(from_states, "from_states")
        b = self.as_states(to_states, "to_states")
        if len(a) != len(b):
            raise InputError(
                f"expected as many rows as from_states ({len(a)}), got {len(b)}", field="to_states"
            )
        return self.native.check_motions(a, b, threads=threads)

    def is_collision_free(self, states: Any, threads: int | None = None) -> np.ndarray:
        """Collision-free ignoring bounds, per row."""
        return self.native.is_collision_free(self.as_states(states), threads=threads)

    def distance(
        self, states: Any, threads: int | None = None
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Minimum robot-environment distance per row and its witness points, in the
        environment frame: ``(d, p_robot, p_env)``, shapes (n,), (n, 3), (n, 3). Exact (RSS trees,
        exact triangle distances; FCL's ``distance()`` to rounding); a touching or intersecting
        row has ``d = 0`` and NaN points (see :meth:`penetration`). Batched, GIL released."""
        return self.native.separation(self.as_states(states), threads=threads)

    def clearance_ok(self, states: Any, d: float, threads: int | None = None) -> np.ndarray:
        """Per row: free and no closer than ``d`` to the environment (the tolerance query,
        which stops at the first pair closer than ``d``). ``d`` must be finite and >= 0."""
        return self.native.clearance_ok(self.as_states(states), float(d), threads=threads)

    def penetration(self, states: Any, threads: int | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Per row: ``(depth, direction)``, the shortest sampled translation that frees an
        intersecting robot (docs/clearance.md); NaN for a free row."""
        return self.native.penetration(self.as_states(states), threads=threads)

    def contact_force(
        self, states: Any, band: float, gain: float, saturation: float
    ) -> tuple[np.ndarray, np.ndarray]:
        """Per row: ``(signed_distance, force)``, a spring along the contact normal of ``gain``
        (force per length) on the proximity ``band - d`` within ``band``, or on ``band + depth``
        when penetrating, capped at ``saturation`` (docs/clearance.md); zero beyond the band."""
        return self.native.contact_force(
            self.as_states(states), float(band), float(gain), float(saturation)
        )

    def with_min_clearance(self, d: float) -> Problem:
        """This problem with states valid only at clearance >= ``d`` (0: the plain problem);
        its fingerprint differs unless ``d`` is 0."""
        return replace(self, native=self.native.with_min_clearance(float(d)))

    @property
    def min_clearance(self) -> float:
        return self.native.min_clearance

    def validate_path(self, path: Any) -> PathCheck:
        """Every state and every motion at the validation resolution."""
        return self.native.validate_path(self.as_states(path, "path"))

    def path_length(self, path: Any) -> float:
        return float(self.native.path_length(self.as_states(path, "path")))

    def sample_uniform(self, count: int, seed: int = 0) -> np.ndarray:
        return self.native.sample_uniform(int(count), int(seed))

    def describe(self) -> dict[str, Any]:
        return {
            "name": self.name,
            "source": self.source,
            "space": self.space,
            "robot_triangles": self.native.robot_triangles,
            "env_triangles": self.native.env_triangles,
            "maximum_extent": self.maximum_extent,
            "bounds_low": self.native.bounds_low,
            "bounds_high": self.native.bounds_high,
        }
