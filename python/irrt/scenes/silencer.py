"""`silencer`: take an exhaust silencer out of a car's underbody by the top (paper §VI-B, Fig. 7), SE(3).

Dimensions in metres, in the body frame (x towards the rear, y across, z up).
The robot is a transverse rear silencer: an oval body 0.50 long (y) with a
0.32 x 0.18 section, an inlet pipe (diameter 50 mm) leaving its front face,
a tailpipe leaving its rear face and two hanger pins on its end plates. Its
smallest dimension is the body's height, 0.18.

Around it: the rear axle beam in front, the heat shield above it, the rear
cross member behind it, the spare-wheel well (a sheet-metal tub with its
wheel) further back, the floor panels beside the well, the two side rails
and the two rubber hangers. The only way up is the slot between the cross
member and the well's front wall: 0.19 wide (x) and 0.25 deep (z). The
silencer's section is 0.32 across, so it must first drop below the cross
member, move back under the slot, pitch by 90 degrees (pipes vertical, the
0.18 side across the slot: 5 mm of clearance each side, 2.8 % of 0.18) and
rise through it while keeping its yaw within about a degree. The goal is
the silencer lifted out above the well, laid flat again.

The user path ``success`` does exactly that and is collision-free. Motion
checks use 0.25 % of the space's extent (9 mm, 9 mrad) instead of OMPL's
1 % (37 mm): the parts are sheet metal a few millimetres thick.
"""

from __future__ import annotations

import numpy as np

from irrt.geometry import quaternion_from_matrix, rotation_about
from irrt.scene.export import shift_states
from irrt.scene.model import Scene
from irrt.scene.parts import Part, box_part, cylinder_part
from irrt.scenes.common import assimp_centre, densify_se3

DESCRIPTION = "an exhaust silencer out of a car underbody by the top: a 90-degree pitch and a 5 mm gap (paper §VI-B)"

BODY_RADII = (0.16, 0.09)  #: semi-axes of the oval section, along x and z
BODY_LENGTH = 0.50
PIPE_RADIUS = 0.025
SLOT = (0.32, 0.51)  #: x range of the slot between the cross member and the well's front wall
SLOT_Y = 0.344  #: the slot (and the well) span |y| < SLOT_Y
SLOT_DEPTH = (0.05, 0.30)  #: z range where both walls of the slot exist
RESOLUTION = 0.0025
BOUNDS = ((-0.5, -0.45, -0.45), (0.9, 0.45, 0.95))
LOW_Z = -0.32  #: height of the silencer's centre while it turns under the slot


def _along_x(**pose: object) -> dict[str, object]:
    return {"axis": [0.0, 1.0, 0.0], "angle_deg": 90.0, **pose}  # a cylinder's z axis turned onto x


def _along_y(**pose: object) -> dict[str, object]:
    return {
        "axis": [1.0, 0.0, 0.0],
        "angle_deg": -90.0,
        **pose,
    }  # a cylinder's z axis turned onto y


def design_robot() -> list[Part]:
    """The silencer in its design frame (origin at the body's centre)."""
    return [
        cylinder_part(BODY_RADII, BODY_LENGTH, name="oval body", segments=48, **_along_y()),
        # Inlet: leaves the front face (x = -0.16) at y = -0.15 and runs 0.22 forward.
        cylinder_part(
            PIPE_RADIUS,
            0.30,
            name="inlet pipe",
            segments=24,
            **_along_x(position=[-0.23, -0.15, 0.0]),
        ),
        # Tailpipe: leaves the rear face at y = +0.15 and runs 0.14 back.
        cylinder_part(
            PIPE_RADIUS, 0.24, name="tailpipe", segments=24, **_along_x(position=[0.18, 0.15, 0.0])
        ),
        # Hanger pins on the end plates (the rubber hangers hold them when mounted).
        cylinder_part(
            0.006, 0.06, name="hanger pin", segments=12, **_along_y(position=[0.0, -0.26, 0.0])
        ),
        cylinder_part(
            0.006, 0.06, name="hanger pin", segments=12, **_along_y(position=[0.0, 0.26, 0.0])
        ),
    ]


def centre() -> np.ndarray:
    """The design-frame point that is the robot's origin: OMPL.app's centre (assimp's vertex mean)."""
    return assimp_centre(design_robot(), planar=False)


