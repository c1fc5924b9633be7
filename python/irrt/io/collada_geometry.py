"""COLLADA geometry as assimp reads it: sources, inputs and one vertex per face corner.

The tool's robot centre is the mean of assimp's vertex list, which starts out
as what ``ColladaParser::ReadMesh``/``ReadPrimitives`` push: for every face
corner, in document order, one value per input of that corner (float32,
through the accessor's offset, stride and component order), an attribute that
appears late padded with assimp's defaults; ``ColladaLoader::CreateMesh``
then cuts that list per submesh and ``ScenePreprocessor`` clears unused
texture-coordinate components. Vertex joining (:mod:`irrt.io.assimp_vertices`)
works on this list, so its order and padding are reproduced exactly. Written
from reading assimp 5.2.5 (``ColladaParser.cpp``, ``ColladaLoader.cpp``,
``ScenePreprocessor.cpp``), not copied.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from lxml import etree

from irrt.io.assimp_scene import AiMesh
from irrt.io.collada_xml import (ColladaFormatError, attr_int, child_elements, descendant_elements, local_name,
                                 parse_floats, parse_ints)  # fmt: skip

F32 = np.float32
_KINDS = {"POSITION": "position", "TEXCOORD": "tex", "NORMAL": "normal", "COLOR": "color", "VERTEX": "vertex",
          "BINORMAL": "bitangent", "TEXBINORMAL": "bitangent", "TANGENT": "tangent",
          "TEXTANGENT": "tangent"}  # fmt: skip
_PADS = {
    "normal": (0, 1, 0),
    "tangent": (1, 0, 0),
    "bitangent": (0, 0, 1),
}  # texture coordinates pad with 0
_SUB = {
    "X": 0,
    "R": 0,
    "S": 0,
    "U": 0,
    "Y": 1,
    "G": 1,
    "T": 1,
    "V": 1,
    "Z": 2,
    "B": 2,
    "P": 2,
    "A": 3,
}


@dataclass(eq=False)
class _Accessor:
    count: int
    offset: int
    stride: int
    source: str
    sub: list[int]
    data: np.ndarray | None = None


@dataclass(eq=False)
class _Input:
    kind: str
    accessor: str
    offset: int = 0
    set: int = 0
    resolved: _Accessor | None = None


class _Stream:
    """A growing float32 (n, 3) vertex attribute with assimp's pad-on-push rule."""

    def __init__(self, pad: tuple[int, int, int]) -> None:
        self.parts: list[np.ndarray] = []
        self.n = 0
        self.pad = np.array(pad, F32)

    def pad_to(self, n: int) -> None:
        if n > self.n:
            self.parts.append(np.tile(self.pad, (n - self.n, 1)))
            self.n = n

    def add(self, rows: np.ndarray) -> None:
        self.parts.append(rows)
        self.n += len(rows)

    def array(self) -> np.ndarray:
        return np.concatenate(self.parts).astype(F32) if self.parts else np.zeros((0, 3), F32)


@dataclass
class Geometry:
    """One <geometry>: vertex streams, face sizes and (material, face count) submeshes, as read so far."""

    vertex_id: str = ""
    per_vertex: list[_Input] = field(default_factory=list)
    streams: dict[str, _Stream] = field(default_factory=dict)
    uv_components: list[int] = field(default_factory=lambda: [2] * 8)
    face_sizes: list[np.ndarray] = field(default_factory=list)
    submeshes: list[tuple[str, int]] = field(default_factory=list)
    arrays: dict[str, np.ndarray] | None = None


