"""Triangle meshes, loaded the way OMPL.app's loader sees them: through assimp itself.

The peer tool (OMPL + FCL + assimp 5.2.5) collides exactly the triangles
assimp produces and re-centres the robot on the mean of assimp's *vertex
list*; a grazing contact flips when either differs by a bit. So every format
(STL, OBJ, PLY, glTF/GLB, COLLADA) is imported by assimp (:mod:`irrt.io.assimp`,
the pinned ``cmeel-assimp``, with OMPL.app's post-processing flags) in a child
process (:mod:`irrt.io.isolated`: a crash of the C++ library on a malformed
file becomes a MeshError), and then walked as OMPL.app's ``assimpUtil.cpp``
does (``extractTriangles``, ``extractVertices``): each node's world transform
is ``parent * node`` and each vertex ``world * v``, in float32 with
``aiMatrix4x4``'s operation order. :attr:`Mesh.vertices` are then the tool's
triangle corners (a triangle soup) and :attr:`Mesh.assimp_vertices` its
vertex list.

assimp 6.0.5 (this loader) and 5.2.5 (the peer's, Debian bookworm's
libassimp5) give bit-identical triangle corners and vertex lists for every
mesh of the shared OMPL.app problems (tests/test_assimp_versions.py), and the
peer's robot centres and verdicts (tests/test_peer_omplapp.py); docs/meshes.md
lists what is known to differ between the two versions on other files.

Zero-area triangles are kept: the collision checker handles them.
"""

from __future__ import annotations

import os
from dataclasses import dataclass

import numpy as np

from irrt.errors import MeshError
from irrt.io import isolated
from irrt.io.assimp import AssimpError, NodeData, SceneData, library, read_scene
from irrt.limits import MAX_COORDINATE, MIN_COORDINATE, coordinates_in_range

__all__ = ["F32", "Mesh", "MeshError", "assimp_vertex_mean", "load_mesh"]

F32 = np.float32
#: Memory an import may take: 512 MiB plus 64 bytes per byte of input. On the shared problems
#: assimp and the walk took at most 12 MB plus 9 bytes per byte; a COLLADA file whose nodes
#: instance each other exponentially (a 2 KB file, a million nodes) stops at the cap in seconds.
IMPORT_MEMORY_BASE, IMPORT_MEMORY_PER_BYTE = 512 << 20, 64
#: The formats load_mesh reads, by extension, with the name its errors use.
FORMATS = {
    ".stl": "STL",
    ".obj": "OBJ",
    ".ply": "PLY",
    ".gltf": "GLTF",
    ".glb": "GLB",
    ".dae": "COLLADA",
}


@dataclass(frozen=True, eq=False)
class Mesh:
    """All triangles of a mesh file, node transforms (and COLLADA's up axis) applied.

    ``vertices`` (3M, 3) float64 and ``triangles`` (M, 3) int64 index into them:
    a triangle soup, exactly the tool's float32 triangle corners;
    ``assimp_vertices`` (K, 3) float32 is assimp's vertex list, whose mean is
    OMPL.app's robot centre (see :func:`assimp_vertex_mean`). Arrays are read-only.
    """

    vertices: np.ndarray
    triangles: np.ndarray
    assimp_vertices: np.ndarray
    path: str


