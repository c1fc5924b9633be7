"""The Open CASCADE side of the import: read a STEP or IGES file, walk its product tree, tessellate.

Only :func:`read_raw` touches OCP, and it runs in a forked child (:mod:`irrt.cad.reader` calls it
through :mod:`irrt.io.isolated`), so a file that makes the C++ library abort cannot end irrt. It
returns plain Python values (pickled back to the parent): :class:`RawAssembly`.

Units: the XCAF document's length unit is set to the metre before the transfer, so OCCT scales
every shape and placement from the file's unit (``FileUnits``, e.g. millimetre) to metres itself.

Tessellation: ``BRepMesh_IncrementalMesh`` once per product (a product instanced many times is
meshed once), absolute linear deflection (the largest distance between a face and its triangles,
in metres here) and angular deflection (radians, the largest angle between neighbouring
triangles' normals along a curved face). Faces reversed in their solid have their triangles
flipped so that every normal points out.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

__all__ = ["UNIT_METRES", "RawAssembly", "RawLeaf", "RawNode", "read_raw"]

#: Metres per unit, by the names OCCT reports for a file's length unit.
UNIT_METRES = {
    "millimetre": 1e-3, "millimeter": 1e-3, "mm": 1e-3, "metre": 1.0, "meter": 1.0, "m": 1.0,
    "centimetre": 1e-2, "centimeter": 1e-2, "cm": 1e-2, "micrometre": 1e-6, "micron": 1e-6,
    "inch": 0.0254, "in": 0.0254, "foot": 0.3048, "ft": 0.3048, "kilometre": 1e3, "km": 1e3,
}  # fmt: skip


@dataclass
class RawNode:
    """One line of the product tree: an assembly or a part instance at ``depth``."""

    depth: int
    name: str
    kind: str  # "assembly" or "part"
    product: str


@dataclass
class RawLeaf:
    """A part instance: its world placement (4x4, metres) and posed triangles (metres)."""

    path: str
    instance: str
    product: str
    placement: np.ndarray
    vertices: np.ndarray
    triangles: np.ndarray
    solids: int


@dataclass
class RawAssembly:
    fmt: str
    unit: str
    tree: list[RawNode] = field(default_factory=list)
    leaves: list[RawLeaf] = field(default_factory=list)
    tessellation_s: float = 0.0
    read_s: float = 0.0


#: The OCP modules the reader uses.
MODULES = ("BRep", "BRepMesh", "IFSelect", "IGESCAFControl", "STEPCAFControl", "TCollection", "TDF",
           "TDataStd", "TDocStd", "TopAbs", "TopExp", "TopLoc", "TopoDS", "XCAFDoc", "collections")  # fmt: skip


def preload() -> None:
    """Import OCP's modules here, in the parent: each forked child then starts with them loaded
    (0.2 s a small file instead of 2 s). Importing reads no file, so it cannot crash on one; a
    missing OCP is an ImportError here, not a failed child."""
    import importlib

    for name in MODULES:
        importlib.import_module(f"OCP.{name}")


class CadReadError(Exception):
    """The file could not be read as ``fmt``: the message says what OCCT reported."""


def read_raw(path: str, fmt: str, linear: float, angular_rad: float) -> RawAssembly:
    """The product tree and posed triangles of ``path`` (``fmt`` "STEP" or "IGES"); ``linear`` is
    in the file's length unit (an unknown unit is taken as mm)."""
    from OCP.IFSelect import IFSelect_RetDone
    from OCP.TCollection import TCollection_ExtendedString
    from OCP.TDocStd import TDocStd_Document
    from OCP.XCAFDoc import XCAFDoc_DocumentTool

    t0 = time.perf_counter()
    doc = TDocStd_Document(TCollection_ExtendedString("XmlXCAF"))
    XCAFDoc_DocumentTool.SetLengthUnit_s(doc, 1.0)  # OCCT scales the file's unit to metres
    if fmt == "STEP":
        from OCP.STEPCAFControl import STEPCAFControl_Reader

        reader = STEPCAFControl_Reader()
    else:
        from OCP.IGESCAFControl import IGESCAFControl_Reader

        reader = IGESCAFControl_Reader()
    reader.SetNameMode(True)
    if reader.ReadFile(path) != IFSelect_RetDone:
        raise CadReadError(f"not a readable {fmt} file (OCCT's reader refused it)")
    if (
        reader.Reader().NbRootsForTransfer() == 0
        if fmt == "STEP"
        else reader.NbRootsForTransfer() == 0
    ):
        return RawAssembly(fmt=fmt, unit=_file_unit(reader, fmt))  # an empty assembly
    if not reader.Transfer(doc):
        raise CadReadError(f"OCCT could not transfer the {fmt} file's shapes")
    out = RawAssembly(fmt=fmt, unit=_file_unit(reader, fmt))
    out.read_s = time.perf_counter() - t0
    linear_m = linear * UNIT_METRES.get(out.unit, 1e-3)
    _Walk(out, XCAFDoc_DocumentTool.ShapeTool_s(doc.Main()), linear_m, angular_rad).run()
    return out


def _file_unit(reader: object, fmt: str) -> str:
    if fmt == "STEP":
        import OCP.collections as c

        names = [c.Sequence_TCollection_AsciiString() for _ in range(3)]
        reader.Reader().FileUnits(*names)  # type: ignore[attr-defined]
        units = {names[0].Value(i).ToCString().lower() for i in range(1, names[0].Length() + 1)}
        return units.pop() if len(units) == 1 else "millimetre"
    model = reader.IGESModel()  # type: ignore[attr-defined]
    return {1: "inch", 2: "millimetre", 4: "foot", 6: "metre", 7: "kilometre", 8: "mil",
            9: "micrometre", 10: "centimetre"}.get(model.GlobalSection().UnitFlag(), "millimetre")  # fmt: skip


