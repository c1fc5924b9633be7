"""Polygons, ear clipping and the solids scenes are built from."""

from __future__ import annotations

import math

import numpy as np
import pytest
import trimesh
from hypothesis import given, settings
from hypothesis import strategies as st

from irrt.geometry import (as_polygon, cylinder, elliptic_cylinder, extrude, matrix_from_quaternion,
                           quaternion_from_matrix, rotation_about, signed_area, triangulate)  # fmt: skip

ARROW = [
    (-1.5, -0.4),
    (0.375, -0.4),
    (0.375, -0.7),
    (1.5, 0.0),
    (0.375, 0.7),
    (0.375, 0.4),
    (-1.5, 0.4),
]
COMB = [
    (0, 0),
    (5, 0),
    (5, 3),
    (4, 3),
    (4, 1),
    (3, 1),
    (3, 3),
    (2, 3),
    (2, 1),
    (1, 1),
    (1, 3),
    (0, 3),
]


def _covers(poly: np.ndarray, tris: np.ndarray) -> None:
    """The triangles are counter-clockwise, tile the polygon's area and lie inside it."""
    p = np.asarray(poly, dtype=float)
    a = p[tris[:, 1]] - p[tris[:, 0]]
    b = p[tris[:, 2]] - p[tris[:, 0]]
    areas = 0.5 * (a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0])
    assert np.all(areas > 0)
    assert areas.sum() == pytest.approx(abs(signed_area(p)), rel=1e-9)
    from matplotlib.path import Path

    centroids = p[tris].mean(axis=1)
    assert Path(p).contains_points(centroids).all()


@pytest.mark.parametrize(
    "poly", [ARROW, COMB, [(0, 0), (1, 0), (0, 1)], [(0, 0), (2, 0), (2, 2), (1, 1), (0, 2)]]
)
def test_ear_clipping_tiles_convex_and_concave_outlines(poly):
    tris = triangulate(poly)
    assert len(tris) <= len(poly) - 2  # fewer when clipping leaves a vertex on a straight line
    _covers(np.asarray(poly), tris)


def test_clockwise_outline_and_collinear_vertex():
    cw = ARROW[::-1]
    _covers(np.asarray(cw), triangulate(cw))
    square = [(0, 0), (1, 0), (2, 0), (2, 2), (0, 2)]  # (1, 0) on a straight edge
    tris = triangulate(square)
    _covers(np.asarray(square), tris)


@settings(max_examples=60, deadline=None)
@given(st.lists(st.floats(0.3, 3.0), min_size=3, max_size=24), st.floats(0.0, 6.28))
def test_star_shaped_polygons_triangulate_to_their_area(radii, phase):
    n = len(radii)
    angles = phase + 2 * np.pi * np.arange(n) / n
    poly = np.column_stack([np.cos(angles), np.sin(angles)]) * np.asarray(radii)[:, None]
    tris = triangulate(poly)
    _covers(poly, tris)


@pytest.mark.parametrize(
    ("poly", "why"),
    [
        ([(0, 0), (1, 0)], "at least 3"),
        ([(0, 0), (1, 0), (2, 0)], "zero area"),
        ([(0, 0), (1, 0), (1, 1), (1, 0), (0, 1)], "repeats"),
        ([(0, 0), (3, 3), (3, 0), (0, 1)], "not simple"),  # a bow tie
        ([(0, 0), (1, 0), (float("nan"), 1)], "NaN"),
    ],
)
def test_bad_polygons_are_refused_with_the_reason(poly, why):
    with pytest.raises(ValueError, match=why):
        as_polygon(poly)


def test_extrusion_is_closed_and_outward_with_the_right_volume():
    v, t = extrude(ARROW, -0.25, 0.25)
    m = trimesh.Trimesh(v, t, process=False)
    assert m.is_watertight and m.is_winding_consistent
    assert m.volume == pytest.approx(abs(signed_area(np.asarray(ARROW))) * 0.5)
    assert m.volume > 0  # outward normals
    v2, t2 = extrude(ARROW[::-1], -0.25, 0.25)  # the winding of the outline does not matter
    assert trimesh.Trimesh(v2, t2, process=False).volume == pytest.approx(m.volume)
    with pytest.raises(ValueError, match="z_low < z_high"):
        extrude(ARROW, 0.25, 0.25)


def test_cylinders_are_inscribed_and_oval_ones_follow_their_radii():
    v, t = cylinder(1.0, 2.0, 64)
    m = trimesh.Trimesh(v, t, process=False)
    assert m.is_watertight
    exact = math.pi * 2.0
    assert 0.99 * exact < m.volume < exact
    assert np.ptp(v, axis=0) == pytest.approx(
        [2.0, 2.0, 2.0]
    )  # 64 corners: the axes' ends are corners
    v, t = elliptic_cylinder(0.16, 0.09, 0.5, 48)
    assert np.ptp(v, axis=0) == pytest.approx([0.32, 0.18, 0.5])
    for bad in ((0.0, 1.0, 1.0), (1.0, -1.0, 1.0), (1.0, 1.0, 0.0)):
        with pytest.raises(ValueError):
            elliptic_cylinder(*bad)


@settings(max_examples=40, deadline=None)
@given(st.tuples(st.floats(-1, 1), st.floats(-1, 1), st.floats(-1, 1)).filter(lambda a: np.linalg.norm(a) > 1e-3),
       st.floats(-6.0, 6.0))  # fmt: skip
def test_rotations_and_quaternions_round_trip(axis, angle):
    r = rotation_about(axis, angle)
    np.testing.assert_allclose(r @ r.T, np.eye(3), atol=1e-12)
    assert np.linalg.det(r) == pytest.approx(1.0)
    k = np.asarray(axis) / np.linalg.norm(axis)
    np.testing.assert_allclose(r @ k, k, atol=1e-12)  # the axis is fixed
    q = quaternion_from_matrix(r)
    assert q[3] >= 0 and np.linalg.norm(q) == pytest.approx(1.0)
    np.testing.assert_allclose(matrix_from_quaternion(q), r, atol=1e-9)
