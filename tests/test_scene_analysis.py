"""The §VII analysis scene: turning chambers an automatic planner misses and a guided one follows."""

from __future__ import annotations

import math

import numpy as np
import pytest

import irrt
from fcl_reference import FclChecker
from irrt.scenes import analysis as ana

#: Iteration budgets (never wall clock): the guided runs below solve in ~16k.
BUDGET = 40_000


@pytest.fixture(scope="module")
def scene():
    return ana.scene()


@pytest.fixture(scope="module")
def problem(scene):
    return scene.problem()


def at(x: float, y: float, thetas) -> np.ndarray:
    thetas = np.atleast_1d(np.asarray(thetas, dtype=np.float64))
    return np.column_stack([np.full(thetas.shape, x), np.full(thetas.shape, y), thetas])


def test_user_path_is_valid_dense_and_ends_on_the_goal(scene, problem):
    user = scene.user_paths["user"]
    np.testing.assert_array_equal(user[0], scene.start)
    np.testing.assert_array_equal(user[-1], scene.goal)
    np.testing.assert_array_equal(scene.user_paths["success"], user)
    assert problem.validate_path(user).valid
    assert FclChecker(problem).path_is_valid(problem, user)
    # Every move is below the validation steps (1 % of the diagonal, 1 % of pi), so its states are all there is.
    steps = np.diff(user, axis=0)
    turn = np.abs((steps[:, 2] + np.pi) % (2 * np.pi) - np.pi)
    assert np.hypot(steps[:, 0], steps[:, 1]).max() < 0.01 * math.hypot(ana.SIZE, ana.SIZE)
    assert turn.max() < 0.01 * np.pi
    # It turns in place on each chamber's centre, from one corridor's axis to the next one's.
    for x, y in ana.CHAMBERS:
        here = user[np.hypot(user[:, 0] - x, user[:, 1] - y) < 1e-9]
        np.testing.assert_allclose(
            [here[:, 2].min(), here[:, 2].max()], [0.0, np.pi / 2], atol=1e-12
        )
        assert len(here) > 40


def test_each_chamber_barely_fits_the_turning_block(problem):
    """Free at every angle on the centre, with 0.03 to spare; a disc 0.005 short of the half-diagonal is not."""
    assert ana.HALF_DIAGONAL == pytest.approx(0.65)
    assert 0.02 <= ana.CHAMBER_CLEARANCE <= 0.04
    thetas = np.linspace(-np.pi, np.pi, 1440, endpoint=False)
    tight = ana.scene(chamber_clearance=-0.005).problem()
    for i, (x, y) in enumerate(ana.CHAMBERS):
        assert problem.is_valid(at(x, y, thetas)).all()
        assert not tight.is_valid(at(x, y, thetas)).all()
        # Mid-turn, the centre cannot leave the chamber's centre by more than ~0.04 in most directions.
        a0, a1 = (0.0, np.pi / 2) if i % 2 == 0 else (np.pi / 2, 0.0)
        reach = []
        for phi in np.linspace(0.0, 2 * np.pi, 36, endpoint=False):
            r = np.arange(0.0, 0.2, 0.002)
            s = np.column_stack(
                [x + r * np.cos(phi), y + r * np.sin(phi), np.full(r.shape, 0.5 * (a0 + a1))]
            )
            free = problem.is_valid(s)
            reach.append(r[np.argmin(free)] if not free.all() else r[-1])
        assert min(reach) > 0.02  # the block turns on the centre with room to spare
        assert np.median(reach) < 0.05  # and not much more: the chamber is tight


