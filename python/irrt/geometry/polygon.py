"""Simple 2D polygons: checks and ear-clipping triangulation (no shapely).

Scene files describe extruded outlines (the labyrinth's arrow, wall
profiles) as 2D polygons; the collision checker needs triangles. Ear
clipping is enough for the few hundred vertices a hand-written outline has
(O(n^2) to O(n^3) on pathological inputs), and it is exact on the outlines we
care about: every triangle it emits lies inside the polygon.
"""

from __future__ import annotations

import numpy as np

from irrt.limits import MAX_COORDINATE

#: Relative tolerance (times the squared size of the polygon) under which a
#: cross product counts as zero: collinear vertices, zero-area polygons.
_REL_EPS = 1e-12


def as_polygon(points: object) -> np.ndarray:
    """``points`` as an (n, 2) float64 array, or ValueError saying why it is not a usable polygon.

    A usable polygon has at least 3 finite vertices, no repeated vertex, a
    non-zero area and no two edges crossing or touching (other than
    neighbours at their shared corner).
    """
    try:
        p = np.asarray(points, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError("polygon must be a list of [x, y] pairs") from None
    if p.ndim != 2 or p.shape[1] != 2:
        raise ValueError(f"polygon must be a list of [x, y] pairs, got shape {p.shape}")
    if len(p) >= 2 and np.array_equal(p[0], p[-1]):
        p = p[:-1]  # a closed ring written with its first vertex repeated
    if len(p) < 3:
        raise ValueError(f"polygon needs at least 3 vertices, got {len(p)}")
    if not np.all(np.isfinite(p)):
        raise ValueError("polygon has NaN or infinite coordinates")
    if np.abs(p).max() > MAX_COORDINATE:  # also keeps the area test below from overflowing
        raise ValueError(
            f"polygon has coordinates beyond ±{MAX_COORDINATE:g} (the collision checker's range)"
        )
    if len(np.unique(p, axis=0)) != len(p):
        raise ValueError("polygon repeats a vertex")
    scale = float(np.ptp(p, axis=0).max()) ** 2
    if abs(signed_area(p)) <= _REL_EPS * scale:
        raise ValueError("polygon has zero area")
    crossing = None if _is_convex(p) else _first_crossing(p)
    if crossing is not None:
        i, j = crossing
        raise ValueError(f"polygon is not simple: edges {i} and {j} intersect")
    return p


def signed_area(p: np.ndarray) -> float:
    """Shoelace area: positive for counter-clockwise vertex order."""
    x, y = p[:, 0], p[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y))


def _is_convex(p: np.ndarray) -> bool:
    """Strictly convex and winding once: then it is simple (the O(n^2) edge test is skipped)."""
    d = np.roll(p, -1, axis=0) - p
    turns = d[:, 0] * np.roll(d[:, 1], -1) - d[:, 1] * np.roll(d[:, 0], -1)
    if not (np.all(turns > 0) or np.all(turns < 0)):
        return False
    heading = np.arctan2(d[:, 1], d[:, 0])
    total = np.sum((np.roll(heading, -1) - heading + np.pi) % (2 * np.pi) - np.pi)
    return bool(abs(abs(total) - 2 * np.pi) < 1e-6)


def _cross(o: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    return float((a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]))


def _segments_touch(a: np.ndarray, b: np.ndarray, c: np.ndarray, d: np.ndarray, eps: float) -> bool:
    """Closed segments ab and cd intersect (collinear overlaps included)."""
    d1, d2 = _cross(c, d, a), _cross(c, d, b)
    d3, d4 = _cross(a, b, c), _cross(a, b, d)
    if ((d1 > eps and d2 < -eps) or (d1 < -eps and d2 > eps)) and (
        (d3 > eps and d4 < -eps) or (d3 < -eps and d4 > eps)
    ):
        return True

    def on(p: np.ndarray, q: np.ndarray, r: np.ndarray, cr: float) -> bool:  # r on segment pq
        return (
            abs(cr) <= eps
            and min(p[0], q[0]) <= r[0] <= max(p[0], q[0])
            and min(p[1], q[1]) <= r[1] <= max(p[1], q[1])
        )

    return on(c, d, a, d1) or on(c, d, b, d2) or on(a, b, c, d3) or on(a, b, d, d4)


def _first_crossing(p: np.ndarray) -> tuple[int, int] | None:
    """The first pair of non-adjacent edges that touch, else None (O(n^2), fine for outlines)."""
    n = len(p)
    eps = _REL_EPS * float(np.ptp(p, axis=0).max()) ** 2
    for i in range(n):
        a, b = p[i], p[(i + 1) % n]
        for j in range(i + 1, n):
            if j == i + 1 or (i == 0 and j == n - 1):
                continue  # neighbours share a corner by construction
            if _segments_touch(a, b, p[j], p[(j + 1) % n], eps):
                return i, j
    return None


def triangulate(points: object) -> np.ndarray:
    """Ear-clipping triangulation of a simple polygon: (n - 2 or fewer, 3) int64 indices, counter-clockwise.

    Vertices in the middle of a straight edge are clipped without emitting a
    (zero-area) triangle, so the result may have fewer than n - 2 rows.
    Raises ValueError for a polygon :func:`as_polygon` refuses.
    """
    p = as_polygon(points)
    n = len(p)
    order = list(range(n)) if signed_area(p) > 0 else list(range(n - 1, -1, -1))
    if _is_convex(p):  # every corner is an ear: a fan (cylinders' polygons take this path)
        return np.array(
            [(order[0], order[i], order[i + 1]) for i in range(1, n - 1)], dtype=np.int64
        )
    eps = _REL_EPS * float(np.ptp(p, axis=0).max()) ** 2
    triangles: list[tuple[int, int, int]] = []
    guard = 0
    i = 0
    while len(order) > 3:
        m = len(order)
        a, b, c = order[(i - 1) % m], order[i % m], order[(i + 1) % m]
        turn = _cross(p[a], p[b], p[c])
        if abs(turn) <= eps:
            # b lies on the straight line a-c: dropping it changes nothing.
            del order[i % m]
            guard = 0
            continue
        if turn > 0 and not _any_inside(p, order, a, b, c, eps):
            triangles.append((a, b, c))
            del order[i % m]
            guard = 0
            continue
        i = (i + 1) % m
        guard += 1
        if guard > m:  # cannot happen for a simple polygon (two-ears theorem); be loud if it does
            raise ValueError("polygon could not be triangulated (numerically degenerate)")
    a, b, c = order
    if abs(_cross(p[a], p[b], p[c])) > eps:
        triangles.append((a, b, c))
    return np.array(triangles, dtype=np.int64).reshape(-1, 3)


def _any_inside(p: np.ndarray, order: list[int], a: int, b: int, c: int, eps: float) -> bool:
    """Some other remaining vertex lies inside or on the ear (a, b, c) (counter-clockwise)."""
    pa, pb, pc = p[a], p[b], p[c]
    for k in order:
        if k in (a, b, c):
            continue
        q = p[k]
        if np.array_equal(q, pa) or np.array_equal(q, pb) or np.array_equal(q, pc):
            continue
        if _cross(pa, pb, q) >= -eps and _cross(pb, pc, q) >= -eps and _cross(pc, pa, q) >= -eps:
            return True
    return False
