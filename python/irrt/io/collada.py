"""COLLADA (``.dae``) import with the semantics of assimp 5.2, the importer of OMPL.app.

Why not trimesh/pycollada here: OMPL.app re-centres the robot on the mean of the
vertex list *as assimp builds it* and hands assimp's float32 coordinates to the
collision checker. Both depend on details no other COLLADA reader shares:
assimp's number parser (``fast_atof``, not correctly rounded), one vertex per
face corner carrying the inputs of that corner, the ``<unit>``/``<up_axis>``
root transform (``Z_UP``: (x, y, z) -> (x, z, -y)), and the scene-graph
flattening of ``aiProcess_OptimizeGraph`` with float32 matrix products and
inverses in assimp's operation order. This module reproduces the importer
(and the float32 helpers it needs); the post-processing steps are in
:mod:`irrt.io.mesh`. Written from reading assimp 5.2.5 (``ColladaParser.cpp``,
``ColladaLoader.cpp``, ``fast_atof.h``, ``matrix4x4.inl``), not copied.
Skinned or morphed geometry (``<library_controllers>``) is refused rather
than imported differently; a scene without geometry is refused too (assimp
would make a mesh of the node skeleton).
"""

from __future__ import annotations

import ctypes
import ctypes.util
import re
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from lxml import etree

F32 = np.float32


class ColladaFormatError(ValueError):
    """The file is not a COLLADA document assimp would import (message says why)."""


# ----------------------------------------------------------- float32 libm
def _libm(name: str, nargs: int) -> Callable[..., np.float32]:
    """glibc's float function ``name``, which assimp calls (numpy's float32 ufunc if unavailable)."""
    fallback = {"powf": np.power, "cosf": np.cos, "sinf": np.sin, "acosf": np.arccos}[name]
    try:
        fn = getattr(ctypes.CDLL(ctypes.util.find_library("m") or "libm.so.6"), name)
    except (OSError, AttributeError):
        return lambda *args: fallback(*(F32(a) for a in args))
    fn.restype, fn.argtypes = ctypes.c_float, [ctypes.c_float] * nargs
    return lambda *args: F32(fn(*args))


powf, cosf, sinf, acosf = (_libm(n, k) for n, k in (("powf", 2), ("cosf", 1), ("sinf", 1), ("acosf", 1)))


# ------------------------------------------------------------ numbers
_FRAC_SCALE = np.array([0.0] + [float(f"1e-{k}") for k in range(1, 16)])  # assimp's fast_atof_table
_SEP = re.compile(r"[ \t\r\n]+")
_SKIP = re.compile(r"[ \t\r\n]*")
_SIMPLE = re.compile(r"[+-]?\d{1,18}(?:\.\d*)?(?:[eE][+-]?\d{1,9})?")
_NUMBER = re.compile(
    r"([+-]?)(?:([nN][aA][nN])|([iI][nN][fF])(?:[iI][nN][iI][tT][yY])?"
    r"|(\d*)(?:[.,](\d+)|(\.))?(?:[eE]([+-]?)(\d+))?)"
)


def _atof_at(s: str, pos: int) -> tuple[np.float32, int]:
    """One number at ``pos`` exactly as ``fast_atoreal_move<float>``; (value, end)."""
    m = _NUMBER.match(s, pos)
    sign, nan, inf, ip, frac, _dot, esign, edigits = m.groups()
    if nan:
        return F32(np.nan), m.end()
    if inf:
        return (F32(-np.inf) if sign == "-" else F32(np.inf)), m.end()
    if not ip and frac is None:
        raise ColladaFormatError(f"cannot parse {s[pos:pos + 20]!r} as a number")
    if len(ip) > 19 or (ip and int(ip) >= 2**64) or (edigits and len(edigits) > 19):
        raise ColladaFormatError(f"number too long: {s[pos:pos + 30]!r}")
    f = F32(np.uint64(int(ip))) if ip else F32(0)  # uint64 -> float, rounded once
    if frac is not None:  # up to 15 digits, scaled in double, added in float
        f = F32(f + F32(float(int(frac[:15])) * _FRAC_SCALE[min(len(frac), 15)]))
    if edigits:
        e = F32(np.uint64(int(edigits)))
        f = F32(f * powf(F32(10), -e if esign == "-" else e))
    return (-f if sign == "-" else f), m.end()


