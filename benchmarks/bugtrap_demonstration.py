"""A demonstration path for OMPL.app's 3D bugtrap, made the way a person would make it.

OMPL.app stores no solution for `3D/bugtrap.cfg` and no automatic planner
finds one in 30 s (irrt's RRT-Connect also failed three 600 s attempts):
the robot is a rod (11.8 long, radius 0.72) inside a closed shell whose only
exit is a funnel-shaped tube with an inner radius of 0.98 at its neck — a
clearance of 0.26, so the rod has to be lined up with the tube within about
2.5°. A person sees the funnel, turns the rod along it and pushes it out.
This script does the same from the geometry, with no planner: the rod's axis
is the main axis of its vertices, the tube's axis is the centre of the
smallest section loop of the shell at a few depths along the tube, and the
path is: turn the rod along the tube above its mouth, push it through, move
clear of the shell, turn back and go to the goal. The result is checked with
the same collision query as every planner result (validate_path).

    .venv/bin/python benchmarks/bugtrap_demonstration.py [--out benchmarks/.cache/bugtrap.path]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import trimesh

import irrt
from irrt.io.cfg import load_cfg_geometry, read_cfg
from irrt.io.pathfile import write_path
from peer import OMPLAPP, require_omplapp

CFG = "3D/bugtrap.cfg"
# Where the funnel is: found by sectioning the shell (a small robot escapes
# along −y near x = 16.5, z = 0); its narrow neck lies between these depths.
TUBE_DIRECTION = np.array([0.0, -1.0, 0.0])
NECK_DEPTHS = (-3.0, -4.0, -5.0)
NEAR = np.array([16.5, 0.0])  # (x, z) of the tube, roughly
OUTSIDE_Y = -32.0  # clear of the shell (it ends at y = -13.3) by more than the rod's length


def rod_axis(robot_vertices: np.ndarray) -> np.ndarray:
    centred = robot_vertices - robot_vertices.mean(axis=0)
    return np.linalg.svd(centred, full_matrices=False)[2][0]


def turning(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The shortest rotation taking unit vector `a` to `b`, as (x, y, z, w) — irrt's SE(3) layout."""
    q = np.r_[np.cross(a, b), 1.0 + float(a @ b)]
    return q / np.linalg.norm(
        q
    )  # a = -b has no shortest turn; the rod and the tube are not antiparallel here


def tube_centre(env_vertices: np.ndarray, env_triangles: np.ndarray) -> tuple[np.ndarray, float]:
    """(x, z) of the tube's axis and its smallest inner radius, from sections of the shell."""
    shell = trimesh.Trimesh(env_vertices, env_triangles, process=False)
    centres, radii = [], []
    for y in NECK_DEPTHS:
        section = shell.section(plane_origin=[0.0, y, 0.0], plane_normal=TUBE_DIRECTION)
        loops = [section.vertices[e.points][:, [0, 2]] for e in section.entities]
        around = [xz for xz in loops if np.linalg.norm(xz.mean(axis=0) - NEAR) < 2.0]
        inner = min(around, key=lambda xz: np.linalg.norm(xz - xz.mean(axis=0), axis=1).min())
        centres.append(inner.mean(axis=0))
        radii.append(np.linalg.norm(inner - inner.mean(axis=0), axis=1).min())
    return np.mean(centres, axis=0), float(min(radii))


def demonstration(cfg_path: Path) -> tuple[np.ndarray, str]:
    cfg = read_cfg(cfg_path)
    robot, _, env, env_tri, _ = load_cfg_geometry(cfg)
    axis = rod_axis(robot)
    (x, z), radius = tube_centre(env, env_tri)
    q_along = turning(axis / np.linalg.norm(axis), TUBE_DIRECTION)
    start, goal = np.asarray(cfg.start, float), np.asarray(cfg.goal, float)
    half = np.ptp((robot - robot.mean(axis=0)) @ axis) / 2
    mouth_y = NECK_DEPTHS[0] + 2.0  # the tube opens into the shell about here
    waypoints = [
        start,
        np.r_[
            x, mouth_y + half + 1.0, z - 1.5, q_along
        ],  # turn the rod along the tube, above its mouth
        np.r_[x, mouth_y + half, z, q_along],  # its tip at the mouth
        np.r_[
            x, OUTSIDE_Y, z, q_along
        ],  # pushed straight out along the tube and clear of the shell
        np.r_[
            goal[0] - 5.0, OUTSIDE_Y, goal[2], goal[3:]
        ],  # turn back while moving to the goal's side
        goal,
    ]
    note = f"rod radius {np.linalg.norm(np.cross(robot, axis), axis=1).max():.2f}, tube neck radius {radius:.2f}"
    return np.array(waypoints), note


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument(
        "--out", type=Path, default=Path(__file__).resolve().parent / ".cache" / "bugtrap.path"
    )
    args = ap.parse_args()
    require_omplapp()
    cfg = OMPLAPP / CFG
    path, note = demonstration(cfg)
    problem = irrt.Problem.from_cfg(cfg)
    check = problem.validate_path(path)
    if not check.valid:
        raise SystemExit(f"the demonstration collides at segment {check.index} ({check.kind})")
    args.out.parent.mkdir(exist_ok=True)
    write_path(args.out, path)
    print(
        f"{args.out}: {len(path)} waypoints, length {problem.path_length(path):.1f}, valid; {note}"
    )


if __name__ == "__main__":
    main()
