"""Robot-environment distance queries (issue 14): FCL's distance to 1e-9 relative on separated
poses (the contact force's band-limited search too), the tolerance query consistent with it,
penetration estimates by their properties."""

from __future__ import annotations

import numpy as np
import pytest

from conftest import omplapp_cfg
from fcl_reference import FclChecker
from irrt.errors import InputError


def _keyhole_poses(problem, n: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    states = problem.sample_uniform(n, seed)
    states[:, 0:2] = rng.uniform(-4.0, 4.0, size=(n, 2))
    states[:, 2] = rng.uniform(-2.5, 2.5, size=n)
    return states


def _check_against_fcl(problem, states: np.ndarray) -> None:
    d, p_robot, p_env = problem.distance(states)
    ref = FclChecker(problem)
    theirs = np.array([ref.distance(s) for s in states])
    free = problem.is_collision_free(states)
    assert 0.05 < free.mean() < 0.98, "want a mix of free and colliding poses"
    rel = np.abs(d[free] - theirs[free]) / theirs[free]
    worst = int(np.argmax(rel))
    assert (
        rel.max() <= 1e-9
    ), f"state {states[free][worst]}: {d[free][worst]} vs FCL {theirs[free][worst]}"
    # The witnesses are d apart; colliding poses have d = 0 (FCL: non-positive) and no witnesses.
    gap = np.linalg.norm(p_robot[free] - p_env[free], axis=1)
    np.testing.assert_allclose(gap, d[free], rtol=1e-9)
    assert np.all(d[~free] == 0.0) and np.all(theirs[~free] <= 0.0)
    assert np.all(np.isnan(p_robot[~free]))
    # The tolerance query agrees with the distance on both sides of a threshold.
    for tol in (0.5 * np.median(d[free]), np.median(d[free])):
        expected = free & (d >= tol)
        near = np.abs(d - tol) <= 1e-9 * tol
        got = problem.clearance_ok(states, tol)
        assert np.array_equal(got[~near], expected[~near])
    assert np.array_equal(problem.clearance_ok(states, 0.0), free)
    # The contact force's search, limited to its band, finds the same distances within it.
    band = float(np.median(d[free]))
    signed, _ = problem.contact_force(states[free], band, 1.0, 1.0)
    inside = theirs[free] < band * (1 - 1e-9)
    assert inside.sum() > 100
    np.testing.assert_allclose(signed[inside], theirs[free][inside], rtol=1e-9)
    assert np.all(np.isinf(signed[theirs[free] > band * (1 + 1e-9)]))


def test_generated_scene_distance_agrees_with_fcl_on_10000_poses(keyhole):
    _check_against_fcl(keyhole, _keyhole_poses(keyhole, 10_000, seed=14))


@pytest.mark.parametrize("rel", ["3D/alpha-1.5.cfg", "3D/cubicles.cfg"])
def test_omplapp_distance_agrees_with_fcl_on_10000_poses(rel):
    import irrt

    problem = irrt.Problem.from_cfg(omplapp_cfg(rel))
    _check_against_fcl(problem, problem.sample_uniform(10_000, seed=14))


def test_penetration_frees_the_robot_and_is_at_most_the_sampled_depths(keyhole):
    states = _keyhole_poses(keyhole, 400, seed=3)
    hit = states[~keyhole.is_collision_free(states)][:20]
    depth, direction = keyhole.penetration(hit)
    assert np.all(depth > 0.0)
    np.testing.assert_allclose(np.linalg.norm(direction, axis=1), 1.0, rtol=1e-12)
    moved = hit.copy()
    moved[:, :3] += depth[:, None] * direction
    assert np.all(keyhole.is_collision_free(moved)), "translating by depth x direction frees"
    # Half the depth along the same direction still collides for most poses (the depth is
    # the first free translation found marching outwards).
    half = hit.copy()
    half[:, :3] += 0.5 * depth[:, None] * direction
    assert np.mean(~keyhole.is_collision_free(half)) > 0.5
    free = states[keyhole.is_collision_free(states)][:5]
    assert np.all(np.isnan(keyhole.penetration(free)[0]))


def test_min_clearance_problem(keyhole):
    states = _keyhole_poses(keyhole, 2000, seed=5)
    d, _, _ = keyhole.distance(states)
    strict = keyhole.with_min_clearance(0.3)
    assert strict.min_clearance == 0.3 and keyhole.min_clearance == 0.0
    in_bounds = keyhole.is_valid(states) | ~keyhole.is_collision_free(states)
    assert np.array_equal(
        strict.is_valid(states) & in_bounds, keyhole.is_valid(states) & (d >= 0.3)
    )
    assert strict.fingerprint != keyhole.fingerprint
    assert keyhole.with_min_clearance(0.0).fingerprint == keyhole.fingerprint


@pytest.mark.parametrize("bad", [-1.0, float("nan"), float("inf")])
def test_bad_clearance_is_an_input_error(keyhole, bad):
    with pytest.raises(InputError, match="clearance"):
        keyhole.clearance_ok(keyhole.start, bad)
    with pytest.raises(InputError, match="min_clearance"):
        keyhole.with_min_clearance(bad)


def test_contact_force_is_a_saturated_spring_along_the_normal(keyhole):
    states = _keyhole_poses(keyhole, 3000, seed=8)
    d, p_robot, p_env = keyhole.distance(states)
    band, gain, cap = float(np.percentile(d[d > 0], 20)), 10.0, 1.0
    signed, force = keyhole.contact_force(states, band, gain, cap)
    near = (d > 0) & (d < band)
    far = d >= band
    assert near.sum() > 50 and np.all(force[far] == 0.0) and np.all(np.isinf(signed[far]))
    np.testing.assert_allclose(signed[near], d[near], rtol=1e-12)
    normal = (p_robot[near] - p_env[near]) / d[near, None]
    want = np.minimum(gain * (band - d[near]), cap)[:, None] * normal
    np.testing.assert_allclose(force[near], want, rtol=1e-9, atol=1e-12)
    # Penetrating: pushed out along the penetration estimate, saturated or growing with depth.
    hit = np.flatnonzero(d == 0)[:5]
    depth, direction = keyhole.penetration(states[hit])
    np.testing.assert_allclose(signed[hit], -depth)
    mag = np.minimum(gain * (band + depth), cap)
    np.testing.assert_allclose(force[hit], mag[:, None] * direction, rtol=1e-12)
    for bad in [(0.0, 1.0, 1.0), (1.0, -1.0, 1.0), (1.0, 1.0, float("nan"))]:
        with pytest.raises(InputError):
            keyhole.contact_force(states[:1], *bad)
