"""Export a scene as an OMPL.app problem: ``NAME.cfg``, binary STL meshes, ``NAME_<path>.path``.

The exported problem must give the same collision verdicts as the scene, in
OMPL.app, in the peer tool (``ompl_fcl_bench``) and through
:meth:`irrt.Problem.from_cfg`. The catch is the robot frame: OMPL.app
re-centres the robot mesh on the mean ``c`` of assimp's vertex list (float32;
in SE(2) only x and y), which is not the scene's robot origin. So:

1. the robot is written shifted by ``-m``, ``m`` an estimate of its assimp
   centre, so that the written mesh's centre ``c`` is tiny (for the built-in
   robots, whose origin is their assimp centre, ``m`` is ~0 already);
2. ``c`` is then computed from the written file exactly as OMPL.app does
   (:func:`irrt.io.mesh.assimp_vertex_mean`), and OMPL.app's robot frame is
   the scene's frame moved by ``s = m + c`` (robot coordinates);
3. every state (start, goal, user paths) is mapped ``(R, t) -> (R, t + R s)``:
   both then put every robot vertex at the same place, to float32 rounding
   of the mesh coordinates (STL stores float32; irrt's own scene is float64).

Bounds are written as the scene's (``volume.*``): they bound the reference
point, which moves by ``|s|`` (~1e-7 for the built-ins), so in-bounds
verdicts agree except within ``|s|`` of the boundary. A scene resolution
other than 1 % is written as ``longest_valid_segment_fraction``, which
OMPL.app passes to its space information.
"""

from __future__ import annotations

import math
import os
import struct
from dataclasses import dataclass, field

import numpy as np

from irrt.errors import InputError
from irrt.scene.model import Scene, state_pose


@dataclass(frozen=True)
class Export:
    """What :func:`export_ompl` wrote, and the frame shift ``shift`` (``s`` above) it used."""

    cfg: str
    robot_mesh: str
    world_mesh: str
    shift: np.ndarray
    space: str
    paths: dict[str, str] = field(default_factory=dict)

    def to_ompl(self, states: np.ndarray) -> np.ndarray:
        """Scene states as states of the exported problem."""
        return shift_states(states, self.shift, self.space)


def approximate_assimp_centre(
    vertices: np.ndarray, triangles: np.ndarray, planar: bool
) -> np.ndarray:
    """The mean of assimp's vertex list for a triangle list written as STL, in float64.

    assimp keeps one vertex per distinct (position, flat normal) among the
    triangle corners; rounding the normals to 1e-6 stands in for its 1e-5
    comparison. An estimate: the exporter measures the exact centre on the
    written file afterwards.
    """
    corners = np.asarray(vertices, dtype=np.float64)[np.asarray(triangles)]
    n = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    n /= np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-300)
    rows = np.concatenate([corners.reshape(-1, 3), np.repeat(np.round(n, 6), 3, axis=0)], axis=1)
    c = np.unique(rows, axis=0)[:, :3].mean(axis=0)
    if planar:
        c[2] = 0.0
    return c


def shift_states(states: np.ndarray, shift: np.ndarray, space: str) -> np.ndarray:
    """Map states ``(R, t) -> (R, t + R shift)``: the same robot placement in a frame moved by ``shift``."""
    a = np.array(states, dtype=np.float64, ndmin=2)
    out = a.copy()
    k = 2 if space == "se2" else 3
    for i, state in enumerate(a):
        r, _ = state_pose(state, space)
        out[i, :k] = state[:k] + (r @ shift)[:k]
    return out


def write_stl(path: str, vertices: np.ndarray, triangles: np.ndarray) -> None:
    """A binary STL (float32), face normals from the float32 corners (zero for zero-area triangles)."""
    corners = np.asarray(vertices, dtype=np.float32)[np.asarray(triangles)]
    n = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0]).astype(np.float32)
    length = np.linalg.norm(n, axis=1, keepdims=True)
    n = np.where(length > 0, n / np.where(length > 0, length, 1), 0).astype(np.float32)
    record = np.zeros(len(corners), dtype=[("n", "<f4", 3), ("v", "<f4", (3, 3)), ("attr", "<u2")])
    record["n"], record["v"] = n, corners
    header = b"irrt binary STL".ljust(80, b" ")  # must not start with "solid" (ASCII STL)
    with open(path, "wb") as fh:
        fh.write(header + struct.pack("<I", len(corners)) + record.tobytes())


