"""The native core's numeric limits (exported by ``irrt._core``), for the readers' own checks (so their errors name
the file and the key).

- :data:`MIN_RESOLUTION` (``irrt_core::space::MIN_RESOLUTION``): the smallest
  motion-validation resolution, as a fraction of the extent; below it a
  motion's check count grows without bound and finally overflows into one
  that checks nothing.
- :data:`MAX_COORDINATE`, :data:`MIN_COORDINATE`
  (``irrt_core::collision::MAX_COORDINATE``/``MIN_COORDINATE``): the range of
  mesh coordinates (nonzero ones) within which the collision test's products
  neither overflow nor underflow; beyond it touching triangles were reported
  free.

``tests/test_limits.py`` checks that the native core refuses exactly past these values.
"""

from __future__ import annotations

import numpy as np

from irrt._core import MAX_COORDINATE, MIN_COORDINATE, MIN_RESOLUTION

__all__ = ["MAX_COORDINATE", "MIN_COORDINATE", "MIN_RESOLUTION", "coordinates_in_range"]


def coordinates_in_range(vertices: np.ndarray) -> bool:
    """Every coordinate finite and zero or within [MIN_COORDINATE, MAX_COORDINATE] in magnitude."""
    size = np.abs(np.asarray(vertices, dtype=np.float64))
    return bool(
        np.isfinite(size).all()
        and not ((size > MAX_COORDINATE) | ((size > 0) & (size < MIN_COORDINATE))).any()
    )