def load_mesh(path: str | os.PathLike[str], *, assimp_library: str | None = None) -> Mesh:
    """Load a STL, OBJ, PLY, glTF/GLB or COLLADA file (``assimp_library``: another libassimp than the pinned one).

    Raises :class:`~irrt.errors.MeshError` naming the file, in one line, for a
    missing, unreadable, corrupt or empty (no triangle) file, non-finite
    coordinates or coordinates outside the collision checker's range
    (:mod:`irrt.limits`); nothing escapes but MeshError, and nothing is printed.
    """
    name = os.fspath(path)
    ext = os.path.splitext(name)[1].lower()
    if not os.path.isfile(name):
        raise MeshError("no such mesh file", file=name)
    if ext not in FORMATS:
        raise MeshError(f"unsupported mesh format {ext or '(no extension)'!r} (use .stl .obj .ply .gltf .glb .dae)",
                        file=name)  # fmt: skip
    try:
        library(assimp_library)  # loaded here, once, rather than by every child
    except AssimpError as e:
        raise MeshError(f"cannot read {FORMATS[ext]} mesh: {_one_line(e)}", file=name) from None
    memory = IMPORT_MEMORY_BASE + IMPORT_MEMORY_PER_BYTE * _input_size(name, ext)
    try:
        corners, verts, raw_finite, incomplete = isolated.call(
            _import, name, assimp_library, memory_bytes=memory
        )
    except AssimpError as e:
        why = (
            f"assimp needed more than {memory >> 20} MiB of memory"
            if "bad_alloc" in str(e)
            else _one_line(e)
        )
        raise MeshError(f"cannot read {FORMATS[ext]} mesh: {why}", file=name) from None
    except isolated.ChildFailed as e:  # a crash, the memory cap or the time limit
        raise MeshError(
            f"cannot read {FORMATS[ext]} mesh: assimp {_one_line(e)}", file=name
        ) from None
    if incomplete:  # assimp stands in a skeleton mesh for a COLLADA file without geometry
        raise MeshError("mesh file has no geometry (assimp marks the scene incomplete)", file=name)
    if not raw_finite or not np.isfinite(corners).all() or not np.isfinite(verts).all():
        raise MeshError("mesh has NaN or infinite vertex coordinates (or ones beyond float32's range, ±3.4e38, "
                        "in which OMPL.app's loader, assimp, stores them)", file=name)  # fmt: skip
    if not len(corners):
        raise MeshError("mesh has no triangles", file=name)
    vertices = corners.astype(np.float64)
    if not coordinates_in_range(vertices):
        raise MeshError(f"mesh has a vertex coordinate beyond ±{MAX_COORDINATE:g} or a nonzero one below {MIN_COORDINATE:g} "
                        "in magnitude (the collision checker's range): rescale it", file=name)  # fmt: skip
    tris = np.arange(len(corners), dtype=np.int64).reshape(-1, 3)
    for a in (vertices, tris, verts):
        a.setflags(write=False)
    return Mesh(vertices, tris, verts, name)


def assimp_vertex_mean(mesh: Mesh) -> np.ndarray:
    """OMPL.app's robot centre (``sceneCenter``): float32 running sum in vertex order, times float32 1/n."""
    v = np.asarray(mesh.assimp_vertices, dtype=F32)
    if not len(v):
        raise MeshError("mesh has no vertices to centre on", file=mesh.path)
    total = np.add.accumulate(v, axis=0, dtype=F32)[-1]
    return (total * (F32(1) / F32(len(v)))).astype(F32)


def _input_size(name: str, ext: str) -> int:
    """Bytes assimp reads: the file, and for a .gltf the files beside it (its buffers and images)."""
    if ext != ".gltf":
        return os.path.getsize(name)
    with os.scandir(os.path.dirname(name) or ".") as entries:
        return sum(e.stat().st_size for e in entries if e.is_file())


def _import(name: str, library_path: str | None) -> tuple[np.ndarray, np.ndarray, bool, bool]:
    """In the child: assimp's scene, walked (triangle corners, vertex list, finite before joining, incomplete)."""
    with np.errstate(all="ignore"):  # inf * 0 in a transform: the caller's checks report it
        scene = read_scene(name, library_path=library_path)
        corners, verts = _world_geometry(scene)
    return corners, verts, scene.raw_finite, scene.incomplete


def _world_geometry(scene: SceneData) -> tuple[np.ndarray, np.ndarray]:
    """OMPL.app's extractTriangles and extractVertices: float32 triangle corners and vertex list."""
    corners: list[np.ndarray] = []
    verts: list[np.ndarray] = []

    def walk(node: NodeData, parent: np.ndarray) -> None:
        world = _mat_mul(parent, node.transform)
        for m in node.meshes:
            v = scene.vertices[m]
            verts.append(_transform_points(world, v))
            corners.append(_transform_points(world, v[scene.triangles[m].reshape(-1)]))
        for child in node.children:
            walk(child, world)

    walk(scene.root, np.eye(4, dtype=F32))
    empty = np.zeros((0, 3), F32)
    return np.concatenate(corners or [empty]), np.concatenate(verts or [empty])


def _mat_mul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``a * b`` as aiMatrix4x4's ``operator*=`` rounds it (float32, terms summed in k order)."""
    c = np.empty((4, 4), F32)
    for i in range(4):
        for j in range(4):
            c[i, j] = b[0, j] * a[i, 0] + b[1, j] * a[i, 1] + b[2, j] * a[i, 2] + b[3, j] * a[i, 3]
    return c


def _transform_points(m: np.ndarray, p: np.ndarray) -> np.ndarray:
    """``m * v`` for each row of ``p`` (aiMatrix4x4 * aiVector3D, float32, left to right)."""
    x, y, z = p[:, 0], p[:, 1], p[:, 2]
    return np.stack(
        [m[r, 0] * x + m[r, 1] * y + m[r, 2] * z + m[r, 3] for r in range(3)], axis=1
    ).astype(F32)


def _one_line(e: BaseException) -> str:
    """An exception as one short line."""
    text = " ".join(str(e).split()) or type(e).__name__
    return text if len(text) <= 200 else text[:197] + "..."