def _floats_vectorised(tokens: list[str]) -> np.ndarray:
    """The common case of :func:`parse_floats`: plain decimal tokens, same arithmetic."""
    a = np.array(tokens)
    neg = np.char.startswith(a, "-")
    mant, _, ex = np.char.partition(np.char.lower(np.char.lstrip(a, "+-")), "e").T
    ip, _, fp = np.char.partition(mant, ".").T
    f = ip.astype(np.uint64).astype(F32)
    fp = fp.astype("<U15")
    nd = np.char.str_len(fp)
    frac = np.where(nd > 0, fp, "0").astype(np.int64).astype(np.float64) * _FRAC_SCALE[nd]
    f = f + frac.astype(F32)
    has_e = np.char.str_len(ex) > 0
    if has_e.any():
        e = np.char.lstrip(ex[has_e], "+")
        mag = np.char.lstrip(e, "-").astype(np.int64).astype(F32)
        exps = np.where(np.char.startswith(e, "-"), -mag, mag)
        f[has_e] = f[has_e] * np.array([powf(F32(10), x) for x in exps], dtype=F32)
    return np.where(neg, -f, f).astype(F32)


def parse_floats(text: str, count: int) -> np.ndarray:
    """``count`` float32 values from a whitespace-separated list, as assimp reads them.

    Extra values are ignored and too few raise, as in assimp's ``float_array``.
    """
    s = text.strip(" \t\n\v\f\r")
    tokens = _SEP.split(s, maxsplit=count) if s else []
    if len(tokens) >= count and all(_SIMPLE.fullmatch(t) for t in tokens[:count]):
        return _floats_vectorised(tokens[:count]) if count else np.zeros(0, F32)
    out, pos = np.empty(count, F32), 0
    for i in range(count):
        if pos >= len(s):
            raise ColladaFormatError(f"expected {count} values, found {i}")
        out[i], pos = _atof_at(s, pos)
        pos = _SKIP.match(s, pos).end()
    return out


def _ints(text: str | None, what: str) -> np.ndarray:
    """Whitespace-separated integers (assimp clamps negative indices to 0)."""
    s = (text or "").strip(" \t\n\v\f\r")
    try:
        return np.maximum(np.array(_SEP.split(s) if s else [], dtype=np.int64), 0)
    except (ValueError, OverflowError):
        raise ColladaFormatError(f"bad integer in <{what}>") from None


def _attr_int(el: etree._Element, name: str, default: int = 0) -> int:
    """An integer attribute as pugixml's as_int reads it (leading digits; else ``default``)."""
    m = re.match(r"\s*([+-]?\d+)", el.get(name, ""))
    return int(m.group(1)) if m else default


# ------------------------------------------------------- float32 matrices
def mat_mul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``a * b`` as aiMatrix4x4's ``operator*=`` rounds it (float32, k in order)."""
    c = np.empty((4, 4), F32)
    for i in range(4):
        for j in range(4):
            c[i, j] = b[0, j] * a[i, 0] + b[1, j] * a[i, 1] + b[2, j] * a[i, 2] + b[3, j] * a[i, 3]
    return c


def transform_points(m: np.ndarray, p: np.ndarray) -> np.ndarray:
    """``m * v`` for each row of ``p`` (aiMatrix4x4 * aiVector3D, float32)."""
    x, y, z = p[:, 0], p[:, 1], p[:, 2]
    return np.stack([m[r, 0] * x + m[r, 1] * y + m[r, 2] * z + m[r, 3] for r in range(3)], axis=1).astype(F32)


