"""Triangle meshes, loaded the way OMPL.app's loader (assimp 5.2) sees them.

The peer tool (OMPL + FCL + assimp) collides exactly the triangles assimp
produces and re-centres the robot on the mean of assimp's *vertex list*; a
grazing contact flips when either differs, so both are reproduced here:

* COLLADA goes through :mod:`irrt.io.collada` (assimp's importer, float32)
  and then assimp's post-processing as the tool requests it
  (``OptimizeGraph | Triangulate | SortByPType | GenNormals |
  JoinIdenticalVertices``), each step with assimp's float32 arithmetic and
  operation order. :attr:`Mesh.vertices` are then the tool's triangle corners
  and :attr:`Mesh.assimp_vertices` its vertex list (one per distinct
  position + normal + first texture coordinate, line vertices included).
* STL, OBJ, PLY and glTF/GLB are read by trimesh. Their ``assimp_vertices``
  approximate assimp's: STL and OBJ one vertex per face corner with flat
  normals, identical ones joined (exact for STL; an OBJ's own normals and
  texture coordinates are not seen); PLY and glTF the file's vertices, those
  at one position joined (their normals are not seen).

This module is the loader itself: :func:`load_mesh`, the tool's walk over
the post-processed scene (``collectNode``: world transforms, triangle corners,
vertex list), :func:`assimp_vertex_mean`, and the readers of the other
formats. The COLLADA importer is :mod:`irrt.io.collada`; assimp's
post-processing steps are :mod:`irrt.io.assimp_graph` (``OptimizeGraph``,
``SortByPType``), :mod:`irrt.io.assimp_triangulate` (``Triangulate``) and
:mod:`irrt.io.assimp_vertices` (``GenNormals``, ``JoinIdenticalVertices``).

Zero-area triangles are kept: the collision checker handles them.
"""

from __future__ import annotations

import logging
import os
import warnings
from dataclasses import dataclass

import numpy as np

from irrt.errors import MeshError
from irrt.io.assimp_graph import optimize_graph, sort_by_primitive_type
from irrt.io.assimp_math import acosf, mat_mul, transform_points
from irrt.io.assimp_scene import AiMesh, AiNode, AiScene
from irrt.io.assimp_triangulate import triangulate
from irrt.io.assimp_vertices import gen_face_normals, join_vertices
from irrt.io.collada import read_collada
from irrt.io.collada_xml import ColladaFormatError
from irrt.limits import MAX_COORDINATE, MIN_COORDINATE, coordinates_in_range

__all__ = ["F32", "AiMesh", "AiNode", "AiScene", "ColladaFormatError", "Mesh", "MeshError", "acosf",
           "assimp_vertex_mean", "load_mesh", "mat_mul", "optimize_graph", "read_collada",
           "transform_points"]  # fmt: skip

F32 = np.float32
_TRIMESH_FORMATS = {".stl": "stl", ".obj": "obj", ".ply": "ply", ".gltf": "gltf", ".glb": "glb"}


@dataclass(frozen=True, eq=False)
class Mesh:
    """All triangles of a mesh file, node transforms (and COLLADA's up axis) applied.

    ``vertices`` (N, 3) float64 and ``triangles`` (M, 3) int64 index into them
    (for COLLADA a triangle soup: exactly the tool's float32 triangle corners);
    ``assimp_vertices`` (K, 3) float32 is assimp's vertex list, whose mean is
    OMPL.app's robot centre (see :func:`assimp_vertex_mean`). Arrays are read-only.
    """

    vertices: np.ndarray
    triangles: np.ndarray
    assimp_vertices: np.ndarray
    path: str


