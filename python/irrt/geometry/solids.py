"""Closed solids as triangle meshes: extruded polygons, cylinders, oval (elliptic) cylinders.

Everything irrt's built-in scenes are made of, besides boxes: the
labyrinth's arrow is an extruded outline, the silencer an oval cylinder with
pipes. Every solid is closed with outward-facing triangles, so it renders
and exports cleanly; the collision checker itself only needs the surface.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.spatial.transform import Rotation

from irrt.geometry.polygon import as_polygon, signed_area, triangulate
from irrt.geometry.primitives import TriangleMesh


def extrude(polygon: object, z_low: float, z_high: float) -> TriangleMesh:
    """A prism: the simple 2D ``polygon`` swept from ``z_low`` to ``z_high`` (ValueError if degenerate)."""
    if not (math.isfinite(z_low) and math.isfinite(z_high)) or not z_high > z_low:
        raise ValueError(f"extrusion needs z_low < z_high, got {z_low} .. {z_high}")
    p = as_polygon(polygon)
    if signed_area(p) < 0:
        p = p[::-1].copy()  # counter-clockwise: caps and sides then face outwards
    n = len(p)
    cap = triangulate(p)
    bottom = np.column_stack([p, np.full(n, float(z_low))])
    top = np.column_stack([p, np.full(n, float(z_high))])
    i = np.arange(n)
    j = (i + 1) % n
    sides = np.concatenate([np.column_stack([i, j, n + j]), np.column_stack([i, n + j, n + i])])
    tris = np.concatenate([cap[:, ::-1], cap + n, sides])
    return np.vstack([bottom, top]), tris.astype(np.int64)


def ellipse(radius_x: float, radius_y: float, segments: int = 32) -> np.ndarray:
    """``segments`` points of an ellipse, counter-clockwise, starting on +x.

    The points lie on the ellipse, so the polygon is inscribed: the solid is
    at most ``r (1 - cos(pi / segments))`` smaller than the true one.
    """
    if not (radius_x > 0 and radius_y > 0 and math.isfinite(radius_x) and math.isfinite(radius_y)):
        raise ValueError(f"radii must be positive, got {radius_x}, {radius_y}")
    if int(segments) != segments or segments < 3:
        raise ValueError(f"segments must be an integer >= 3, got {segments}")
    a = np.linspace(0.0, 2.0 * np.pi, int(segments), endpoint=False)
    return np.column_stack([radius_x * np.cos(a), radius_y * np.sin(a)])


def cylinder(radius: float, length: float, segments: int = 32) -> TriangleMesh:
    """A circular cylinder along z, centred on the origin."""
    return elliptic_cylinder(radius, radius, length, segments)


def elliptic_cylinder(
    radius_x: float, radius_y: float, length: float, segments: int = 32
) -> TriangleMesh:
    """An oval cylinder along z, centred on the origin (semi-axes along x and y)."""
    if not (length > 0 and math.isfinite(length)):
        raise ValueError(f"length must be positive, got {length}")
    return extrude(ellipse(radius_x, radius_y, segments), -0.5 * length, 0.5 * length)


def rotation_about(axis: object, angle: float) -> np.ndarray:
    """The rotation matrix of ``angle`` radians about ``axis`` (Rodrigues; ValueError for a zero axis)."""
    k = np.asarray(axis, dtype=np.float64).reshape(-1)
    if k.shape != (3,) or not np.all(np.isfinite(k)):
        raise ValueError("axis must be 3 finite numbers")
    norm = float(np.linalg.norm(k))
    if norm == 0.0:
        raise ValueError("axis must not be zero")
    if not math.isfinite(angle):
        raise ValueError("angle must be finite")
    x, y, z = k / norm
    c, s = math.cos(angle), math.sin(angle)
    t = 1.0 - c
    return np.array(
        [
            [c + x * x * t, x * y * t - z * s, x * z * t + y * s],
            [y * x * t + z * s, c + y * y * t, y * z * t - x * s],
            [z * x * t - y * s, z * y * t + x * s, c + z * z * t],
        ]
    )


def quaternion_from_matrix(r: np.ndarray) -> np.ndarray:
    """Unit quaternion (qx, qy, qz, qw), qw >= 0, of a rotation matrix (scipy's ``Rotation``)."""
    return Rotation.from_matrix(np.asarray(r, dtype=np.float64)).as_quat(canonical=True)


def matrix_from_quaternion(q: object) -> np.ndarray:
    """Rotation matrix of a (qx, qy, qz, qw) quaternion (normalised first; scipy's ``Rotation``)."""
    return Rotation.from_quat(np.asarray(q, dtype=np.float64)).as_matrix()