def test_corridors_leave_0_03_each_side_and_no_room_to_turn(problem):
    h = 0.5 * ana.BLOCK[1] + ana.CORRIDOR_CLEARANCE
    assert h - 0.5 * ana.BLOCK[1] == pytest.approx(0.03)
    (x1, y1), (x2, y2), (x3, _) = ana.CHAMBERS
    middles = [(x1, 0.5 * (y1 + y2), np.pi / 2), (0.5 * (x2 + x3), y2, 0.0)]
    for x, y, a in middles:
        across = np.array([0.0, 1.0]) if a == 0.0 else np.array([1.0, 0.0])
        for off, free in ((0.025, True), (0.035, False)):
            for sign in (1, -1):
                q = np.array([[x + sign * off * across[0], y + sign * off * across[1], a]])
                assert bool(problem.is_valid(q)[0]) is free
        # 0.06 rad off the axis collides wherever the block is across the corridor.
        for off in np.linspace(-0.03, 0.03, 13):
            q = np.array(
                [[x + off * across[0], y + off * across[1], t] for t in (a - 0.06, a + 0.06)]
            )
            assert not problem.is_valid(q).any()


def test_sigmas_span_tight_tracking_to_almost_uniform_and_only_tracking_lands_on_a_turn(problem):
    """Gaussian samples around a user turning in a chamber: 0.1 stays within the block's size, 5.0 fills the plane."""
    x, y = ana.CHAMBERS[1]
    rng = np.random.default_rng(0)
    far, centred = [], {}
    for sigma in (0.1, 0.5, 1.0, 5.0):
        s = np.array([x, y]) + rng.normal(0.0, sigma, (20_000, 2))
        s = np.clip(s, 0.0, ana.SIZE)
        d = np.hypot(s[:, 0] - x, s[:, 1] - y)
        far.append(np.mean(d > max(ana.BLOCK)))  # further than the block is long
        centred[sigma] = np.mean(d < ana.CHAMBER_CLEARANCE)  # where the block can turn
        if sigma == 5.0:  # almost uniform: the free region gets a fair share
            assert np.mean(s[:, 0] < ana.ENTRY_X) > 0.2
    assert far[0] < 0.001  # sigma 0.1 stays within the block's length
    assert far[-1] > 0.8  # sigma 5.0 mostly lands further
    assert far == sorted(far) and len(set(far)) == 4  # tracking loosens strictly with sigma
    uniform = np.pi * ana.CHAMBER_CLEARANCE**2 / ana.SIZE**2
    assert centred[0.1] > 0.03  # tracking lands on the turn
    assert uniform < 1e-5  # uniform sampling almost never does
    assert centred[5.0] < 1e-3  # nor does a wide Gaussian


def passes_every_chamber_turning(problem, path) -> bool:
    """Some state of the (interpolated) path is on each chamber's centre, half-way through its turn."""
    dense = np.array([problem.native.interpolate(a, b, t) for a, b in zip(path[:-1], path[1:])
                      for t in np.linspace(0, 1, 20)])  # fmt: skip
    for x, y in ana.CHAMBERS:
        near = dense[np.hypot(dense[:, 0] - x, dense[:, 1] - y) < 0.1]
        off_axes = np.abs(np.sin(2 * near[:, 2])) > 0.5  # more than 15 degrees from both axes
        if not off_axes.any():
            return False
    return True


@pytest.mark.parametrize("planner", ["rrt", "rrtconnect", "irrt"])
def test_automatic_planners_do_not_get_through_on_a_budget_the_guided_user_needs(problem, planner):
    result = irrt.plan(
        problem, irrt.IRRT() if planner == "irrt" else planner, seed=1, max_iterations=BUDGET
    )
    assert not result.solved and result.status == "iteration_limit"


@pytest.mark.parametrize(("sampler", "sigma", "n"), [("mag", 0.1, 20_000), ("irrt", None, 2000)])
def test_a_simulated_user_guides_i_rrt_through(scene, problem, sampler, sigma, n):
    path = scene.user_paths["user"]
    user = irrt.SimulatedUser(path, speed=problem.path_length(path) / n)
    result = irrt.plan(
        problem, irrt.IRRT(sampler=sampler, sigma=sigma), user=user, seed=1, max_iterations=BUDGET
    )
    assert result.solved
    assert (
        result.iterations < n
    )  # before the user arrives: the goal bias connects once the tree is in the room
    assert FclChecker(problem).path_is_valid(problem, result.path)
    assert passes_every_chamber_turning(problem, result.path)
