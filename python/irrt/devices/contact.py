"""The contact force a device renders (issue 14): :meth:`Problem.contact_force` at the user's pose.

The spring of docs/clearance.md (``crates/irrt-core/src/contact.rs``): along
the contact normal, from the obstacle towards the robot; none beyond the
band δ, ``k·(δ − d)`` within it at clearance ``d``, ``k·(δ + depth)`` when
the pose penetrates (the user may: I-RRT shows penetration rather than
blocking it), capped at ``F_max``. A force on the robot in the environment
frame, three components (SE(2): z is 0); no torque.

Defaults, scaled to the scene and to the device's force gain ``g`` (the
gain of ``g · Fa``, ``--force-gain``):

- δ = 1 % of the space's maximum extent: OMPL's default motion-check step,
  the scale at which the planner's own checks see contact;
- k = |g|: the same force per scene unit as ``g · Fa``, so a driver that
  adds the two adds one unit;
- F_max = 2 k δ: reached at a penetration of δ (2 × the force at contact).

Cost: a distance query limited to the band for a free pose (about 0.1 ms,
docs/clearance.md); a penetrating pose needs the penetration estimate,
milliseconds.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from irrt.errors import InputError
from irrt.problem import Problem

#: δ as a fraction of the space's maximum extent.
BAND_FRACTION = 0.01
#: F_max as a multiple of the force at contact, k δ.
SATURATION_FACTOR = 2.0


def _check(field: str, value: float | None, zero_ok: bool) -> float | None:
    if value is None:
        return None
    v = float(value)
    if not math.isfinite(v) or v < 0 or (v == 0 and not zero_ok):
        want = ">= 0" if zero_ok else "> 0"
        raise InputError(f"must be a finite number {want}, got {value}", field=field)
    return v


@dataclass(frozen=True)
class ContactSpring:
    """The spring's band δ, gain k and saturation F_max; ``None``: the default above."""

    band: float | None = None
    gain: float | None = None
    saturation: float | None = None

    def __post_init__(self) -> None:
        _check("contact_band", self.band, zero_ok=False)
        _check("contact_gain", self.gain, zero_ok=True)
        _check("contact_saturation", self.saturation, zero_ok=False)

    def parameters(self, problem: Problem, force_gain: float) -> tuple[float, float, float]:
        """(δ, k, F_max) for ``problem`` and a device of force gain ``force_gain``."""
        band = self.band if self.band is not None else BAND_FRACTION * problem.maximum_extent
        gain = self.gain if self.gain is not None else abs(float(force_gain))
        if self.saturation is not None:
            saturation = self.saturation
        else:  # with k = 0 the force is 0 whatever the cap; the core wants a positive one
            saturation = SATURATION_FACTOR * gain * band if gain > 0 else 1.0
        return band, gain, saturation

    def force(self, problem: Problem, q: np.ndarray, force_gain: float) -> tuple[np.ndarray, float]:
        """(force (3,), signed distance) at state ``q``: clearance within the band, minus the
        penetration depth when penetrating, infinity beyond the band (force 0)."""
        signed, force = problem.contact_force(q, *self.parameters(problem, force_gain))
        return np.asarray(force, dtype=np.float64).reshape(-1, 3)[0], float(signed[0])
