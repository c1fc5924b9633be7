"""`analysis`: the environment of the paper's §VII experiments (Fig. 8), SE(2).

A 20 x 20 plane: a free region, then a walled channel to a closed goal room.
The robot is a 1.2 x 0.5 block (half-diagonal 0.65)::

    y 17.5                 +-----+
                           |room |   goal (16, 16, 90 deg), inside 3 x 3
    14.5                   +-+ +-+
      11           C2========C3      chambers: discs of radius 0.68
                   ||                corridors: 0.56 wide
                   ||                walls: 0.6 thick
       3   mouth===C1                start (2, 6, 0) in the free region
           9       11        16   x

* Corridors leave 0.03 each side of the block; it cannot turn in them by
  0.06 rad. Chambers C1 (11, 3), C2 (11, 11), C3 (16, 11) are 0.03 wider
  than the half-diagonal, entered along one axis and left along the other:
  the block turns by 90 degrees in place, its centre mid-turn within ~0.04
  of the chamber's centre in most directions (tests/test_scene_analysis.py).
* The free region is on the walls' other side.

Why automatic planning fails: while the block turns, its centre must stay
in about 0.01 of area around a chamber's centre, so a chamber's turn is
~6e-6 of the C-space (one uniform sample in ~170k); samples near the
channel are nearer the tree outside the walls than the tree inside, which
is then rarely extended; and a corridor is followed only by extensions
aimed down its axis to within 0.03 and 0.05 rad. RRT, RRT-Connect and
I-RRT without a user (whose extensions keep their free part, so it creeps)
solve 0 of 10 seeds in 30 s (1.2M-1.9M iterations each, 2-core machine);
in 1.6M iterations the no-user I-RRT gets through C1 and a quarter to
three fifths of the way up the corridor to C2 (seeds 1, 2).
Earlier designs, for the record: a solid fill around the channel gave the
inner tree all of the fill's samples (no-user I-RRT through in 5-17 s);
walls 1 thick and corridors 4.1 and 2.6 long, 4/10 within 30 s on a
lightly loaded machine (1.3M-1.6M iterations); walls 0.3 thick were
harder still, but for a tree guided at sigma = 0.5 too.

Guided, by a simulated user walking ``user`` (also ``success``: the
corridors' axes, a turn in place on each chamber's centre, 30.1 long), over
seeds 1-10: MAG with sigma = 0.1 and a user taking 20000 iterations solves
10/10, median 16.6k iterations (0.45 s); the default I-RRT with a user
taking 2000 iterations 10/10, 1.7k (0.02 s), and 20000 iterations 10/10,
16.6k (0.27 s). The tree keeps up with the user: the goal bias connects it
once the user is in the room's doorway, 83 % of the way.

Scaled for the §VII widths: sigma = 0.1 keeps samples within the block's
size of the user (4 % land where it can turn), 0.5 follows a user taking
60k iterations (2/3 seeds) but not one taking 12k, 1.0 and 5.0 (almost
uniform) spread them too wide to get through. OMPL's default resolution
(1 %) and weights apply.
"""

from __future__ import annotations

import math

import numpy as np

from irrt.scene.model import Scene
from irrt.scene.parts import Part, box_part, extrusion_part
from irrt.scenes.common import ROBOT_Z, WALL_Z, densify_se2, frame

DESCRIPTION = (
    "free region, then a channel with three tight turning chambers; the §VII user path (Fig. 8)"
)

SIZE = 20.0
BLOCK = (1.2, 0.5)
HALF_DIAGONAL = 0.5 * math.hypot(*BLOCK)  #: 0.65: the radius the block sweeps turning in place
ENTRY_X, ENTRY_Y = 9.0, 3.0  #: the channel's mouth and the entry corridor's centre line
#: Chamber centres, in order: reached along x, left along y, reached along y, left along x, ...
CHAMBERS = ((11.0, 3.0), (11.0, 11.0), (16.0, 11.0))
ROOM_Y = 14.5  #: floor of the goal room
ROOM = (3.0, 3.0)  #: the goal room's inner size
WALL = 0.6  #: thickness of the channel's and room's wall
CORRIDOR_CLEARANCE = 0.03  #: each side of the block in a corridor
CHAMBER_CLEARANCE = 0.03  #: free disc radius minus the half-diagonal
START = (2.0, 6.0, 0.0)
ARC_STEP = 2.0 * math.pi / 128  #: the chambers' polygon edges span at most this angle


def _arc(
    c: np.ndarray, r: float, a0: float, a1: float, clockwise: bool
) -> list[tuple[float, float]]:
    """Points from angle a0 to a1 (both included) on the circle of radius ``r``, at most ARC_STEP apart."""
    span = (a0 - a1) % (2 * math.pi) if clockwise else (a1 - a0) % (2 * math.pi)
    n = max(1, math.ceil(span / ARC_STEP))
    s = -1.0 if clockwise else 1.0
    return [(float(c[0] + r * math.cos(a0 + s * span * i / n)), float(c[1] + r * math.sin(a0 + s * span * i / n)))
            for i in range(n + 1)]  # fmt: skip


