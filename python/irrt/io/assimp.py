"""assimp itself, through its C API: the scene OMPL.app's loader gets for a mesh file.

The library is ``libassimp.so`` of the ``cmeel-assimp`` wheel (pinned in
pyproject.toml; it sits under ``cmeel.prefix/lib`` of the environment). Its
``libz.so.1`` is the one of ``cmeel-zlib`` (``cmeel.prefix/lib64``, which its
``$ORIGIN`` runpath does not reach), loaded first, or else the system's.

The binding is this small ctypes shim rather than ``impasse`` or
``assimp-py``. ``impasse`` (cffi) declares assimp 5's structs, finds a
libassimp by its own search and wraps every struct in a Python object;
``assimp-py`` is a compiled extension carrying its own static assimp behind
one ``import_file(path, flags)`` call. The shim uses the pinned library,
whose triangulation and vertex joining decide grazing contacts; it imports
in two steps (``aiImportFile``, then ``aiApplyPostProcessing``, which is what
``ReadFile`` with the flags does), so that the coordinates can be checked
before vertex joining merges a NaN vertex away; it can load another
libassimp (OMPL.app's 5.2.5, to compare: tests/test_assimp_versions.py); and
it reads only what OMPL.app reads (``aiScene.mRootNode``/``mMeshes``,
``aiNode`` transforms and mesh lists, ``aiMesh`` vertices and faces) through
a leading prefix of each struct (``scene.h``, ``mesh.h``), so later fields
may change without breaking it, copying them into numpy.

The post-processing is OMPL.app's (``RigidBodyGeometry::addRobotMesh``):
``GenNormals | Triangulate | JoinIdenticalVertices | SortByPType |
OptimizeGraph``. :func:`read_scene` runs in the calling process; a caller
that must survive a crash of the C++ library on a malformed file runs it
through :mod:`irrt.io.isolated`.
"""

from __future__ import annotations

import ctypes as C
import functools
import os
from dataclasses import dataclass, field
from importlib import metadata
from pathlib import Path

import numpy as np

__all__ = ["OMPLAPP_FLAGS", "AssimpError", "NodeData", "SceneData", "library", "read_scene"]

# postprocess.h
_JOIN_IDENTICAL_VERTICES, _TRIANGULATE, _GEN_NORMALS = 0x2, 0x8, 0x20
_SORT_BY_PTYPE, _OPTIMIZE_GRAPH = 0x8000, 0x400000
_SCENE_FLAGS_INCOMPLETE = 0x1  # scene.h
#: The post-processing OMPL.app asks for.
OMPLAPP_FLAGS = (
    _GEN_NORMALS | _TRIANGULATE | _JOIN_IDENTICAL_VERTICES | _SORT_BY_PTYPE | _OPTIMIZE_GRAPH
)
#: A node tree deeper than this is refused (the walk is recursive, in assimp and here).
MAX_DEPTH = 500


class AssimpError(Exception):
    """assimp could not import the file, or the library is missing (the message says which)."""


class _String(C.Structure):  # aiString
    _fields_ = [("length", C.c_uint32), ("data", C.c_char * 1024)]


class _Face(C.Structure):  # aiFace
    _fields_ = [("mNumIndices", C.c_uint), ("mIndices", C.POINTER(C.c_uint))]


class _Mesh(C.Structure):  # aiMesh, its fields up to mFaces
    _fields_ = [("mPrimitiveTypes", C.c_uint), ("mNumVertices", C.c_uint), ("mNumFaces", C.c_uint),
                ("mVertices", C.POINTER(C.c_float)), ("mNormals", C.c_void_p),
                ("mTangents", C.c_void_p), ("mBitangents", C.c_void_p),
                ("mColors", C.c_void_p * 8), ("mTextureCoords", C.c_void_p * 8),
                ("mNumUVComponents", C.c_uint * 8), ("mFaces", C.POINTER(_Face))]  # fmt: skip


