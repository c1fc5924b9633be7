"""Each built-in scene is solved by I-RRT guided along its own user path
(fixed seed, iteration budget), and the path validates under FCL."""

from __future__ import annotations

import pytest

import irrt
from fcl_reference import FclChecker


@pytest.mark.parametrize("name", ["labyrinth", "silencer", "analysis"])
def test_irrt_with_the_scene_user_path_solves_and_fcl_agrees(name):
    problem = irrt.load_scene(name).problem()
    user_path = problem.user_paths["success" if "success" in problem.user_paths else "user"]
    extent = problem.maximum_extent
    user = irrt.SimulatedUser(
        user_path, speed=problem.path_length(user_path) / 5000, jitter=0.002 * extent
    )
    result = irrt.plan(
        problem, irrt.IRRT(sigma=0.005 * extent), user=user, seed=1, max_iterations=200_000
    )
    assert result.solved, result.status
    assert FclChecker(problem).path_is_valid(problem, result.path)


def test_the_labyrinth_deadlock_path_alone_does_not_lead_to_the_goal():
    """A user stuck in the deadlock passage: with MAG (no uniform samples) the
    planner only tracks the user and cannot finish within the budget."""
    problem = irrt.load_scene("labyrinth").problem()
    path = problem.user_paths["deadlock"]
    user = irrt.SimulatedUser(path, speed=problem.path_length(path) / 5000)
    result = irrt.plan(
        problem,
        irrt.IRRT(sampler="mag", sigma=0.005 * problem.maximum_extent, goal_bias=0.0),
        user=user,
        seed=1,
        max_iterations=60_000,
    )
    assert not result.solved