def _chunks(
    chambers: np.ndarray, h: float, rv: float, grow: float
) -> list[list[tuple[float, float]]]:
    """The channel's and room's outline grown by ``grow``, as runs of points: per side, straight, arc, straight,
    ..., then the room. Inner and outer outlines have the same runs, so the wall's pieces pair them up."""
    h, rv = h + grow, rv + grow
    d = math.asin(
        h / rv
    )  # a corridor's edge (offset h from its axis) meets the circle d off the axis
    arcs: tuple[list, list] = (
        [],
        [],
    )  # per chamber, the arc on the left and on the right of the way in
    for i, c in enumerate(chambers):
        # Even chambers are reached along x and left upwards, odd ones reached upwards and left along x.
        turn_left = i % 2 == 0
        phi_in, phi_out = (math.pi, math.pi / 2) if turn_left else (1.5 * math.pi, 0.0)
        left = _arc(c, rv, phi_in - d, phi_out + d, clockwise=True)
        right = _arc(c, rv, phi_in + d, phi_out - d, clockwise=False)
        if (
            d >= math.pi / 4
        ):  # grown this far, the inner side's corridor edges cross before the circle
            if turn_left:
                left = [(float(c[0] - h), float(c[1] + h))]
            else:
                right = [(float(c[0] + h), float(c[1] - h))]
        arcs[0].append(left)
        arcs[1].append(right)
    x = float(chambers[-1][0])
    (x0, y0), (x1, y1) = room(chambers)
    x0, y0, x1, y1 = x0 - grow, y0 - grow, x1 + grow, y1 + grow
    out: list[list[tuple[float, float]]] = []
    for side, sign in zip(arcs, (1.0, -1.0)):
        mouth, floor = (ENTRY_X, ENTRY_Y + sign * h), (x - sign * h, y0)
        ends = [mouth] + [q for arc in side for q in (arc[0], arc[-1])] + [floor]
        for k, arc in enumerate(side):
            out += [
                [ends[2 * k], ends[2 * k + 1]],
                arc,
            ]  # the corridor up to the chamber, then its arc
        out.append([ends[-2], ends[-1]])
    return out + [[(x - h, y0), (x0, y0), (x0, y1), (x1, y1), (x1, y0), (x + h, y0)]]


def _split(inner: list, outer: list, most: int = 8) -> list[tuple[list, list]]:
    """Both runs cut into the same number of pieces of at most ``most`` inner edges (cheap to triangulate)."""
    m = 1 if len(outer) == 1 else max(1, math.ceil((len(inner) - 1) / most))

    def part(run: list, k: int) -> list:
        return run[round(k * (len(run) - 1) / m) : round((k + 1) * (len(run) - 1) / m) + 1]

    return [(part(inner, k), part(outer, k)) for k in range(m)]


def walls(corridor_clearance: float = CORRIDOR_CLEARANCE, chamber_clearance: float = CHAMBER_CLEARANCE,
          chambers: tuple[tuple[float, float], ...] = CHAMBERS, thickness: float = WALL) -> list[Part]:  # fmt: skip
    """The frame and a wall ``thickness`` thick around the channel and the room, open at the entry, in pieces."""
    if len(chambers) % 2 == 0:
        raise ValueError(
            "the channel leaves its last chamber upwards, into the room: needs an odd number of chambers"
        )
    c = np.asarray(chambers, dtype=np.float64)
    h = 0.5 * BLOCK[1] + corridor_clearance
    # Inner vertices at rv, so that every chord stays at least the free radius from the centre.
    rv = (HALF_DIAGONAL + chamber_clearance) / math.cos(0.5 * ARC_STEP)
    pieces = [
        p
        for i, o in zip(_chunks(c, h, rv, 0.0), _chunks(c, h, rv, thickness))
        for p in _split(i, o)
    ]
    return frame(SIZE, SIZE) + [
        extrusion_part(i + o[::-1], WALL_Z, name="channel wall") for i, o in pieces
    ]


def room(
    chambers: tuple[tuple[float, float], ...] | np.ndarray = CHAMBERS,
) -> tuple[tuple[float, float], tuple[float, float]]:
    """The goal room (lower-left, upper-right corners), centred above the last chamber."""
    x = float(chambers[-1][0])
    return (x - 0.5 * ROOM[0], ROOM_Y), (x + 0.5 * ROOM[0], ROOM_Y + ROOM[1])


def goal(chambers: tuple[tuple[float, float], ...] = CHAMBERS) -> tuple[float, float, float]:
    """The room's centre, pointing up (the way the channel enters it)."""
    return (chambers[-1][0], ROOM_Y + 0.5 * ROOM[1], math.pi / 2)


def user_waypoints(
    chambers: tuple[tuple[float, float], ...] = CHAMBERS,
) -> list[tuple[float, float, float]]:
    """Across the free region to the entry, then each corridor's centre line, turning on each chamber's centre."""
    out = [START, (ENTRY_X - 1.0, ENTRY_Y, 0.0)]
    for i, (x, y) in enumerate(chambers):
        a0, a1 = (0.0, math.pi / 2) if i % 2 == 0 else (math.pi / 2, 0.0)
        out += [(x, y, a0), (x, y, a1)]
    return out + [goal(chambers)]


def scene(*, corridor_clearance: float = CORRIDOR_CLEARANCE, chamber_clearance: float = CHAMBER_CLEARANCE,
          chambers: tuple[tuple[float, float], ...] = CHAMBERS, thickness: float = WALL) -> Scene:  # fmt: skip
    """The scene; the keywords vary the design for tests (the user path follows ``chambers``)."""
    # Dense on purpose: each move is below irrt's validation step, so validating the path checks its states.
    user = densify_se2(user_waypoints(chambers), 0.05, 0.02)
    return Scene(
        name="analysis",
        space="se2",
        bounds_low=(0.0, 0.0),
        bounds_high=(SIZE, SIZE),
        start=np.array(START),
        goal=np.array(goal(chambers)),
        robot=[
            box_part(
                (-BLOCK[0] / 2, -BLOCK[1] / 2, ROBOT_Z[0]),
                (BLOCK[0] / 2, BLOCK[1] / 2, ROBOT_Z[1]),
                "block",
            )
        ],
        obstacles=walls(corridor_clearance, chamber_clearance, chambers, thickness),
        user_paths={"user": user, "success": user.copy()},
        description=DESCRIPTION,
        source="builtin:analysis",
    )
