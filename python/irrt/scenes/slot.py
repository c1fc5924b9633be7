"""`slot`: a planar bar that must pass a narrow slot in a wall (SE(2)).

The slot is only slightly wider than the bar, so the bar must turn to pass
it lengthwise: a small narrow-passage problem that plans in well under a
second, used by the demo and the tests.
"""

from __future__ import annotations

import numpy as np

from irrt.scene.model import Scene
from irrt.scene.parts import Part, box_part

DESCRIPTION = "a 4x1 bar passes a 1.3-wide slot in a wall; must turn to fit"

_Z = (-0.5, 0.5)  # walls are slabs; the robot moves in the plane z = 0


def _walls() -> list[Part]:
    h = 10.0
    boxes = [
        ((-h - 1, -h - 1), (h + 1, -h)),  # bottom
        ((-h - 1, h), (h + 1, h + 1)),  # top
        ((-h - 1, -h), (-h, h)),  # left
        ((h, -h), (h + 1, h)),  # right
        ((-0.5, -h), (0.5, -0.65)),  # the wall below the slot
        ((-0.5, 0.65), (0.5, h)),  # and above it
    ]
    return [box_part((x0, y0, _Z[0]), (x1, y1, _Z[1])) for (x0, y0), (x1, y1) in boxes]


def scene() -> Scene:
    return Scene(
        name="slot",
        space="se2",
        bounds_low=(-10.0, -10.0),
        bounds_high=(10.0, 10.0),
        start=np.array([-6.0, -5.0, np.pi / 2]),
        goal=np.array([6.0, 5.0, np.pi / 2]),
        robot=[box_part((-2.0, -0.5, -0.25), (2.0, 0.5, 0.25), name="bar")],
        obstacles=_walls(),
        description=DESCRIPTION,
        source="builtin:slot",
    )
