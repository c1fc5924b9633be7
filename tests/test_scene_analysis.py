"""The §VII analysis scene: solvable automatically, a valid user path, scaled for sigma 0.1 .. 5."""

from __future__ import annotations

import numpy as np
import pytest

import irrt
from fcl_reference import FclChecker
from irrt.scenes import analysis as ana


@pytest.fixture(scope="module")
def scene():
    return ana.scene()


def test_rrtconnect_solves_it_and_the_path_passes_fcl(scene):
    problem = scene.problem()
    result = irrt.plan(problem, "rrtconnect", seed=1, max_iterations=200_000)
    assert result.solved
    assert FclChecker(problem).path_is_valid(problem, result.path)
    # Every solution goes through the passage: some state is inside the wall's x range.
    inside = (result.path[:, 0] > ana.WALL_X[0]) & (result.path[:, 0] < ana.WALL_X[1])
    dense = np.array([problem.native.interpolate(a, b, t) for a, b in zip(result.path[:-1], result.path[1:])
                      for t in np.linspace(0, 1, 50)])  # fmt: skip
    in_wall = dense[(dense[:, 0] > ana.WALL_X[0] + 0.6) & (dense[:, 0] < ana.WALL_X[1] - 0.6)]
    assert inside.any() or len(in_wall)
    assert np.all(np.abs(in_wall[:, 1] - ana.PASSAGE_Y) < ana.PASSAGE / 2)


def test_user_path_is_valid_and_ends_on_the_goal(scene):
    problem = scene.problem()
    user = scene.user_paths["user"]
    np.testing.assert_array_equal(user[0], scene.start)
    np.testing.assert_array_equal(user[-1], scene.goal)
    np.testing.assert_array_equal(scene.user_paths["success"], user)
    assert problem.validate_path(user).valid
    assert FclChecker(problem).path_is_valid(problem, user)


def test_scale_spans_tight_tracking_to_almost_uniform_over_the_paper_sigmas(scene):
    """Gaussian samples around a user in the passage: sigma 0.1 stays within the robot's size, 5.0 fills the plane."""
    problem = scene.problem()
    q = np.array([0.5 * sum(ana.WALL_X), ana.PASSAGE_Y, 0.0])
    rng = np.random.default_rng(0)
    length = max(ana.BLOCK)
    far, free = [], {}
    for sigma in (0.1, 0.5, 1.0, 5.0):
        s = q + rng.normal(0.0, sigma, (4000, 3))
        s[:, :2] = np.clip(s[:, :2], 0.0, ana.SIZE)
        s[:, 2] = (s[:, 2] + np.pi) % (2 * np.pi) - np.pi
        far.append(np.mean(np.hypot(*(s[:, :2] - q[:2]).T) > length))  # further than the robot is long
        free[sigma] = problem.is_valid(s).mean()
        if sigma == 5.0:  # almost uniform: both sides of the wall get a fair share
            assert np.mean(s[:, 0] < ana.WALL_X[0]) > 0.3 and np.mean(s[:, 0] > ana.WALL_X[1]) > 0.1
    assert far[0] < 0.001 and far[-1] > 0.8
    assert far == sorted(far) and len(set(far)) == 4  # tracking loosens steadily with sigma
    assert free[0.1] > 0.3  # tight tracking keeps many samples free even inside the narrow passage
