"""Scene parts: one solid (a primitive or a mesh file) with a pose.

A part is what one ``[[robot]]`` or ``[[obstacles]]`` table of a scene file
describes. :data:`SCHEMA` says which keys each ``type`` takes, so the reader
can reject an unknown key by name and the writer can emit exactly what the
reader accepts; :meth:`Part.mesh` builds the triangles. Every check raises
:class:`ValueError` with the key in ``args[1]`` so the scene reader can name
the file and the field (``obstacles[3].radius``) in its one-line error.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from irrt.errors import InputError
from irrt.geometry import as_polygon, box, elliptic_cylinder, extrude, rotation_about, transformed
from irrt.geometry.primitives import TriangleMesh

#: Keys every part takes (its pose, in the frame of its owner: the world for
#: obstacles, the robot frame for robot parts; rotation then translation).
POSE_KEYS = ("position", "axis", "angle_deg")
#: Per type: the keys it takes besides ``type``, ``name`` and the pose keys.
SCHEMA: dict[str, tuple[str, ...]] = {
    "box": ("size", "min", "max"),
    "cylinder": ("radius", "radii", "length", "segments"),
    "extrusion": ("polygon", "z"),
    "mesh": ("file", "scale"),
    "triangles": ("vertices", "triangles"),
}


#: Most sides a cylinder may have (a huge count is a huge allocation and ear clipping).
MAX_SEGMENTS = 1024


class PartError(ValueError):
    """A bad part value: ``key`` names the offending key, ``message`` says why."""

    def __init__(self, key: str, message: str):
        super().__init__(message, key)
        self.key = key
        self.message = message


def _vector(key: str, value: Any, n: int, *, positive: bool = False) -> tuple[float, ...]:
    if not isinstance(value, (list, tuple)) or len(value) != n:
        raise PartError(key, f"must be a list of {n} numbers, got {value!r}")
    out = []
    for v in value:
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise PartError(key, f"must be a list of {n} finite numbers, got {value!r}")
        if positive and not v > 0:
            raise PartError(key, f"must be positive, got {value!r}")
        out.append(float(v))
    return tuple(out)


def _vector3(key: str, value: Any) -> tuple[float, float, float]:
    x, y, z = _vector(key, value, 3)
    return x, y, z


def _positive(key: str, value: Any) -> float:
    if (
        isinstance(value, bool)
        or not isinstance(value, (int, float))
        or not math.isfinite(value)
        or not value > 0
    ):
        raise PartError(key, f"must be a positive number, got {value!r}")
    return float(value)


@dataclass(frozen=True)
class Part:
    """One solid: ``kind`` is a :data:`SCHEMA` key, ``params`` its validated keys.

    ``base_dir`` resolves a relative mesh ``file`` (the scene file's folder).
    Build parts with :meth:`make` (or the helpers :func:`box_part`, ...), which
    validate; the constructor trusts its arguments.
    """

    kind: str
    params: dict[str, Any]
    position: tuple[float, float, float] = (0.0, 0.0, 0.0)
    axis: tuple[float, float, float] = (0.0, 0.0, 1.0)
    angle_deg: float = 0.0
    name: str = ""
    base_dir: str = field(default=".", compare=False)

    @classmethod
    def make(cls, table: dict[str, Any], base_dir: str = ".") -> Part:
        """A part from a scene-file table (``type`` plus keys); PartError names a bad key."""
        kind = table.get("type")
        if (
            not isinstance(kind, str) or kind not in SCHEMA
        ):  # a table or an array is no type (nor hashable)
            got = "missing" if "type" not in table else f"got {kind!r}"
            raise PartError("type", f"{got}: must be one of {', '.join(SCHEMA)}")
        allowed = set(SCHEMA[kind]) | set(POSE_KEYS) | {"type", "name"}
        for key in table:
            if key not in allowed:
                raise PartError(
                    key,
                    f"unknown key for a {kind} (allowed: {', '.join(sorted(allowed - {'type'}))})",
                )
        name = table.get("name", "")
        if not isinstance(name, str):
            raise PartError("name", f"must be a string, got {name!r}")
        position = _vector3("position", table.get("position", (0.0, 0.0, 0.0)))
        axis = _vector3("axis", table.get("axis", (0.0, 0.0, 1.0)))
        if not any(axis):
            raise PartError("axis", "must not be the zero vector")
        angle = table.get("angle_deg", 0.0)
        if (
            isinstance(angle, bool)
            or not isinstance(angle, (int, float))
            or not math.isfinite(angle)
        ):
            raise PartError("angle_deg", f"must be a finite number, got {angle!r}")
        params = _CHECKS[kind]({k: v for k, v in table.items() if k in SCHEMA[kind]})
        part = cls(kind, params, position, axis, float(angle), name, base_dir)
        if kind != "mesh":
            part.mesh()  # a degenerate primitive fails here, naming its key
        return part

    def rotation(self) -> np.ndarray:
        return rotation_about(self.axis, math.radians(self.angle_deg))

    def mesh(self) -> TriangleMesh:
        """The part's triangles, posed (a mesh file is read here: MeshError if it cannot be).

        A primitive the geometry refuses (e.g. a size so small that half of it
        is 0) is a PartError naming its key.
        """
        try:
            return self._mesh()
        except (PartError, InputError):
            raise
        except (ValueError, ArithmeticError) as e:  # ArithmeticError: e.g. a square of a huge size
            key = next((k for k in SCHEMA[self.kind] if k in self.params), "type")
            raise PartError(key, str(e)) from None

    def _mesh(self) -> TriangleMesh:
        p = self.params
        if self.kind == "box":
            if "size" in p:
                half = np.asarray(p["size"]) / 2.0
                local = box(tuple(-half), tuple(half))
            else:
                local = box(p["min"], p["max"])
        elif self.kind == "cylinder":
            rx, ry = p["radii"] if "radii" in p else (p["radius"], p["radius"])
            local = elliptic_cylinder(rx, ry, p["length"], p.get("segments", 32))
        elif self.kind == "extrusion":
            try:
                local = extrude(p["polygon"], *p["z"])
            except ValueError as e:
                raise PartError("polygon", str(e)) from None
        elif self.kind == "triangles":
            local = (
                np.array(p["vertices"], dtype=np.float64),
                np.array(p["triangles"], dtype=np.int64),
            )
        else:
            from irrt.io.mesh import load_mesh

            m = load_mesh(self.mesh_path())
            scale = p.get("scale", 1.0)
            local = (
                np.asarray(m.vertices) * np.asarray(scale, dtype=np.float64),
                np.asarray(m.triangles).copy(),
            )
        return transformed(local, self.rotation(), np.asarray(self.position))

    def mesh_path(self) -> str:
        f = self.params["file"]
        return f if os.path.isabs(f) else os.path.normpath(os.path.join(self.base_dir, f))

    def to_table(self) -> dict[str, Any]:
        """The scene-file table that :meth:`make` reads back into this part."""
        out: dict[str, Any] = {"type": self.kind}
        if self.name:
            out["name"] = self.name
        for key in SCHEMA[self.kind]:
            if key in self.params:
                v = self.params[key]
                nested = key in ("polygon", "vertices", "triangles")
                out[key] = (
                    [list(q) for q in v] if nested else (list(v) if isinstance(v, tuple) else v)
                )
        if any(self.position):
            out["position"] = list(self.position)
        if self.angle_deg:
            out["axis"] = list(self.axis)
            out["angle_deg"] = self.angle_deg
        return out


def _check_box(p: dict[str, Any]) -> dict[str, Any]:
    if "size" in p:
        if "min" in p or "max" in p:
            raise PartError("size", "give either size or min and max, not both")
        return {"size": _vector("size", p["size"], 3, positive=True)}
    if "min" not in p or "max" not in p:
        raise PartError("size", "a box needs size, or min and max")
    lo, hi = _vector("min", p["min"], 3), _vector("max", p["max"], 3)
    if not all(h > low for low, h in zip(lo, hi)):
        raise PartError("max", f"must exceed min on every axis (min {list(lo)}, max {list(hi)})")
    return {"min": lo, "max": hi}


def _check_cylinder(p: dict[str, Any]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    if ("radius" in p) == ("radii" in p):
        raise PartError(
            "radius", "a cylinder needs exactly one of radius (circular) or radii (oval: [rx, ry])"
        )
    if "radius" in p:
        out["radius"] = _positive("radius", p["radius"])
    else:
        out["radii"] = _vector("radii", p["radii"], 2, positive=True)
    if "length" not in p:
        raise PartError("length", "missing (the cylinder's length along its z axis)")
    out["length"] = _positive("length", p["length"])
    if "segments" in p:
        s = p["segments"]
        if isinstance(s, bool) or not isinstance(s, int) or not 3 <= s <= MAX_SEGMENTS:
            raise PartError("segments", f"must be an integer from 3 to {MAX_SEGMENTS}, got {s!r}")
        out["segments"] = s
    return out


def _check_extrusion(p: dict[str, Any]) -> dict[str, Any]:
    if "polygon" not in p:
        raise PartError("polygon", "missing (a list of [x, y] vertices)")
    poly = p["polygon"]
    if not isinstance(poly, list) or not all(isinstance(q, (list, tuple)) for q in poly):
        raise PartError("polygon", "must be a list of [x, y] pairs")
    pts = [_vector("polygon", q, 2) for q in poly]
    try:
        as_polygon(pts)
    except ValueError as e:
        raise PartError("polygon", str(e)) from None
    if "z" not in p:
        raise PartError("z", "missing ([z_low, z_high] of the extrusion)")
    z = _vector("z", p["z"], 2)
    if not z[1] > z[0]:
        raise PartError("z", f"must be [z_low, z_high] with z_low < z_high, got {list(z)}")
    return {"polygon": tuple(pts), "z": z}


def _check_mesh(p: dict[str, Any]) -> dict[str, Any]:
    f = p.get("file")
    if not isinstance(f, str) or not f:
        raise PartError("file", "missing (a mesh file name: .stl .obj .ply .gltf .glb .dae)")
    out: dict[str, Any] = {"file": f}
    if "scale" in p:
        s = p["scale"]
        out["scale"] = (
            _vector("scale", s, 3, positive=True) if isinstance(s, list) else _positive("scale", s)
        )
    return out


def _check_triangles(p: dict[str, Any]) -> dict[str, Any]:
    """An inline triangle list: zero-area triangles are allowed (CAD exports have them), bad indices are not."""
    for key in ("vertices", "triangles"):
        if not isinstance(p.get(key), list) or not p[key]:
            raise PartError(
                key, "missing or empty (vertices: [[x, y, z], ...], triangles: [[i, j, k], ...])"
            )
    verts = tuple(_vector("vertices", v, 3) for v in p["vertices"])
    tris = []
    for t in p["triangles"]:
        if (
            not isinstance(t, list)
            or len(t) != 3
            or not all(isinstance(i, int) and not isinstance(i, bool) for i in t)
        ):
            raise PartError(
                "triangles", f"each triangle must be 3 integer vertex indices, got {t!r}"
            )
        if not all(0 <= i < len(verts) for i in t):
            raise PartError("triangles", f"index out of range 0..{len(verts) - 1}: {t!r}")
        tris.append(tuple(t))
    return {"vertices": verts, "triangles": tuple(tris)}


_CHECKS = {"box": _check_box, "cylinder": _check_cylinder, "extrusion": _check_extrusion, "mesh": _check_mesh,
           "triangles": _check_triangles}  # fmt: skip


# ------------------------------------------------------------------ helpers for scene code
def box_part(
    low: tuple[float, float, float], high: tuple[float, float, float], name: str = "", **pose: Any
) -> Part:
    """A box from its corners (in the part frame)."""
    return Part.make({"type": "box", "min": list(low), "max": list(high), "name": name, **pose})


def sized_box(size: tuple[float, float, float], name: str = "", **pose: Any) -> Part:
    """A box of ``size`` centred on its pose."""
    return Part.make({"type": "box", "size": list(size), "name": name, **pose})


def cylinder_part(radius: float | tuple[float, float], length: float, name: str = "", segments: int = 32,
                  **pose: Any) -> Part:  # fmt: skip
    """A circular (``radius``) or oval (``(rx, ry)``) cylinder along the part's z axis."""
    key: dict[str, Any] = (
        {"radii": list(radius)} if isinstance(radius, tuple) else {"radius": radius}
    )
    return Part.make(
        {"type": "cylinder", **key, "length": length, "segments": segments, "name": name, **pose}
    )


def triangles_part(
    vertices: np.ndarray, triangles: np.ndarray, name: str = "", **pose: Any
) -> Part:
    """An inline triangle mesh (for generated shapes no primitive describes)."""
    return Part.make({"type": "triangles", "vertices": np.asarray(vertices, dtype=np.float64).tolist(),
                      "triangles": np.asarray(triangles, dtype=np.int64).tolist(), "name": name, **pose})  # fmt: skip


def extrusion_part(
    polygon: list[tuple[float, float]], z: tuple[float, float], name: str = "", **pose: Any
) -> Part:
    """A 2D outline swept along z."""
    return Part.make(
        {
            "type": "extrusion",
            "polygon": [list(q) for q in polygon],
            "z": list(z),
            "name": name,
            **pose,
        }
    )


__all__ = ["POSE_KEYS", "SCHEMA", "Part", "PartError", "box_part", "cylinder_part", "extrusion_part",
           "sized_box", "triangles_part"]  # fmt: skip
