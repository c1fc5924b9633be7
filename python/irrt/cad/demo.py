"""Demo STEP assemblies built by irrt itself with Open CASCADE (OCP): nothing is downloaded.

``gearbox`` is a housing (a block with a vertical bore and a bearing seat), a shaft with a collar
below the housing, and a bearing cover resting on the housing's top with a hole for the shaft. Each
is an XCAF product placed by an instance location (so the product tree has names, instances and
placements); the file is in millimetres. The cover comes out along +z (up the shaft); the shaft
only along -z (its collar is wider than the bore). ``gearbox_row`` instances the housing ``n``
times in a row (the import benchmark's large assembly).

Run ``python -m irrt.cad.demo OUT.step [gearbox|gearbox_row N]``; the same call writes the same
bytes (the header's time stamp, which OCCT sets to the clock, is replaced by a fixed one).
"""

from __future__ import annotations

import contextlib
import os
import re
import sys
from collections.abc import Iterator

__all__ = ["GEARBOX_PARTS", "location", "write_assembly", "write_gearbox", "write_gearbox_row"]

#: The STEP header's time stamp in every file written here (reproducible output).
TIME_STAMP = "2026-01-01T00:00:00"
#: Product names of the gearbox, as the product tree lists them.
GEARBOX_PARTS = ("housing", "shaft", "bearing_cover")

# Dimensions in mm (the file's unit). The bore's and the cover hole's clearance around the shaft
# is 3 mm in radius; the cover rests on the housing's top face (a contact, as in CAD).
HOUSING = (80.0, 60.0, 50.0)
BORE_R, SHAFT_R, COLLAR_R = 14.0, 11.0, 20.0
SEAT_R, SEAT_DEPTH = 26.0, 4.0
COVER_R, COVER_T = 36.0, 6.0
SHAFT_LEN, COLLAR_T = 110.0, 8.0


def _housing():
    from OCP.BRepAlgoAPI import BRepAlgoAPI_Cut
    from OCP.BRepPrimAPI import BRepPrimAPI_MakeBox, BRepPrimAPI_MakeCylinder
    from OCP.gp import gp_Ax2, gp_Dir, gp_Pnt

    dx, dy, dz = HOUSING
    block = BRepPrimAPI_MakeBox(gp_Pnt(-dx / 2, -dy / 2, 0.0), dx, dy, dz).Shape()
    up = gp_Dir(0, 0, 1)
    bore = BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(0, 0, -1.0), up), BORE_R, dz + 2.0).Shape()
    seat = BRepPrimAPI_MakeCylinder(
        gp_Ax2(gp_Pnt(0, 0, dz - SEAT_DEPTH), up), SEAT_R, SEAT_DEPTH + 1.0
    ).Shape()
    return BRepAlgoAPI_Cut(BRepAlgoAPI_Cut(block, bore).Shape(), seat).Shape()


def _shaft():
    from OCP.BRepAlgoAPI import BRepAlgoAPI_Fuse
    from OCP.BRepPrimAPI import BRepPrimAPI_MakeCylinder
    from OCP.gp import gp_Ax2, gp_Dir, gp_Pnt

    up = gp_Dir(0, 0, 1)
    body = BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(0, 0, 0), up), SHAFT_R, SHAFT_LEN).Shape()
    collar = BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(0, 0, 0), up), COLLAR_R, COLLAR_T).Shape()
    return BRepAlgoAPI_Fuse(body, collar).Shape()


def _cover():
    from OCP.BRepAlgoAPI import BRepAlgoAPI_Cut, BRepAlgoAPI_Fuse
    from OCP.BRepPrimAPI import BRepPrimAPI_MakeCylinder
    from OCP.gp import gp_Ax2, gp_Dir, gp_Pnt

    up = gp_Dir(0, 0, 1)
    # a flange on the housing's top and a spigot into the bearing seat (1 mm radial clearance)
    flange = BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(0, 0, 0), up), COVER_R, COVER_T).Shape()
    spigot = BRepPrimAPI_MakeCylinder(
        gp_Ax2(gp_Pnt(0, 0, -SEAT_DEPTH), up), SEAT_R - 1.0, SEAT_DEPTH
    ).Shape()
    hole = BRepPrimAPI_MakeCylinder(
        gp_Ax2(gp_Pnt(0, 0, -SEAT_DEPTH - 1), up), BORE_R, COVER_T + SEAT_DEPTH + 2
    ).Shape()
    return BRepAlgoAPI_Cut(BRepAlgoAPI_Fuse(flange, spigot).Shape(), hole).Shape()


def location(x: float, y: float, z: float, angle_deg: float = 0.0):
    import math

    from OCP.gp import gp_Ax1, gp_Dir, gp_Pnt, gp_Trsf, gp_Vec
    from OCP.TopLoc import TopLoc_Location

    t = gp_Trsf()
    t.SetRotation(gp_Ax1(gp_Pnt(0, 0, 0), gp_Dir(0, 0, 1)), math.radians(angle_deg))
    move = gp_Trsf()
    move.SetTranslation(gp_Vec(x, y, z))
    return TopLoc_Location(move.Multiplied(t))


@contextlib.contextmanager
def _quiet_stdout() -> Iterator[None]:
    sys.stdout.flush()
    saved, devnull = os.dup(1), os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, 1)
    try:
        yield
    finally:
        os.dup2(saved, 1)
        os.close(saved)
        os.close(devnull)


