"""`keyhole`: an L-shaped key through a square hole in a plate (SE(3)).

Generated for tests of the collision checker against FCL and for SE(3)
planning: the hole is wider than the key's stem but narrower than its
foot, so the key must turn (or tilt) to pass it. The plate contains
a few zero-area triangles on purpose: CAD exports have them and they must
not change a collision verdict.
"""

from __future__ import annotations

import numpy as np

from irrt.geometry import box, merge
from irrt.scene.model import Scene
from irrt.scene.parts import triangles_part

DESCRIPTION = "an L-shaped key through a square hole in a plate; needs a turn"

HOLE = 1.2  # half-width of the square hole


def plate() -> tuple[np.ndarray, np.ndarray]:
    s, t = 6.0, 0.4  # half-size of the plate, half-thickness
    parts = [
        box((-s, -s, -t), (-HOLE, s, t)),
        box((HOLE, -s, -t), (s, s, t)),
        box((-HOLE, -s, -t), (HOLE, -HOLE, t)),
        box((-HOLE, HOLE, -t), (HOLE, s, t)),
    ]
    v, tris = merge(parts)
    # Zero-area triangles on the plate's top face: collinear and repeated corners.
    extra_v = np.array([[-3.0, 3.0, t], [-2.0, 3.0, t], [-1.5, 3.0, t], [2.5, -2.5, t]])
    base = len(v)
    extra_t = np.array(
        [[base, base + 1, base + 2], [base + 3, base + 3, base + 3], [base, base + 2, base + 1]]
    )
    return np.vstack([v, extra_v]), np.vstack([tris, extra_t])


def key() -> tuple[np.ndarray, np.ndarray]:
    stem = box((-0.4, -0.4, -2.0), (0.4, 0.4, 2.0))
    foot = box((-0.4, -0.4, -2.0), (2.05, 0.4, -1.2))
    return merge([stem, foot])


def scene() -> Scene:
    return Scene(
        name="keyhole",
        space="se3",
        bounds_low=(-8.0, -8.0, -8.0),
        bounds_high=(8.0, 8.0, 8.0),
        start=np.array([0.0, 0.0, -5.0, 0.0, 0.0, 0.0, 1.0]),
        goal=np.array([0.0, 0.0, 5.0, 0.0, 0.0, 0.0, 1.0]),
        robot=[triangles_part(*key(), name="key")],
        obstacles=[triangles_part(*plate(), name="plate")],
        description=DESCRIPTION,
        source="builtin:keyhole",
    )
