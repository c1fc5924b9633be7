"""`peg-slide`: slide a double-T part along a T-slot with 0.5 % clearance (SE(3)).

The sliding task of issue 14's insertion scene (see :mod:`irrt.scenes.peg`
for why it is a scene of its own). Millimetres. A rail (120 long in x,
60 wide, top face at z = 0) has a T-slot through its length: a 10.12-wide
opening in the top, a 24.12 x 8 undercut below it. The part is a double T
20 long: a foot (24 x 8 section) that runs in the undercut, a neck (10
wide) through the opening and a head (like the foot) that rides on the rail's
top face. Every gap, each side of the foot and of the neck, under the foot,
over the foot (under the lips) and under the head, is 0.06: 0.5 % of the
part's half-width (12). The part can only enter by a slot's end; in the slot
it can yaw or pitch by 0.006 rad at most, roll by 0.004.

The user path ``slide``: from the start (turned a quarter about z, off the
rail's end) approach the slot's entry at its height, align (turn square to
the slot) and slide along it to the goal, 30 from the rail's middle. The
head slides along the rail's top face at 0.06 and the foot along the
undercut: contact-band motion all the way. The part is symmetric about its
centre, so its vertex mean (OMPL.app's robot frame) is its origin.

Resolution as :mod:`irrt.scenes.peg`: 0.025 % of the extent, 0.048 here,
below the gaps.
"""

from __future__ import annotations

import numpy as np

from irrt.scene.model import Scene
from irrt.scene.parts import Part
from irrt.scenes.peg import box, state, task_scene

DESCRIPTION = (
    "a double-T part slid along a T-slot with 0.5 % clearance: approach, align, slide (issue 14)"
)

HALF_WIDTH = 12.0  #: the part's half-width (foot and head, y)
GAP = 0.005 * HALF_WIDTH  #: every clearance of the part in the slot
NECK_HALF = 5.0
HALF_LENGTH = 10.0  #: the part's half-length along the slot (x)
FOOT = (7.0, 15.0)  #: |z| range of the foot (below the centre) and the head (above)
RAIL = ((-60.0, -30.0, -30.0), (60.0, 30.0, 0.0))
SLIDE_Z = GAP - FOOT[0]  #: the part's centre height in the slot: its head GAP above the top face
BOUNDS = ((-100.0, -40.0, -30.0), (60.0, 40.0, 40.0))


def robot() -> list[Part]:
    """The double T: foot, neck and head, centred on the origin."""
    h, w, n = HALF_LENGTH, HALF_WIDTH, NECK_HALF
    return [
        box((-h, -w, -FOOT[1]), (h, w, -FOOT[0]), "foot"),
        box((-h, -n, -FOOT[0]), (h, n, FOOT[0]), "neck"),
        box((-h, -w, FOOT[0]), (h, w, FOOT[1]), "head"),
    ]


def environment() -> list[Part]:
    """The rail with its T-slot along x (see the module docstring)."""
    (x0, y0, z0), (x1, y1, z1) = RAIL
    lip = SLIDE_Z - FOOT[0] + GAP  #: the lips' underside, GAP above the foot
    floor = SLIDE_Z - FOOT[1] - GAP  #: the undercut's floor, GAP below the foot
    wide, narrow = HALF_WIDTH + GAP, NECK_HALF + GAP
    return [
        box((x0, y0, z0), (x1, y1, floor), "rail"),
        box((x0, y0, floor), (x1, -wide, z1), "rail"),
        box((x0, wide, floor), (x1, y1, z1), "rail"),
        box((x0, -wide, lip), (x1, -narrow, z1), "slot lip"),
        box((x0, narrow, lip), (x1, wide, z1), "slot lip"),
    ]


def waypoints() -> np.ndarray:
    """Start (a quarter turn about z, off the rail's end), approach, align, slide (the goal)."""
    return np.array([
        state(-85.0, 0.0, 20.0, (0.0, 0.0, 1.0), 90.0),  # start: above and before the rail's end
        state(-80.0, 0.0, SLIDE_Z, (0.0, 0.0, 1.0), 90.0),  # approach: at the slot's height
        state(-80.0, 0.0, SLIDE_Z),  # align: square to the slot
        state(30.0, 0.0, SLIDE_Z),  # slide: in by the end, along the slot
    ])  # fmt: skip


def scene() -> Scene:
    return task_scene(
        "peg-slide", DESCRIPTION, BOUNDS, robot(), environment(), "slide", waypoints()
    )
