"""Where a scene came from in CAD: the ``[cad]`` table of a scene file, and the way back.

``irrt scene from-cad`` writes it. The robot frame's origin is the moving parts' bounding-box
centre ``origin`` (metres, in the assembly frame), its axes the assembly's, so the state of the
parts as the assembly places them is ``(origin, identity)``. A path goes back to CAD as the parts'
*displacement* from their assembly placement, in the file's unit: the rigid motion ``x -> R x + d``
of the assembly frame with ``R`` the state's rotation and ``d = (t - R origin) / metres_per_unit``
(so the assembly pose is the identity, ``0 0 0 0 0 0 1``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

__all__ = ["CAD_KEYS", "CadFrame"]

CAD_KEYS = ("file", "unit", "metres_per_unit", "origin", "parts")


@dataclass(frozen=True)
class CadFrame:
    """The CAD file, its length unit, the robot frame's origin (m) and the moving parts' paths."""

    file: str
    unit: str
    metres_per_unit: float
    origin: tuple[float, float, float]
    parts: tuple[str, ...]

    @classmethod
    def from_table(cls, table: Any) -> CadFrame:
        """The ``[cad]`` table, checked: ValueError(message, key) naming the bad key."""
        if not isinstance(table, dict):
            raise ValueError("must be a table [cad]", "cad")
        for key in table:
            if key not in CAD_KEYS:
                raise ValueError(f"unknown key (allowed: {', '.join(CAD_KEYS)})", f"cad.{key}")
        for key in ("file", "unit"):
            if not isinstance(table.get(key), str):
                raise ValueError("missing or not a string", f"cad.{key}")
        m = table.get("metres_per_unit")
        if (
            isinstance(m, bool)
            or not isinstance(m, (int, float))
            or not (math.isfinite(m) and m > 0)
        ):
            raise ValueError(f"must be a positive number, got {m!r}", "cad.metres_per_unit")
        o = table.get("origin")
        if not (isinstance(o, list) and len(o) == 3 and all(_finite(v) for v in o)):
            raise ValueError(f"must be 3 finite numbers (metres), got {o!r}", "cad.origin")
        parts = table.get("parts", [])
        if not (isinstance(parts, list) and all(isinstance(p, str) for p in parts)):
            raise ValueError("must be a list of part paths (strings)", "cad.parts")
        x, y, z = (float(v) for v in o)
        return cls(table["file"], table["unit"], float(m), (x, y, z), tuple(parts))

    def to_table(self) -> dict[str, Any]:
        return {"file": self.file, "unit": self.unit, "metres_per_unit": self.metres_per_unit,
                "origin": list(self.origin), "parts": list(self.parts)}  # fmt: skip

    def assembly_state(self) -> np.ndarray:
        """The state of the moving parts as the assembly places them."""
        return np.array([*self.origin, 0.0, 0.0, 0.0, 1.0])

    def displacements(self, states: np.ndarray) -> np.ndarray:
        """SE(3) states -> rows ``dx dy dz qx qy qz qw``: the parts' motion from their assembly
        placement, in the assembly frame and the file's unit."""
        from scipy.spatial.transform import Rotation

        s = np.atleast_2d(np.asarray(states, dtype=np.float64))
        r = Rotation.from_quat(s[:, 3:7])
        d = (s[:, :3] - r.apply(np.asarray(self.origin))) / self.metres_per_unit
        return np.hstack([d, r.as_quat()])


def _finite(v: Any) -> bool:
    return not isinstance(v, bool) and isinstance(v, (int, float)) and math.isfinite(v)
