"""Helpers shared by the built-in scenes: planar walls, dense user paths, robot centring."""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation, Slerp

from irrt.scene.parts import Part, box_part

#: Walls of the planar scenes are slabs through the plane z = 0; robots are
#: thinner slabs (|z| <= 0.25), so contacts are side faces crossing side faces,
#: never coplanar faces (which would make verdicts hinge on rounding).
WALL_Z = (-0.5, 0.5)
ROBOT_Z = (-0.25, 0.25)


def wall(x0: float, y0: float, x1: float, y1: float, name: str = "") -> Part:
    """A solid rectangle [x0, x1] x [y0, y1] of a planar scene."""
    return box_part((x0, y0, WALL_Z[0]), (x1, y1, WALL_Z[1]), name=name)


def frame(size_x: float, size_y: float, thickness: float = 1.0) -> list[Part]:
    """The four outer walls around [0, size_x] x [0, size_y] (outside the bounds)."""
    t = thickness
    return [
        wall(-t, -t, size_x + t, 0.0, "outer wall"),
        wall(-t, size_y, size_x + t, size_y + t, "outer wall"),
        wall(-t, 0.0, 0.0, size_y, "outer wall"),
        wall(size_x, 0.0, size_x + t, size_y, "outer wall"),
    ]


def wrap_angle(theta: float) -> float:
    """``theta`` in [-pi, pi)."""
    return float((theta + np.pi) % (2.0 * np.pi) - np.pi)


def densify_se2(
    waypoints: list[tuple[float, float, float]], step: float, angle_step: float
) -> np.ndarray:
    """Waypoints joined by straight moves (shortest-arc turns) cut so no move exceeds either step.

    User paths are stored dense on purpose: when every move is shorter than
    the validation step, checking the path is checking its states, and irrt
    and OMPL (which splits rotations by a step of its own) agree on it.
    """
    w = np.asarray(waypoints, dtype=np.float64)
    out = [w[0]]
    for a, b in zip(w[:-1], w[1:]):
        dtheta = wrap_angle(b[2] - a[2])
        n = max(1, int(np.ceil(max(np.hypot(*(b[:2] - a[:2])) / step, abs(dtheta) / angle_step))))
        for i in range(1, n):
            t = i / n
            out.append(
                np.array(
                    [
                        a[0] + t * (b[0] - a[0]),
                        a[1] + t * (b[1] - a[1]),
                        wrap_angle(a[2] + t * dtheta),
                    ]
                )
            )
        out.append(b)  # the waypoint itself, exactly
    return np.array(out)


def densify_se3(waypoints: np.ndarray, step: float, angle_step: float) -> np.ndarray:
    """SE(3) waypoints (x y z qx qy qz qw) joined by linear moves and slerp, cut below both steps."""
    w = np.asarray(waypoints, dtype=np.float64)
    out = [w[0]]
    for a, b in zip(w[:-1], w[1:]):
        ends = Rotation.from_quat([a[3:], b[3:]])  # normalised; slerp takes the shorter arc
        angle = (ends[0].inv() * ends[1]).magnitude()
        n = max(1, int(np.ceil(max(np.linalg.norm(b[:3] - a[:3]) / step, angle / angle_step))))
        turn = Slerp([0.0, 1.0], ends)
        for i in range(1, n):
            t = i / n
            out.append(np.concatenate([a[:3] + t * (b[:3] - a[:3]), turn(t).as_quat()]))
        out.append(b)  # the waypoint itself, exactly
    return np.array(out)


def assimp_centre(parts: list[Part], planar: bool) -> np.ndarray:
    """Where OMPL.app would put the robot's origin: the mean of assimp's vertex list of its mesh.

    Built-in robots are shifted by this point so that their frame is OMPL.app's
    (to float32 rounding): exported start, goal and user paths are then the
    scene's own states, and bounds mean the same point in both tools.
    """
    from irrt.geometry import merge
    from irrt.scene.export import approximate_assimp_centre

    v, t = merge([p.mesh() for p in parts])
    return approximate_assimp_centre(v, t, planar)


def s_bend(
    x: float, y0: float, y1: float, radius: float, straight: float, segments: int = 24
) -> tuple[np.ndarray, np.ndarray]:
    """Centre line (points, unit tangents) of a corridor going up from (x, y0) to y1.

    Straight for ``straight``, an arc of ``radius`` bending right, the mirror
    arc bending back, straight again: the exit is vertical, shifted right by
    ``2 radius (1 - cos a)`` with ``sin a = (y1 - y0 - 2 straight) / (2 radius)``.
    """
    rise = y1 - y0 - 2.0 * straight
    if not 0 < rise <= 2.0 * radius:
        raise ValueError("the bend does not fit: need 0 < y1 - y0 - 2 straight <= 2 radius")
    a = float(np.arcsin(rise / (2.0 * radius)))
    c1 = np.array([x + radius, y0 + straight])
    t1 = np.pi - a * np.arange(segments + 1) / segments
    p1 = c1 + radius * np.column_stack([np.cos(t1), np.sin(t1)])
    g1 = np.column_stack([np.sin(t1), -np.cos(t1)])
    c2 = 2.0 * p1[-1] - c1
    t2 = -a + a * np.arange(1, segments + 1) / segments
    p2 = c2 + radius * np.column_stack([np.cos(t2), np.sin(t2)])
    g2 = np.column_stack([-np.sin(t2), np.cos(t2)])
    points = np.vstack([[x, y0], p1, p2, [p2[-1, 0], y1]])
    tangents = np.vstack([[0.0, 1.0], g1, g2, [0.0, 1.0]])
    return points, tangents


def band_with_corridor(x0: float, x1: float, y0: float, y1: float, points: np.ndarray, tangents: np.ndarray,
                       width: float, name: str = "") -> list[Part]:  # fmt: skip
    """The solid band [x0, x1] x [y0, y1] minus a corridor of ``width`` around a bottom-to-top centre line.

    Two extruded outlines: everything left of the corridor, everything right
    of it (offset curves of the centre line by +-width/2 along its normals,
    so the corridor is exactly ``width`` wide where the centre line is an arc).
    """
    from irrt.scene.parts import extrusion_part

    normals = np.column_stack(
        [tangents[:, 1], -tangents[:, 0]]
    )  # pointing right of the direction of travel
    left = points - 0.5 * width * normals
    right = points + 0.5 * width * normals
    left_outline = [(x0, y0)] + [tuple(p) for p in left] + [(x0, y1)]
    right_outline = [(x1, y1)] + [tuple(p) for p in right[::-1]] + [(x1, y0)]
    return [
        extrusion_part(left_outline, WALL_Z, name=name),
        extrusion_part(right_outline, WALL_Z, name=name),
    ]
