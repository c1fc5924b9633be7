"""The silencer's design (paper §VI-B): realistic sizes, out by the top through a tight gap after a turn."""

from __future__ import annotations

import fcl
import numpy as np
import pytest

import irrt
from fcl_reference import FclChecker, _model, rotation_of
from irrt.geometry import merge
from irrt.scene.export import shift_states
from irrt.scenes import silencer as sil


@pytest.fixture(scope="module")
def scene():
    return sil.scene()


@pytest.fixture(scope="module")
def problem(scene):
    return scene.problem()


CENTRE = sil.centre()


def at(x: float, z: float, pitch: float, yaw: float = 0.0) -> np.ndarray:
    """A state placing the silencer's body centre at (x, 0, z), pitched then yawed (degrees)."""
    from irrt.geometry import quaternion_from_matrix, rotation_about

    r = rotation_about((0, 0, 1), np.radians(yaw)) @ rotation_about((0, 1, 0), np.radians(pitch))
    design = np.array([[x, 0.0, z, *quaternion_from_matrix(r)]])
    return shift_states(design, CENTRE, "se3")


def test_dimensions_are_a_real_silencer_in_metres():
    v = merge([p.mesh() for p in sil.design_robot()])[0]
    np.testing.assert_allclose(
        np.ptp(v, axis=0), [0.68, 0.58, 0.18], atol=1e-9
    )  # pipes, pins, body height
    body = sil.design_robot()[0].mesh()[0]
    np.testing.assert_allclose(np.ptp(body, axis=0), [0.32, 0.50, 0.18], atol=1e-9)


def test_success_path_is_valid_under_irrt_and_fcl(scene, problem):
    path = scene.user_paths["success"]
    np.testing.assert_array_equal(path[0], scene.start)
    np.testing.assert_array_equal(path[-1], scene.goal)
    assert problem.validate_path(path).valid
    assert FclChecker(problem).path_is_valid(problem, path)
    assert path[-1][2] - path[0][2] > 0.7  # it comes out at the top


def test_the_gap_is_tight_at_most_5_percent_of_the_smallest_dimension(scene, problem):
    rv, rt = scene.robot_mesh()
    ev, et = scene.environment_mesh()
    robot = fcl.CollisionObject(_model(rv, rt), fcl.Transform())
    env = fcl.CollisionObject(_model(ev, et), fcl.Transform())
    path = scene.user_paths["success"]
    clearance = []
    for state in path:
        r, t = rotation_of(state, "se3")
        robot.setTransform(fcl.Transform(r, t))
        clearance.append(fcl.distance(robot, env, fcl.DistanceRequest(), fcl.DistanceResult()))
    clearance = np.array(clearance)
    smallest = 0.18
    assert 0.0 < clearance.min() <= 0.05 * smallest
    tight = path[clearance <= 0.05 * smallest]
    # The tight stretch is the rise through the slot, pitched by 90 degrees.
    assert np.all((tight[:, 0] > sil.SLOT[0]) & (tight[:, 0] < sil.SLOT[1]))
    assert np.ptp(tight[:, 2]) > 0.2
    assert all(abs(sil.pitch_deg(s) + 90.0) < 1e-6 for s in tight)


def test_it_needs_a_turn_to_pass_the_slot(problem):
    xs = np.linspace(sil.SLOT[0], sil.SLOT[1], 21)
    z = 0.5 * sum(sil.SLOT_DEPTH)
    mid = 0.5 * sum(sil.SLOT)
    assert problem.is_valid(at(mid, z, -90.0))[0]
    for pitch in (
        0.0,
        -30.0,
        -60.0,
        -75.0,
        30.0,
    ):  # not turned enough: nowhere across the slot fits
        assert not any(problem.is_valid(at(x, z, pitch))[0] for x in xs), pitch
    # Nor with a small yaw: the 0.58-long silencer spans the 0.19-wide slot only when square to it.
    assert not problem.is_valid(at(mid, z, -90.0, yaw=2.0))[0]
    assert not problem.is_valid(at(mid + 0.006, z, -90.0))[0]  # 6 mm off centre touches a wall


def test_automatic_rrtconnect_does_not_get_out_on_a_budget_that_solves_keyhole(problem):
    budget = 25_000
    assert irrt.plan(irrt.load("keyhole"), "rrtconnect", seed=0, max_iterations=budget).solved
    assert not irrt.plan(problem, "rrtconnect", seed=0, max_iterations=budget).solved