def load_mesh(path: str | os.PathLike[str]) -> Mesh:
    """Load a STL, OBJ, PLY, glTF/GLB or COLLADA file.

    Raises :class:`~irrt.errors.MeshError` naming the file, in one line, for a
    missing, unreadable, corrupt or empty (no triangle) file, non-finite
    coordinates or coordinates outside the collision checker's range
    (:mod:`irrt.limits`); library exceptions never
    escape, and nothing is printed (numpy's and the libraries' warnings are
    silenced: the checks below report what they would have warned about).
    """
    name = os.fspath(path)
    ext = os.path.splitext(name)[1].lower()
    if not os.path.isfile(name):
        raise MeshError("no such mesh file", file=name)
    with np.errstate(all="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore")
        vertices, tris, verts = _read(name, ext)
    if not len(tris):
        raise MeshError("mesh has no triangles", file=name)
    if not np.isfinite(vertices).all():
        raise MeshError("mesh has NaN or infinite vertex coordinates", file=name)
    if not coordinates_in_range(vertices):
        raise MeshError(f"mesh has a vertex coordinate beyond ±{MAX_COORDINATE:g} or a nonzero one below {MIN_COORDINATE:g} "
                        "in magnitude (the collision checker's range): rescale it", file=name)  # fmt: skip
    if not np.isfinite(verts).all():
        raise MeshError("mesh has vertex coordinates beyond float32's range (±3.4e38), in which OMPL.app's loader "
                        "(assimp) stores them: rescale it", file=name)  # fmt: skip
    for a in (vertices, tris, verts):
        a.setflags(write=False)
    return Mesh(vertices, tris, verts, name)


