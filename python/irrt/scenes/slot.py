"""`slot`: a planar bar that must pass a narrow slot in a wall (SE(2)).

The slot is only slightly wider than the bar, so the bar must turn to pass
it lengthwise: a small narrow-passage problem that plans in well under a
second, used by the demo and the tests.
"""

from __future__ import annotations

import numpy as np

from irrt.geometry import box, merge
from irrt.problem import Problem

DESCRIPTION = "a 4x1 bar passes a 1.3-wide slot in a wall; must turn to fit"

_Z = (-0.5, 0.5)  # walls are slabs; the robot moves in the plane z = 0


def _walls() -> list:
    h = 10.0
    return [
        box((-h - 1, -h - 1, _Z[0]), (h + 1, -h, _Z[1])),  # bottom
        box((-h - 1, h, _Z[0]), (h + 1, h + 1, _Z[1])),  # top
        box((-h - 1, -h, _Z[0]), (-h, h, _Z[1])),  # left
        box((h, -h, _Z[0]), (h + 1, h, _Z[1])),  # right
        box((-0.5, -h, _Z[0]), (0.5, -0.65, _Z[1])),  # the wall below the slot
        box((-0.5, 0.65, _Z[0]), (0.5, h, _Z[1])),  # and above it
    ]


def build() -> Problem:
    robot = box((-2.0, -0.5, -0.25), (2.0, 0.5, 0.25))
    return Problem.from_arrays(
        space="se2",
        bounds_low=(-10.0, -10.0),
        bounds_high=(10.0, 10.0),
        robot=robot,
        environment=merge(_walls()),
        start=(-6.0, -5.0, np.pi / 2),
        goal=(6.0, 5.0, np.pi / 2),
        name="slot",
        source="builtin:slot",
    )
