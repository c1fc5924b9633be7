"""Triangle-mesh building blocks irrt's scenes are made of (no downloaded meshes).

Meshes are (vertices (n, 3) float64, triangles (m, 3) int64) pairs:
:func:`box`, :func:`extrude` (a 2D polygon, triangulated by ear clipping),
:func:`cylinder`, :func:`elliptic_cylinder`, plus :func:`merge` and
:func:`transformed` to place and combine them.
"""

from irrt.geometry.polygon import as_polygon, signed_area, triangulate
from irrt.geometry.primitives import TriangleMesh, box, merge, transformed
from irrt.geometry.solids import (cylinder, ellipse, elliptic_cylinder, extrude, matrix_from_quaternion,
                                  quaternion_from_matrix, rotation_about)  # fmt: skip

__all__ = [
    "TriangleMesh",
    "as_polygon",
    "box",
    "cylinder",
    "ellipse",
    "elliptic_cylinder",
    "extrude",
    "matrix_from_quaternion",
    "merge",
    "quaternion_from_matrix",
    "rotation_about",
    "signed_area",
    "transformed",
    "triangulate",
]
