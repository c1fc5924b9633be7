"""``irrt.simplify`` / ``irrt._core.simplify``: shortcut any valid path; the result is FCL-valid and no longer."""

from __future__ import annotations

import numpy as np
import pytest

import irrt
from irrt import _core
from fcl_reference import FclChecker

BUDGET = 200_000  # iterations: the planners stop on counts in tests, never on time


@pytest.fixture(scope="module")
def slot_path(slot):
    raw = irrt.plan(slot, "rrt", seed=5, max_iterations=BUDGET)
    assert raw.solved, raw.status
    return raw.path


def test_simplified_path_is_valid_under_fcl_and_no_longer(slot, slot_path):
    short = irrt.simplify(slot, slot_path, seed=5)
    assert short.shape[1] == 3 and 2 <= len(short) <= len(slot_path)
    assert slot.path_length(short) <= slot.path_length(slot_path)
    np.testing.assert_array_equal(short[0], slot_path[0])
    np.testing.assert_array_equal(short[-1], slot_path[-1])
    assert FclChecker(slot).path_is_valid(slot, short)


def test_same_simplifier_as_plan_with_simplify(slot, slot_path):
    planned = irrt.plan(slot, "rrt", seed=5, max_iterations=BUDGET, simplify=True)
    # plan(simplify=True) shortcuts with the planner's seed: the same call, the same path.
    np.testing.assert_array_equal(irrt.simplify(slot, slot_path, seed=5), planned.path)
    np.testing.assert_array_equal(
        irrt.simplify(slot, slot_path, seed=9), irrt.simplify(slot, slot_path, seed=9)
    )


def test_se3_path_and_a_list_input(keyhole):
    raw = irrt.plan(keyhole, "rrtconnect", seed=2, max_iterations=BUDGET)
    assert raw.solved, raw.status
    short = irrt.simplify(keyhole, raw.path.tolist())
    assert keyhole.path_length(short) <= raw.path_length
    assert FclChecker(keyhole).path_is_valid(keyhole, short)
    np.testing.assert_allclose(np.linalg.norm(short[:, 3:7], axis=1), 1.0, atol=1e-9)


def test_a_path_too_short_to_shortcut_comes_back_unchanged(slot, slot_path):
    two = slot_path[[0, 1]]
    np.testing.assert_array_equal(irrt.simplify(slot, two), two)


def test_bad_input_raises_input_errors_naming_the_path(slot, slot_path):
    nan = slot_path.copy()
    nan[2, 1] = np.nan
    blocked = slot_path.copy()
    samples = slot.sample_uniform(200, seed=1)
    blocked[1] = samples[~slot.is_valid(samples)][0]  # a state in collision
    for native in (True, False):
        call = (
            (lambda p: _core.simplify(slot.native, p))
            if native
            else (lambda p: irrt.simplify(slot, p))
        )
        with pytest.raises(irrt.InputError, match="3") as e:
            call(slot_path[:, :2].copy())
        assert e.value.field == "path"
        with pytest.raises(irrt.InputError, match="NaN") as e:
            call(nan)
        assert e.value.field == "path"
        with pytest.raises(irrt.InputError, match="not a valid path") as e:
            call(blocked)
        assert e.value.field == "path"
    with pytest.raises(irrt.InputError, match="2-D float64") as e:
        _core.simplify(slot.native, slot_path[0].copy())
    with pytest.raises(irrt.InputError, match="2-D float64"):
        _core.simplify(slot.native, slot_path.astype(np.float32))
    with pytest.raises(irrt.InputError, match="non-negative") as e:
        irrt.simplify(slot, slot_path, seed=-1)
    assert e.value.field == "seed"