class _Walk:
    """Depth-first over the XCAF labels: assemblies' components with their composed locations."""

    def __init__(self, out: RawAssembly, tool: object, linear_m: float, angular_rad: float):
        self.out, self.tool = out, tool
        self.linear_m, self.angular_rad = linear_m, angular_rad
        self.meshes: dict[str, tuple[np.ndarray, np.ndarray, int]] = {}

    def run(self) -> None:
        import OCP.collections as c

        free = c.Sequence_TDF_Label()
        self.tool.GetFreeShapes(free)  # type: ignore[attr-defined]
        used: set[str] = set()
        for i in range(1, free.Length() + 1):
            label = free.Value(i)
            name = _unique(_name(label) or f"shape{i}", used)
            self._visit(label, name, name, np.eye(4), 0)

    def _visit(
        self, label: object, instance: str, path: str, world: np.ndarray, depth: int
    ) -> None:
        import OCP.collections as c
        from OCP.TDF import TDF_Label
        from OCP.XCAFDoc import XCAFDoc_ShapeTool

        product = _name(label) or instance
        if XCAFDoc_ShapeTool.IsAssembly_s(label):
            self.out.tree.append(RawNode(depth, instance, "assembly", product))
            components = c.Sequence_TDF_Label()
            XCAFDoc_ShapeTool.GetComponents_s(label, components, False)
            used: set[str] = set()
            for i in range(1, components.Length() + 1):
                comp = components.Value(i)
                ref = TDF_Label()
                XCAFDoc_ShapeTool.GetReferredShape_s(comp, ref)
                child = _unique(_name(comp) or _name(ref) or f"{product}.{i}", used)
                placed = world @ _matrix(XCAFDoc_ShapeTool.GetLocation_s(comp))
                self._visit(ref, child, f"{path}/{child}", placed, depth + 1)
            return
        self.out.tree.append(RawNode(depth, instance, "part", product))
        v, t, solids = self._mesh(label)
        posed = v @ world[:3, :3].T + world[:3, 3]
        self.out.leaves.append(RawLeaf(path, instance, product, world, posed, t, solids))

    def _mesh(self, label: object) -> tuple[np.ndarray, np.ndarray, int]:
        from OCP.TCollection import TCollection_AsciiString
        from OCP.TDF import TDF_Tool
        from OCP.XCAFDoc import XCAFDoc_ShapeTool

        entry = TCollection_AsciiString()
        TDF_Tool.Entry_s(label, entry)
        key = entry.ToCString()
        if key not in self.meshes:
            t0 = time.perf_counter()
            self.meshes[key] = _tessellate(
                XCAFDoc_ShapeTool.GetShape_s(label), self.linear_m, self.angular_rad
            )
            self.out.tessellation_s += time.perf_counter() - t0
        return self.meshes[key]


def _unique(name: str, used: set[str]) -> str:
    """``name``, or ``name#2``, ``name#3``, ... if a sibling has it already (paths stay unique)."""
    out, k = name, 1
    while out in used:
        k += 1
        out = f"{name}#{k}"
    used.add(out)
    return out


def _name(label: object) -> str:
    from OCP.TDataStd import TDataStd_Name

    attr = TDataStd_Name()
    if label.FindAttribute(TDataStd_Name.GetID_s(), attr):  # type: ignore[attr-defined]
        return str(attr.Get().ToExtString()).strip()
    return ""


def _matrix(location: object) -> np.ndarray:
    t = location.Transformation()  # type: ignore[attr-defined]
    m = np.eye(4)
    for i in range(3):
        for j in range(4):
            m[i, j] = t.Value(i + 1, j + 1)
    return m


def _tessellate(
    shape: object, linear_m: float, angular_rad: float
) -> tuple[np.ndarray, np.ndarray, int]:
    """(vertices, triangles, number of solids) of ``shape`` in its own frame."""
    from OCP.BRep import BRep_Tool
    from OCP.BRepMesh import BRepMesh_IncrementalMesh
    from OCP.TopAbs import TopAbs_FACE, TopAbs_REVERSED, TopAbs_SOLID
    from OCP.TopExp import TopExp_Explorer
    from OCP.TopLoc import TopLoc_Location
    from OCP.TopoDS import TopoDS

    solids = 0
    explorer = TopExp_Explorer(shape, TopAbs_SOLID)
    while explorer.More():
        solids += 1
        explorer.Next()
    BRepMesh_IncrementalMesh(shape, linear_m, False, angular_rad, False)
    verts: list[np.ndarray] = []
    tris: list[np.ndarray] = []
    base = 0
    explorer = TopExp_Explorer(shape, TopAbs_FACE)
    while explorer.More():
        face = TopoDS.Face(explorer.Current())
        explorer.Next()
        loc = TopLoc_Location()
        poly = BRep_Tool.Triangulation_s(face, loc)
        if poly is None:
            continue
        n, m = poly.NbNodes(), poly.NbTriangles()
        v = np.array([poly.Node(i).Coord() for i in range(1, n + 1)], dtype=np.float64)
        t = np.array([poly.Triangle(i).Get() for i in range(1, m + 1)], dtype=np.int64) - 1
        if face.Orientation() == TopAbs_REVERSED:
            t = t[:, ::-1]
        if not loc.IsIdentity():
            mat = _matrix(loc)
            v = v @ mat[:3, :3].T + mat[:3, 3]
        verts.append(v)
        tris.append(t + base)
        base += n
    if not verts:
        return np.zeros((0, 3)), np.zeros((0, 3), dtype=np.int64), solids
    return np.concatenate(verts), np.concatenate(tris), solids
