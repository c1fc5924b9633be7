"""The contact layer: the user's clearance, its closest points and the contact force (issue: contact).

At each frame, for the user's pose:

- the clearance ``d`` to the environment (:meth:`Problem.distance`, exact),
  for the readout, and the segment between the two closest points while
  the object is within ``SEGMENT_BANDS`` contact bands of an obstacle (a
  segment across the scene says nothing);
- the contact force a haptic driver gets on the UDP device
  (:class:`irrt.devices.contact.ContactSpring`, same defaults) as an arrow
  from the object, at true scale;
- the object's colour says where it is: free, in the contact band, or
  penetrating (:class:`SceneLayer`).

A penetrating pose costs the penetration estimate (milliseconds); the
layer recomputes only when the pose changed.
"""

from __future__ import annotations

import math

import numpy as np
import viser

from irrt.devices.contact import ContactSpring
from irrt.devices.metric import Metric
from irrt.problem import Problem
from irrt.viewer.forces import add_arrow, add_lines

SEGMENT_COLOR = (255, 170, 0)
CONTACT_COLOR = (0, 170, 90)
#: The closest-point segment is drawn within this many contact bands.
SEGMENT_BANDS = 10.0


class ContactLayer:
    """Owns ``/contact``; driven by the update thread only."""

    def __init__(
        self,
        server: viser.ViserServer,
        problem: Problem,
        metric: Metric,
        *,
        size: float,
        force_gain: float = 1.0,
        spring: ContactSpring | None = None,
    ) -> None:
        self.problem = problem
        self.metric = metric
        self.force_gain = force_gain
        self.spring = spring or ContactSpring()
        self.band = self.spring.parameters(problem, force_gain)[0]
        self.clearance: float | None = None
        self.force = np.zeros(3)
        self._last: bytes | None = None
        self.segment = add_lines(server.scene, "/contact/closest", SEGMENT_COLOR, thickness=3.0)
        self.arrow = add_arrow(server.scene, "/contact/force", CONTACT_COLOR, size)

    def in_band(self) -> bool:
        """Within the contact band (touching or penetrating included)."""
        return self.clearance is not None and self.clearance <= self.band

    def update(self, q_user: np.ndarray | None) -> None:
        """Recomputes for the user's pose (None: no user yet) when it moved."""
        if q_user is None:
            self.clearance = None
            self.segment.visible = self.arrow.visible = False
            return
        key = np.asarray(q_user, dtype=np.float64).tobytes()
        if key == self._last:
            return
        self._last = key
        q = np.asarray(q_user, dtype=np.float64).reshape(1, -1)
        d, p_robot, p_env = self.problem.distance(q, threads=1)
        self.clearance = float(d[0])
        near = 0.0 < self.clearance <= SEGMENT_BANDS * self.band
        if near and np.all(np.isfinite(p_robot[0])) and np.all(np.isfinite(p_env[0])):
            self.segment.points = np.array([[p_robot[0], p_env[0]]], dtype=np.float32)
            self.segment.visible = True
        else:
            self.segment.visible = False
        # Beyond the band the spring is zero by definition: no second query for it.
        if self.clearance > self.band:
            self.force = np.zeros(3)
        else:
            self.force, _ = self.spring.force(self.problem, q[0], self.force_gain)
        if float(np.linalg.norm(self.force)) > 0.0:
            at = self.metric.pose(q[0])[0]
            self.arrow.points = np.array([[at, at + self.force]], dtype=np.float32)
            self.arrow.visible = True
        else:
            self.arrow.visible = False

    def readout(self) -> str:
        """The readout's line: clearance and contact force."""
        if self.clearance is None:
            return "clearance –"
        d = "0 (touching or penetrating)" if self.clearance == 0.0 else f"{self.clearance:.4g}"
        f = float(np.linalg.norm(self.force))
        band = " · **in contact band**" if self.in_band() else ""
        return (
            f"clearance {d} · contact force {f:.3g}{band}" if math.isfinite(f) else f"clearance {d}"
        )
