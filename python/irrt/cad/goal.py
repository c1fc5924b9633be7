"""The ``--goal`` of ``irrt scene from-cad``: a displacement, or ``out:AXIS[:MARGIN]`` (disassembly).

* ``out:+z`` / ``out:-x:25``: the parts moved along the axis, at their start orientation, until
  their bounding box clears the whole assembly's by MARGIN (the file's unit; default
  :data:`DEFAULT_MARGIN_FRACTION` of the assembly's bounding-box diagonal).
* ``dx,dy,dz`` or ``dx,dy,dz,qx,qy,qz,qw``: the parts' displacement from their assembly
  placement (the file's unit; a rotation as a quaternion, scalar last), as ``--path-out`` writes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["DEFAULT_MARGIN_FRACTION", "Goal", "parse_goal"]

#: The default margin of ``out:AXIS``: a tenth of the assembly's bounding-box diagonal.
DEFAULT_MARGIN_FRACTION = 0.1
AXES = {"x": 0, "y": 1, "z": 2}


@dataclass(frozen=True)
class Goal:
    """``axis`` (index, sign) and ``margin`` (file unit, None: default) for ``out:``, else
    ``displacement`` (dx dy dz qx qy qz qw, file unit)."""

    axis: tuple[int, float] | None = None
    margin: float | None = None
    displacement: tuple[float, ...] | None = None

    def direction(self) -> np.ndarray | None:
        """The unit vector of an ``out:`` goal."""
        if self.axis is None:
            return None
        e = np.zeros(3)
        e[self.axis[0]] = self.axis[1]
        return e


def parse_goal(text: str) -> Goal:
    """The option's value, checked: ValueError saying why."""
    if text.startswith("out:"):
        fields = text[4:].split(":")
        if (
            len(fields) > 2
            or len(fields[0]) != 2
            or fields[0][0] not in "+-"
            or fields[0][1] not in AXES
        ):
            raise ValueError(f"expected out:+x, out:-y, ... optionally :MARGIN, got {text!r}")
        axis = (AXES[fields[0][1]], 1.0 if fields[0][0] == "+" else -1.0)
        margin = None
        if len(fields) == 2:
            margin = _number(fields[1], text)
            if not margin >= 0:
                raise ValueError(f"the margin must be >= 0, got {fields[1]!r}")
        return Goal(axis=axis, margin=margin)
    fields = text.split(",")
    if len(fields) not in (3, 7):
        raise ValueError(
            f"expected out:AXIS[:MARGIN], dx,dy,dz or dx,dy,dz,qx,qy,qz,qw, got {text!r}"
        )
    values = [_number(f, text) for f in fields]
    if len(values) == 3:
        values += [0.0, 0.0, 0.0, 1.0]
    if not math.hypot(*values[3:]) > 1e-9:
        raise ValueError(f"the quaternion must not be zero, got {text!r}")
    return Goal(displacement=tuple(values))


def _number(field: str, text: str) -> float:
    try:
        v = float(field)
    except ValueError:
        raise ValueError(f"not a number: {field!r} in {text!r}") from None
    if not math.isfinite(v):
        raise ValueError(f"not a finite number: {field!r} in {text!r}")
    return v
