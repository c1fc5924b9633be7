"""Reading a STEP or IGES assembly: :func:`read_cad` -> :class:`Assembly` (product tree, parts in m).

The format is decided by the file's content, not its name: a STEP file starts with
``ISO-10303-21;``, an IGES file has an ``S`` in column 73 of its first line. OCCT runs in a forked
child (:mod:`irrt.io.isolated`, as assimp does for meshes), so a corrupt file that makes it abort
is an :class:`~irrt.errors.InputError` naming the file, never the end of irrt. Every length is in
metres (OCCT converts from the file's unit, which :attr:`Assembly.unit` keeps for the way back).
"""

from __future__ import annotations

import difflib
import math
import os
from dataclasses import dataclass

import numpy as np

from irrt.cad.occt import UNIT_METRES, RawLeaf, RawNode
from irrt.errors import InputError

__all__ = [
    "DEFAULT_ANGULAR_DEG",
    "DEFAULT_LINEAR",
    "Assembly",
    "Deflection",
    "Part",
    "read_cad",
    "sniff",
]

#: Default linear deflection, in the file's length unit (0.1 mm for a file in mm).
DEFAULT_LINEAR = 0.1
#: Default angular deflection, degrees.
DEFAULT_ANGULAR_DEG = 20.0
#: Address space the OCCT child may add: its libraries are large (about 1 GiB mapped) and a
#: B-rep's mesh takes about 200 bytes a triangle; 3 GiB plus 256 bytes per byte of input.
CHILD_MEMORY_BASE, CHILD_MEMORY_PER_BYTE = 3 << 30, 256


@dataclass(frozen=True)
class Deflection:
    """Tessellation tolerances: ``linear`` in the file's unit (> 0), ``angular_deg`` in (0, 180)."""

    linear: float = DEFAULT_LINEAR
    angular_deg: float = DEFAULT_ANGULAR_DEG

    @classmethod
    def parse(cls, text: str) -> Deflection:
        """``L`` or ``L,A`` (the --deflection option); ValueError saying why."""
        fields = text.split(",")
        if len(fields) > 2 or not all(f.strip() for f in fields):
            raise ValueError(
                f"expected L or L,A (linear in the file's unit, angular in degrees), got {text!r}"
            )
        try:
            values = [float(f) for f in fields]
        except ValueError:
            raise ValueError(f"not a number in {text!r}") from None
        linear = values[0]
        angular = values[1] if len(values) > 1 else DEFAULT_ANGULAR_DEG
        return cls(linear, angular).checked()

    def checked(self) -> Deflection:
        if not (math.isfinite(self.linear) and self.linear > 0):
            raise ValueError(f"the linear deflection must be a positive number, got {self.linear}")
        if not (math.isfinite(self.angular_deg) and 0 < self.angular_deg < 180):
            raise ValueError(
                f"the angular deflection must be in (0, 180) degrees, got {self.angular_deg}"
            )
        return self


@dataclass(frozen=True)
class Part:
    """A part instance of the assembly, posed in the assembly frame, in metres."""

    path: str  # top/sub/instance: unique
    instance: str
    product: str
    placement: np.ndarray  # 4x4, the instance's location in the assembly frame (metres)
    vertices: np.ndarray
    triangles: np.ndarray
    solids: int


