"""irrt's collision checker agrees with FCL (python-fcl) on every pose."""

from __future__ import annotations

import numpy as np
import pytest

from conftest import omplapp_cfg
from fcl_reference import FclChecker


def _poses_near_plate(problem, n: int, seed: int) -> np.ndarray:
    """Uniform orientations, positions concentrated around the plate so both verdicts are frequent."""
    rng = np.random.default_rng(seed)
    states = problem.sample_uniform(n, seed)
    states[:, 0:2] = rng.uniform(-4.0, 4.0, size=(n, 2))
    states[:, 2] = rng.uniform(-2.5, 2.5, size=n)
    return states


def _agreement(problem, states: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    ref = FclChecker(problem)
    ours = problem.is_collision_free(states)
    theirs = np.array([not ref.collides(s) for s in states])
    return ours, theirs


def test_generated_scene_agrees_with_fcl_on_10000_poses(keyhole):
    states = _poses_near_plate(keyhole, 10_000, seed=11)
    ours, theirs = _agreement(keyhole, states)
    assert 0.2 < theirs.mean() < 0.8, "the poses must mix free and colliding verdicts"
    disagree = np.flatnonzero(ours != theirs)
    assert (
        disagree.size == 0
    ), f"{disagree.size} disagreements, first states: {states[disagree[:3]]}"


@pytest.mark.parametrize("rel", ["3D/alpha-1.5.cfg", "3D/cubicles.cfg"])
def test_omplapp_problem_agrees_with_fcl_on_10000_poses(rel):
    import irrt

    problem = irrt.Problem.from_cfg(omplapp_cfg(rel))
    states = problem.sample_uniform(10_000, seed=5)
    ours, theirs = _agreement(problem, states)
    assert 0.0 < theirs.mean() < 1.0
    assert np.array_equal(ours, theirs), f"{np.count_nonzero(ours != theirs)} disagreements"


def _near_contact(problem, n: int, seed: int) -> np.ndarray:
    """States near contact, where the trees' boxes prune least: from a free uniform state to a
    colliding one's position (the free one's rotation kept), the position bisected 34 times,
    both ends returned; where the far end collides, the two close in on a contact to 2^-34 of
    their first distance."""
    pool = problem.sample_uniform(4 * n, seed)
    free = problem.is_collision_free(pool)
    a, b = pool[free][: n // 2], pool[~free][: n // 2]
    k = min(len(a), len(b))
    lo, hi = a[:k].copy(), a[:k].copy()
    hi[:, :2] = b[:k, :2]
    for _ in range(34):
        mid = lo.copy()
        mid[:, :2] = 0.5 * (lo[:, :2] + hi[:, :2])
        ok = problem.is_collision_free(mid)
        lo[ok], hi[~ok] = mid[ok], mid[~ok]
    return np.concatenate([lo, hi])


@pytest.mark.parametrize(
    "rel", ["2D/Maze_planar.cfg", "2D/UniqueSolutionMaze.cfg", "2D/BugTrap_planar.cfg"]
)
def test_se2_problem_agrees_with_fcl_uniform_and_near_contact(rel):
    """SE(2) problems' trees have every box on z and test boxes on 5 axes (`Bvh::build_z_aligned`);
    the verdicts must still be FCL's, most of all where robot and walls graze (the mazes' robots
    and walls share the plane z = 0, so many of those pairs are coplanar)."""
    import irrt

    problem = irrt.Problem.from_cfg(omplapp_cfg(rel))
    assert problem.space == "se2"
    uniform = problem.sample_uniform(4_000, seed=7)
    near = _near_contact(problem, 4_000, seed=8)
    for name, states in [("uniform", uniform), ("near-contact", near)]:
        ours, theirs = _agreement(problem, states)
        assert 0.0 < theirs.mean() < 1.0, name
        disagree = np.flatnonzero(ours != theirs)
        assert (
            disagree.size == 0
        ), f"{name}: {disagree.size} disagreements, first {states[disagree[:3]]}"
    assert len(near) > 1_000


def test_bounds_are_part_of_validity(slot):
    inside = np.array([[-6.0, -5.0, np.pi / 2]])
    outside = np.array([[-60.0, -5.0, 0.0]])
    assert slot.is_valid(inside)[0]
    assert not slot.is_valid(outside)[0]
    assert slot.is_collision_free(outside)[0], "collision ignores bounds"