def _normalize(v: np.ndarray) -> np.ndarray:
    """aiVector3D::Normalize (multiply by 1/length; zero stays zero)."""
    n = np.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
    return v if n == 0 else (v * (F32(1) / n)).astype(F32)


def _node_transform(steps: list[tuple[str, np.ndarray]]) -> np.ndarray:
    """ColladaParser::CalculateResultTransform: the steps multiplied in order."""
    res = np.eye(4, dtype=F32)
    for kind, f in steps:
        t = np.eye(4, dtype=F32)
        if kind == "matrix":
            t = f.reshape(4, 4)
        elif kind == "translate":
            t[:3, 3] = f
        elif kind == "scale":
            t[0, 0], t[1, 1], t[2, 2] = f
        elif kind == "rotate":
            a = F32(f[3] * F32(np.pi)) / F32(180)
            c, s = cosf(a), sinf(a)
            u, (x, y, z) = F32(1) - c, f[:3]
            t[:3, :3] = [[u*x*x + c, u*x*y - s*z, u*x*z + s*y],
                         [u*x*y + s*z, u*y*y + c, u*y*z - s*x],
                         [u*x*z - s*y, u*y*z + s*x, u*z*z + c]]  # fmt: skip
        elif kind == "lookat":
            pos, up = f[0:3], _normalize(f[6:9])
            d = _normalize((f[3:6] - pos).astype(F32))
            right = _normalize(np.array([d[1]*up[2] - d[2]*up[1], d[2]*up[0] - d[0]*up[2],
                                         d[0]*up[1] - d[1]*up[0]], F32))  # fmt: skip
            t[:3, 0], t[:3, 1], t[:3, 2], t[:3, 3] = right, up, -d, pos
        else:  # <skew>: assimp asserts in debug builds and ignores it in release builds
            continue
        res = mat_mul(res, t)
    return res


# ------------------------------------------------------------ scene model
@dataclass
class AiMesh:
    """One aiMesh: float32 per-vertex arrays and faces (sizes + flat vertex indices)."""

    positions: np.ndarray
    face_sizes: np.ndarray
    face_index: np.ndarray
    normals: np.ndarray | None = None
    tangents: np.ndarray | None = None
    bitangents: np.ndarray | None = None
    uv: np.ndarray | None = None  #: first texture-coordinate set, the only one vertex joining compares


@dataclass
class AiNode:
    """One aiNode: name, float32 local transform, mesh indices, children."""

    name: str
    transform: np.ndarray
    meshes: list[int] = field(default_factory=list)
    children: list[AiNode] = field(default_factory=list)


@dataclass
class AiScene:
    """An imported scene: its meshes and the root of its node tree."""

    meshes: list[AiMesh]
    root: AiNode


def read_collada(path: str) -> tuple[AiScene, set[str]]:
    """Import a COLLADA file as assimp's importer does (before any post-processing).

    Returns the scene and the node names assimp's graph optimisation must keep
    (nodes of cameras, lights and animations). Raises
    :class:`ColladaFormatError` (or ``OSError``) for what assimp rejects.
    """
    with open(path, "rb") as fh:
        return _Document(fh.read()).build_scene()


def xml_root(data: bytes) -> etree._Element:
    """Parse without network access, entity expansion or comments."""
    parser = etree.XMLParser(resolve_entities=False, no_network=True, huge_tree=True,
                             remove_comments=True, remove_pis=True)  # fmt: skip
    try:
        return etree.fromstring(data, parser)
    except etree.XMLSyntaxError as e:
        raise ColladaFormatError(f"malformed XML: {e}") from None


def _local(el: etree._Element) -> str:
    """The element name without namespace (assimp's pugixml ignores the default namespace)."""
    return el.tag.rpartition("}")[2] if isinstance(el.tag, str) else ""


