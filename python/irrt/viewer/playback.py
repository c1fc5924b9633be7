"""The path layer: once solved, the path, a play/pause animation along it, simplify and export.

The animation moves a ghost of the object along the path at a constant
C-space speed (the path takes ``duration_s`` to play), stepped by the
viewer's update thread. "Simplify" shortcuts the path with
:func:`irrt.simplify` (the simplifier ``irrt plan --simplify`` uses) and
keeps the result only if it re-validates; "export" writes the path in OMPL's ``.path`` layout.
"""

from __future__ import annotations

import io
import time

import numpy as np
import viser

from irrt.devices.metric import Metric, PathCursor
from irrt.planning import simplify
from irrt.problem import Problem
from irrt.viewer.scene import MESH, problem_meshes

PATH_COLOR = (150, 60, 220)


def path_text(path: np.ndarray) -> str:
    """The ``.path`` text of ``path`` (as :func:`irrt.io.pathfile.write_path` writes it)."""
    buf = io.StringIO()
    for row in np.asarray(path, dtype=np.float64).tolist():
        buf.write(" ".join(repr(v) for v in row) + "\n")
    return buf.getvalue()


class PathLayer:
    """Owns ``/path``; ``show`` a solution, ``step`` the animation each frame."""

    def __init__(
        self,
        server: viser.ViserServer,
        problem: Problem,
        metric: Metric,
        *,
        size: float,
        overlay_z: float,
    ) -> None:
        self.server = server
        self.problem = problem
        self.metric = metric
        self.size = size
        self.overlay_z = overlay_z
        self.path: np.ndarray | None = None
        self.cursor: PathCursor | None = None
        self.playing = False
        self.duration_s = 8.0
        self._s = 0.0
        self._last: float | None = None
        self.simplified = False
        self.line: viser.LineSegmentsHandle | None = None
        (rv, rt), _ = problem_meshes(problem)
        self.ghost = server.scene.add_mesh_simple(
            "/path/ghost", rv, rt, color=PATH_COLOR, opacity=0.75, visible=False, **MESH
        )

    def show(self, path: np.ndarray) -> None:
        """Draws ``path`` (n, state_len) and parks the ghost at its start."""
        self.path = np.asarray(path, dtype=np.float64)
        self.cursor = PathCursor(self.problem, self.path)
        pts = np.array([self.metric.pose(q)[0] for q in self.path], dtype=np.float32)
        if self.metric.space == "se2":
            pts[:, 2] = self.overlay_z
        segs = (
            np.stack([pts[:-1], pts[1:]], axis=1)
            if len(pts) > 1
            else np.zeros((1, 2, 3), np.float32)
        )
        if self.line is not None:
            self.line.remove()
        self.line = self.server.scene.add_line_segments(
            "/path/line", segs, PATH_COLOR, thickness=3.0, thickness_units="screen"
        )
        self._s, self._last = 0.0, None
        self._place(self.path[0])
        self.ghost.visible = True

    def clear(self) -> None:
        self.path, self.cursor, self.playing, self.simplified = None, None, False, False
        if self.line is not None:
            self.line.remove()
            self.line = None
        self.ghost.visible = False

    def _place(self, q: np.ndarray) -> None:
        pos, wxyz = self.metric.pose(q)
        with self.server.atomic():
            self.ghost.position = pos
            self.ghost.wxyz = wxyz

    def toggle(self) -> bool:
        """Play/pause; playing from the end starts over. Returns whether it plays."""
        if self.cursor is None:
            return False
        self.playing = not self.playing
        if self.playing and self._s >= self.cursor.length:
            self._s = 0.0
        self._last = None
        return self.playing

    def step(self) -> None:
        """Advances the animation (called every frame)."""
        if not self.playing or self.cursor is None:
            return
        now = time.monotonic()
        if self._last is not None and self.cursor.length > 0:
            self._s += (now - self._last) * self.cursor.length / self.duration_s
        self._last = now
        if self._s >= self.cursor.length:
            self._s, self.playing = self.cursor.length, False
        self._place(self.cursor.state_at(self._s))

    def simplify(self, seed: int = 0) -> str:
        """Shortcuts the shown path natively; returns a message for the user."""
        if self.path is None:
            return "no path yet"
        before = self.problem.path_length(self.path)
        shorter = simplify(self.problem, self.path, seed=seed)
        check = self.problem.validate_path(shorter)
        if not check.valid:
            return f"the simplified path failed validation ({check.describe()}); kept the original"
        self.show(shorter)
        self.simplified = True
        return f"simplified: {len(shorter)} states, length {before:.3f} → {self.problem.path_length(shorter):.3f}"