class _Node(C.Structure):  # aiNode, all of it
    pass


_Node._fields_ = [("mName", _String), ("mTransformation", C.c_float * 16), ("mParent", C.POINTER(_Node)),
                  ("mNumChildren", C.c_uint), ("mChildren", C.POINTER(C.POINTER(_Node))),
                  ("mNumMeshes", C.c_uint), ("mMeshes", C.POINTER(C.c_uint)),
                  ("mMetaData", C.c_void_p)]  # fmt: skip


class _Scene(C.Structure):  # aiScene, its fields up to mMeshes
    _fields_ = [("mFlags", C.c_uint), ("mRootNode", C.POINTER(_Node)), ("mNumMeshes", C.c_uint),
                ("mMeshes", C.POINTER(C.POINTER(_Mesh)))]  # fmt: skip


@dataclass
class NodeData:
    """One aiNode: its float32 (4, 4) local transform (row-major, as aiMatrix4x4), mesh indices, children."""

    transform: np.ndarray
    meshes: list[int]
    children: list[NodeData] = field(default_factory=list)


@dataclass
class SceneData:
    """An imported, post-processed scene, as plain data.

    ``vertices[i]`` is mesh ``i``'s float32 (n, 3) vertex list, ``triangles[i]``
    its (m, 3) uint32 indices of the faces with 3 corners (in face order; lines
    and points are left out, as OMPL.app skips them); ``root`` the node tree.
    """

    vertices: list[np.ndarray]
    triangles: list[np.ndarray]
    root: NodeData
    raw_finite: bool  #: every vertex coordinate was finite as imported, before post-processing
    incomplete: bool  #: AI_SCENE_FLAGS_INCOMPLETE, e.g. no geometry (a skeleton mesh stands in)


@functools.cache
def library(path: str | None = None) -> C.CDLL:
    """A libassimp, loaded once: the pinned cmeel-assimp one, or the one at ``path`` (to compare versions).

    AssimpError when cmeel-assimp is not installed or the library does not load.
    """
    try:
        if path is None:
            path = _cmeel_library()
        lib = C.CDLL(path)
    except OSError as e:
        raise AssimpError(f"cannot load libassimp: {e}") from None
    lib.aiImportFile.restype = C.POINTER(_Scene)
    lib.aiImportFile.argtypes = [C.c_char_p, C.c_uint]
    lib.aiApplyPostProcessing.restype = C.POINTER(_Scene)
    lib.aiApplyPostProcessing.argtypes = [C.POINTER(_Scene), C.c_uint]
    lib.aiReleaseImport.restype = None
    lib.aiReleaseImport.argtypes = [C.POINTER(_Scene)]
    lib.aiGetErrorString.restype = C.c_char_p
    lib.aiGetErrorString.argtypes = []
    for name in ("aiGetVersionMajor", "aiGetVersionMinor", "aiGetVersionPatch"):
        getattr(lib, name).restype = C.c_uint
    return lib


def _cmeel_library() -> str:
    try:
        dist = metadata.distribution("cmeel-assimp")
    except metadata.PackageNotFoundError:
        raise AssimpError("the cmeel-assimp package (libassimp) is not installed") from None
    prefix = Path(str(dist.locate_file("cmeel.prefix")))
    zlib = prefix / "lib64" / "libz.so.1"  # cmeel-zlib's, outside libassimp's $ORIGIN runpath
    if zlib.is_file():  # loaded first, it is the libz.so.1 libassimp binds to (else the system's)
        C.CDLL(str(zlib), mode=C.RTLD_GLOBAL)
    return str(prefix / "lib" / f"libassimp.so.{dist.version.split('.')[0]}")


def version(library_path: str | None = None) -> str:
    """The libassimp's version, e.g. ``6.0.5``."""
    lib = library(library_path)
    return f"{lib.aiGetVersionMajor()}.{lib.aiGetVersionMinor()}.{lib.aiGetVersionPatch()}"


