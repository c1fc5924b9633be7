"""OMPL.app ``.cfg`` problem files, read and interpreted as OMPL.app (and the peer tool) does.

Reading follows the tool's ``readConfig`` (boost::program_options style:
``[section]`` headers, ``key = value`` lines, ``#`` starts a comment, the last
value of a repeated ``[problem]`` key wins); interpretation follows its
``setupProblem``: SE(2) unless one of ``start.z``, ``goal.z``,
``start.axis.x``, ``goal.axis.x`` is given; mesh paths relative to the cfg's
folder; SE(3) orientations from axis-angle as OMPL's ``setAxisAngle``; bounds
from ``volume.*`` when given for every translation axis, else the box of the
environment's (assimp) vertices, then grown to contain start and goal.
Values must be finite decimal numbers (the tool's ``std::stod`` would accept
a prefix like ``10abc``; a problem file with one is rejected here).
"""

from __future__ import annotations

import functools
import math
import os
import re
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from irrt.errors import InputError, MeshError
from irrt.io.mesh import Mesh, assimp_vertex_mean, load_mesh

_DECLARED = {
    "name", "world", "robot", "objective", "objective.threshold", "control", "start.x", "start.y", "start.z",
    "start.axis.x", "start.axis.y", "start.axis.z", "start.theta", "goal.x", "goal.y", "goal.z", "goal.axis.x",
    "goal.axis.y", "goal.axis.z", "goal.theta", "statespace", "turningradius", "threshold", "solution_length",
    "volume.min.x", "volume.min.y", "volume.min.z", "volume.max.x", "volume.max.y", "volume.max.z",
}  # fmt: skip
_DECIMAL = re.compile(r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?")
_AXES = ("x", "y", "z")


@dataclass(frozen=True, eq=False)
class CfgProblem:
    """A ``.cfg`` problem as OMPL.app sets it up (arrays are read-only float64).

    ``start``/``goal`` are ``x y theta`` (SE(2)) or ``x y z qx qy qz qw`` (SE(3));
    ``bounds_low``/``bounds_high`` cover the 2 or 3 translation axes;
    ``planner_options`` maps a planner to the parameters of its first instance
    in ``[planner]`` (``rrt.range=10`` -> ``{"rrt": {"range": "10"}}``);
    ``extra`` holds the ``[problem]`` keys OMPL.app does not declare (e.g.
    ``sampler``), which it passes on as parameters.
    """

    path: str
    name: str
    space: str
    robot_mesh_path: str
    world_mesh_path: str
    start: np.ndarray
    goal: np.ndarray
    bounds_low: np.ndarray
    bounds_high: np.ndarray
    threshold: float
    planner_options: dict[str, dict[str, str]]
    extra: dict[str, str]


class CfgGeometry(NamedTuple):
    """What the collision checker gets: float64 copies of the tool's float32 coordinates."""

    robot_vertices: np.ndarray  #: robot triangle vertices minus ``centre`` (float32 subtraction)
    robot_triangles: np.ndarray
    env_vertices: np.ndarray
    env_triangles: np.ndarray
    centre: np.ndarray  #: float32 (3,): assimp vertex mean of the robot; z = 0 for SE(2)


def read_cfg(path: str | os.PathLike[str]) -> CfgProblem:
    """Read and interpret a ``.cfg`` file; bad input raises InputError naming the field.

    The environment mesh is loaded only when ``volume.*`` does not give the bounds.
    """
    name = os.fspath(path)
    problem, planner, has_problem = _parse(name)
    if not has_problem:
        raise InputError("missing [problem] section", file=name, field="problem")

    def num(key: str) -> float:
        if key not in problem:
            raise InputError("missing value", file=name, field=f"problem.{key}")
        text = problem[key]
        if not _DECIMAL.fullmatch(text):
            raise InputError(f"not a number: {text!r}", file=name, field=f"problem.{key}")
        value = float(text)
        if not math.isfinite(value):
            raise InputError(f"not a finite number: {text!r}", file=name, field=f"problem.{key}")
        return value

    planar = not any(k in problem for k in ("start.z", "goal.z", "start.axis.x", "goal.axis.x"))
    folder = os.path.dirname(name) or "."
    meshes = {}
    for key in ("robot", "world"):
        if not problem.get(key):
            raise InputError("missing mesh file name", file=name, field=f"problem.{key}")
        meshes[key] = os.path.normpath(
            folder + "/" + problem[key]
        )  # the tool concatenates dir + "/" + value

    def state(prefix: str) -> np.ndarray:
        if planar:
            return np.array([num(f"{prefix}.x"), num(f"{prefix}.y"), num(f"{prefix}.theta")])
        xyz = [num(f"{prefix}.{a}") for a in _AXES]
        ax, ay, az = (num(f"{prefix}.axis.{a}") for a in _AXES)
        return np.array(xyz + _axis_angle_quaternion(ax, ay, az, num(f"{prefix}.theta")))

    start, goal = state("start"), state("goal")
    threshold = num("threshold") if "threshold" in problem else 1e-6
    if threshold < 0:
        raise InputError(
            f"must not be negative: {threshold!r}", file=name, field="problem.threshold"
        )
    dim = 2 if planar else 3
    if all(f"volume.{e}.{a}" in problem for a in _AXES[:dim] for e in ("min", "max")):
        low = np.array([num(f"volume.min.{a}") for a in _AXES[:dim]])
        high = np.array([num(f"volume.max.{a}") for a in _AXES[:dim]])
        for a, lo, hi in zip(_AXES, low, high):
            if not lo < hi:
                raise InputError(f"volume.min.{a} = {lo!r} is not below volume.max.{a} = {hi!r}",
                                 file=name, field=f"problem.volume.min.{a}")  # fmt: skip
    else:  # OMPL.app's fallback: the box around the environment's vertices
        env = (
            _cached_mesh(meshes["world"], name, "world").assimp_vertices[:, :dim].astype(np.float64)
        )
        low, high = env.min(axis=0), env.max(axis=0)
    low = np.minimum(low, np.minimum(start[:dim], goal[:dim]))  # grown, never shrunk
    high = np.maximum(high, np.maximum(start[:dim], goal[:dim]))
    for array in (start, goal, low, high):
        array.setflags(write=False)
    return CfgProblem(
        path=name,
        name=problem.get("name") or os.path.splitext(os.path.basename(name))[0],
        space="se2" if planar else "se3",
        robot_mesh_path=meshes["robot"],
        world_mesh_path=meshes["world"],
        start=start,
        goal=goal,
        bounds_low=low,
        bounds_high=high,
        threshold=threshold,
        planner_options=_planner_options(planner),
        extra={k: v for k, v in problem.items() if k not in _DECLARED},
    )


def load_cfg_geometry(cfg: CfgProblem) -> CfgGeometry:
    """Robot and environment triangles exactly as the tool hands them to FCL.

    The robot is shifted by its assimp vertex mean in float32 (``p -= centre``;
    in SE(2) only x and y of the centre); both meshes then go to float64.
    """
    robot, env = (
        _cached_mesh(cfg.robot_mesh_path, cfg.path, "robot"),
        _cached_mesh(cfg.world_mesh_path, cfg.path, "world"),
    )
    centre = assimp_vertex_mean(robot)
    if cfg.space == "se2":
        centre[2] = np.float32(0)
    rv = (robot.vertices.astype(np.float32) - centre).astype(np.float64)
    ev = env.vertices.astype(np.float32).astype(np.float64)
    return CfgGeometry(rv, robot.triangles.copy(), ev, env.triangles.copy(), centre)


def _parse(name: str) -> tuple[dict[str, str], list[tuple[str, str]], bool]:
    """The tool's readConfig: ([problem] keys, [planner] key/value list, saw [problem])."""
    try:
        with open(name, encoding="utf-8") as fh:
            text = fh.read()
    except FileNotFoundError:
        raise InputError("no such problem file", file=name) from None
    except (OSError, ValueError) as e:  # ValueError: undecodable text, or a NUL in the name
        raise InputError(f"cannot read problem file: {e}", file=name) from None
    problem: dict[str, str] = {}
    planner: list[tuple[str, str]] = []
    section, has_problem = "", False
    for raw in text.split("\n"):
        line = raw.split("#", 1)[0].strip(" \t\r\n")
        if not line:
            continue
        if line[0] == "[" and line[-1] == "]":
            section = line[1:-1].strip(" \t\r\n")
            has_problem = has_problem or section == "problem"
            continue
        key, eq, value = line.partition("=")
        if not eq:
            continue
        key, value = key.strip(" \t\r\n"), value.strip(" \t\r\n")
        if section == "problem":
            problem[key] = value
        elif section == "planner":
            planner.append((key, value))
    return problem, planner, has_problem


def _planner_options(keys: list[tuple[str, str]]) -> dict[str, dict[str, str]]:
    """Per planner, the tool's cfgPlannerParams: ``name.param`` keys up to its second ``name=``."""
    options: dict[str, dict[str, str]] = {}
    for planner in dict.fromkeys(k.split(".", 1)[0] for k, _ in keys):
        params, instances = {}, 0
        for key, value in keys:
            if key == planner:
                instances += 1
                if instances > 1:
                    break
            elif (
                key.startswith(planner + ".")
                and len(key) > len(planner) + 1
                and key[len(planner) + 1 :] != "name"
            ):
                params[key[len(planner) + 1 :]] = value
        options[planner] = params
    return options


def _axis_angle_quaternion(ax: float, ay: float, az: float, angle: float) -> list[float]:
    """OMPL's SO3 ``setAxisAngle``: the axis is normalised; a (near) zero axis gives identity.

    An axis so long that its squares overflow is scaled down first (OMPL
    would divide the rotation part to zero).
    """
    norm = math.sqrt(ax * ax + ay * ay + az * az)
    if math.isinf(norm):
        m = max(abs(ax), abs(ay), abs(az))
        ax, ay, az = ax / m, ay / m, az / m
        norm = math.sqrt(ax * ax + ay * ay + az * az)
    if norm < 1e-9:
        return [0.0, 0.0, 0.0, 1.0]
    half = angle / 2.0
    s = math.sin(half) / norm
    return [s * ax, s * ay, s * az, math.cos(half)]


def _cached_mesh(path: str, cfg_path: str, key: str) -> Mesh:
    """load_mesh, reused while the file is unchanged (fallback bounds and geometry read it twice).

    A MeshError names the mesh file, and says which key of which problem file named it.
    """
    try:
        try:
            st = os.stat(path)
        except (OSError, ValueError):  # ValueError: a NUL in the name
            return load_mesh(path)  # raises the MeshError naming the file
        return _load_cached(os.path.realpath(path), st.st_mtime_ns, st.st_size, path)
    except MeshError as e:
        raise MeshError(
            f"{e.message} (problem.{key} of {cfg_path})", file=e.file, field=e.field
        ) from None


@functools.lru_cache(maxsize=8)
def _load_cached(real: str, mtime_ns: int, size: int, path: str) -> Mesh:
    del real, mtime_ns, size  # cache key only
    return load_mesh(path)
