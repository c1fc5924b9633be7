"""The labyrinth's design (paper §VI-A): a hidden narrow passage, a deadlock, a way through."""

from __future__ import annotations

import math

import numpy as np
import pytest

import irrt
from fcl_reference import FclChecker
from irrt.problem import Problem
from irrt.scenes import labyrinth as lab


@pytest.fixture(scope="module")
def scene():
    return lab.scene()


@pytest.fixture(scope="module")
def problem(scene):
    return scene.problem()


def wrap(a):
    return (np.asarray(a) + np.pi) % (2 * np.pi) - np.pi


def test_success_path_is_valid_under_irrt_and_fcl(scene, problem):
    path = scene.user_paths["success"]
    np.testing.assert_array_equal(path[0], scene.start)
    np.testing.assert_array_equal(path[-1], scene.goal)
    assert problem.validate_path(path).valid
    assert FclChecker(problem).path_is_valid(problem, path)


def test_deadlock_path_goes_into_the_bend_and_stops_there(scene, problem):
    path = scene.user_paths["deadlock"]
    assert problem.validate_path(path).valid
    end = path[-1]
    assert end[1] == lab.D_Y and end[2] == 0.0  # in D1, pointing east
    assert end[0] + 1.5 > lab.D2_X  # the head is in the bend's square
    # ... and it cannot push on: 0.1 further east collides with the corridor's end wall.
    assert not problem.is_valid(end + [0.1, 0.0, 0.0])[0]


def test_the_block_cannot_rotate_inside_the_narrow_passage(problem):
    points, tangents = lab.n1_centre_line()
    angles = np.arctan2(tangents[:, 1], tangents[:, 0])
    inside = slice(1, -1)  # the corridor proper (the first and last points are at its mouths)
    on_line = np.column_stack([points[inside], angles[inside]])
    assert problem.is_valid(on_line).all()
    # Any turn between 9 and 171 degrees collides (180 degrees is the arrow reversed: it fits).
    for degrees in (9, 20, 45, 90, 135, 160, 171):
        for sign in (1, -1):
            turned = on_line.copy()
            turned[:, 2] = wrap(turned[:, 2] + sign * math.radians(degrees))
            assert not problem.is_valid(turned).any(), f"turned by {sign * degrees} degrees"
    # In the start room the same block turns freely.
    free_turn = np.array([[8.0, 7.0, a] for a in np.linspace(-np.pi, np.pi, 72, endpoint=False)])
    assert problem.is_valid(free_turn).all()


def _deadlock_corridor(pocket: bool) -> Problem:
    """Bounds restricted to the hub's end, D1, D2 and the goal room's doorway: D is the only way."""
    scene = lab.scene(deadlock_pocket=pocket)
    return Problem.from_arrays(space="se2", bounds_low=(28.0, 22.0), bounds_high=(37.0, 32.0),
                               robot=scene.robot_mesh(), environment=scene.environment_mesh(),
                               start=scene.user_paths["deadlock"][-1], goal=(lab.D2_X, 31.0, math.pi / 2),
                               resolution=lab.RESOLUTION)  # fmt: skip


def test_no_path_through_the_deadlock_bend_but_one_with_a_turning_pocket():
    blocked, control = _deadlock_corridor(False), _deadlock_corridor(True)
    for seed in (0, 1):
        # With a 4.2 x 4.2 pocket cut into the bend, RRT-Connect turns the arrow quickly ...
        solved = irrt.plan(control, "rrtconnect", seed=seed, max_iterations=20_000)
        assert solved.solved and FclChecker(control).path_is_valid(control, solved.path)
        # ... without it, 15x that budget finds nothing: D1 and D2 are disconnected.
        failed = irrt.plan(blocked, "rrtconnect", seed=seed, max_iterations=300_000)
        assert not failed.solved and failed.status == "iteration_limit"


def test_automatic_rrtconnect_does_not_get_through_on_a_budget_that_solves_slot(problem):
    # OMPL's all-or-nothing RRT-Connect; irrt's default, which keeps a blocked motion's free part,
    # solves the labyrinth (README, "Planners").
    budget = 100_000
    slot = irrt.load("slot")
    assert irrt.plan(slot, "rrtconnect", extend="ompl", seed=0, max_iterations=budget).solved
    assert not irrt.plan(problem, "rrtconnect", extend="ompl", seed=0, max_iterations=budget).solved


def test_layout_is_what_the_docs_say(scene):
    assert (scene.space, scene.bounds_low, scene.bounds_high) == ("se2", (0.0, 0.0), (40.0, 40.0))
    v = scene.robot_mesh()[0]
    np.testing.assert_allclose(np.ptp(v, axis=0), [3.0, 1.4, 0.5])
    assert lab.CORRIDOR - lab.HEAD_WIDTH == pytest.approx(0.08)
    assert scene.start[0] < 5 and scene.start[1] < 5 and scene.goal[0] > 35 and scene.goal[1] > 35


def test_dead_end_rooms_are_open_rooms_off_the_hub(scene, problem):
    ev, et = scene.environment_mesh()
    corners = np.asarray(ev)[np.asarray(et)][:, :, :2].mean(axis=1)  # triangle centroids
    for name, room in lab.dead_end_rooms().items():
        inside = (
            (corners[:, 0] > room.x0)
            & (corners[:, 0] < room.x1)
            & (corners[:, 1] > room.y0)
            & (corners[:, 1] < room.y1)
        )
        assert not inside.any(), name  # no wall inside the room
        # the arrow fits in the middle of the room, and just below its door in the hub
        middle = ((room.x0 + room.x1) / 2, (room.y0 + room.y1) / 2, 0.0)
        door = ((room.door[0] + room.door[1]) / 2, lab.HUB_CEILING - 1.0, 0.0)
        assert problem.is_valid(np.array([middle, door])).all(), name
        assert room.contains(np.array([middle])).all() and not room.contains(np.array([door])).any()
    for path in scene.user_paths.values():
        assert not lab.in_dead_end_rooms(path).any()  # the users never look into them