class GeometryReader:
    """The geometry half of assimp's ColladaParser state: float arrays, accessors and geometries by id.

    Sources are registered as they are read; a ``<p>`` resolves its inputs
    against all sources read before it, in this or an earlier geometry.
    """

    def __init__(self) -> None:
        self.data: dict[str, np.ndarray | None] = {}
        self.accessors: dict[str, _Accessor] = {}
        self.geometries: dict[str, Geometry] = {}

    def read_library(self, el: etree._Element) -> None:
        """<library_geometries>: the <mesh> of each <geometry> (the first geometry of an id wins)."""
        for g in child_elements(el):
            gid = g.get("id", "")
            if local_name(g) == "geometry" and gid not in self.geometries:
                self.geometries[gid] = geo = Geometry()
                for m in child_elements(g):
                    if local_name(m) == "mesh":
                        self._mesh(m, geo)

    def _mesh(self, m: etree._Element, geo: Geometry) -> None:
        """ColladaParser::ReadMesh: sources, vertices and primitives in document (pre-)order."""
        for el in descendant_elements(m):
            tag = local_name(el)
            if tag == "source":
                self._source(el)
            elif tag == "vertices":
                geo.vertex_id = el.get("id", "")
                for c in child_elements(el):
                    if local_name(c) != "input":
                        raise ColladaFormatError(f"unexpected <{local_name(c)}> in <vertices>")
                    if (inp := self._input(c)) is not None:
                        geo.per_vertex.append(inp)
            elif tag in (
                "triangles",
                "lines",
                "linestrips",
                "polygons",
                "polylist",
                "trifans",
                "tristrips",
            ):
                self._primitives(el, geo, tag)

    def _source(self, el: etree._Element) -> None:
        """A <source>: its float array (assimp's fast_atof) and accessor, by id."""
        for d in descendant_elements(el):
            tag = local_name(d)
            if tag in ("float_array", "IDREF_array", "Name_array"):
                count = attr_int(d, "count")
                if count < 0:
                    raise ColladaFormatError(f"negative count in <{tag}>")
                self.data[d.get("id", "")] = (
                    parse_floats(d.text or "", count) if tag == "float_array" else None
                )
            elif tag == "technique_common":
                acc = next((a for a in child_elements(d) if local_name(a) == "accessor"), None)
                if acc is None:
                    continue
                src = acc.get("source", "")
                if not src.startswith("#"):
                    raise ColladaFormatError(f"unknown reference format {src!r} in <accessor>")
                sub, params = (
                    [0, 0, 0, 0],
                    [p for p in descendant_elements(acc) if local_name(p) == "param"],
                )
                for k, p in enumerate(params):
                    if p.get("name") in _SUB:
                        sub[_SUB[p.get("name")]] = k
                count, offset, stride = (
                    attr_int(acc, "count"),
                    attr_int(acc, "offset"),
                    attr_int(acc, "stride", 1),
                )
                if min(count, offset, stride) < 0:
                    raise ColladaFormatError("negative count, offset or stride in <accessor>")
                self.accessors[el.get("id", "")] = _Accessor(count, offset, stride, src[1:], sub)

    def _input(self, el: etree._Element) -> _Input | None:
        """An <input>; None for semantics assimp ignores (after checking its reference, as assimp does)."""
        kind, src = _KINDS.get(el.get("semantic", "")), el.get("source", "")
        if not src.startswith("#"):
            raise ColladaFormatError(f"unknown reference format {src!r} in <input>")
        uv_set = attr_int(el, "set") if kind in ("tex", "color") else 0
        inp = _Input(kind or "", src[1:], attr_int(el, "offset"), uv_set)
        if min(inp.offset, inp.set) < 0:
            raise ColladaFormatError("negative offset or set in <input>")
        return inp if kind else None

    def _primitives(self, el: etree._Element, geo: Geometry, tag: str) -> None:
        """ColladaParser::ReadIndexData: one submesh; unknown sub-elements are errors, as in assimp."""
        count, inputs, vcount, faces = attr_int(el, "count"), [], np.zeros(0, np.int64), 0
        if count < 0:
            raise ColladaFormatError(f"negative count in <{tag}>")
        for d in descendant_elements(el):
            sub = local_name(d)
            if sub == "input":
                if (inp := self._input(d)) is not None:
                    inputs.append(inp)
            elif sub == "vcount" and count:
                vcount = parse_ints(d.text, "vcount")
                if len(vcount) < count or (vcount < 0).any():
                    raise ColladaFormatError("too few or negative values in <vcount>")
                vcount = vcount[:count]
            elif sub == "p":
                faces += self._p(d, geo, inputs, count, vcount, tag)
            elif sub not in ("extra", "ph"):
                raise ColladaFormatError(f"unexpected <{sub}> in <{tag}>")
        geo.submeshes.append((el.get("material", ""), faces))

    def _p(
        self,
        el: etree._Element,
        geo: Geometry,
        inputs: list[_Input],
        count: int,
        vcount: np.ndarray,
        tag: str,
    ) -> int:
        """One <p>: per-corner attributes appended to the geometry (ColladaParser::ReadPrimitives)."""
        stride = max([1] + [i.offset + 1 for i in inputs])
        vo = next((i.offset for i in reversed(inputs) if i.kind == "vertex"), None)
        expected = {"polylist": int(vcount.sum()), "lines": 2 * count, "triangles": 3 * count}.get(
            tag, 0
        )
        idx = np.maximum(parse_ints(el.text, "p"), 0) if count > 0 else np.zeros(0, np.int64)
        if expected > 0 and len(idx) != expected * stride:
            if tag != "lines":
                raise ColladaFormatError(
                    f"<{tag}> has {len(idx)} indices, expected {expected * stride}"
                )
            count = len(idx) // stride // 2  # assimp's work-around for SketchUp's line counts
        elif expected == 0 and len(idx) % stride:
            raise ColladaFormatError(f"<{tag}> index count is not a multiple of its inputs")
        if vo is None:
            raise ColladaFormatError(f"<{tag}> has no VERTEX input")
        for inp in geo.per_vertex + [i for i in inputs if i.kind != "vertex"]:
            if inp.resolved is None:
                acc = self.accessors.get(inp.accessor)
                if acc is None or (acc.data is None and self.data.get(acc.source) is None):
                    raise ColladaFormatError(f"cannot resolve source {inp.accessor!r}")
                acc.data = acc.data if acc.data is not None else self.data[acc.source]
                inp.resolved = acc
        if any(i.kind == "vertex" and i.accessor != geo.vertex_id for i in inputs):
            raise ColladaFormatError("unsupported vertex referencing scheme")
        if tag == "polylist" and len(vcount) < count:
            raise ColladaFormatError("<polylist> without a <vcount> before its <p>")
        nv, s = len(idx) // stride, np.arange(max(len(idx) // stride - 2, 0))
        if tag in ("lines", "triangles"):
            k = 2 if tag == "lines" else 3
            n, corners, sizes = count, np.arange(k * count), np.full(count, k)
        elif tag == "polylist":
            n, corners, sizes = count, np.arange(expected), vcount
        elif tag in ("polygons", "trifans"):
            n, corners, sizes = 1, np.arange(nv), np.array([nv])
        elif tag == "tristrips":
            odd = s % 2 == 1
            n, sizes = nv - 2, np.full(max(nv - 2, 0), 3)
            corners = np.stack([np.where(odd, s + 1, s), np.where(odd, s, s + 1), s + 2], 1).ravel()
        else:
            n, sizes, s = nv - 1, np.full(max(nv - 1, 0), 2), np.arange(max(nv - 1, 0))
            corners = np.stack([s, s + 1], 1).ravel()
        if n < 0 or (sizes == 0).any():
            raise ColladaFormatError(f"<{tag}> has an empty primitive")
        base = corners * stride
        if len(base) and base.max() + stride > len(idx):
            raise ColladaFormatError(f"<{tag}> has too few indices")
        pushes = [(i, idx[base + vo]) for i in geo.per_vertex] + [
            (i, idx[base + i.offset]) for i in inputs
        ]
        self._push(geo, pushes, len(corners))
        geo.face_sizes.append(np.asarray(sizes, np.int64))
        return n

    def _push(self, geo: Geometry, pushes: list[tuple[_Input, np.ndarray]], n: int) -> None:
        """Append each corner's attributes in assimp's order, padding late attributes."""
        rows = []
        for inp, ids in pushes:
            if inp.kind == "vertex":
                continue
            acc = inp.resolved
            assert acc is not None and acc.data is not None  # read_primitive resolved every input
            if len(ids) and ids.max() >= acc.count:
                raise ColladaFormatError(
                    f"index {ids.max()} out of range of source {inp.accessor!r}"
                )
            cols = (acc.offset + ids * acc.stride)[:, None] + np.array(acc.sub)[None, :]
            if cols.size and cols.max() >= len(acc.data):
                raise ColladaFormatError(f"source {inp.accessor!r} is shorter than its accessor")
            target = {"position": "position", "normal": "normal", "tangent": "tangent", "bitangent": "bitangent",
                      "tex": f"tex{inp.set}" if inp.set < 8 else None}.get(inp.kind)  # fmt: skip
            if target is None:
                continue
            if inp.kind == "tex" and n and (acc.sub[2] or acc.sub[3]):
                geo.uv_components[inp.set] = 3
            if target not in geo.streams:
                geo.streams[target] = _Stream(_PADS.get(target, (0, 0, 0)))
            rows.append((geo.streams[target], acc.data[cols][:, :3]))
        if not n or not rows:
            return
        pos = geo.streams.get("position")
        if rows[0][0] is pos and len({id(r[0]) for r in rows}) == len(rows):
            p0 = pos.n
            for stream, v in rows:
                stream.pad_to(p0)
                stream.add(v)
            return
        for k in range(n):  # unusual input order: replay assimp's corner-by-corner rule
            for stream, v in rows:
                if stream is not pos:
                    if pos is None or pos.n == 0:
                        raise ColladaFormatError("vertex attribute before any position")
                    stream.pad_to(pos.n - 1)
                stream.add(v[k : k + 1])


