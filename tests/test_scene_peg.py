"""The insertion scenes of issue 14: `peg` (a peg into a hole, 0.5 % radial clearance) and
`peg-slide` (a double T along a T-slot, 0.5 % clearance), their user paths, their resolution,
and I-RRT guided along the user paths (FCL validates every path)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import irrt
from fcl_reference import FclChecker
from irrt.scenes import peg, peg_slide
from irrt.scenes.common import assimp_centre

SCENES = {"peg": ("insert", peg), "peg-slide": ("slide", peg_slide)}


@pytest.fixture(scope="module", params=list(SCENES))
def case(request):
    scene = irrt.load_scene(request.param)
    problem = scene.problem()
    path_name, module = SCENES[request.param]
    return scene, problem, scene.user_paths[path_name], module


def test_the_scenes_load_with_free_start_and_goal_and_a_centred_robot(case):
    scene, problem, path, module = case
    assert problem.source == f"builtin:{scene.name}" and problem.space == "se3"
    ends = np.array([scene.start, scene.goal])
    assert problem.is_valid(ends).all()
    fcl = FclChecker(problem)
    assert fcl.is_valid(scene.start) and fcl.is_valid(scene.goal)
    np.testing.assert_array_equal(path[0], scene.start)
    np.testing.assert_array_equal(path[-1], scene.goal)
    # The robot's origin is its assimp vertex mean: OMPL.app's frame, exports do not shift states.
    np.testing.assert_allclose(assimp_centre(scene.robot, planar=False), 0.0, atol=1e-9)


def test_the_peg_has_half_a_percent_of_radial_clearance_in_the_hole():
    problem = irrt.load("peg")
    assert peg.HOLE_RADIUS / peg.PEG_RADIUS - 1.0 == pytest.approx(0.005, rel=1e-12)
    # Along the hole's axis, from just inside to the goal: the least distance is the bore's,
    # (R_hole - R_peg) cos(pi/64) between two 64-gons of the same phase, to rounding (and FCL's).
    depths = np.linspace(2.0, peg.INSERTED, 12)
    inside = np.array([peg.state(0.0, 0.0, peg.PEG_LENGTH / 2 - d) for d in depths])
    d = problem.distance(inside)[0]
    want = (peg.HOLE_RADIUS - peg.PEG_RADIUS) * np.cos(np.pi / peg.SEGMENTS)
    np.testing.assert_allclose(d, want, rtol=1e-9)
    assert want / peg.PEG_RADIUS == pytest.approx(0.005, rel=2e-3)
    fcl = FclChecker(problem)
    np.testing.assert_allclose([fcl.distance(s) for s in inside], want, rtol=1e-9)
    # Spun by half a segment about its axis it still fits; off the axis by more than the
    # clearance it does not, nor tilted by 0.0025 rad at the goal (0.002 fits).
    spun = peg.state(0.0, 0.0, problem.goal[2], (0.0, 0.0, 1.0), 180.0 / peg.SEGMENTS)
    assert 0.037 < problem.distance(spun)[0][0] < want
    off = problem.goal + [0.06, 0, 0, 0, 0, 0, 0]
    tilted = peg.state(0.0, 0.0, problem.goal[2], (1.0, 0.0, 0.0), np.degrees(0.0025))
    fits = peg.state(0.0, 0.0, problem.goal[2], (1.0, 0.0, 0.0), np.degrees(0.0019))
    assert not problem.is_valid(np.array([off, tilted])).any() and problem.is_valid(fits)[0]
    assert fcl.collides(off) and fcl.collides(tilted)


def test_the_slide_has_half_a_percent_of_clearance_in_the_slot():
    problem = irrt.load("peg-slide")
    gap = peg_slide.GAP
    assert gap / peg_slide.HALF_WIDTH == pytest.approx(0.005, rel=1e-12)
    along = np.array([peg_slide.state(x, 0.0, peg_slide.SLIDE_Z) for x in np.linspace(-45, 30, 9)])
    np.testing.assert_allclose(problem.distance(along)[0], gap, rtol=1e-9)
    fcl = FclChecker(problem)
    np.testing.assert_allclose([fcl.distance(s) for s in along], gap, rtol=1e-9)
    for shift in ([0, 1.2 * gap, 0], [0, 0, 1.2 * gap], [0, 0, -1.2 * gap]):  # across, up, down
        moved = problem.goal + [*shift, 0, 0, 0, 0]
        assert not problem.is_valid(moved)[0] and fcl.collides(moved), shift
    yawed = peg_slide.state(*problem.goal[:3], (0.0, 0.0, 1.0), np.degrees(0.007))
    assert not problem.is_valid(yawed)[0] and fcl.collides(yawed)
    # In the slot it cannot lift out: the head rides on the top face, the foot is under the lips.
    assert not problem.is_valid(problem.goal + [0, 0, 1.0, 0, 0, 0, 0])[0]


def test_the_user_path_is_valid_for_irrt_and_fcl_and_the_resolution_suffices(case):
    scene, problem, path, _ = case
    assert problem.validate_path(path).valid
    fcl = FclChecker(problem)
    assert fcl.path_is_valid(problem, path)
    # FCL at 4x the scene's sampling finds nothing its resolution missed.
    fine = dataclasses.replace(scene, resolution=scene.resolution / 4).problem()
    assert fcl.path_is_valid(fine, path)
    # The tight part is the end: the last move runs within the contact band all along.
    a, b = path[-2], path[-1]
    n = problem.native.segment_count(a, b)
    tail = np.array([problem.native.interpolate(a, b, t) for t in np.linspace(0.5, 1.0, n // 2)])
    assert problem.distance(tail)[0].max() < 0.01 * problem.robot_radius


def test_the_scene_resolution_refuses_a_motion_that_cuts_the_rim_at_1_percent():
    """The peg pulled sideways out of the hole: at OMPL's 1 % both ends and every sample are
    free, but the motion cuts the hole's wall (FCL, 20,000 samples); the scene's 0.025 % sees it."""
    scene = irrt.load_scene("peg")
    problem = scene.problem()
    coarse = dataclasses.replace(scene, resolution=0.01).problem()
    a = peg.state(0.0, 0.0, peg.PEG_LENGTH / 2 - 1.0)  # 1 mm into the hole
    b = peg.state(10.0, 0.0, peg.PEG_LENGTH / 2 + 10.0)  # up and aside
    motion = np.array([a, b])
    fcl = FclChecker(problem)
    assert fcl.is_valid(a) and fcl.is_valid(b)
    assert coarse.validate_path(motion).valid and fcl.path_is_valid(coarse, motion)
    assert not all(
        fcl.is_valid(problem.native.interpolate(a, b, t)) for t in np.linspace(0, 1, 20001)
    )
    assert not problem.validate_path(motion).valid


def test_irrt_guided_along_the_user_path_solves_and_fcl_agrees(case):
    """A user on the iterations clock walking the path in 3,000 iterations; sigma below the
    clearance (a precise hand). Solved within 5,000 iterations; the path validates under FCL."""
    scene, problem, path, _ = case
    user = irrt.SimulatedUser(path, speed=problem.path_length(path) / 3000, clock="iterations")
    result = irrt.plan(problem, irrt.IRRT(sigma=0.02), user=user, seed=1, max_iterations=5000)
    assert result.solved, result.status
    assert FclChecker(problem).path_is_valid(problem, result.path)
    np.testing.assert_allclose(result.path[-1], scene.goal, atol=1e-9)


def test_without_the_user_the_same_planner_does_not_slide_in():
    problem = irrt.load("peg-slide")
    assert not irrt.plan(problem, irrt.IRRT(sigma=0.02), seed=1, max_iterations=5000).solved