def robot() -> list[Part]:
    """The silencer with its origin at its assimp vertex mean (OMPL.app's robot frame)."""
    c = centre()
    parts = []
    for p in design_robot():
        table = p.to_table()
        table["position"] = list(np.asarray(p.position) - c)
        parts.append(Part.make(table))
    return parts


def environment() -> list[Part]:
    """The underbody around the silencer (see the module docstring)."""
    x0, x1 = SLOT
    return [
        box_part((-0.56, -0.70, -0.08), (-0.46, 0.70, 0.02), "rear axle beam"),
        box_part((-0.75, -0.56, 0.125), (0.20, 0.56, 0.128), "heat shield"),
        box_part((0.20, -0.60, SLOT_DEPTH[0]), (x0, 0.60, 0.30), "rear cross member"),
        # The spare-wheel well: a 4 mm sheet-metal tub hanging from the floor, with its wheel.
        box_part((x1, -SLOT_Y, 0.016), (x1 + 0.004, SLOT_Y, 0.30), "spare-wheel well"),
        box_part((1.196, -SLOT_Y, 0.016), (1.20, SLOT_Y, 0.30), "spare-wheel well"),
        box_part((x1, -SLOT_Y, 0.016), (1.20, -SLOT_Y + 0.004, 0.30), "spare-wheel well"),
        box_part((x1, SLOT_Y - 0.004, 0.016), (1.20, SLOT_Y, 0.30), "spare-wheel well"),
        box_part((x1, -SLOT_Y, 0.016), (1.20, SLOT_Y, 0.020), "spare-wheel well"),
        cylinder_part(0.30, 0.16, name="spare wheel", segments=48, position=[0.855, 0.0, 0.10]),
        box_part((0.20, SLOT_Y - 0.004, 0.300), (1.30, 0.56, 0.303), "floor panel"),
        box_part((0.20, -0.56, 0.300), (1.30, -SLOT_Y + 0.004, 0.303), "floor panel"),
        box_part((-0.90, 0.55, 0.10), (1.30, 0.67, 0.30), "side rail"),
        box_part((-0.90, -0.67, 0.10), (1.30, -0.55, 0.30), "side rail"),
        cylinder_part(
            0.008, 0.155, name="rubber hanger", segments=12, position=[0.0, 0.33, 0.0475]
        ),
        cylinder_part(
            0.008, 0.155, name="rubber hanger", segments=12, position=[0.0, -0.33, 0.0475]
        ),
    ]


def _state(x: float, y: float, z: float, pitch_deg: float = 0.0) -> np.ndarray:
    q = quaternion_from_matrix(rotation_about((0.0, 1.0, 0.0), np.radians(pitch_deg)))
    return np.array([x, y, z, *q])


def design_waypoints() -> np.ndarray:
    """The way out, in the design frame: drop, back under the slot, pitch -90, up, lay flat."""
    xs = 0.5 * (SLOT[0] + SLOT[1])
    return np.array([
        _state(0.0, 0.0, 0.0),  # mounted: pins beside the hangers, body under the heat shield
        _state(0.0, 0.0, -0.10),  # drop below the hangers and the cross member
        _state(xs, 0.0, LOW_Z),  # back (and down) under the slot
        _state(xs, 0.0, LOW_Z, -90.0),  # pitch: tailpipe up, inlet down, the 0.18 side across the slot
        _state(xs, 0.0, 0.80, -90.0),  # up through the slot (0.19 wide, 0.25 deep)
        _state(xs, 0.0, 0.80),  # lay it flat above the well
    ])  # fmt: skip


def scene() -> Scene:
    c = centre()
    waypoints = shift_states(
        design_waypoints(), c, "se3"
    )  # the same placements, in the robot frame
    success = densify_se3(waypoints, 0.004, 0.004)
    return Scene(
        name="silencer",
        space="se3",
        bounds_low=BOUNDS[0],
        bounds_high=BOUNDS[1],
        start=waypoints[0],
        goal=waypoints[-1],
        robot=robot(),
        obstacles=environment(),
        user_paths={"success": success},
        description=DESCRIPTION,
        resolution=RESOLUTION,
        source="builtin:silencer",
    )


def pitch_deg(state: np.ndarray) -> float:
    """The rotation angle of a state about y, in degrees (states of this scene only turn about y)."""
    _qx, qy, _qz, qw = state[3:7]
    return float(np.degrees(2.0 * np.arctan2(qy, qw)))
