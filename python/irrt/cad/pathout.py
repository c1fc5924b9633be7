"""A path back to CAD: the moving parts' displacements in the assembly's unit and frame.

Rows ``dx dy dz qx qy qz qw`` (:meth:`~irrt.scene.cadframe.CadFrame.displacements`: the rigid
motion of the parts from their assembly placement; the first row is the assembly pose, the
identity, so a leave-contact move is the first motion). ``.csv`` gets a header naming the unit;
any other name gets OMPL's ``.path`` layout (one state a line, space-separated).
"""

from __future__ import annotations

import os
import tomllib

import numpy as np

from irrt.errors import InputError
from irrt.scene.cadframe import CadFrame

__all__ = ["cad_frame_of", "write_cad_path"]


def cad_frame_of(scene_file: str) -> CadFrame:
    """The ``[cad]`` table of a scene file (InputError when it has none: not made from CAD)."""
    try:
        with open(scene_file, "rb") as fh:
            doc = tomllib.load(fh)
    except (OSError, ValueError) as e:
        raise InputError(f"cannot read the scene's [cad] table: {e}", file=scene_file) from None
    if "cad" not in doc:
        raise InputError("no [cad] table: not a scene made by irrt scene from-cad", file=scene_file,
                         field="--cad-path-out")  # fmt: skip
    try:
        return CadFrame.from_table(doc["cad"])
    except ValueError as e:
        raise InputError(e.args[0], file=scene_file, field=e.args[1]) from None


def write_cad_path(file: str, frame: CadFrame, states: np.ndarray) -> np.ndarray:
    """Write ``states`` (SE(3), the scene's) as displacements; returns the rows written."""
    rows = frame.displacements(states)
    start = frame.assembly_state()
    if not np.allclose(np.asarray(states)[0], start, rtol=0, atol=1e-12):
        rows = np.vstack([frame.displacements(start), rows])  # the leave-contact move first
    if file.lower().endswith(".csv"):
        u = frame.unit
        lines = [f"# {', '.join(frame.parts)} of {frame.file}: displacement from the assembly "
                 f"placement, assembly frame, lengths in {u}",
                 f"dx_{u},dy_{u},dz_{u},qx,qy,qz,qw"]  # fmt: skip
        lines += [",".join(repr(float(v)) for v in row) for row in rows]
    else:
        lines = [" ".join(repr(float(v)) for v in row) for row in rows]
    tmp = f"{file}.tmp{os.getpid()}"
    try:
        with open(tmp, "w", encoding="utf-8") as fh:
            fh.write("\n".join(lines) + "\n")
        os.replace(tmp, file)
    except OSError as e:
        raise InputError(f"cannot write the path: {e.strerror or e}", file=file) from None
    return rows
