"""The tree layer: nodes as a point cloud coloured by a label, edges as line segments.

Streamed incrementally with bounded work per frame: only the nodes added
since the last frame are read (``Session.nodes(since=k)``) and appended to a
small *fresh* chunk, the only one re-sent while it fills. A full fresh chunk
is sealed; every ``MERGE`` sealed chunks are merged into one big chunk — so
the browser holds a few dozen scene objects for a 100k-node tree, and a
frame sends at most ``FRESH`` nodes. Labels change in place as nodes are
extended, so :meth:`TreeLayer.recolor` refreshes the colours of the chunks
whose colours changed, every few seconds.

Edges are drawn as GL lines — a wireframe mesh of degenerate triangles
``(parent, node, node)`` — rather than viser's screen-space "fat" line
segments: those are instanced quads with a heavy shader, and 100k of them
render at under 1 frame/s in software WebGL (the headless tests, a laptop
without a GPU) against ~35 frames/s for the wireframe.

Colours: the collision label (green 0 → yellow → red 1, the paper's visual
hint of where extensions fail), the distance label (bright near the goal,
dark far from it), or the tree (I-RRT-Connect: the start's blue, the goal's
orange). :meth:`TreeLayer.mark_bridge` highlights where the two trees met.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import viser

FRESH = 1024
MERGE = 16
EDGE = (120, 130, 150)
MODES = ("collision", "distance", "tree")
#: The start tree's and the goal tree's colours (mode "tree"), and the bridge's.
TREE_COLORS = np.array([[40, 110, 230], [240, 140, 30]], dtype=np.uint8)
BRIDGE = (250, 30, 200)


def _lut(mode: str) -> np.ndarray:
    """A 256-entry uint8 RGB table for a label in [0, 1] (mode "tree": the side, 0 or 1)."""
    x = np.linspace(0.0, 1.0, 256)
    if mode == "tree":
        return TREE_COLORS[(x >= 0.5).astype(np.int64)]
    if mode == "collision":
        r = np.clip(2.0 * x, 0, 1) * 225 + 30
        g = np.clip(2.0 * (1.0 - x), 0, 1) * 170 + 30
        b = np.full_like(x, 50.0)
        return np.stack([r, g, b], axis=1).astype(np.uint8)
    from matplotlib import colormaps

    return (colormaps["viridis"](1.0 - x)[:, :3] * 255).astype(np.uint8)


LUTS = {m: _lut(m) for m in MODES}


def colors_of(labels: np.ndarray, mode: str) -> np.ndarray:
    """(n, 3) uint8 colours of labels in [0, 1]."""
    i = np.clip((np.asarray(labels, dtype=np.float32) * 255.0 + 0.5).astype(np.int32), 0, 255)
    return LUTS[mode][i]


class _Growing:
    """An append-only array with amortised doubling (no per-frame reallocation)."""

    def __init__(self, width: int, dtype: type) -> None:
        self.data: np.ndarray = (
            np.zeros((1024, width), dtype=dtype) if width else np.zeros(1024, dtype=dtype)
        )
        self.n = 0

    def extend(self, rows: np.ndarray) -> None:
        m = len(rows)
        if self.n + m > len(self.data):
            cap = max(len(self.data) * 2, self.n + m)
            new = np.zeros((cap, *self.data.shape[1:]), dtype=self.data.dtype)
            new[: self.n] = self.data[: self.n]
            self.data = new
        self.data[self.n : self.n + m] = rows
        self.n += m

    def view(self, a: int = 0, b: int | None = None) -> np.ndarray:
        return self.data[a : self.n if b is None else b]


@dataclass
class _Chunk:
    start: int
    stop: int
    points: viser.PointCloudHandle
    edges: viser.MeshHandle | None
    colors: np.ndarray  # what the browser shows, to send only changes


class TreeLayer:
    """Owns the tree's scene objects under ``/tree``; driven by the update thread only."""

    def __init__(
        self, server: viser.ViserServer, *, size: float, overlay_z: float, space: str
    ) -> None:
        self.server = server
        self.point_size = 0.006 * size
        self.overlay_z = overlay_z
        self.space = space
        self.mode = "collision"
        self.show_edges = True
        self._generation = 0
        self.reset()

    def reset(self) -> None:
        """Removes every node (a new planner run)."""
        for c in getattr(self, "_sealed", []) + getattr(self, "_big", []):
            self._remove(c)
        if (fresh := getattr(self, "_fresh", None)) is not None:
            self._remove(fresh)
        self._pos = _Growing(3, np.float32)
        self._parent_pos = _Growing(3, np.float32)
        self._labels = {m: _Growing(0, np.float32) for m in MODES}
        self._sealed: list[_Chunk] = []
        self._big: list[_Chunk] = []
        self._fresh: _Chunk | None = None
        if (bridge := getattr(self, "_bridge", None)) is not None:
            bridge.remove()
        self._bridge: viser.PointCloudHandle | None = None
        self._generation += 1
        self.sent_nodes = 0

    @property
    def count(self) -> int:
        return self._pos.n

    def scene_objects(self) -> int:
        return 2 * (len(self._sealed) + len(self._big) + (self._fresh is not None))

    # ------------------------------------------------------------ streaming
    def positions(self, states: np.ndarray) -> np.ndarray:
        """Display positions of states: SE(2) at the overlay height, SE(3) their translation."""
        if self.space == "se2":
            return np.column_stack(
                [states[:, 0], states[:, 1], np.full(len(states), self.overlay_z)]
            ).astype(np.float32)
        return np.ascontiguousarray(states[:, :3], dtype=np.float32)

    def add(self, batch: dict) -> int:
        """Appends a ``Session.nodes(since=count)`` batch; returns how many nodes were new."""
        start = int(batch["start"])
        if start != self._pos.n:  # not the continuation (a new run): the caller resets first
            raise ValueError(f"batch starts at {start}, the layer holds {self._pos.n}")
        states = batch["states"]
        m = len(states)
        if m == 0:
            return 0
        pos = self.positions(states)
        parents = np.asarray(batch["parents"], dtype=np.int64)
        self._pos.extend(pos)
        all_pos = self._pos.view()
        ppos = np.where((parents >= 0)[:, None], all_pos[np.clip(parents, 0, None)], pos)
        self._parent_pos.extend(ppos)
        self._labels["collision"].extend(batch["collision_labels"])
        self._labels["distance"].extend(batch["distance_labels"])
        sides = batch["sides"] if "sides" in batch else np.zeros(m, dtype=np.uint8)
        self._labels["tree"].extend(np.asarray(sides, dtype=np.float32))
        self._flush_fresh()
        return m

    def _edge_mesh(self, a: int, b: int) -> tuple[np.ndarray, np.ndarray]:
        """Vertices and faces whose wireframe is the edges of nodes ``a..b``."""
        m = b - a
        vertices = np.concatenate([self._parent_pos.view(a, b), self._pos.view(a, b)])
        i = np.arange(m, dtype=np.uint32)
        return vertices, np.stack([i, i + m, i + m], axis=1)

    def _make(self, a: int, b: int, tag: str) -> _Chunk:
        colors = colors_of(self._labels[self.mode].view(a, b), self.mode)
        name = f"/tree/g{self._generation}/{tag}{a}"
        points = self.server.scene.add_point_cloud(
            f"{name}/nodes",
            self._pos.view(a, b),
            colors,
            point_size=self.point_size,
            point_shape="circle",
            precision="float32",
        )
        vertices, faces = self._edge_mesh(a, b)
        edges = self.server.scene.add_mesh_simple(
            f"{name}/edges",
            vertices,
            faces,
            color=EDGE,
            wireframe=True,
            cast_shadow=False,
            receive_shadow=False,
            visible=self.show_edges,
        )
        return _Chunk(a, b, points, edges, colors)

    def _remove(self, c: _Chunk) -> None:
        c.points.remove()
        if c.edges is not None:
            c.edges.remove()

    def _flush_fresh(self) -> None:
        n = self._pos.n
        while True:
            a = self._fresh.start if self._fresh is not None else self._sealed_end()
            b = min(n, a + FRESH)
            if b <= a or (self._fresh is not None and self._fresh.stop == b):
                break
            if self._fresh is None:
                self._fresh = self._make(a, b, "f")
            else:  # re-send the fresh chunk with its new nodes
                f = self._fresh
                f.colors = colors_of(self._labels[self.mode].view(a, b), self.mode)
                with self.server.atomic():
                    f.points.points = self._pos.view(a, b)
                    f.points.colors = f.colors
                    if f.edges is not None:
                        f.edges.vertices, f.edges.faces = self._edge_mesh(a, b)
                f.stop = b
            self.sent_nodes = b
            if b - a < FRESH:
                break
            self._sealed.append(self._fresh)  # full: seal it, start the next
            self._fresh = None
            if len(self._sealed) >= MERGE:
                self._merge()
            if b == n:
                break

    def _sealed_end(self) -> int:
        if self._sealed:
            return self._sealed[-1].stop
        return self._big[-1].stop if self._big else 0

    def _merge(self) -> None:
        a, b = self._sealed[0].start, self._sealed[-1].stop
        big = self._make(a, b, "b")
        for c in self._sealed:
            self._remove(c)
        self._sealed = []
        self._big.append(big)

    def mark_bridge(self, bridge: tuple[int, int] | None) -> bool:
        """Highlights the path's join of the two trees (``Feedback.bridge``), once; true when drawn."""
        if bridge is None or self._bridge is not None or max(bridge) >= self._pos.n:
            return False
        at = self._pos.view()[list(bridge)]
        self._bridge = self.server.scene.add_point_cloud(
            f"/tree/g{self._generation}/bridge", at, np.array([BRIDGE, BRIDGE], dtype=np.uint8),
            point_size=4.0 * self.point_size, point_shape="circle", precision="float32",
        )  # fmt: skip
        return True

    # ------------------------------------------------------------ colours
    def chunks(self) -> list[_Chunk]:
        return self._big + self._sealed + ([self._fresh] if self._fresh is not None else [])

    def set_mode(self, mode: str) -> None:
        if mode not in MODES:
            raise ValueError(f"unknown colour mode {mode!r}")
        self.mode = mode
        self._recolor_all(force=True)

    def set_edges_visible(self, visible: bool) -> None:
        self.show_edges = visible
        for c in self.chunks():
            if c.edges is not None:
                c.edges.visible = visible

    def recolor(self, batch: dict) -> int:
        """Takes the current labels of every node (``Session.labels()``); returns chunks re-sent."""
        n = min(len(batch["collision_labels"]), self._pos.n)
        self._labels["collision"].view()[:n] = batch["collision_labels"][:n]
        self._labels["distance"].view()[:n] = batch["distance_labels"][:n]
        return self._recolor_all(force=False)

    def _recolor_all(self, *, force: bool) -> int:
        sent = 0
        for c in self.chunks():
            colors = colors_of(self._labels[self.mode].view(c.start, c.stop), self.mode)
            if force or not np.array_equal(colors, c.colors):
                c.colors = colors
                c.points.colors = colors
                sent += 1
        return sent