def _children(el: etree._Element) -> list[etree._Element]:
    """Child elements (not comments or entities)."""
    return [c for c in el if isinstance(c.tag, str)]


def _descendants(el: etree._Element) -> list[etree._Element]:
    """Descendant elements in document order (assimp's pre-order XmlNodeIterator)."""
    return [c for c in el.iterdescendants() if isinstance(c.tag, str)]


_KINDS = {"POSITION": "position", "TEXCOORD": "tex", "NORMAL": "normal", "COLOR": "color", "VERTEX": "vertex",
          "BINORMAL": "bitangent", "TEXBINORMAL": "bitangent", "TANGENT": "tangent",
          "TEXTANGENT": "tangent"}  # fmt: skip
_PADS = {"normal": (0, 1, 0), "tangent": (1, 0, 0), "bitangent": (0, 0, 1)}  # texture coordinates pad with 0
_SUB = {"X": 0, "R": 0, "S": 0, "U": 0, "Y": 1, "G": 1, "T": 1, "V": 1, "Z": 2, "B": 2, "P": 2, "A": 3}
_UP = {"X_UP": [[0, -1, 0, 0], [1, 0, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]],
       "Z_UP": [[1, 0, 0, 0], [0, 0, 1, 0], [0, -1, 0, 0], [0, 0, 0, 1]]}  # fmt: skip
_TRANSFORMS = {"matrix": 16, "translate": 3, "scale": 3, "rotate": 4, "lookat": 9, "skew": 7}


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
class _Geometry:
    vertex_id: str = ""
    per_vertex: list[_Input] = field(default_factory=list)
    streams: dict[str, _Stream] = field(default_factory=dict)
    uv_components: list[int] = field(default_factory=lambda: [2] * 8)
    face_sizes: list[np.ndarray] = field(default_factory=list)
    submeshes: list[tuple[str, int]] = field(default_factory=list)
    arrays: dict[str, np.ndarray] | None = None


@dataclass
class _Node:
    id: str = ""
    sid: str = ""
    name: str = ""
    transforms: list[tuple[str, np.ndarray]] = field(default_factory=list)
    children: list[_Node] = field(default_factory=list)
    instances: list[str] = field(default_factory=list)
    geometries: list[tuple[str, dict[str, str]]] = field(default_factory=list)
    attached: list[str] = field(default_factory=list)  #: camera and light ids