def create_mesh(geo: Geometry, vs: int, fs: int, nf: int) -> AiMesh:
    """ColladaLoader::CreateMesh plus ScenePreprocessor's texture-coordinate clean-up."""
    arr = geo.arrays
    assert arr is not None  # the caller packs the streams into arrays once per geometry
    pos = arr.get("position", np.zeros((0, 3), F32))
    if not len(pos):
        raise ColladaFormatError("a mesh has faces but no vertex positions")
    sizes = arr["sizes"][fs : fs + nf]
    nv = int(sizes.sum())
    if vs + nv > len(pos):
        raise ColladaFormatError("a mesh references more vertices than it defines")

    def part(key: str) -> np.ndarray | None:
        a = arr.get(key)
        return a[vs : vs + nv].copy() if a is not None and len(a) >= vs + nv else None

    uv = None
    for k in range(8):
        if (uv := part(f"tex{k}")) is not None:
            if geo.uv_components[k] != 3:
                uv[:, 2] = 0
            break
    mesh = AiMesh(pos[vs : vs + nv].copy(), sizes.copy(), np.arange(nv), part("normal"), part("tangent"),
                  part("bitangent"), uv)  # fmt: skip
    if mesh.tangents is not None and mesh.normals is not None and mesh.bitangents is None:
        a, b = mesh.normals, mesh.tangents
        mesh.bitangents = np.stack([a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1], a[:, 2] * b[:, 0] - a[:, 0] * b[:, 2],
                                    a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]], 1).astype(F32)  # fmt: skip
    return mesh
