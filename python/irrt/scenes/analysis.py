"""`analysis`: the environment of the paper's §VII experiments (Fig. 8), SE(2).

A 20 x 20 plane: a free region (x < 12), a 3-thick wall with one narrow
passage (0.7 wide, 3 long) and the goal just behind it. The robot is a
1.2 x 0.5 block: 0.1 of clearance on each side in the passage, where it
can turn by at most ~10 degrees. The simulated user path ``user`` (also
shipped as ``success``) crosses the free region in a smooth curve, lines up
with the passage, goes through it and ends on the goal.

The scale is chosen for the §VII sampling widths: with the robot about one
unit long, sigma = 0.1 keeps samples within the robot's own footprint of the
user (tight tracking), 0.5 and 1.0 cover the passage's surroundings, and
sigma = 5.0 spreads them over most of the 20 x 20 plane and all angles
(almost uniform). OMPL's default resolution (1 %) and weights apply.
"""

from __future__ import annotations

import math

import numpy as np

from irrt.scene.model import Scene
from irrt.scene.parts import box_part
from irrt.scenes.common import ROBOT_Z, densify_se2, frame, wall

DESCRIPTION = "free region then a narrow passage, with the simulated user path of the §VII experiments (Fig. 8)"

SIZE = 20.0
BLOCK = (1.2, 0.5)
WALL_X = (12.0, 15.0)
PASSAGE_Y = 10.0  #: centre line of the passage
PASSAGE = 0.7
START = (2.0, 3.0, 0.0)
GOAL = (17.5, 13.0, math.pi / 2)


def user_waypoints() -> list[tuple[float, float, float]]:
    """A smooth approach across the free region, the passage on its centre line, then the goal."""
    ts = np.linspace(0.0, 1.0, 17)
    # x = 2 + 8 t, y = 3 + 7 sin(pi t / 2), heading along the curve (turning on the spot at the start).
    arc = [(2.0 + 8.0 * t, 3.0 + 7.0 * math.sin(0.5 * math.pi * t), math.atan2(3.5 * math.pi * math.cos(0.5 * math.pi * t), 8.0))
           for t in ts]  # fmt: skip
    return [START] + arc + [(11.0, PASSAGE_Y, 0.0), (16.0, PASSAGE_Y, 0.0), (17.5, 11.0, math.pi / 2), GOAL]


def scene() -> Scene:
    h = PASSAGE / 2.0
    user = densify_se2(user_waypoints(), 0.05, 0.02)
    return Scene(
        name="analysis",
        space="se2",
        bounds_low=(0.0, 0.0),
        bounds_high=(SIZE, SIZE),
        start=np.array(START),
        goal=np.array(GOAL),
        robot=[box_part((-BLOCK[0] / 2, -BLOCK[1] / 2, ROBOT_Z[0]), (BLOCK[0] / 2, BLOCK[1] / 2, ROBOT_Z[1]), "block")],
        obstacles=frame(SIZE, SIZE)
        + [wall(WALL_X[0], 0.0, WALL_X[1], PASSAGE_Y - h, "wall"), wall(WALL_X[0], PASSAGE_Y + h, WALL_X[1], SIZE, "wall")],
        user_paths={"user": user, "success": user.copy()},
        description=DESCRIPTION,
        source="builtin:analysis",
    )
