"""An assembly becomes a scene: the named parts (rigidly joined) are the robot, the others the world.

The robot frame's origin is the moving parts' bounding-box centre, its axes the assembly's
(:class:`~irrt.scene.cadframe.CadFrame`); the start is the parts' assembly placement, the goal a
displacement or ``out:AXIS`` (:mod:`irrt.cad.goal`); the bounds cover the assembly and the goal
with the robot's radius around them.

**The leave-contact rule.** A part resting in its seat touches its neighbours, and touching
triangles are a collision for the checker. When the assembly pose is in collision, the start is
moved along the goal's direction (the ``out:`` axis, or towards a displacement goal) by the first
of ``leave_contact`` x 1/8, 1/4, 1/2, 1 that is free; that short straight move is the path's first
motion (``--path-out`` writes it, from the assembly pose, and it is the one motion not checked,
since it starts in contact). If none is free the parts are jammed, and the error names the parts
they collide with.
"""

from __future__ import annotations

import numpy as np

from irrt.cad.goal import DEFAULT_MARGIN_FRACTION, Goal
from irrt.cad.reader import Assembly, Part
from irrt.errors import InputError, InvalidStateError
from irrt.geometry import merge
from irrt.scene import Scene
from irrt.scene.cadframe import CadFrame
from irrt.scene.parts import triangles_part

__all__ = ["DEFAULT_LEAVE_CONTACT", "RESOLUTION", "CadScene", "scene_from_cad"]

#: Default leave-contact distance, in the file's unit (1 mm for a file in mm).
DEFAULT_LEAVE_CONTACT = 1.0
#: Motion-validation step of a CAD scene, as a fraction of the bounds' largest extent (finer than
#: OMPL's 1 %: CAD clearances are small against the assembly).
RESOLUTION = 0.005
FRACTIONS = (0.0, 0.125, 0.25, 0.5, 1.0)


class CadScene:
    """The scene, the assembly pose (the path's first state) and what the import measured."""

    def __init__(self, scene: Scene, assembly_state: np.ndarray, lifted: float, skipped: list[str]):
        self.scene = scene
        self.assembly_state = assembly_state
        self.lifted = lifted  # the leave-contact move, in the file's unit (0: the start was free)
        self.skipped = skipped  # parts without triangles, left out of the world


