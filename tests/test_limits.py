"""irrt.limits mirrors the native core's limits: the core accepts values at them and refuses values just past them."""

from __future__ import annotations

import math

import numpy as np
import pytest

from irrt.errors import InputError, MeshError
from irrt.geometry import box
from irrt.limits import MAX_COORDINATE, MIN_COORDINATE, MIN_RESOLUTION, coordinates_in_range
from irrt.problem import Problem


def problem(vertex: float = 1.0, resolution: float = 0.01) -> Problem:
    v, t = box((-1, -1, -1), (1, 1, 1))
    v = np.vstack([v, [[vertex, 0.0, 5.0]]])
    t = np.vstack([t, [[0, 1, len(v) - 1]]])
    return Problem.from_arrays(space="se2", bounds_low=[-10, -10], bounds_high=[10, 10], robot=box((-0.1,) * 3, (0.1,) * 3),
                               environment=(v, t), start=[5, 5, 0], goal=[-5, 5, 0], resolution=resolution)  # fmt: skip


@pytest.mark.parametrize("c", [MAX_COORDINATE, -MAX_COORDINATE, MIN_COORDINATE, -MIN_COORDINATE])
def test_coordinates_at_the_limits_are_accepted_and_just_past_them_refused(c):
    assert coordinates_in_range(np.array([c])) and problem(vertex=c).native.env_triangles == 13
    past = math.nextafter(c, math.copysign(math.inf, c) if abs(c) == MAX_COORDINATE else 0.0)
    assert not coordinates_in_range(np.array([past]))
    with pytest.raises(MeshError, match="out of range"):
        problem(vertex=past)


def test_the_resolution_limit_is_the_native_one():
    assert problem(resolution=MIN_RESOLUTION).native.resolution == MIN_RESOLUTION
    with pytest.raises(InputError, match=r"must be in \[1e-6, 1\]") as e:
        problem(resolution=math.nextafter(MIN_RESOLUTION, 0.0))
    assert e.value.field == "resolution"
