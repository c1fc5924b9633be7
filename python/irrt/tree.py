"""The final I-RRT tree: :class:`Tree` (``irrt.plan(..., tree=True).tree``) and its ``.npz`` file.

Node ``i`` has the state ``states[i]`` and the parent ``parents[i]`` (-1 for
the root, node 0, the start); each edge ``parents[i] -> i`` is the motion
the planner added. ``classes[i]`` is the extension that created the node
(:data:`CLASS_NAMES`: 0 collision, 1 obstacle — stopped short by an
obstacle, the node is its last free step — 2 reached; collisions add no
node, so nodes are 1 or 2, the root 2). ``collision_labels`` and
``distance_labels`` are the labels the planner weighs ``Fa``'s centre of
mass with (paper §V-C, §V-E), as at the end of the run. The arrays are
those of :meth:`irrt.Session.nodes`.
"""

from __future__ import annotations

import itertools
import os
import tempfile
import zipfile
from dataclasses import dataclass
from typing import Any

import numpy as np

from irrt.errors import InputError

#: ``classes`` values by name (crates/irrt-core/src/interactive/extend.rs, ExtensionClass).
CLASS_NAMES = ("collision", "obstacle", "reached")
#: The arrays of a tree file (plus the strings ``space`` and ``problem``).
ARRAYS = ("states", "parents", "collision_labels", "distance_labels", "classes")
_TMP_COUNTER = itertools.count()


@dataclass(frozen=True)
class Tree:
    """An I-RRT tree: ``states`` (n, state_len) float64, ``parents`` (n,) int64 (-1: root),
    ``collision_labels`` and ``distance_labels`` (n,) float32, ``classes`` (n,) uint8."""

    states: np.ndarray
    parents: np.ndarray
    collision_labels: np.ndarray
    distance_labels: np.ndarray
    classes: np.ndarray

    @classmethod
    def from_batch(cls, batch: Any) -> Tree:
        """From a native :class:`irrt._core.NodeBatch` (``plan(..., tree=True).tree`` or ``Session.nodes(0)``)."""
        return cls(**{k: np.asarray(getattr(batch, k)) for k in ARRAYS})

    def __len__(self) -> int:
        return len(self.parents)

    def save_npz(self, path: str | os.PathLike[str], *, space: str, problem: str) -> None:
        """Writes the tree with :func:`numpy.savez` (the arrays, plus ``space`` and ``problem`` strings), atomically:
        into a new temporary file beside ``path``, then renamed over it, so a failed write leaves ``path`` as it was."""
        target = os.fspath(path)
        tmp = f"{target}.tmp{os.getpid()}-{next(_TMP_COUNTER)}"
        try:
            with open(tmp, "xb") as f:  # exclusive: never truncates another writer's file
                np.savez(
                    f,
                    **{k: getattr(self, k) for k in ARRAYS},
                    space=np.str_(space),
                    problem=np.str_(problem),
                )
            os.replace(tmp, target)
        except BaseException:
            if os.path.exists(tmp):
                os.unlink(tmp)
            raise

    @classmethod
    def load_npz(cls, path: str | os.PathLike[str]) -> tuple[Tree, str, str]:
        """The tree, space and problem of a file written by :meth:`save_npz`; :class:`InputError` naming the
        file if it cannot be read or is not a tree file."""
        name = os.fspath(path)
        try:
            with np.load(name, allow_pickle=False) as z:
                missing = [k for k in (*ARRAYS, "space", "problem") if k not in z.files]
                if missing:
                    raise InputError(f"not a tree file: no {', '.join(missing)}", file=name)
                return cls(**{k: z[k] for k in ARRAYS}), str(z["space"]), str(z["problem"])
        except (OSError, ValueError, EOFError, zipfile.BadZipFile) as e:
            if isinstance(e, InputError):
                raise
            raise InputError(f"not a readable tree file: {e}", file=name) from None


def check_writable(path: str | os.PathLike[str], field: str) -> None:
    """Raises :class:`InputError` naming ``field`` unless a file can be created in ``path``'s folder
    (tried with a temporary file, removed at once) and ``path`` is not a folder."""
    target = os.fspath(path)
    if os.path.isdir(target):
        raise InputError("is a folder, not a file", file=target, field=field)
    folder = os.path.dirname(os.path.abspath(target))
    try:
        with tempfile.NamedTemporaryFile(prefix=".tree-", suffix=".check", dir=folder):
            pass
    except OSError as e:
        raise InputError(
            f"cannot write here: {e.strerror or e}", file=target, field=field
        ) from None
