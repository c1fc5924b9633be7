"""`peg`: insert a cylindrical peg into a blind hole with 0.5 % radial clearance (SE(3)).

Issue 14's insertion task (the assembly operations I-RRT-C targets: Blin et
al., IROS 2016). Units are millimetres. The peg is a cylinder of radius 10
and length 50; the block (80 x 80 x 40, top face at z = 0) has a blind hole
of radius 10.05 and depth 30 at its centre: a radial clearance of 0.05,
0.5 % of the peg's radius. Both circles are 64-gons of the same phase
(trimesh's), so the meshes' clearance with the peg centred and upright is
``0.05 cos(pi/64)`` = 0.04994 (measured with ``Problem.distance`` in
tests/test_scene_peg.py), and stays above 0.037 at any spin of the peg
about its axis. At the goal the peg may tilt by 0.002 rad about its centre.

The goal is the peg upright with 25 of its 50 mm in the hole (5 mm above
the bottom). The user path ``insert``: from the start (the peg lying on its
side, off the block) approach above the hole, align (turn upright 40 mm
above the face), insert (straight down the axis). Stored as its waypoints:
every move is a pure translation or a pure rotation in free space or along
the hole's axis, checked at the scene's resolution.

Resolution: 0.025 % of the space's extent (0.05 mm, the clearance) instead
of OMPL's 1 % (2 mm). A motion that pulls the peg out of the hole sideways
crosses the rim within about a millimetre of travel; at 1 % such a motion
can validate although it cuts through the hole's wall (the test shows one),
at the clearance it cannot.

The sliding task is a second scene, :mod:`irrt.scenes.peg_slide`
(``peg-slide``): a scene has one start and one goal (a problem, a saved
session, an exported OMPL.app ``.cfg`` all carry one pair), so two tasks
are two scenes sharing this module's helpers.

Meshes are trimesh primitives (``trimesh.creation``): the block is four
boxes around a square opening, filled by a thick tube whose bore is the
hole, and a floor under it. Overlapping solids are fine for a triangle
collision test: the peg only ever meets the block's outer faces and the
bore.
"""

from __future__ import annotations

import numpy as np
import trimesh

from irrt.geometry import quaternion_from_matrix, rotation_about
from irrt.scene.model import Scene
from irrt.scene.parts import Part, triangles_part

DESCRIPTION = (
    "a peg into a blind hole with 0.5 % radial clearance: approach, align, insert (issue 14)"
)

PEG_RADIUS = 10.0
PEG_LENGTH = 50.0
CLEARANCE_RATIO = 0.005  #: radial clearance as a fraction of the peg's radius
HOLE_RADIUS = PEG_RADIUS * (1.0 + CLEARANCE_RATIO)
HOLE_DEPTH = 30.0
BLOCK_HALF = 40.0  #: half-width of the block (x and y)
BLOCK_DEPTH = 40.0  #: the block spans z in [-BLOCK_DEPTH, 0]
SEGMENTS = 64
INSERTED = 25.0  #: how deep the peg's end goes at the goal
BOUNDS = ((-60.0, -60.0, -10.0), (60.0, 60.0, 80.0))
RESOLUTION = 0.00025


def mesh_part(mesh: trimesh.Trimesh, name: str) -> Part:
    """A trimesh mesh as an inline ``triangles`` part (written into saved scene files as is)."""
    return triangles_part(np.asarray(mesh.vertices), np.asarray(mesh.faces), name=name)


def box(low: tuple[float, float, float], high: tuple[float, float, float], name: str) -> Part:
    """An axis-aligned box from its corners, as trimesh makes it."""
    lo, hi = np.asarray(low, dtype=np.float64), np.asarray(high, dtype=np.float64)
    m = trimesh.creation.box(
        extents=hi - lo, transform=trimesh.transformations.translation_matrix((lo + hi) / 2)
    )
    return mesh_part(m, name)


def robot() -> list[Part]:
    """The peg, its axis along z, its origin at its centre (its vertex mean, OMPL.app's frame)."""
    return [
        mesh_part(
            trimesh.creation.cylinder(radius=PEG_RADIUS, height=PEG_LENGTH, sections=SEGMENTS),
            "peg",
        )
    ]


def environment() -> list[Part]:
    """The block with its blind hole (see the module docstring)."""
    s, d, a = BLOCK_HALF, BLOCK_DEPTH, 15.0  # a: half-width of the square opening the tube fills
    tube = trimesh.creation.annulus(
        r_min=HOLE_RADIUS, r_max=a * np.sqrt(2.0) + 0.5, height=HOLE_DEPTH, sections=SEGMENTS,
        transform=trimesh.transformations.translation_matrix((0.0, 0.0, -HOLE_DEPTH / 2)),
    )  # fmt: skip
    return [
        box((-s, -s, -d), (-a, s, 0.0), "block"),
        box((a, -s, -d), (s, s, 0.0), "block"),
        box((-a, -s, -d), (a, -a, 0.0), "block"),
        box((-a, a, -d), (a, s, 0.0), "block"),
        box((-a, -a, -d), (a, a, -HOLE_DEPTH), "hole floor"),
        mesh_part(tube, "hole wall"),
    ]


def state(x: float, y: float, z: float, axis: tuple[float, float, float] = (1.0, 0.0, 0.0),
          angle_deg: float = 0.0) -> np.ndarray:  # fmt: skip
    """An SE(3) state: the robot's origin at (x, y, z), turned by ``angle_deg`` about ``axis``."""
    q = quaternion_from_matrix(rotation_about(axis, np.radians(angle_deg)))
    return np.array([x, y, z, *q])


def waypoints() -> np.ndarray:
    """Start (lying on its side), approach above the hole, align (upright), insert (the goal)."""
    above = 40.0  # the peg's centre while it turns: its end sweeps no lower than 15 above the face
    goal_z = PEG_LENGTH / 2 - INSERTED
    return np.array([
        state(-40.0, -30.0, 40.0, angle_deg=90.0),  # start: lying along y, off the block
        state(0.0, 0.0, above, angle_deg=90.0),  # approach: over the hole
        state(0.0, 0.0, above),  # align: upright, on the hole's axis
        state(0.0, 0.0, goal_z),  # insert: straight down the axis
    ])  # fmt: skip


def task_scene(name: str, description: str, bounds: tuple[tuple[float, ...], tuple[float, ...]],
               robot: list[Part], obstacles: list[Part], path_name: str, path: np.ndarray) -> Scene:  # fmt: skip
    """An insertion task of this module's family: from the user path's first state to its last,
    at :data:`RESOLUTION`."""
    return Scene(
        name=name,
        space="se3",
        bounds_low=bounds[0],
        bounds_high=bounds[1],
        start=path[0],
        goal=path[-1],
        robot=robot,
        obstacles=obstacles,
        user_paths={path_name: path},
        description=description,
        resolution=RESOLUTION,
        source=f"builtin:{name}",
    )


def scene() -> Scene:
    return task_scene("peg", DESCRIPTION, BOUNDS, robot(), environment(), "insert", waypoints())
