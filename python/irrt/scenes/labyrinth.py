r"""`labyrinth`: the paper's 2D labyrinth with an arrow-shaped block (§VI-A, Figs. 4-6), SE(2).

A 40 x 40 maze. The arrow (3.0 long, 1.4 wide at the head, 0.8 along the
shaft) goes from the bottom-left corner to the top-right one::

    y 40 +-------------+--------------+------+--------------+
         |             |              |      |              |
         | R2 (dead    | R1 (dead     |      |  G (goal)    |
         |     end)    |     end)     |      |              |
    27.5 +--+====+-----+---+====+-----+  29  +--+D2+---+P2+-+
         |          H (hub)           D1 ==/     (solid) |  |
      22 +---------\ N1 \---+-+P1+-----------------------+  |
         |  (solid) \    \  |                             |  |
      14 +-------+ N1 +-----+  BR (back room)       18 ---+  |
         |  S (start)       |                                |
       0 +------------------+--------------------------------+
         0       14         20  24                        37  40

* **N1**, the early narrow passage: an S-bend (two arcs of radius 4.5)
  through S's ceiling, only 1.48 wide (the head is 1.4). Inside, the arrow
  cannot turn by 9 degrees off the bend's tangent; to enter it must point
  up and be centred to +-0.04. Random samples seldom line up with the
  entrance and straight RRT extensions cannot follow the bend; a planner
  tracking a user through it can.
* **R1, R2**, two big dead-end rooms opening off the hub H: a classic RRT
  grows into them (Voronoi bias) and wastes its time there. :data:`ROOMS`
  (also :func:`dead_end_rooms`) holds their interiors; the walls are built
  from it, and ``benchmarks/fig6_dead_ends.py`` counts the tree nodes in them.
* **D1 -> D2**, the deadlock: a corridor from the hub's end towards the goal
  room, as narrow as N1, with a right-angle bend the arrow cannot turn (a
  3.0 x 1.4 body in 1.48-wide arms; see ``tests/test_scene_labyrinth.py``,
  which shows the two arms are disconnected). ``deadlock_pocket=True`` cuts a
  turning pocket into the bend: the control case that makes it passable.
* **P1 -> BR -> P2**, the passage the planner can find: down from the hub
  into the back room (away from the goal, so a user does not look there),
  then up a 2.5-wide corridor along the right wall into the goal room.

User paths: ``success`` (S, N1, H, P1, BR, P2, G: collision-free) and
``deadlock`` (S, N1, H, D1, ending stuck at the bend). Motion checks use a
finer resolution than OMPL's default (0.25 % of the extent, 0.15 in
translation) so that no validated move can step through the bend's walls.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from irrt.scene.model import Scene
from irrt.scene.parts import Part, extrusion_part
from irrt.scenes.common import (
    ROBOT_Z,
    assimp_centre,
    band_with_corridor,
    densify_se2,
    frame,
    s_bend,
    wall,
)

DESCRIPTION = "arrow-shaped block through a 2D maze: hidden narrow passage, dead-end rooms, a deadlock (paper §VI-A)"

SIZE = 40.0
#: The arrow's outline (tail at -1.5, tip at +1.5). The head base sits at
#: x = 0.375 so the outline's vertex mean is the origin: the robot frame is
#: then OMPL.app's (the mean of assimp's vertex list), see scenes.common.
ARROW = [
    (-1.5, -0.4),
    (0.375, -0.4),
    (0.375, -0.7),
    (1.5, 0.0),
    (0.375, 0.7),
    (0.375, 0.4),
    (-1.5, 0.4),
]
HEAD_WIDTH = 1.4
CORRIDOR = 1.48  #: width of N1 and of the deadlock corridor (clearance 0.04 each side of the head)
PASSAGE = 2.5  #: width of P1 and P2
N1_X = 14.0  #: N1 leaves S here, going up
N1_RADIUS = 4.5  #: radius of N1's two bends
D_Y = 24.5  #: centre line of D1
D2_X = 34.25  #: centre line of D2
P1_X = 25.25  #: centre line of P1
P2_X = 38.25  #: centre line of P2
START = (3.0, 3.0, 0.0)
GOAL = (37.0, 37.0, 0.0)
RESOLUTION = 0.0025
POCKET = (
    4.2  #: side of the turning pocket of the control case (the arrow turns within a 3.1 circle)
)
HUB_CEILING = 27.0  #: the hub's ceiling runs from here up to the rooms' floor, ROOM_FLOOR
ROOM_FLOOR = 27.5
INNER_WALL = 0.5  #: thickness of the walls between R2, R1 and G


@dataclass(frozen=True)
class Room:
    """A room's interior [x0, x1] x [y0, y1] (the walls around it excluded), entered through a door in its
    floor from x = door[0] to door[1]."""

    x0: float
    y0: float
    x1: float
    y1: float
    door: tuple[float, float]

    def contains(self, states: np.ndarray) -> np.ndarray:
        """For each state (its first two coordinates: the reference point's x, y), whether it lies in the room."""
        xy = np.atleast_2d(np.asarray(states, dtype=np.float64))[:, :2]
        return (
            (xy[:, 0] >= self.x0)
            & (xy[:, 0] <= self.x1)
            & (xy[:, 1] >= self.y0)
            & (xy[:, 1] <= self.y1)
        )


#: The two dead-end rooms off the hub (15.5 x 12.5 and 14 x 12.5), with their 5-wide doors.
ROOMS = {
    "R1": Room(14.0 + INNER_WALL, ROOM_FLOOR, 30.0, SIZE, door=(20.0, 25.0)),
    "R2": Room(0.0, ROOM_FLOOR, 14.0, SIZE, door=(3.0, 8.0)),
}


def dead_end_rooms() -> dict[str, Room]:
    """R1 and R2 by name (a copy of :data:`ROOMS`)."""
    return dict(ROOMS)


def in_dead_end_rooms(states: np.ndarray) -> np.ndarray:
    """For each state, whether its reference point (x, y) lies in R1 or R2."""
    inside = np.zeros(len(np.atleast_2d(states)), dtype=bool)
    for room in ROOMS.values():
        inside |= room.contains(states)
    return inside


def arrow() -> list[Part]:
    """The block, centred on its assimp vertex mean (the origin, by the outline's choice)."""
    parts = [extrusion_part(ARROW, ROBOT_Z, name="arrow")]
    centre = assimp_centre(parts, planar=True)
    assert np.allclose(centre, 0.0, atol=1e-12), centre  # the outline was chosen for this
    return parts


def n1_centre_line() -> tuple[np.ndarray, np.ndarray]:
    """N1's centre line: up from S's ceiling at x = 14, an S-bend of radius 4.5, into the hub."""
    return s_bend(N1_X, 14.0, 22.0, N1_RADIUS, 0.5)


def walls(corridor: float = CORRIDOR, deadlock_pocket: bool = False) -> list[Part]:
    """The maze's walls (solid rectangles and two outlines around N1); see the module docstring."""
    h = corridor / 2.0
    q = PASSAGE / 2.0
    r1, r2 = ROOMS["R1"], ROOMS["R2"]
    points, tangents = n1_centre_line()
    out = frame(SIZE, SIZE)
    out += band_with_corridor(0.0, 20.5, 14.0, 22.0, points, tangents, corridor, name="S ceiling")
    out += [
        wall(20.0, 0.0, 20.5, 14.0, "S / BR wall"),
        # BR's ceiling with P1 (into the hub) and P2 (up to the goal room).
        wall(20.5, 18.0, P1_X - q, 22.0, "BR ceiling"),
        wall(P1_X + q, 18.0, P2_X - q, 22.0, "BR ceiling"),
        wall(P2_X + q, 18.0, SIZE, 29.0, "P2 wall"),
        # The hub's ceiling with the doors into the dead-end rooms, and the walls between the rooms.
        wall(r2.x0, HUB_CEILING, r2.door[0], ROOM_FLOOR, "H ceiling"),
        wall(r2.door[1], HUB_CEILING, r1.door[0], ROOM_FLOOR, "H ceiling"),
        wall(r1.door[1], HUB_CEILING, r1.x1, ROOM_FLOOR, "H ceiling"),
        wall(r2.x1, ROOM_FLOOR, r1.x0, SIZE, "R2 / R1 wall"),
        wall(r1.x1, ROOM_FLOOR, r1.x1 + INNER_WALL, SIZE, "R1 / G wall"),
    ]
    # The deadlock block: D1 east from the hub's end, bending north into D2;
    # the bend's inner corner is (D2_X - h, D_Y + h).
    out += [
        wall(30.0, 22.0, P2_X - q, D_Y - h, "D block"),  # below D1
        wall(D2_X + h, D_Y - h, P2_X - q, 29.0, "D block"),  # D1's end, right of D2
    ]
    if not deadlock_pocket:
        out.append(wall(30.0, D_Y + h, D2_X - h, 29.0, "D block"))  # above D1, left of D2
    else:
        # Control case: a POCKET x POCKET square at the bend, where the arrow can turn.
        x0, y0 = D2_X + h - POCKET, D_Y - h + POCKET
        out += [wall(30.0, D_Y + h, x0, 29.0, "D block"), wall(x0, y0, D2_X - h, 29.0, "D block")]
    return out


def _up(x: float, y: float) -> tuple[float, float, float]:
    return (x, y, math.pi / 2)


def through_n1() -> list[tuple[float, float, float]]:
    """START to the hub through N1, the arrow tangent to N1's centre line."""
    points, tangents = n1_centre_line()
    angles = np.arctan2(tangents[:, 1], tangents[:, 0])
    exit_x = float(points[-1, 0])
    return [START, (N1_X, 7.0, 0.0), _up(N1_X, 9.0)] + [
        (float(x), float(y), float(a)) for (x, y), a in zip(points, angles)
    ] + [_up(exit_x, 24.5), (exit_x + 3.0, 24.5, 0.0)]  # fmt: skip


def success_waypoints() -> list[tuple[float, float, float]]:
    """S -> N1 -> H -> P1 -> BR -> P2 -> G, along the corridors' centre lines."""
    return through_n1() + [
        (P1_X, 24.5, 0.0),
        (P1_X, 24.5, -math.pi / 2),  # turn above P1 (the hub is 5 high, the arrow's radius 1.55)
        (P1_X, 14.0, -math.pi / 2),  # down through P1 (22 .. 18) into BR
        (P1_X + 3.0, 12.0, 0.0),
        (P2_X, 12.0, 0.0),
        _up(P2_X, 13.0),  # turn in BR, below P2
        _up(P2_X, 32.0),  # up through P2 (18 .. 29) into the goal room
        (37.0, 35.0, 0.0),
        GOAL,
    ]


def deadlock_waypoints() -> list[tuple[float, float, float]]:
    """S -> N1 -> H -> D1, pushing into the bend where the arrow gets stuck."""
    head_end = D2_X + CORRIDOR / 2.0 - 1.5 - 0.08  # the tip 0.08 short of D1's end wall
    return through_n1() + [(28.0, D_Y, 0.0), (head_end, D_Y, 0.0)]


def scene(*, corridor: float = CORRIDOR, deadlock_pocket: bool = False) -> Scene:
    """The labyrinth; ``corridor`` and ``deadlock_pocket`` vary the design for tests."""
    # Dense user paths: each move is one validation step for irrt (0.145), so validating
    # a path checks its states; OMPL's finer rotation step (0.008 rad) is checked in the tests.
    step, angle_step = 0.05, 0.02
    return Scene(
        name="labyrinth",
        space="se2",
        bounds_low=(0.0, 0.0),
        bounds_high=(SIZE, SIZE),
        start=np.array(START),
        goal=np.array(GOAL),
        robot=arrow(),
        obstacles=walls(corridor, deadlock_pocket),
        user_paths={
            "success": densify_se2(success_waypoints(), step, angle_step),
            "deadlock": densify_se2(deadlock_waypoints(), step, angle_step),
        },
        description=DESCRIPTION,
        resolution=RESOLUTION,
        source="builtin:labyrinth",
    )
