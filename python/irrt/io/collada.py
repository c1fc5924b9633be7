"""COLLADA (``.dae``) import with the semantics of assimp 5.2, the importer of OMPL.app.

Why not trimesh/pycollada here: OMPL.app re-centres the robot on the mean of the
vertex list *as assimp builds it* and hands assimp's float32 coordinates to the
collision checker. Both depend on details no other COLLADA reader shares:
assimp's number parser (``fast_atof``, not correctly rounded), one vertex per
face corner carrying the inputs of that corner, the ``<unit>``/``<up_axis>``
root transform (``Z_UP``: (x, y, z) -> (x, z, -y)), and the scene-graph
flattening of ``aiProcess_OptimizeGraph`` with float32 matrix products and
inverses in assimp's operation order.

This module reproduces the document walk of ``ColladaParser`` (assets, visual
scenes, library nodes and their transforms, instances) and the node hierarchy
``ColladaLoader`` builds from it, including its root transform and its mesh
instancing; :func:`read_collada` is the entry point. The parts it uses:
:mod:`irrt.io.collada_xml` (XML access, number parsing,
:class:`ColladaFormatError`), :mod:`irrt.io.collada_geometry` (sources and
per-corner vertices), :mod:`irrt.io.assimp_scene` (the scene it returns) and
:mod:`irrt.io.assimp_math` (float32 maths); the post-processing steps are in
:mod:`irrt.io.assimp_graph`, :mod:`irrt.io.assimp_triangulate` and
:mod:`irrt.io.assimp_vertices`, run by :mod:`irrt.io.mesh`. Written from
reading assimp 5.2.5 (``ColladaParser.cpp``, ``ColladaLoader.cpp``,
``fast_atof.h``, ``matrix4x4.inl``), not copied. Skinned or morphed geometry
(``<library_controllers>``) is refused rather than imported differently; a
scene without geometry is refused too (assimp would make a mesh of the node
skeleton).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from lxml import etree

from irrt.io.assimp_math import acosf, cosf, mat_mul, normalize, powf, sinf, transform_points
from irrt.io.assimp_scene import AiMesh, AiNode, AiScene
from irrt.io.collada_geometry import GeometryReader, create_mesh
from irrt.io.collada_xml import (ColladaFormatError, atof_at, child_elements, descendant_elements, local_name,
                                 parse_floats, xml_root)  # fmt: skip

__all__ = ["F32", "AiMesh", "AiNode", "AiScene", "ColladaFormatError", "acosf", "cosf", "mat_mul", "parse_floats",
           "powf", "read_collada", "sinf", "transform_points", "xml_root"]  # fmt: skip

F32 = np.float32
_UP = {"X_UP": [[0, -1, 0, 0], [1, 0, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]],
       "Z_UP": [[1, 0, 0, 0], [0, 0, 1, 0], [0, -1, 0, 0], [0, 0, 0, 1]]}  # fmt: skip
_TRANSFORMS = {"matrix": 16, "translate": 3, "scale": 3, "rotate": 4, "lookat": 9, "skew": 7}
#: Most nodes a scene may expand to: instances of instances double at each
#: level, so a 2 KB file nesting 30 of them would expand forever.
MAX_NODES = 10_000


def read_collada(path: str) -> tuple[AiScene, set[str]]:
    """Import a COLLADA file as assimp's importer does (before any post-processing).

    Returns the scene and the node names assimp's graph optimisation must keep
    (nodes of cameras, lights and animations). Raises
    :class:`ColladaFormatError` (or ``OSError``) for what assimp rejects.
    """
    with open(path, "rb") as fh:
        return _Document(fh.read()).build_scene()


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
            pos, up = f[0:3], normalize(f[6:9])
            d = normalize((f[3:6] - pos).astype(F32))
            right = normalize(np.array([d[1]*up[2] - d[2]*up[1], d[2]*up[0] - d[0]*up[2],
                                         d[0]*up[1] - d[1]*up[0]], F32))  # fmt: skip
            t[:3, 0], t[:3, 1], t[:3, 2], t[:3, 3] = right, up, -d, pos
        else:  # <skew>: assimp asserts in debug builds and ignores it in release builds
            continue
        res = mat_mul(res, t)
    return res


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
    """The parsed COLLADA document (assimp's ColladaParser state; the geometry part in :attr:`geometry`)."""

    def __init__(self, data: bytes) -> None:
        root = xml_root(data)
        if local_name(root) != "COLLADA":
            raise ColladaFormatError("not a COLLADA document (no <COLLADA> root element)")
        self.geometry = GeometryReader()
        self.nodes: dict[str, _Node] = {}
        self.scene: _Node | None = None
        self.unit, self.up = F32(1), ""
        self.attachables: set[str] = set()  # camera and light ids
        self.locked: set[str] = set()  # animated node ids
        self.controllers = False
        for el in child_elements(root):
            tag = local_name(el)
            if tag == "asset":
                self._asset(el)
            elif tag == "library_geometries":
                self.geometry.read_library(el)
            elif tag == "library_visual_scenes":
                for vs in child_elements(el):
                    if local_name(vs) == "visual_scene":
                        node = _Node(id=vs.get("id", ""), name=vs.get("name", "Scene"))
                        self.nodes[node.id] = node
                        self._node(vs, node)
            elif tag == "library_nodes":
                self._node(el, None)
            elif tag == "scene":
                self._scene(el)
            elif tag == "library_controllers":
                self.controllers = self.controllers or any(
                    local_name(c) == "controller" for c in child_elements(el)
                )
            elif tag in ("library_cameras", "library_lights"):
                self.attachables |= {c.get("id", "") for c in child_elements(el)
                                     if local_name(c) in ("camera", "light")}  # fmt: skip
            elif tag == "library_animations":
                self.locked |= {c.get("target", "").split("/")[0] for c in descendant_elements(el)
                                if local_name(c) == "channel"}  # fmt: skip

    # ------------------------------------------------------------ header
    def _asset(self, el: etree._Element) -> None:
        """<unit meter> (a bad value keeps 1, as assimp) and <up_axis> (compared verbatim)."""
        for c in child_elements(el):
            if local_name(c) == "unit":
                self.unit = F32(1)
                if "meter" in c.attrib:
                    try:
                        self.unit = atof_at(c.get("meter"), 0)[0]
                    except ColladaFormatError:
                        pass  # assimp warns and keeps 1
            elif local_name(c) == "up_axis":
                self.up = c.text or ""

    def _scene(self, el: etree._Element) -> None:
        """<scene>: the visual scene (defined earlier in the file) is the root node."""
        for c in child_elements(el):
            if local_name(c) == "instance_visual_scene":
                url = c.get("url", "")
                if self.scene is not None:
                    raise ColladaFormatError("more than one <instance_visual_scene>")
                if not url.startswith("#") or url[1:] not in self.nodes:
                    raise ColladaFormatError(f"cannot resolve visual scene {url!r}")
                self.scene = self.nodes[url[1:]]

    # ------------------------------------------------------------ nodes
    def _node(self, el: etree._Element, node: _Node | None) -> None:
        """ColladaParser::ReadSceneNode: children, transforms and instances (library nodes if ``node`` is None)."""
        for c in child_elements(el):
            tag = local_name(c)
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
                if (
                    tag in ("instance_node", "instance_camera", "instance_light")
                    and "url" not in c.attrib
                ):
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
                    for b in child_elements(c):
                        for t in child_elements(b) if local_name(b) == "bind_material" else []:
                            for im in (
                                child_elements(t) if local_name(t) == "technique_common" else []
                            ):
                                if local_name(im) == "instance_material":
                                    mats[im.get("symbol", "")] = im.get("target", "").removeprefix(
                                        "#"
                                    )
                    node.geometries.append((url[1:], mats))

    # ------------------------------------------------------------ scene
    def build_scene(self) -> tuple[AiScene, set[str]]:
        """ColladaLoader: the node hierarchy, one aiMesh per used submesh, root transform."""
        scene = self.scene
        if scene is None:
            raise ColladaFormatError(
                "no <scene> with an <instance_visual_scene>: the file came out empty"
            )
        if self.controllers:
            raise ColladaFormatError(
                "skinned or morphed geometry (<library_controllers>) is not supported"
            )
        meshes: list[AiMesh] = []
        index: dict[tuple[str, int, str], int] = {}
        locked, counter, active, built = set(self.locked), [0], set(), [0]

        def find(n: _Node, key: str) -> _Node | None:
            if key in (n.name, n.id):
                return n
            return next((f for c in n.children if (f := find(c, key)) is not None), None)

        def build(n: _Node) -> AiNode:
            if id(n) in active:
                raise ColladaFormatError(f"node {n.id or n.name!r} instances itself")
            built[0] += 1
            if built[0] > MAX_NODES:
                raise ColladaFormatError(
                    f"the scene expands to more than {MAX_NODES} nodes (instances of instances)"
                )
            active.add(id(n))
            name = n.id or n.sid
            if not name:
                name, counter[0] = f"$ColladaAutoName$_{counter[0]}", counter[0] + 1
            node = AiNode(name, _node_transform(n.transforms))
            inst = [self.nodes.get(k) or find(scene, k) for k in n.instances]
            node.children = [build(c) for c in n.children] + [
                build(c) for c in inst if c is not None
            ]
            node.meshes = self._meshes_for(n, meshes, index)
            if any(a in self.attachables for a in n.attached):
                locked.add(name)
            active.discard(id(n))
            return node

        root = build(scene)
        root.transform = mat_mul(root.transform, np.diag(np.array([self.unit] * 3 + [1], F32)))
        if self.up in _UP:
            root.transform = mat_mul(root.transform, np.array(_UP[self.up], F32))
        return AiScene(meshes, root), locked

    def _meshes_for(self, n: _Node, meshes: list[AiMesh], index: dict) -> list[int]:
        """ColladaLoader::BuildMeshesForNode, including its instancing quirks."""
        refs = []
        for url, mats in n.geometries:
            geo = self.geometry.geometries.get(url)
            if geo is None:
                continue  # assimp warns and skips unknown geometry
            if geo.arrays is None:
                geo.arrays = {k: s.array() for k, s in geo.streams.items()}
                geo.arrays["sizes"] = (
                    np.concatenate(geo.face_sizes) if geo.face_sizes else np.zeros(0, np.int64)
                )
            vs = fs = 0
            for sm, (mat, nf) in enumerate(geo.submeshes):
                if nf == 0:
                    continue
                key = (url, sm, mats[mat] if mat in mats else (mats[min(mats)] if mats else ""))
                if key not in index:
                    index[key] = len(meshes)
                    meshes.append(create_mesh(geo, vs, fs, nf))
                    vs, fs = vs + len(meshes[-1].positions), fs + nf
                refs.append(index[key])
        return refs