def scene_from_cad(
    asm: Assembly, names: list[str], goal: Goal, leave_contact: float = DEFAULT_LEAVE_CONTACT
) -> CadScene:
    """The scene in which the parts ``names`` move (InputError naming the file and the option)."""
    moving: list[Part] = []
    for n in names:
        p = asm.find(n)
        # IGES stores surfaces, not solids: its faces are taken as the part's boundary
        if not len(p.triangles) or (p.solids == 0 and asm.fmt != "IGES"):
            raise InputError(f"part {p.path!r} has no solid to move", file=asm.file, field="--part")
        if p not in moving:
            moving.append(p)
    others = [p for p in asm.parts if p not in moving]
    skipped = [p.path for p in others if not len(p.triangles)]
    others = [p for p in others if len(p.triangles)]
    if not others:
        raise InputError(
            "the assembly has no other part to be the world", file=asm.file, field="--part"
        )
    mpu = asm.metres_per_unit
    rv, rt = merge([(p.vertices, p.triangles) for p in moving])
    lo, hi = rv.min(axis=0), rv.max(axis=0)
    centre = (lo + hi) / 2
    all_v = np.concatenate([p.vertices for p in asm.parts if len(p.triangles)])
    asm_lo, asm_hi = all_v.min(axis=0), all_v.max(axis=0)
    start = np.array([*centre, 0.0, 0.0, 0.0, 1.0])
    goal_state, direction = _goal_state(goal, centre, lo, hi, asm_lo, asm_hi, mpu)
    radius = float(np.linalg.norm(rv - centre, axis=1).max())
    low = np.minimum(asm_lo, goal_state[:3]) - radius
    high = np.maximum(asm_hi, goal_state[:3]) + radius
    robot = [triangles_part(p.vertices - centre, p.triangles, name=p.path) for p in moving]
    world = [triangles_part(p.vertices, p.triangles, name=p.path) for p in others]
    checker = _problem(robot, world, low, high, start)
    if not checker.native.is_valid(goal_state.reshape(1, -1))[0]:
        raise InputError("the goal is in collision (a larger out: margin, or another pose)",
                         file=asm.file, field="--goal")  # fmt: skip
    lifted = _leave_contact(checker, start, direction, leave_contact * mpu)
    if lifted is None:
        hits = [p.path for p in others if _collides(robot, p, low, high, start)]
        raise InvalidStateError(
            f"{', '.join(p.path for p in moving)} collide(s) with {', '.join(hits) or 'the world'} "
            f"at the assembly pose and still {leave_contact:g} {asm.unit} further along the goal's "
            "direction (the leave-contact rule, docs/cad.md: a larger --leave-contact?)",
            file=asm.file, field="start",
        )  # fmt: skip
    first = start.copy()
    first[:3] += direction * lifted
    frame = CadFrame(asm.file, asm.unit, mpu, (float(centre[0]), float(centre[1]), float(centre[2])),
                     tuple(p.path for p in moving))  # fmt: skip
    scene = Scene(
        name="_".join(p.product for p in moving) + "_out",
        space="se3",
        bounds_low=tuple(float(v) for v in low),
        bounds_high=tuple(float(v) for v in high),
        start=first,
        goal=goal_state,
        robot=robot,
        obstacles=world,
        description=f"{', '.join(p.path for p in moving)} taken out of {asm.file} "
        f"(tessellated at {asm.deflection.linear:g} {asm.unit}, {asm.deflection.angular_deg:g} deg)",
        resolution=RESOLUTION,
        source=asm.file,
        cad=frame,
    )
    return CadScene(scene, start, lifted / mpu, skipped)


def _goal_state(goal: Goal, centre, lo, hi, asm_lo, asm_hi, mpu: float):
    e = goal.direction()
    if e is not None and goal.axis is not None:
        i, sign = goal.axis
        margin = (
            goal.margin * mpu
            if goal.margin is not None
            else DEFAULT_MARGIN_FRACTION * float(np.linalg.norm(asm_hi - asm_lo))
        )
        shift = (asm_hi[i] - lo[i] if sign > 0 else hi[i] - asm_lo[i]) + margin
        return np.array([*(centre + shift * e), 0.0, 0.0, 0.0, 1.0]), e
    from scipy.spatial.transform import Rotation

    assert goal.displacement is not None
    d = np.asarray(goal.displacement[:3]) * mpu
    q = np.asarray(goal.displacement[3:7], dtype=np.float64)
    q = q / np.linalg.norm(q)
    t = Rotation.from_quat(q).apply(centre) + d
    move = t - centre
    norm = float(np.linalg.norm(move))
    return np.array([*t, *q]), (move / norm if norm > 0 else np.array([0.0, 0.0, 1.0]))


def _problem(robot, world, low, high, state):
    from irrt.problem import Problem

    return Problem.from_arrays(
        space="se3", bounds_low=low, bounds_high=high, robot=merge([p.mesh() for p in robot]),
        environment=merge([p.mesh() for p in world]), start=state, goal=state, resolution=RESOLUTION,
    )  # fmt: skip


def _leave_contact(
    checker, start: np.ndarray, direction: np.ndarray, distance_m: float
) -> float | None:
    """The first free leave-contact distance along ``direction`` (metres), None if none is."""
    for f in FRACTIONS:
        s = start.copy()
        s[:3] += direction * distance_m * f
        if checker.native.is_valid(s.reshape(1, -1))[0]:
            return f * distance_m
    return None


def _collides(robot, part: Part, low, high, state: np.ndarray) -> bool:
    one = triangles_part(part.vertices, part.triangles, name=part.path)
    return not _problem(robot, [one], low, high, state).native.is_valid(state.reshape(1, -1))[0]
