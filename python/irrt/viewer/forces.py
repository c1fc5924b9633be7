"""The forces layer: ``Fa`` as an arrow, the centre of mass, the sampling ellipse, the user's trace.

- ``Fa`` (the paper's visual pseudo-force, §V-A) is drawn from the user's
  object at true scale: with the default gain it points at the centre of
  mass of the ``p`` nearest nodes, which is drawn too.
- The sampling area (§V-B, Fig. 3): the ``irrt`` sampler's Gaussian is σ
  across and ``σ + |Fr|`` along ``Fr`` in metric tangent coordinates; the
  ellipse shown is the 2σ contour of its translation marginal (SE(3): the
  three principal sections of the ellipsoid). MAG/PATH samplers show their
  isotropic σ circle; ``uniform`` shows none.
- The user's trace: where the object has been, decimated to a bounded
  number of points.
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np
import viser

from irrt._core import Feedback
from irrt.devices.metric import Metric

FA_COLOR = (220, 40, 160)
COM_COLOR = (220, 40, 160)
ELLIPSE_COLOR = (40, 120, 255)
TRACE_COLOR = (255, 120, 0)
TRACE_MAX = 4000


def sampling_covariance(fr: np.ndarray, sigma: float, sampler: str, dims: int) -> np.ndarray | None:
    """Covariance of the sampler's translation marginal (dims × dims), or None (uniform)."""
    if sampler == "uniform":
        return None
    cov = sigma * sigma * np.eye(dims)
    norm = float(np.linalg.norm(fr))
    if sampler == "irrt" and norm > 0:
        s = 1.0 + norm / sigma
        u = np.asarray(fr[:dims], dtype=np.float64) / norm
        cov += sigma * sigma * (s * s - 1.0) * np.outer(u, u)
    return cov


def ellipse_segments(
    centre: np.ndarray, cov: np.ndarray, *, k: float = 2.0, n: int = 64
) -> np.ndarray:
    """(m, 2, 3) line segments of the k-σ contour(s) of a 2×2 or 3×3 covariance around ``centre``."""
    vals, vecs = np.linalg.eigh(cov)
    radii = k * np.sqrt(np.clip(vals, 0, None))
    t = np.linspace(0, 2 * np.pi, n + 1)
    loops = []
    pairs = [(0, 1)] if len(vals) == 2 else [(0, 1), (1, 2), (0, 2)]
    for i, j in pairs:
        pts = np.outer(np.cos(t), radii[i] * vecs[:, i]) + np.outer(
            np.sin(t), radii[j] * vecs[:, j]
        )
        if len(vals) == 2:
            pts = np.column_stack([pts, np.zeros(len(t))])
        pts = pts + centre
        loops.append(np.stack([pts[:-1], pts[1:]], axis=1))
    return np.concatenate(loops).astype(np.float32)


def add_arrow(scene: Any, name: str, color: tuple[int, int, int], size: float) -> Any:
    """A hidden one-arrow handle, its thickness scaled to the scene (``Fa``, the contact force)."""
    r = 0.004 * size
    return scene.add_arrows(name, np.zeros((1, 2, 3), np.float32), color, shaft_radius=r,
                            head_radius=2.5 * r, head_length=6 * r, visible=False)  # fmt: skip


def add_lines(scene: Any, name: str, color: tuple[int, int, int], thickness: float = 2.0) -> Any:
    """A hidden line-segments handle of ``thickness`` screen pixels."""
    return scene.add_line_segments(name, np.zeros((1, 2, 3), np.float32), color, thickness=thickness,
                                   thickness_units="screen", visible=False)  # fmt: skip


class ForcesLayer:
    """Owns ``/forces``; driven by the update thread only."""

    def __init__(
        self, server: viser.ViserServer, metric: Metric, *, size: float, overlay_z: float
    ) -> None:
        self.server = server
        self.metric = metric
        self.size = size
        self.overlay_z = overlay_z
        scene = server.scene
        self.fa = add_arrow(scene, "/forces/fa", FA_COLOR, size)
        self.com = scene.add_icosphere(
            "/forces/com", radius=0.008 * size, color=COM_COLOR, visible=False
        )
        self.ellipse = add_lines(scene, "/forces/ellipse", ELLIPSE_COLOR)
        self.trace = add_lines(scene, "/forces/trace", TRACE_COLOR)
        self._trace: list[np.ndarray] = []
        self._trace_dirty = False
        self._trace_sent = 0.0
        self.show_ellipse = True
        self._last_key: tuple | None = None

    def _at(self, q: np.ndarray) -> np.ndarray:
        p = self.metric.pose(q)[0]
        if self.metric.space == "se2":
            p[2] = self.overlay_z
        return p

    def update(self, q_user: np.ndarray | None, fb: Feedback, sigma: float, sampler: str) -> None:
        """Redraws from the latest feedback; ``q_user``: the device's pose (None: no user yet)."""
        if q_user is None:
            for h in (self.fa, self.com, self.ellipse):
                h.visible = False
            return
        p = self._at(q_user)
        key = (
            p.tobytes(),
            np.asarray(fb["fa"]).tobytes(),
            np.asarray(fb["fr"]).tobytes(),
            str(fb.get("com")),
            sigma,
            sampler,
            self.show_ellipse,
        )
        if (
            key == self._last_key
        ):  # nothing moved: send nothing (a paused planner costs the browser nothing)
            return
        self._last_key = key
        fa_t = self.metric.translation(np.asarray(fb["fa"], dtype=np.float64))
        with self.server.atomic():
            if float(np.linalg.norm(fa_t)) > 1e-4 * self.size:
                self.fa.points = np.array([[p, p + fa_t]], dtype=np.float32)
                self.fa.visible = True
            else:
                self.fa.visible = False
            com = fb.get("com")
            if com is not None:
                self.com.position = self._at(np.asarray(com))
                self.com.visible = True
            else:
                self.com.visible = False
            dims = 2 if self.metric.space == "se2" else 3
            cov = sampling_covariance(np.asarray(fb["fr"], dtype=np.float64), sigma, sampler, dims)
            if cov is None or not self.show_ellipse:
                self.ellipse.visible = False
            else:
                self.ellipse.points = ellipse_segments(p, cov)
                self.ellipse.visible = True
        self._extend_trace(p)

    def _extend_trace(self, p: np.ndarray) -> None:
        tr = self._trace
        if not tr or float(np.linalg.norm(p - tr[-1])) > 0.004 * self.size:
            tr.append(p.copy())
            self._trace_dirty = True
            if len(tr) > TRACE_MAX:
                self._trace = tr[::2] if len(tr) % 2 else tr[::2] + [tr[-1]]
        now = time.monotonic()
        if self._trace_dirty and len(self._trace) >= 2 and now - self._trace_sent > 0.3:
            pts = np.array(self._trace, dtype=np.float32)
            self.trace.points = np.stack([pts[:-1], pts[1:]], axis=1)
            self.trace.visible = True
            self._trace_dirty, self._trace_sent = False, now

    def clear_trace(self) -> None:
        self._trace = []
        self.trace.visible = False
