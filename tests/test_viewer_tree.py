"""The tree layer's bounded streaming: chunks, merges, recolouring (a viser server, no browser)."""

from __future__ import annotations

import numpy as np
import pytest

viser = pytest.importorskip("viser")

from irrt.viewer.tree import FRESH, MERGE, TreeLayer, colors_of  # noqa: E402


@pytest.fixture()
def server():
    s = viser.ViserServer(host="127.0.0.1", port=0, verbose=False)
    yield s
    s.stop()


def batch(start, m, rng):
    parents = (
        np.array([max(0, start + i - 1 - int(rng.integers(0, 50))) for i in range(m)])
        if start or m
        else np.zeros(0)
    )
    if start == 0:
        parents[0] = -1
    return {
        "start": start,
        "states": rng.uniform(-5, 5, size=(m, 3)),
        "parents": parents,
        "collision_labels": rng.uniform(0, 1, m).astype(np.float32),
        "distance_labels": rng.uniform(0, 1, m).astype(np.float32),
    }


def test_a_big_tree_is_a_few_dozen_objects_and_each_frame_sends_at_most_a_fresh_chunk(server):
    rng = np.random.default_rng(0)
    tree = TreeLayer(server, size=10.0, overlay_z=0.5, space="se2")
    n = 0
    for m in [1] + [700] * 60 + [3000]:  # the last batch spans several chunks at once
        assert tree.add(batch(n, m, rng)) == m
        n += m
        assert tree.sent_nodes == n == tree.count
    assert tree.scene_objects() <= 2 * (MERGE + n // (FRESH * MERGE) + 1)
    pts = np.concatenate([c.points.points for c in tree.chunks()])
    assert len(pts) == n and np.allclose(pts[:, 2], 0.5)  # SE(2) drawn at the overlay height
    assert all(c.edges.vertices.shape == (2 * (c.stop - c.start), 3) for c in tree.chunks())
    with pytest.raises(ValueError):
        tree.add(batch(n + 5, 3, rng))  # not the continuation


def test_recolour_sends_only_changed_chunks_and_switches_label(server):
    rng = np.random.default_rng(1)
    tree = TreeLayer(server, size=10.0, overlay_z=0.0, space="se2")
    b = batch(0, 3 * FRESH + 10, rng)
    tree.add(b)
    assert tree.recolor(b) == 0
    b["collision_labels"][5] = (
        1.0 - b["collision_labels"][5] if abs(b["collision_labels"][5] - 0.5) > 0.1 else 1.0
    )
    assert tree.recolor(b) == 1
    tree.set_mode("distance")
    first = tree.chunks()[0]
    np.testing.assert_array_equal(
        first.points.colors, colors_of(b["distance_labels"][: first.stop], "distance")
    )
    tree.set_edges_visible(False)
    assert not any(c.edges.visible for c in tree.chunks())
    tree.reset()
    assert tree.count == 0 and tree.scene_objects() == 0