def _read(name: str, ext: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(vertices, triangles, assimp vertex list) of a file, or MeshError."""
    if ext == ".dae":
        try:
            corners, verts = _load_collada(name)
        except (OSError, ValueError) as e:  # ColladaFormatError is a ValueError
            raise MeshError(f"cannot read COLLADA mesh: {_one_line(e)}", file=name) from None
        except RecursionError:
            raise MeshError(
                "cannot read COLLADA mesh: nodes nested too deeply", file=name
            ) from None
        tris = np.arange(len(corners), dtype=np.int64).reshape(-1, 3)
        vertices = corners.astype(np.float64)
    elif (
        ext == ".stl" and (stl := _binary_stl(name)) is not None
    ):  # exact: assimp reads these floats as is
        corners, normals = stl
        vertices, tris = (
            corners.astype(np.float64),
            np.arange(len(corners), dtype=np.int64).reshape(-1, 3),
        )
        mesh = AiMesh(corners, np.full(len(tris), 3), np.arange(len(corners)), normals)
        verts = corners[join_vertices(mesh)[0]]
    elif ext in _TRIMESH_FORMATS:
        vertices, tris = _load_trimesh(name, _TRIMESH_FORMATS[ext])
        verts = _generic_assimp_vertices(vertices, tris, indexed=ext not in (".stl", ".obj"))
    else:
        raise MeshError(f"unsupported mesh format {ext or '(no extension)'!r} (use .stl .obj .ply .gltf .glb .dae)",
                        file=name)  # fmt: skip
    return vertices, tris, verts


def assimp_vertex_mean(mesh: Mesh) -> np.ndarray:
    """OMPL.app's robot centre: float32 running sum in vertex order, times float32 1/n."""
    v = np.asarray(mesh.assimp_vertices, dtype=F32)
    if not len(v):
        raise MeshError("mesh has no vertices to centre on", file=mesh.path)
    total = np.add.accumulate(v, axis=0, dtype=F32)[-1]
    return (total * (F32(1) / F32(len(v)))).astype(F32)


def _one_line(e: BaseException) -> str:
    """An exception as one short line (with its type when the message alone says little)."""
    text = " ".join(str(e).split())
    if isinstance(e, (KeyError, IndexError, TypeError, AttributeError)) or not text:
        text = f"{type(e).__name__} {text}".strip()
    return text if len(text) <= 200 else text[:197] + "..."


# ------------------------------------------------------------------ other formats
def _binary_stl(name: str) -> tuple[np.ndarray, np.ndarray] | None:
    """(corners, facet normal per corner) of a binary STL as assimp reads it, None if not binary."""
    try:
        with open(name, "rb") as fh:
            data = fh.read()
    except OSError as e:
        raise MeshError(f"cannot read STL mesh: {_one_line(e)}", file=name) from None
    if len(data) < 84 or 84 + 50 * int.from_bytes(data[80:84], "little") != len(data):
        return None  # assimp's test for binary STL; anything else is read as ASCII
    rec = np.frombuffer(
        data, np.dtype([("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")]), offset=84
    )
    return rec["v"].reshape(-1, 3).astype(F32), np.repeat(rec["n"], 3, axis=0).astype(F32)


def _load_trimesh(name: str, kind: str) -> tuple[np.ndarray, np.ndarray]:
    """Vertices and triangles of a trimesh-readable file, scene transforms applied, unprocessed."""
    import trimesh  # noqa: PLC0415  (heavy import, only for these formats)

    logging.getLogger("trimesh").addHandler(
        logging.NullHandler()
    )  # its parsers log tracebacks; the MeshError says it
    try:
        loaded: trimesh.parent.Geometry | None = trimesh.load(name, file_type=kind, process=False)
        if isinstance(loaded, trimesh.Scene):
            loaded = loaded.to_geometry() if loaded.geometry else None
        if not isinstance(loaded, trimesh.Trimesh):  # nothing, or no faces (points, paths)
            return np.zeros((0, 3)), np.zeros((0, 3), np.int64)
        vertices = np.array(loaded.vertices, dtype=np.float64).reshape(-1, 3)
        tris = np.array(loaded.faces, dtype=np.int64).reshape(-1, 3)
    except Exception as e:  # noqa: BLE001 - trimesh and its parsers raise anything on corrupt input
        why = (
            "unrecognised content" if isinstance(e, ImportError) else _one_line(e)
        )  # trimesh's text fallback
        raise MeshError(f"cannot read {kind.upper()} mesh: {why}", file=name) from None
    if len(tris) and (tris.min() < 0 or tris.max() >= len(vertices)):
        raise MeshError("mesh has triangle indices out of range", file=name)
    return vertices, tris


def _generic_assimp_vertices(vertices: np.ndarray, tris: np.ndarray, indexed: bool) -> np.ndarray:
    """assimp's vertex list, approximately (see the module docstring)."""
    if indexed:
        mesh = AiMesh(vertices.astype(F32), np.full(len(tris), 3), tris.ravel())
    else:
        corners = vertices[tris].reshape(-1, 3).astype(F32)
        mesh = AiMesh(corners, np.full(len(tris), 3), np.arange(len(corners)))
        gen_face_normals(mesh)
    return mesh.positions[join_vertices(mesh)[0]]


# ------------------------------------------------------------------ COLLADA pipeline
def _load_collada(name: str) -> tuple[np.ndarray, np.ndarray]:
    """The tool's triangle corners and vertex list, both float32 (see module docstring)."""
    scene, locked = read_collada(name)
    if not scene.meshes:  # assimp would substitute a skeleton mesh; there is nothing to collide
        raise ColladaFormatError("the scene has no geometry")
    if not all(
        np.isfinite(m.positions).all() for m in scene.meshes
    ):  # before vertex joining, which merges NaN away
        raise ColladaFormatError("mesh has NaN or infinite vertex coordinates")
    scene = optimize_graph(scene, locked)
    for mesh in scene.meshes:
        triangulate(mesh)
    sort_by_primitive_type(scene)
    corners, verts, joined = [], [], {}

    def walk(node: AiNode, parent: np.ndarray) -> None:  # the tool's collectNode()
        world = mat_mul(parent, node.transform)
        for m in node.meshes:
            mesh = scene.meshes[m]
            if m not in joined:
                gen_face_normals(mesh)
                joined[m] = join_vertices(mesh)
            kept, remap = joined[m]
            verts.append(transform_points(world, mesh.positions[kept]))
            tri = mesh.face_sizes == 3
            if tri.any():
                starts = np.cumsum(mesh.face_sizes) - mesh.face_sizes
                corner = mesh.face_index[(starts[tri][:, None] + np.arange(3)).ravel()]
                corners.append(transform_points(world, mesh.positions[remap[corner]]))
        for c in node.children:
            walk(c, world)

    walk(scene.root, np.eye(4, dtype=F32))
    empty = np.zeros((0, 3), F32)
    return np.concatenate(corners or [empty]), np.concatenate(verts or [empty])
