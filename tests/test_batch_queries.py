"""Batched queries (Problem.is_valid, Problem.check_motions): the answers of single queries,
on any number of threads."""

from __future__ import annotations

import numpy as np
import pytest

import irrt


@pytest.mark.parametrize("fixture", ["slot", "keyhole"])
def test_check_motions_answers_as_single_motion_checks(fixture, request):
    problem = request.getfixturevalue(fixture)
    # Above the native parallel threshold (2048), so the threaded path runs.
    a = problem.sample_uniform(2600, 5)
    far = problem.sample_uniform(2600, 6)
    b = np.array([problem.native.interpolate(x, y, 0.2) for x, y in zip(a, far)])
    single = np.array(
        [problem.is_valid(x)[0] and problem.native.check_motion(x, y) for x, y in zip(a, b)]
    )
    assert single.any() and not single.all(), "some motions valid, some not"
    for threads in (1, 2, 3, None):
        assert np.array_equal(problem.check_motions(a, b, threads=threads), single)
        assert np.array_equal(problem.is_valid(a, threads=threads), problem.is_valid(a, threads=1))


def test_check_motions_rejects_unequal_or_malformed_batches(slot):
    a = slot.sample_uniform(4, 1)
    with pytest.raises(irrt.InputError, match="to_states"):
        slot.check_motions(a, a[:3])
    with pytest.raises(irrt.InputError, match="from_states"):
        slot.check_motions(np.zeros((2, 2)), a[:2])