def read_scene(path: str, flags: int = OMPLAPP_FLAGS, library_path: str | None = None) -> SceneData:
    """Import ``path`` with assimp and ``flags``; AssimpError with assimp's message when it cannot.

    The import and the post-processing are two calls (``aiImportFile`` with no
    flags, then ``aiApplyPostProcessing``), which is what ``ReadFile`` with the
    flags does, so that :attr:`SceneData.raw_finite` can see the file's
    coordinates before vertex joining merges a NaN one into a neighbour.
    ``library_path`` picks another libassimp than the pinned one (see :func:`library`).
    """
    lib = library(library_path)
    scene = lib.aiImportFile(os.fsencode(path), 0)
    if not scene:
        raise AssimpError(_error(lib) or "assimp could not import the file")
    try:
        raw = scene.contents
        raw_finite = all(
            np.isfinite(_vertices(raw.mMeshes[i].contents)).all() for i in range(raw.mNumMeshes)
        )
        processed = lib.aiApplyPostProcessing(scene, flags)
        if not processed:  # assimp has released the scene
            scene = None
            raise AssimpError(_error(lib) or "assimp's post-processing failed")
        scene = processed
        s = scene.contents
        if not s.mRootNode:
            raise AssimpError("the scene has no root node")
        meshes = [_mesh_data(s.mMeshes[i].contents) for i in range(s.mNumMeshes)]
        root = _node_data(s.mRootNode.contents, s.mNumMeshes, 0)
        incomplete = bool(s.mFlags & _SCENE_FLAGS_INCOMPLETE)
    finally:
        if scene:
            lib.aiReleaseImport(scene)
    return SceneData([m[0] for m in meshes], [m[1] for m in meshes], root, raw_finite, incomplete)


def _error(lib: C.CDLL) -> str:
    return " ".join((lib.aiGetErrorString() or b"").decode("utf-8", "replace").split())


def _vertices(mesh: _Mesh) -> np.ndarray:
    """A view of the mesh's float32 (n, 3) vertices (valid while the scene is)."""
    n = mesh.mNumVertices
    return (
        np.ctypeslib.as_array(mesh.mVertices, (n, 3))
        if n and mesh.mVertices
        else np.zeros((0, 3), np.float32)
    )


def _mesh_data(mesh: _Mesh) -> tuple[np.ndarray, np.ndarray]:
    vertices = _vertices(mesh).copy()
    n = len(vertices)
    faces = (
        np.ctypeslib.as_array(C.cast(mesh.mFaces, C.POINTER(C.c_uint64)), (mesh.mNumFaces, 2))
        if mesh.mNumFaces
        else np.zeros((0, 2), np.uint64)
    )  # aiFace is {unsigned int, pad, unsigned int *}: 16 bytes
    sizes, pointers = (faces[:, 0] & 0xFFFFFFFF), faces[:, 1]
    corners = b"".join(C.string_at(int(p), 12) for p in pointers[sizes == 3])
    triangles = np.frombuffer(corners, np.uint32).reshape(-1, 3).copy()
    if len(triangles) and triangles.max() >= n:
        raise AssimpError("a face indexes past the mesh's vertices")
    return vertices, triangles


def _node_data(node: _Node, num_meshes: int, depth: int) -> NodeData:
    if depth > MAX_DEPTH:
        raise AssimpError(f"nodes nested deeper than {MAX_DEPTH}")
    meshes = [node.mMeshes[i] for i in range(node.mNumMeshes)]
    if any(m >= num_meshes for m in meshes):
        raise AssimpError("a node names a mesh the scene does not have")
    transform = np.array(node.mTransformation, np.float32).reshape(4, 4)
    children = [
        _node_data(node.mChildren[i].contents, num_meshes, depth + 1)
        for i in range(node.mNumChildren)
    ]
    return NodeData(transform, meshes, children)