def write_assembly(
    path: str, name: str, products: list[tuple[str, object]], instances: list
) -> None:
    """An XCAF document with ``products`` (name, shape) placed by ``instances`` (index, location)."""
    from OCP.IFSelect import IFSelect_RetDone
    from OCP.Interface import Interface_Static
    from OCP.STEPCAFControl import STEPCAFControl_Writer
    from OCP.STEPControl import STEPControl_AsIs
    from OCP.TCollection import TCollection_ExtendedString
    from OCP.TDataStd import TDataStd_Name
    from OCP.TDocStd import TDocStd_Document
    from OCP.XCAFDoc import XCAFDoc_DocumentTool

    if path.lower().endswith((".igs", ".iges")):
        _write_iges(path, products, instances)
        return
    doc = TDocStd_Document(TCollection_ExtendedString("XmlXCAF"))
    tool = XCAFDoc_DocumentTool.ShapeTool_s(doc.Main())
    XCAFDoc_DocumentTool.SetLengthUnit_s(doc, 0.001)  # the document is in mm
    top = tool.NewShape()
    TDataStd_Name.Set_s(top, TCollection_ExtendedString(name))
    labels = []
    for product, shape in products:
        label = tool.AddShape(shape, False)
        TDataStd_Name.Set_s(label, TCollection_ExtendedString(product))
        labels.append(label)
    for k, (index, location) in enumerate(instances):
        component = tool.AddComponent(top, labels[index], location)
        TDataStd_Name.Set_s(component, TCollection_ExtendedString(f"{products[index][0]}:{k + 1}"))
    tool.UpdateAssemblies()
    Interface_Static.SetCVal_s("write.step.unit", "MM")
    Interface_Static.SetCVal_s("write.step.product.name", name)
    writer = STEPCAFControl_Writer()
    writer.SetNameMode(True)
    with _quiet_stdout():  # OCCT prints its transfer statistics there, from C++
        if not writer.Transfer(doc, STEPControl_AsIs):
            raise RuntimeError("OCCT could not transfer the assembly to STEP")
        if writer.Write(path) != IFSelect_RetDone:
            raise OSError(f"OCCT could not write {path}")
    with open(path, encoding="utf-8") as fh:
        text = fh.read()
    with open(path, "w", encoding="utf-8") as fh:
        fh.write(re.sub(r"'\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d'", f"'{TIME_STAMP}'", text, count=1))


def _write_iges(path: str, products: list[tuple[str, object]], instances: list) -> None:
    """The assembly as IGES (mm): one entity per instance, placed. IGES has no product tree, so
    the reader sees unnamed top-level shapes (shape1, shape2, ...) of faces, not solids."""
    from OCP.IGESControl import IGESControl_Controller, IGESControl_Writer

    IGESControl_Controller.Init_s()
    writer = IGESControl_Writer("MM", 0)  # 0: faces (IGES 5.3 solids are rarely read back)
    for index, location in instances:
        writer.AddShape(products[index][1].Located(location))
    writer.ComputeModel()
    with _quiet_stdout():
        if not writer.Write(path):
            raise OSError(f"OCCT could not write {path}")
    with open(path, encoding="ascii") as fh:  # the global section's dates, for reproducible bytes
        text = fh.read()
    with open(path, "w", encoding="ascii") as fh:
        fh.write(re.sub(r"15H\d{8}\.\d{6}", "15H20260101.000000", text))


def write_gearbox(path: str | os.PathLike[str]) -> None:
    """The housing, shaft and bearing cover assembly as a STEP file (mm); IGES for .igs/.iges."""
    top = HOUSING[2]
    products = [("housing", _housing()), ("shaft", _shaft()), ("bearing_cover", _cover())]
    instances = [
        (0, location(0.0, 0.0, 0.0)),
        (1, location(0.0, 0.0, -COLLAR_T - 2.0)),  # the collar 2 mm below the housing
        (2, location(0.0, 0.0, top, 30.0)),  # resting on the top face, turned (a placement)
    ]
    write_assembly(os.fspath(path), "gearbox", products, instances)


def write_gearbox_row(path: str | os.PathLike[str], n: int) -> None:
    """``n`` housings in a row (x every 100 mm), each with its shaft and cover: one product each."""
    products = [("housing", _housing()), ("shaft", _shaft()), ("bearing_cover", _cover())]
    instances = []
    for i in range(n):
        x = 100.0 * i
        instances += [
            (0, location(x, 0.0, 0.0)),
            (1, location(x, 0.0, -COLLAR_T - 2.0)),
            (2, location(x, 0.0, HOUSING[2], 30.0)),
        ]
    write_assembly(os.fspath(path), f"gearbox_row_{n}", products, instances)


def main(argv: list[str]) -> int:
    if not argv or len(argv) > 3:
        print("usage: python -m irrt.cad.demo OUT.step [gearbox | gearbox_row N]", file=sys.stderr)
        return 2
    kind = argv[1] if len(argv) > 1 else "gearbox"
    if kind == "gearbox_row":
        write_gearbox_row(argv[0], int(argv[2]) if len(argv) > 2 else 50)
    else:
        write_gearbox(argv[0])
    print(f"wrote {argv[0]}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