class _Document:
    """The parsed COLLADA document (assimp's ColladaParser state)."""

    def __init__(self, data: bytes) -> None:
        root = xml_root(data)
        if _local(root) != "COLLADA":
            raise ColladaFormatError("not a COLLADA document (no <COLLADA> root element)")
        self.data: dict[str, np.ndarray | None] = {}
        self.accessors: dict[str, _Accessor] = {}
        self.geometries: dict[str, _Geometry] = {}
        self.nodes: dict[str, _Node] = {}
        self.scene: _Node | None = None
        self.unit, self.up = F32(1), ""
        self.attachables: set[str] = set()  # camera and light ids
        self.locked: set[str] = set()  # animated node ids
        self.controllers = False
        for el in _children(root):
            tag = _local(el)
            if tag == "asset":
                self._asset(el)
            elif tag == "library_geometries":
                for g in _children(el):
                    gid = g.get("id", "")
                    if _local(g) == "geometry" and gid not in self.geometries:
                        self.geometries[gid] = geo = _Geometry()
                        for m in _children(g):
                            if _local(m) == "mesh":
                                self._mesh(m, geo)
            elif tag == "library_visual_scenes":
                for vs in _children(el):
                    if _local(vs) == "visual_scene":
                        node = _Node(id=vs.get("id", ""), name=vs.get("name", "Scene"))
                        self.nodes[node.id] = node
                        self._node(vs, node)
            elif tag == "library_nodes":
                self._node(el, None)
            elif tag == "scene":
                self._scene(el)
            elif tag == "library_controllers":
                self.controllers = self.controllers or any(_local(c) == "controller" for c in _children(el))
            elif tag in ("library_cameras", "library_lights"):
                self.attachables |= {c.get("id", "") for c in _children(el) if _local(c) in ("camera", "light")}
            elif tag == "library_animations":
                self.locked |= {c.get("target", "").split("/")[0] for c in _descendants(el) if _local(c) == "channel"}

    # ------------------------------------------------------------ header
    def _asset(self, el: etree._Element) -> None:
        """<unit meter> (a bad value keeps 1, as assimp) and <up_axis> (compared verbatim)."""
        for c in _children(el):
            if _local(c) == "unit":
                self.unit = F32(1)
                if "meter" in c.attrib:
                    try:
                        self.unit = _atof_at(c.get("meter"), 0)[0]
                    except ColladaFormatError:
                        pass  # assimp warns and keeps 1
            elif _local(c) == "up_axis":
                self.up = c.text or ""

    def _scene(self, el: etree._Element) -> None:
        """<scene>: the visual scene (defined earlier in the file) is the root node."""
        for c in _children(el):
            if _local(c) == "instance_visual_scene":
                url = c.get("url", "")
                if self.scene is not None:
                    raise ColladaFormatError("more than one <instance_visual_scene>")
                if not url.startswith("#") or url[1:] not in self.nodes:
                    raise ColladaFormatError(f"cannot resolve visual scene {url!r}")
                self.scene = self.nodes[url[1:]]

    # ------------------------------------------------------------ nodes
    def _node(self, el: etree._Element, node: _Node | None) -> None:
        """ColladaParser::ReadSceneNode: children, transforms and instances (library nodes if ``node`` is None)."""
        for c in _children(el):
            tag = _local(c)
            if tag == "node":
                child = _Node(id=c.get("id", ""), sid=c.get("sid", ""), name=c.get("name", ""))
                if node is not None:
                    node.children.append(child)
                else:
                    self.nodes[child.id] = child
                self._node(c, child)
            elif node is None:
                continue
            elif tag in _TRANSFORMS:
                node.transforms.append((tag, parse_floats(c.text or "", _TRANSFORMS[tag])))
            elif tag in ("instance_node", "instance_geometry", "instance_controller", "instance_camera",
                         "instance_light"):  # fmt: skip
                url = c.get("url", "")
                if tag in ("instance_node", "instance_camera", "instance_light") and "url" not in c.attrib:
                    continue
                if not url.startswith("#"):
                    if tag == "instance_node":
                        continue  # assimp logs and skips it
                    raise ColladaFormatError(f"unknown reference format {url!r} in <{tag}>")
                if tag == "instance_node":
                    node.instances.append(url[1:])
                elif tag in ("instance_camera", "instance_light"):
                    node.attached.append(url[1:])
                else:
                    mats = {}
                    for b in _children(c):
                        for t in (_children(b) if _local(b) == "bind_material" else []):
                            for im in (_children(t) if _local(t) == "technique_common" else []):
                                if _local(im) == "instance_material":
                                    mats[im.get("symbol", "")] = im.get("target", "").removeprefix("#")
                    node.geometries.append((url[1:], mats))

    # ------------------------------------------------------------ geometry
    def _mesh(self, m: etree._Element, geo: _Geometry) -> None:
        """ColladaParser::ReadMesh: sources, vertices and primitives in document (pre-)order."""
        for el in _descendants(m):
            tag = _local(el)
            if tag == "source":
                self._source(el)
            elif tag == "vertices":
                geo.vertex_id = el.get("id", "")
                for c in _children(el):
                    if _local(c) != "input":
                        raise ColladaFormatError(f"unexpected <{_local(c)}> in <vertices>")
                    if (inp := self._input(c)) is not None:
                        geo.per_vertex.append(inp)
            elif tag in ("triangles", "lines", "linestrips", "polygons", "polylist", "trifans", "tristrips"):
                self._primitives(el, geo, tag)

    def _source(self, el: etree._Element) -> None:
        """A <source>: its float array (assimp's fast_atof) and accessor, by id."""
        for d in _descendants(el):
            tag = _local(d)
            if tag in ("float_array", "IDREF_array", "Name_array"):
                count = _attr_int(d, "count")
                if count < 0:
                    raise ColladaFormatError(f"negative count in <{tag}>")
                self.data[d.get("id", "")] = parse_floats(d.text or "", count) if tag == "float_array" else None
            elif tag == "technique_common":
                acc = next((a for a in _children(d) if _local(a) == "accessor"), None)
                if acc is None:
                    continue
                src = acc.get("source", "")
                if not src.startswith("#"):
                    raise ColladaFormatError(f"unknown reference format {src!r} in <accessor>")
                sub, params = [0, 0, 0, 0], [p for p in _descendants(acc) if _local(p) == "param"]
                for k, p in enumerate(params):
                    if p.get("name") in _SUB:
                        sub[_SUB[p.get("name")]] = k
                count, offset, stride = _attr_int(acc, "count"), _attr_int(acc, "offset"), _attr_int(acc, "stride", 1)
                if min(count, offset, stride) < 0:
                    raise ColladaFormatError("negative count, offset or stride in <accessor>")
                self.accessors[el.get("id", "")] = _Accessor(count, offset, stride, src[1:], sub)

    def _input(self, el: etree._Element) -> _Input | None:
        """An <input>; None for semantics assimp ignores (after checking its reference, as assimp does)."""
        kind, src = _KINDS.get(el.get("semantic", "")), el.get("source", "")
        if not src.startswith("#"):
            raise ColladaFormatError(f"unknown reference format {src!r} in <input>")
        uv_set = _attr_int(el, "set") if kind in ("tex", "color") else 0
        inp = _Input(kind or "", src[1:], _attr_int(el, "offset"), uv_set)
        if min(inp.offset, inp.set) < 0:
            raise ColladaFormatError("negative offset or set in <input>")
        return inp if kind else None

    def _primitives(self, el: etree._Element, geo: _Geometry, tag: str) -> None:
        """ColladaParser::ReadIndexData: one submesh; unknown sub-elements are errors, as in assimp."""
        count, inputs, vcount, faces = _attr_int(el, "count"), [], np.zeros(0, np.int64), 0
        if count < 0:
            raise ColladaFormatError(f"negative count in <{tag}>")
        for d in _descendants(el):
            sub = _local(d)
            if sub == "input":
                if (inp := self._input(d)) is not None:
                    inputs.append(inp)
            elif sub == "vcount" and count:
                vcount = _ints(d.text, "vcount")
                if len(vcount) < count or (vcount < 0).any():
                    raise ColladaFormatError("too few or negative values in <vcount>")
                vcount = vcount[:count]
            elif sub == "p":
                faces += self._p(d, geo, inputs, count, vcount, tag)
            elif sub not in ("extra", "ph"):
                raise ColladaFormatError(f"unexpected <{sub}> in <{tag}>")
        geo.submeshes.append((el.get("material", ""), faces))

    def _p(self, el: etree._Element, geo: _Geometry, inputs: list[_Input], count: int, vcount: np.ndarray, tag: str) -> int:
        """One <p>: per-corner attributes appended to the geometry (ColladaParser::ReadPrimitives)."""
        stride = max([1] + [i.offset + 1 for i in inputs])
        vo = next((i.offset for i in reversed(inputs) if i.kind == "vertex"), None)
        expected = {"polylist": int(vcount.sum()), "lines": 2 * count, "triangles": 3 * count}.get(tag, 0)
        idx = np.maximum(_ints(el.text, "p"), 0) if count > 0 else np.zeros(0, np.int64)
        if expected > 0 and len(idx) != expected * stride:
            if tag != "lines":
                raise ColladaFormatError(f"<{tag}> has {len(idx)} indices, expected {expected * stride}")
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
        pushes = [(i, idx[base + vo]) for i in geo.per_vertex] + [(i, idx[base + i.offset]) for i in inputs]
        self._push(geo, pushes, len(corners))
        geo.face_sizes.append(np.asarray(sizes, np.int64))
        return n

    def _push(self, geo: _Geometry, pushes: list[tuple[_Input, np.ndarray]], n: int) -> None:
        """Append each corner's attributes in assimp's order, padding late attributes."""
        rows = []
        for inp, ids in pushes:
            if inp.kind == "vertex":
                continue
            acc = inp.resolved
            if len(ids) and ids.max() >= acc.count:
                raise ColladaFormatError(f"index {ids.max()} out of range of source {inp.accessor!r}")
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

    # ------------------------------------------------------------ scene
    def build_scene(self) -> tuple[AiScene, set[str]]:
        """ColladaLoader: the node hierarchy, one aiMesh per used submesh, root transform."""
        if self.scene is None:
            raise ColladaFormatError("no <scene> with an <instance_visual_scene>: the file came out empty")
        if self.controllers:
            raise ColladaFormatError("skinned or morphed geometry (<library_controllers>) is not supported")
        meshes: list[AiMesh] = []
        index: dict[tuple[str, int, str], int] = {}
        locked, counter, active = set(self.locked), [0], set()

        def find(n: _Node, key: str) -> _Node | None:
            if key in (n.name, n.id):
                return n
            return next((f for c in n.children if (f := find(c, key)) is not None), None)

        def build(n: _Node) -> AiNode:
            if id(n) in active:
                raise ColladaFormatError(f"node {n.id or n.name!r} instances itself")
            active.add(id(n))
            name = n.id or n.sid
            if not name:
                name, counter[0] = f"$ColladaAutoName$_{counter[0]}", counter[0] + 1
            node = AiNode(name, _node_transform(n.transforms))
            inst = [self.nodes.get(k) or find(self.scene, k) for k in n.instances]
            node.children = [build(c) for c in n.children] + [build(c) for c in inst if c is not None]
            node.meshes = self._meshes_for(n, meshes, index)
            if any(a in self.attachables for a in n.attached):
                locked.add(name)
            active.discard(id(n))
            return node

        root = build(self.scene)
        root.transform = mat_mul(root.transform, np.diag(np.array([self.unit] * 3 + [1], F32)))
        if self.up in _UP:
            root.transform = mat_mul(root.transform, np.array(_UP[self.up], F32))
        return AiScene(meshes, root), locked

    def _meshes_for(self, n: _Node, meshes: list[AiMesh], index: dict) -> list[int]:
        """ColladaLoader::BuildMeshesForNode, including its instancing quirks."""
        refs = []
        for url, mats in n.geometries:
            geo = self.geometries.get(url)
            if geo is None:
                continue  # assimp warns and skips unknown geometry
            if geo.arrays is None:
                geo.arrays = {k: s.array() for k, s in geo.streams.items()}
                geo.arrays["sizes"] = np.concatenate(geo.face_sizes) if geo.face_sizes else np.zeros(0, np.int64)
            vs = fs = 0
            for sm, (mat, nf) in enumerate(geo.submeshes):
                if nf == 0:
                    continue
                key = (url, sm, mats[mat] if mat in mats else (mats[min(mats)] if mats else ""))
                if key not in index:
                    index[key] = len(meshes)
                    meshes.append(_create_mesh(geo, vs, fs, nf))
                    vs, fs = vs + len(meshes[-1].positions), fs + nf
                refs.append(index[key])
        return refs


def _create_mesh(geo: _Geometry, vs: int, fs: int, nf: int) -> AiMesh:
    """ColladaLoader::CreateMesh plus ScenePreprocessor's texture-coordinate clean-up."""
    arr = geo.arrays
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
