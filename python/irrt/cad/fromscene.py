"""A scene as a STEP assembly, built with OCP: how irrt makes the silencer underbody a CAD file.

Each primitive part becomes a true solid (a box, a circular or elliptic cylinder, a polygon
prism; not the scene's polygonal approximation: the STEP's cylinders are round), posed as the
part is. The robot's parts are one product (``robot_name``) placed at the scene's start; every
obstacle is a product of its own, named by the part (``name#2`` ... when names repeat), at the
identity. Lengths are written in millimetres. Mesh and triangle parts have no B-rep and are
refused (ValueError).
"""

from __future__ import annotations

import math
import os

import numpy as np

from irrt.cad.demo import write_assembly
from irrt.scene import Scene
from irrt.scene.model import state_pose
from irrt.scene.parts import Part

__all__ = ["write_scene_step"]

MM = 1000.0


def write_scene_step(scene: Scene, path: str | os.PathLike[str], robot_name: str = "robot") -> None:
    """Write ``scene`` (SE(3)) as a STEP assembly in mm: the robot at its start, the obstacles."""
    from OCP.BRep import BRep_Builder
    from OCP.TopoDS import TopoDS_Compound

    if scene.space != "se3":
        raise ValueError("only SE(3) scenes become STEP assemblies")
    compound = TopoDS_Compound()
    builder = BRep_Builder()
    builder.MakeCompound(compound)
    for part in scene.robot:
        builder.Add(compound, _solid(part))
    products: list[tuple[str, object]] = [(robot_name, compound)]
    used: dict[str, int] = {}
    for part in scene.obstacles:
        base = part.name or part.kind
        used[base] = used.get(base, 0) + 1
        products.append((base if used[base] == 1 else f"{base}#{used[base]}", _solid(part)))
    r, t = state_pose(scene.start, "se3")
    instances = [(0, _location(r, t * MM))] + [
        (i, _location(np.eye(3), np.zeros(3))) for i in range(1, len(products))
    ]
    write_assembly(os.fspath(path), scene.name, products, instances)


def _location(r: np.ndarray, t: np.ndarray):
    from OCP.gp import gp_Trsf
    from OCP.TopLoc import TopLoc_Location

    trsf = gp_Trsf()
    trsf.SetValues(*(float(v) for row in np.hstack([r, t.reshape(3, 1)]) for v in row))
    return TopLoc_Location(trsf)


def _solid(part: Part):
    """The part's solid in mm, posed (rotation about its axis, then its position)."""
    from OCP.BRepBuilderAPI import BRepBuilderAPI_Transform

    local = _local(part)
    trsf = _location(part.rotation(), np.asarray(part.position) * MM).Transformation()
    return BRepBuilderAPI_Transform(local, trsf, True).Shape()


def _local(part: Part):
    from OCP.BRepBuilderAPI import (
        BRepBuilderAPI_MakeEdge,
        BRepBuilderAPI_MakeFace,
        BRepBuilderAPI_MakePolygon,
    )
    from OCP.BRepBuilderAPI import BRepBuilderAPI_MakeWire
    from OCP.BRepPrimAPI import BRepPrimAPI_MakeBox, BRepPrimAPI_MakeCylinder, BRepPrimAPI_MakePrism
    from OCP.gp import gp_Ax2, gp_Dir, gp_Elips, gp_Pnt, gp_Vec

    p = part.params
    if part.kind == "box":
        lo, hi = (
            (-np.asarray(p["size"]) / 2, np.asarray(p["size"]) / 2)
            if "size" in p
            else (p["min"], p["max"])
        )
        lo, hi = np.asarray(lo) * MM, np.asarray(hi) * MM
        return BRepPrimAPI_MakeBox(gp_Pnt(*lo), gp_Pnt(*hi)).Shape()
    if part.kind == "cylinder":
        length = p["length"] * MM
        base = gp_Pnt(0.0, 0.0, -length / 2)
        rx, ry = (np.asarray(p["radii"]) if "radii" in p else np.array([p["radius"]] * 2)) * MM
        if math.isclose(rx, ry):
            return BRepPrimAPI_MakeCylinder(gp_Ax2(base, gp_Dir(0, 0, 1)), rx, length).Shape()
        # gp_Elips takes the major radius along the frame's x: turn the frame when ry is the larger
        x_dir = gp_Dir(1, 0, 0) if rx >= ry else gp_Dir(0, 1, 0)
        ellipse = gp_Elips(gp_Ax2(base, gp_Dir(0, 0, 1), x_dir), max(rx, ry), min(rx, ry))
        wire = BRepBuilderAPI_MakeWire(BRepBuilderAPI_MakeEdge(ellipse).Edge()).Wire()
        face = BRepBuilderAPI_MakeFace(wire).Face()
        return BRepPrimAPI_MakePrism(face, gp_Vec(0, 0, length)).Shape()
    if part.kind == "extrusion":
        z0, z1 = (v * MM for v in p["z"])
        poly = BRepBuilderAPI_MakePolygon()
        for x, y in p["polygon"]:
            poly.Add(gp_Pnt(x * MM, y * MM, z0))
        poly.Close()
        face = BRepBuilderAPI_MakeFace(poly.Wire()).Face()
        return BRepPrimAPI_MakePrism(face, gp_Vec(0, 0, z1 - z0)).Shape()
    raise ValueError(f"a {part.kind} part ({part.name!r}) has no B-rep to write to STEP")