def export_ompl(scene: Scene, directory: str | os.PathLike[str]) -> Export:
    """Write ``scene`` as an OMPL.app problem into ``directory`` (created if needed)."""
    from irrt.io.mesh import assimp_vertex_mean, load_mesh
    from irrt.io.pathfile import write_path

    scene.problem()  # the scene must be valid first (start, goal, user paths)
    folder = os.fspath(directory)
    try:
        os.makedirs(folder, exist_ok=True)
    except OSError as e:
        raise InputError(
            f"cannot create the export folder: {e.strerror or e}", file=folder
        ) from None
    rv, rt = scene.robot_mesh()
    ev, et = scene.environment_mesh()
    if not len(et):
        raise InputError("cannot export a scene without obstacles (OMPL.app needs a world mesh)",
                         file=scene.source, field="obstacles")  # fmt: skip
    planar = scene.space == "se2"
    stem = file_stem(scene.name)
    robot_file, world_file = f"{stem}_robot.stl", f"{stem}_env.stl"
    m = approximate_assimp_centre(rv, rt, planar)
    write_stl(os.path.join(folder, robot_file), np.asarray(rv) - m, rt)
    write_stl(os.path.join(folder, world_file), ev, et)
    c = assimp_vertex_mean(load_mesh(os.path.join(folder, robot_file))).astype(np.float64)
    if planar:
        c[2] = 0.0
    shift = m + c
    start, goal = (shift_states(s, shift, scene.space)[0] for s in (scene.start, scene.goal))
    lines = [
        f"# OMPL.app problem exported by irrt from {scene.source} ({scene.space}).",
        "# The robot's frame here is the scene's moved by s (robot coordinates):",
        f"#   s = {' '.join(repr(float(v)) for v in shift)}",
        "# so every state (R, t) of the scene is (R, t + R s) here; the .path files are mapped already.",
        "[problem]",
        f"name = {stem}",
        f"robot = {robot_file}",
        f"world = {world_file}",
    ]
    lines += _state_lines("start", start, scene.space) + _state_lines("goal", goal, scene.space)
    for edge, values in (("min", scene.bounds_low), ("max", scene.bounds_high)):
        lines += [f"volume.{edge}.{a} = {float(v)!r}" for a, v in zip("xyz", values)]
    if scene.goal_threshold != 1e-6:
        lines.append(f"threshold = {scene.goal_threshold!r}")
    if scene.resolution != 0.01:
        lines.append(f"longest_valid_segment_fraction = {scene.resolution!r}")
    if scene.rotation_weight is not None:
        lines.append(
            f"# note: the scene's rotation_weight {scene.rotation_weight!r} has no OMPL.app key; OMPL's default applies"
        )
    lines += ["", "[planner]", "rrtconnect=", "rrt="]
    cfg = os.path.join(folder, f"{stem}.cfg")
    with open(cfg, "w", encoding="utf-8") as fh:
        fh.write("\n".join(lines) + "\n")
    paths = {}
    for name, states in scene.user_paths.items():
        file = os.path.join(folder, f"{stem}_{file_stem(name)}.path")
        write_path(file, shift_states(states, shift, scene.space))
        paths[name] = file
    return Export(
        cfg,
        os.path.join(folder, robot_file),
        os.path.join(folder, world_file),
        shift,
        scene.space,
        paths,
    )


def _state_lines(prefix: str, state: np.ndarray, space: str) -> list[str]:
    if space == "se2":
        return [f"{prefix}.x = {float(state[0])!r}", f"{prefix}.y = {float(state[1])!r}",
                f"{prefix}.theta = {float(state[2])!r}"]  # fmt: skip
    q = np.asarray(state[3:7], dtype=np.float64)
    q = q / np.linalg.norm(q)
    if q[3] < 0:
        q = -q
    s = math.sqrt(max(0.0, 1.0 - q[3] * q[3]))
    angle = 2.0 * math.atan2(s, q[3])
    axis = q[:3] / s if s > 1e-12 else np.array([0.0, 0.0, 1.0])
    out = [f"{prefix}.{a} = {float(v)!r}" for a, v in zip("xyz", state[:3])]
    out += [f"{prefix}.axis.{a} = {float(v)!r}" for a, v in zip("xyz", axis)]
    return out + [f"{prefix}.theta = {angle!r}"]


def file_stem(name: str) -> str:
    """``name`` made safe for a file name."""
    safe = "".join(ch if ch.isalnum() or ch in "-_." else "_" for ch in name).strip(".")
    return safe or "scene"
