"""``.path`` files: one state a line, ``x y theta`` (SE(2)) or ``x y z qx qy qz qw`` (SE(3)).

The layout OMPL.app writes (``PathGeometric::printAsMatrix``) and the peer
tool reads. Reading is stricter than the tool (which silently ignores extra or
unparsable columns): every non-blank line must hold exactly the state's
numbers, all finite. SE(3) quaternions are renormalised as the tool does
(OMPL's ``SO3StateSpace::enforceBounds``). Writing uses the shortest decimal
that reads back as the same double, so a path round-trips exactly.
"""

from __future__ import annotations

import math
import os
import re

import numpy as np

from irrt.errors import InputError

_COLUMNS = {"se2": 3, "se3": 7}
_LAYOUT = {"se2": "x y theta", "se3": "x y z qx qy qz qw"}
_DECIMAL = re.compile(r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?")


def read_path(path: str | os.PathLike[str], space: str, *, renormalize: bool = True) -> np.ndarray:
    """The states of a ``.path`` file as an (n, 3) or (n, 7) float64 array.

    Blank lines are skipped; a line with the wrong number of columns or a
    non-numeric or non-finite value raises InputError with ``field="line N"``.
    """
    name = os.fspath(path)
    if space not in _COLUMNS:
        raise InputError(
            f"unknown state space {space!r} (expected 'se2' or 'se3')", file=name, field="space"
        )
    k = _COLUMNS[space]
    try:
        with open(name, encoding="utf-8") as fh:
            text = fh.read()
    except FileNotFoundError:
        raise InputError("no such path file", file=name) from None
    except (OSError, ValueError) as e:  # ValueError: undecodable text, or a NUL in the name
        raise InputError(f"cannot read path file: {e}", file=name) from None
    rows = []
    for number, line in enumerate(text.split("\n"), start=1):
        tokens = line.split()
        if not tokens:
            continue
        where = f"line {number}"
        if len(tokens) != k:
            raise InputError(
                f"expected {k} numbers ({_LAYOUT[space]}), found {len(tokens)}",
                file=name,
                field=where,
            )
        for t in tokens:
            if not _DECIMAL.fullmatch(t):
                raise InputError(f"not a number: {t!r}", file=name, field=where)
        values = [float(t) for t in tokens]
        if not all(math.isfinite(v) for v in values):
            raise InputError("not a finite number", file=name, field=where)
        rows.append(values)
    states = np.array(rows, dtype=np.float64).reshape(-1, k)
    if space == "se3" and renormalize:
        states[:, 3:] = normalize_quaternions(states[:, 3:])
    return states


def write_path(path: str | os.PathLike[str], states: np.ndarray) -> None:
    """Write (n, 3) SE(2) or (n, 7) SE(3) states, one a line, exactly (shortest round-trip decimals)."""
    name = os.fspath(path)
    a = np.asarray(states, dtype=np.float64)
    if a.ndim != 2 or a.shape[1] not in (3, 7):
        raise InputError(
            f"states must be an (n, 3) or (n, 7) array, got shape {a.shape}",
            file=name,
            field="states",
        )
    if not np.isfinite(a).all():
        raise InputError("states must be finite", file=name, field="states")
    text = "".join(" ".join(repr(v) for v in row) + "\n" for row in a.tolist())
    try:
        with open(name, "w", encoding="utf-8") as fh:
            fh.write(text)
    except OSError as e:
        raise InputError(f"cannot write path file: {e}", file=name) from None


def normalize_quaternions(q: np.ndarray) -> np.ndarray:
    """OMPL's SO3 enforceBounds on each (qx, qy, qz, qw) row.

    Nearly unit (|1 - |q|^2| < 2.107342e-08): the first-order scale
    2 / (1 + |q|^2); |q|^2 < 1e-6: identity; else divide by |q|. A
    quaternion so large that |q|^2 overflows is first divided by its largest
    component (OMPL would divide it down to zero, which is no rotation).
    """
    q = np.array(q, dtype=np.float64).reshape(-1, 4)
    with np.errstate(all="ignore"):  # zero and huge quaternions are handled below, as OMPL does
        nrmsq = q[:, 0] * q[:, 0] + q[:, 1] * q[:, 1] + q[:, 2] * q[:, 2] + q[:, 3] * q[:, 3]
        over = np.isinf(nrmsq) & np.isfinite(q).all(axis=1)
        if over.any():
            q[over] /= np.abs(q[over]).max(axis=1, keepdims=True)
            nrmsq[over] = (q[over] * q[over]).sum(axis=1)
        near = np.abs(1.0 - nrmsq) < 2.107342e-08
        scale = np.where(near, 2.0 / (1.0 + nrmsq), 1.0 / np.sqrt(nrmsq))
        out = q * scale[:, None]
    out[~near & (nrmsq < 1e-6)] = (0.0, 0.0, 0.0, 1.0)
    return out