@dataclass(frozen=True)
class Assembly:
    """A CAD file's product tree (``tree``: depth, name, kind, product) and part instances."""

    file: str
    fmt: str
    unit: str
    metres_per_unit: float
    tree: tuple[RawNode, ...]
    parts: tuple[Part, ...]
    deflection: Deflection
    read_s: float
    tessellation_s: float

    @property
    def triangle_count(self) -> int:
        return sum(len(p.triangles) for p in self.parts)

    def find(self, name: str) -> Part:
        """The one part instance that ``name`` names: its path, its instance name or its product
        name. InputError (field ``--part``) for no match (with the closest names) or several."""
        for key in ("path", "instance", "product"):
            hits = [p for p in self.parts if getattr(p, key) == name]
            if len(hits) == 1:
                return hits[0]
            if len(hits) > 1:
                paths = ", ".join(p.path for p in hits[:6])
                raise InputError(f"{name!r} names {len(hits)} instances; give one path: {paths}",
                                 file=self.file, field="--part")  # fmt: skip
        names = sorted({n for p in self.parts for n in (p.path, p.instance, p.product)})
        close = difflib.get_close_matches(name, names, n=4, cutoff=0.4)
        hint = f"; closest: {', '.join(close)}" if close else f"; parts: {', '.join(names[:8])}"
        raise InputError(f"no part {name!r}{hint} (irrt scene from-cad FILE --list)",
                         file=self.file, field="--part")  # fmt: skip

    def describe_tree(self) -> list[str]:
        """The product tree, one line a node (indented), with each part's triangles and solids."""
        by_path = {p.path: p for p in self.parts}
        lines: list[str] = []
        stack: list[str] = []
        for node in self.tree:
            del stack[node.depth :]
            stack.append(node.name)
            pad = "  " * node.depth
            if node.kind == "assembly":
                lines.append(f"{pad}{node.name}  (assembly {node.product!r})")
                continue
            part = by_path.get("/".join(stack))
            extra = f", {len(part.triangles)} triangles, {part.solids} solid(s)" if part else ""
            origin = part.placement[:3, 3] / self.metres_per_unit if part else np.zeros(3)
            at = " ".join(f"{v:.6g}" for v in origin)
            lines.append(f"{pad}{node.name}  (part {node.product!r}{extra}; at {at} {self.unit})")
        return lines


def sniff(path: str) -> str:
    """ "STEP" or "IGES" from the first bytes of ``path``; InputError for anything else."""
    try:
        with open(path, "rb") as fh:
            head = fh.read(200)
    except FileNotFoundError:
        raise InputError("no such CAD file", file=path) from None
    except (OSError, ValueError) as e:
        raise InputError(
            f"cannot read CAD file: {getattr(e, 'strerror', None) or e}", file=path
        ) from None
    if head.lstrip().startswith(b"ISO-10303-21"):
        return "STEP"
    first = head.split(b"\n", 1)[0].rstrip(b"\r")
    if len(first) >= 73 and first[72:73] == b"S":
        return "IGES"
    if not head:
        raise InputError("empty file: not a STEP or IGES assembly", file=path)
    raise InputError("not a STEP file (no ISO-10303-21 header) nor an IGES file", file=path)


def read_cad(path: str | os.PathLike[str], deflection: Deflection = Deflection()) -> Assembly:
    """Read and tessellate the assembly in ``path``: InputError naming the file for bad input."""
    from irrt.cad.occt import CadReadError, preload, read_raw
    from irrt.io import isolated

    name = os.fspath(path)
    fmt = sniff(name)
    try:
        deflection.checked()
    except ValueError as e:
        raise InputError(str(e), file=name, field="--deflection") from None
    try:
        preload()
    except ImportError as e:
        raise InputError(
            f"reading CAD files needs Open CASCADE: pip install 'irrt[cad]' ({e})", file=name
        ) from None
    memory = CHILD_MEMORY_BASE + CHILD_MEMORY_PER_BYTE * os.path.getsize(name)
    angular = math.radians(deflection.angular_deg)
    try:
        raw = isolated.call(read_raw, name, fmt, deflection.linear, angular, memory_bytes=memory)
    except CadReadError as e:
        raise InputError(str(e), file=name) from None
    except isolated.ChildFailed as e:
        raise InputError(f"the {fmt} reader (OCCT) failed on this file: {e}", file=name) from None
    except Exception as e:  # noqa: BLE001 - whatever OCP raised on a malformed file
        raise InputError(
            f"the {fmt} reader (OCCT) failed: {type(e).__name__}: {e}", file=name
        ) from None
    if not raw.leaves:
        raise InputError("empty assembly: no part with a shape", file=name)
    parts = tuple(_part(leaf) for leaf in raw.leaves)
    return Assembly(name, fmt, raw.unit, UNIT_METRES.get(raw.unit, 1e-3), tuple(raw.tree), parts,
                    deflection, raw.read_s, raw.tessellation_s)  # fmt: skip


def _part(leaf: RawLeaf) -> Part:
    return Part(leaf.path, leaf.instance, leaf.product, leaf.placement, leaf.vertices,
                leaf.triangles, leaf.solids)  # fmt: skip
