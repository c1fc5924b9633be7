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

Zero-area triangles are kept: the collision checker handles them.
"""

from __future__ import annotations

import os
from dataclasses import dataclass

import numpy as np

from irrt.errors import MeshError
from irrt.io.collada import (AiMesh, AiNode, AiScene, ColladaFormatError, acosf, mat_mul, read_collada,
                             transform_points)  # fmt: skip

F32 = np.float32
_TRIMESH_FORMATS = {".stl": "stl", ".obj": "obj", ".ply": "ply", ".gltf": "gltf", ".glb": "glb"}
_EPS2 = F32(1e-5) * F32(1e-5)  # JoinVerticesProcess: squared distance under which attributes are equal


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
    missing, unreadable, corrupt or empty (no triangle) file or non-finite
    coordinates; library exceptions never escape.
    """
    name = os.fspath(path)
    ext = os.path.splitext(name)[1].lower()
    if not os.path.isfile(name):
        raise MeshError("no such mesh file", file=name)
    if ext == ".dae":
        try:
            corners, verts = _load_collada(name)
        except (OSError, ValueError) as e:  # ColladaFormatError is a ValueError
            raise MeshError(f"cannot read COLLADA mesh: {_one_line(e)}", file=name) from None
        except RecursionError:
            raise MeshError("cannot read COLLADA mesh: nodes nested too deeply", file=name) from None
        tris = np.arange(len(corners), dtype=np.int64).reshape(-1, 3)
        vertices = corners.astype(np.float64)
    elif ext == ".stl" and (stl := _binary_stl(name)) is not None:  # exact: assimp reads these floats as is
        corners, normals = stl
        vertices, tris = corners.astype(np.float64), np.arange(len(corners), dtype=np.int64).reshape(-1, 3)
        mesh = AiMesh(corners, np.full(len(tris), 3), np.arange(len(corners)), normals)
        verts = corners[_join_vertices(mesh)[0]]
    elif ext in _TRIMESH_FORMATS:
        vertices, tris = _load_trimesh(name, _TRIMESH_FORMATS[ext])
        verts = _generic_assimp_vertices(vertices, tris, indexed=ext not in (".stl", ".obj"))
    else:
        raise MeshError(f"unsupported mesh format {ext or '(no extension)'!r} (use .stl .obj .ply .gltf .glb .dae)",
                        file=name)  # fmt: skip
    if not len(tris):
        raise MeshError("mesh has no triangles", file=name)
    if not (np.isfinite(vertices).all() and np.isfinite(verts).all()):
        raise MeshError("mesh has NaN or infinite vertex coordinates", file=name)
    for a in (vertices, tris, verts):
        a.setflags(write=False)
    return Mesh(vertices, tris, verts, name)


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
    rec = np.frombuffer(data, np.dtype([("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")]), offset=84)
    return rec["v"].reshape(-1, 3).astype(F32), np.repeat(rec["n"], 3, axis=0).astype(F32)


def _load_trimesh(name: str, kind: str) -> tuple[np.ndarray, np.ndarray]:
    """Vertices and triangles of a trimesh-readable file, scene transforms applied, unprocessed."""
    import trimesh  # noqa: PLC0415  (heavy import, only for these formats)

    try:
        loaded = trimesh.load(name, file_type=kind, process=False)
        if isinstance(loaded, trimesh.Scene):
            loaded = loaded.to_geometry() if loaded.geometry else None
        if loaded is None or not hasattr(loaded, "faces"):
            return np.zeros((0, 3)), np.zeros((0, 3), np.int64)
        vertices = np.array(loaded.vertices, dtype=np.float64).reshape(-1, 3)
        tris = np.array(loaded.faces, dtype=np.int64).reshape(-1, 3)
    except Exception as e:  # noqa: BLE001 - trimesh and its parsers raise anything on corrupt input
        why = "unrecognised content" if isinstance(e, ImportError) else _one_line(e)  # trimesh's text fallback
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
        _gen_face_normals(mesh)
    return mesh.positions[_join_vertices(mesh)[0]]


# ------------------------------------------------------------------ COLLADA pipeline
def _load_collada(name: str) -> tuple[np.ndarray, np.ndarray]:
    """The tool's triangle corners and vertex list, both float32 (see module docstring)."""
    scene, locked = read_collada(name)
    if not scene.meshes:  # assimp would substitute a skeleton mesh; there is nothing to collide
        raise ColladaFormatError("the scene has no geometry")
    scene = optimize_graph(scene, locked)
    for mesh in scene.meshes:
        _triangulate(mesh)
    _sort_by_primitive_type(scene)
    corners, verts, joined = [], [], {}

    def walk(node: AiNode, parent: np.ndarray) -> None:  # the tool's collectNode()
        world = mat_mul(parent, node.transform)
        for m in node.meshes:
            mesh = scene.meshes[m]
            if m not in joined:
                _gen_face_normals(mesh)
                joined[m] = _join_vertices(mesh)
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


def optimize_graph(scene: AiScene, locked: set[str]) -> AiScene:
    """``aiProcess_OptimizeGraph``: flatten unlocked nodes, join leaves into one node.

    Nodes fold their world transform into their children (float32, innermost
    last); under a locked node (the dummy root) all childless unlocked nodes
    without instanced meshes are merged into the first one, their vertices
    moved into its frame with the float32 inverse of its transform.
    """
    refs = [0] * len(scene.meshes)

    def count(n: AiNode) -> None:
        for m in n.meshes:
            refs[m] += 1
        for c in n.children:
            count(c)

    count(scene.root)
    reserved = "$Reserved_And_Evil"
    locked = set(locked) | {reserved}
    merged = [0]

    def collect(nd: AiNode, out: list[AiNode]) -> None:
        kids: list[AiNode] = []
        for c in nd.children:
            collect(c, kids)
        if nd.name not in locked:
            keep = []
            for c in kids:
                if c.name not in locked:
                    c.transform = mat_mul(nd.transform, c.transform)
                    out.append(c)
                else:
                    keep.append(c)
            kids = keep
            if not nd.meshes and not kids:
                return
            out.append(nd)
        else:
            out.append(nd)
            master, inv, joined, rest = None, None, [], []
            for c in kids:
                if not c.children and c.name not in locked and all(refs[m] <= 1 for m in c.meshes):
                    if master is not None:
                        c.transform = mat_mul(inv, c.transform)
                        joined.append(c)
                        continue
                    master, inv = c, _inv4(c.transform)
                rest.append(c)
            kids = rest
            if master is not None and joined:
                master.name = f"$MergedNode_{merged[0]}"
                merged[0] += 1
                for j in joined:
                    for m in j.meshes:
                        _move_mesh(scene.meshes[m], j.transform)
                    master.meshes = master.meshes + j.meshes
        nd.children = kids

    dummy = AiNode(reserved, np.eye(4, dtype=F32), [], [scene.root])
    previous = scene.root.name
    collect(dummy, [])
    if not dummy.children:
        raise ColladaFormatError("after optimizing the scene graph, no data remains")
    dummy.name = previous
    return AiScene(scene.meshes, dummy.children[0] if len(dummy.children) == 1 else dummy)


def _move_mesh(mesh: AiMesh, t: np.ndarray) -> None:
    """Move a joined mesh into the master's frame (winding flipped for mirrors)."""
    if _det4(t) < 0:
        starts = np.concatenate([[0], np.cumsum(mesh.face_sizes)[:-1]])
        mesh.face_index = np.concatenate(
            [mesh.face_index[s : s + n][::-1] for s, n in zip(starts, mesh.face_sizes)] or [mesh.face_index]
        )
    it = _normal_matrix(t)
    mesh.positions = transform_points(t, mesh.positions)
    lin = np.zeros((4, 4), F32)
    lin[:3, :3] = it
    if mesh.normals is not None:
        mesh.normals = transform_points(lin, mesh.normals)
    if mesh.tangents is not None and mesh.bitangents is not None:
        mesh.tangents, mesh.bitangents = transform_points(lin, mesh.tangents), transform_points(lin, mesh.bitangents)


def _det4(m: np.ndarray) -> np.float32:
    """aiMatrix4x4::Determinant: the 24-term expansion, left to right."""
    (a1, a2, a3, a4), (b1, b2, b3, b4), (c1, c2, c3, c4), (d1, d2, d3, d4) = m
    return (a1*b2*c3*d4 - a1*b2*c4*d3 + a1*b3*c4*d2 - a1*b3*c2*d4 + a1*b4*c2*d3 - a1*b4*c3*d2
            - a2*b3*c4*d1 + a2*b3*c1*d4 - a2*b4*c1*d3 + a2*b4*c3*d1 - a2*b1*c3*d4 + a2*b1*c4*d3
            + a3*b4*c1*d2 - a3*b4*c2*d1 + a3*b1*c2*d4 - a3*b1*c4*d2 + a3*b2*c4*d1 - a3*b2*c1*d4
            - a4*b1*c2*d3 + a4*b1*c3*d2 - a4*b2*c3*d1 + a4*b2*c1*d3 - a4*b3*c1*d2 + a4*b3*c2*d1)  # fmt: skip


def _inv4(m: np.ndarray) -> np.ndarray:
    """aiMatrix4x4::Inverse: each cofactor with assimp's term order, times +-1/det (float32)."""
    det = _det4(m)
    if det == 0:
        return np.full((4, 4), np.nan, F32)
    inv, res = F32(1) / det, np.empty((4, 4), F32)
    for i in range(4):
        for j in range(4):
            x, y, z = (m[r] for r in range(4) if r != j)
            c1, c2, c3 = (c for c in range(4) if c != i)
            cof = (x[c1] * (y[c2] * z[c3] - y[c3] * z[c2]) + x[c2] * (y[c3] * z[c1] - y[c1] * z[c3])
                   + x[c3] * (y[c1] * z[c2] - y[c2] * z[c1]))  # fmt: skip
            res[i, j] = (inv if (i + j) % 2 == 0 else -inv) * cof
    return res


def _normal_matrix(m: np.ndarray) -> np.ndarray:
    """aiMatrix3x3(m).Inverse().Transpose() (float32, assimp's term order)."""
    (a1, a2, a3), (b1, b2, b3), (c1, c2, c3) = m[:3, :3]
    det = a1*b2*c3 - a1*b3*c2 + a2*b3*c1 - a2*b1*c3 + a3*b1*c2 - a3*b2*c1  # fmt: skip
    if det == 0:
        return np.full((3, 3), np.nan, F32)
    inv, res = F32(1) / det, np.empty((3, 3), F32)
    for i in range(3):
        for j in range(3):
            x, y = (m[r, :3] for r in range(3) if r != j)
            k, n = (c for c in range(3) if c != i)
            res[j, i] = (inv if (i + j) % 2 == 0 else -inv) * (x[k] * y[n] - x[n] * y[k])
    return res


# ------------------------------------------------------------------ per-mesh steps
def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise aiVector3D cross product (operator^), float32."""
    return np.stack([a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1], a[:, 2] * b[:, 0] - a[:, 0] * b[:, 2],
                     a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]], axis=1).astype(F32)  # fmt: skip


def _scale_by_inverse_length(v: np.ndarray, only_positive: bool) -> np.ndarray:
    """aiVector3D Normalize/NormalizeSafe: v * (1/|v|), left alone when |v| is 0 (or not > 0)."""
    n = np.sqrt(v[:, 0] * v[:, 0] + v[:, 1] * v[:, 1] + v[:, 2] * v[:, 2])
    ok = n > 0 if only_positive else n != 0
    out = v.copy()
    out[ok] = v[ok] * (F32(1) / n[ok])[:, None]
    return out.astype(F32)


def _gen_face_normals(mesh: AiMesh) -> None:
    """aiProcess_GenNormals: flat normals for triangle meshes without normals (last face wins)."""
    if mesh.normals is not None or not (mesh.face_sizes >= 3).any():
        return
    starts = np.cumsum(mesh.face_sizes) - mesh.face_sizes
    normals = np.zeros_like(mesh.positions)
    big = mesh.face_sizes >= 3
    p = mesh.positions
    i0, i1 = mesh.face_index[starts[big]], mesh.face_index[starts[big] + 1]
    i2 = mesh.face_index[starts[big] + mesh.face_sizes[big] - 1]
    n = _scale_by_inverse_length(_cross(p[i1] - p[i0], p[i2] - p[i0]), only_positive=True)
    face_of = np.repeat(np.arange(len(mesh.face_sizes)), mesh.face_sizes)
    value = np.full((len(mesh.face_sizes), 3), np.nan, F32)  # points and lines in a mixed mesh
    value[big] = n
    flat = mesh.face_index
    last = len(flat) - 1 - np.unique(flat[::-1], return_index=True)[1]
    normals[flat[last]] = value[face_of[last]]
    mesh.normals = normals


def _join_vertices(mesh: AiMesh) -> tuple[np.ndarray, np.ndarray]:
    """aiProcess_JoinIdenticalVertices: (vertices kept, in order; vertex each one maps to).

    assimp 5.2 keeps each used vertex unless an already kept one compares equal:
    position, normal, first texture coordinate, tangent and bitangent each
    within 1e-5 (squared float32 distance). Candidates are the vertices in the
    same bucket of its ``std::unordered_map`` (libstdc++'s hash of the position
    modulo the bucket count ``reserve(n)`` picks) and the most recently kept
    equal one wins, so two positions closer than 1e-5 merge only when they
    share a bucket; all of that is reproduced.
    """
    n = len(mesh.positions)
    remap = np.arange(n)
    if not len(mesh.face_sizes):  # assimp skips meshes without faces (e.g. a polygon it failed to cut)
        return remap.copy(), remap
    used = np.zeros(n, bool)
    used[mesh.face_index] = True
    idx = np.flatnonzero(used)
    attrs = [a for a in (mesh.normals, mesh.uv) if a is not None]
    if mesh.tangents is not None and mesh.bitangents is not None:
        attrs += [mesh.tangents, mesh.bitangents]
    if not len(idx):
        return idx, remap
    cols = [mesh.positions[idx] + F32(0)] + [a[idx] for a in attrs]  # + 0 makes -0.0 equal to 0.0
    _, first, cls = np.unique(_rows(np.concatenate(cols, axis=1)), return_index=True, return_inverse=True)
    order = np.argsort(first)  # classes of bit-identical vertices, by first appearance
    rank = np.empty_like(order)
    rank[order] = np.arange(len(order))
    rep = idx[first[order]]  # only the first vertex of a class can be kept
    bucket = _position_hash(mesh.positions[rep]) % np.uint64(_bucket_count(n))
    srt = np.lexsort((np.arange(len(rep)), bucket))
    pairs = [np.zeros((0, 2), np.int64)]
    for d in range(1, len(rep)):  # every pair of representatives sharing a bucket, earlier one first
        same = np.flatnonzero(bucket[srt[:-d]] == bucket[srt[d:]])
        if not len(same):
            break
        pairs.append(np.stack([srt[same], srt[same + d]], axis=1))
    p = np.concatenate(pairs)
    equal = np.ones(len(p), bool)
    for a in [mesh.positions] + attrs:
        diff = (a[rep[p[:, 0]]] - a[rep[p[:, 1]]]).astype(F32)
        equal &= ~((diff[:, 0] * diff[:, 0] + diff[:, 1] * diff[:, 1] + diff[:, 2] * diff[:, 2]) > _EPS2)
    p = p[equal][np.lexsort((p[equal][:, 0], p[equal][:, 1]))]
    keep = np.ones(len(rep), bool)
    for i, j in p:
        if keep[i]:
            keep[j] = False
    cls = rank[cls.ravel()]  # class of each used vertex, as an index into rep
    remap[idx] = rep[cls]
    merged = ~keep  # their vertices map to the latest kept equal vertex that precedes them
    fwd, back = merged[p[:, 1]] & keep[p[:, 0]], merged[p[:, 0]] & keep[p[:, 1]]
    key = np.concatenate([p[fwd, 1], p[back, 0]]) * (n + 1) + np.concatenate([rep[p[fwd, 0]], rep[p[back, 1]]])
    key.sort()
    member = merged[cls]
    at = np.searchsorted(key, cls[member] * (n + 1) + idx[member]) - 1
    remap[idx[member]] = key[at] % (n + 1)
    return rep[keep], remap


_MUL, _SEED = np.uint64(0xC6A4A7935BD1E995), np.uint64(0xC70F6907)
_PRIMES = np.array([  # libstdc++'s __prime_list (bucket counts), from 17 on
    17, 19, 23, 29, 31, 37, 41, 43, 47, 53, 59, 61, 67, 71, 73, 79, 83, 89, 97, 103, 109, 113, 127, 137, 139, 149, 157,
    167, 179, 193, 199, 211, 227, 241, 257, 277, 293, 313, 337, 359, 383, 409, 439, 467, 503, 541, 577, 619, 661, 709,
    761, 823, 887, 953, 1031, 1109, 1193, 1289, 1381, 1493, 1613, 1741, 1879, 2029, 2179, 2357, 2549, 2753, 2971, 3209,
    3469, 3739, 4027, 4349, 4703, 5087, 5503, 5953, 6427, 6949, 7517, 8123, 8783, 9497, 10273, 11113, 12011, 12983,
    14033, 15173, 16411, 17749, 19183, 20753, 22447, 24281, 26267, 28411, 30727, 33223, 35933, 38873, 42043, 45481,
    49201, 53201, 57557, 62233, 67307, 72817, 78779, 85229, 92203, 99733, 107897, 116731, 126271, 136607, 147793,
    159871, 172933, 187091, 202409, 218971, 236897, 256279, 277261, 299951, 324503, 351061, 379787, 410857, 444487,
    480881, 520241, 562841, 608903, 658753, 712697, 771049, 834181, 902483, 976369, 1056323, 1142821, 1236397, 1337629,
    1447153, 1565659, 1693859, 1832561, 1982627, 2144977, 2320627, 2510653, 2716249, 2938679, 3179303, 3439651, 3721303,
    4026031, 4355707, 4712381, 5098259, 5515729, 5967347, 6456007, 6984629, 7556579, 8175383, 8844859, 9569143,
    10352717, 11200489, 12117689, 13109983, 14183539, 15345007, 16601593, 17961079, 19431899, 21023161, 22744717,
    24607243, 26622317, 28802401, 31160981, 33712729, 36473443, 39460231, 42691603, 46187573, 49969847, 54061849,
    58488943, 63278561, 68460391, 74066549, 80131819, 86693767, 93793069, 101473717, 109783337, 118773397, 128499677,
])  # fmt: skip


def _bucket_count(n: int) -> int:
    """Buckets of a fresh libstdc++ unordered_map after ``reserve(n)``."""
    fast = (2, 2, 2, 3, 5, 5, 7, 7, 11, 11, 11, 11, 13, 13)
    if n < len(fast):
        return fast[n]
    if n > _PRIMES[-1]:
        raise MeshError(f"mesh too large ({n} vertices)")
    return int(_PRIMES[np.searchsorted(_PRIMES, n)])


def _position_hash(p: np.ndarray) -> np.ndarray:
    """assimp's hash of a position: std::hash<float> (murmur, 0 for +-0) hash-combined over x, y, z."""
    seed = np.zeros(len(p), np.uint64)
    with np.errstate(over="ignore"):
        for c in range(3):
            h = (_SEED ^ (np.uint64(4) * _MUL)) ^ p[:, c].astype(F32).view(np.uint32).astype(np.uint64)
            h = (h * _MUL ^ (h * _MUL >> np.uint64(47))) * _MUL
            h = np.where(p[:, c] == 0, np.uint64(0), h ^ (h >> np.uint64(47)))
            seed ^= h + np.uint64(0x9E3779B9) + (seed << np.uint64(6)) + (seed >> np.uint64(2))
    return seed


def _rows(a: np.ndarray) -> np.ndarray:
    """Each row of a float32 array as one opaque value (for exact row comparisons)."""
    a = np.ascontiguousarray(a, dtype=F32)
    return a.view(np.dtype((np.void, 4 * a.shape[1]))).ravel()


def _sort_by_primitive_type(scene: AiScene) -> None:
    """aiProcess_SortByPType: split meshes mixing points, lines and triangles (copying corners)."""
    new_meshes: list[AiMesh] = []
    replace: list[list[int]] = []
    for mesh in scene.meshes:
        kinds = [k for k in (1, 2, 3) if (mesh.face_sizes == k).any()]
        if len(kinds) <= 1:
            replace.append([len(new_meshes)])
            new_meshes.append(mesh)
            continue
        starts = np.cumsum(mesh.face_sizes) - mesh.face_sizes
        replace.append([])
        for k in kinds:
            sel = np.flatnonzero(mesh.face_sizes == k)
            src = mesh.face_index[(starts[sel][:, None] + np.arange(k)).ravel()]

            def take(a: np.ndarray | None, src: np.ndarray = src) -> np.ndarray | None:
                return None if a is None else a[src]

            tangents = take(mesh.tangents)
            part = AiMesh(mesh.positions[src], np.full(len(sel), k), np.arange(len(src)), take(mesh.normals),
                          tangents, take(mesh.bitangents) if tangents is not None else None, take(mesh.uv))  # fmt: skip
            replace[-1].append(len(new_meshes))
            new_meshes.append(part)

    def update(node: AiNode) -> None:
        node.meshes = [r for m in node.meshes for r in replace[m]]
        for c in node.children:
            update(c)

    scene.meshes[:] = new_meshes
    update(scene.root)


def _triangulate(mesh: AiMesh) -> None:
    """aiProcess_Triangulate for faces of more than 3 corners (quads fan from the concave corner)."""
    sizes, flat = mesh.face_sizes, mesh.face_index
    if not (sizes > 3).any():
        return
    starts = np.cumsum(sizes) - sizes
    out: list[list[int]] = []
    quads = np.flatnonzero(sizes == 4)
    q = flat[starts[quads][:, None] + np.arange(4)]
    first = _quad_start(mesh.positions, q)
    for f, n in enumerate(sizes):
        if n <= 3:
            out.append(list(flat[starts[f] : starts[f] + n]))
        elif n == 4:
            t = q[np.searchsorted(quads, f)]
            s = first[np.searchsorted(quads, f)]
            out += [[t[s], t[(s + 1) % 4], t[(s + 2) % 4]], [t[s], t[(s + 2) % 4], t[(s + 3) % 4]]]
        else:
            poly = flat[starts[f] : starts[f] + n]
            last = -1
            for tri in _ear_clip(mesh.positions[poly]):
                tri = [int(poly[i]) for i in tri]
                if tri[0] == last:  # assimp's n-gon encoding rotates such triangles
                    tri = [tri[2], tri[0], tri[1]]
                last = tri[0]
                out.append(tri)
    mesh.face_sizes = np.array([len(t) for t in out], dtype=np.int64)
    mesh.face_index = np.array([i for t in out for i in t], dtype=np.int64)


def _quad_start(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """The first corner of each quad whose two angles to the far diagonal sum past pi (else 0)."""
    start = np.zeros(len(q), np.int64)
    found = np.zeros(len(q), bool)
    for i in range(4):
        v = p[q[:, i]]
        left, diag, right = (_scale_by_inverse_length((p[q[:, (i + k) % 4]] - v).astype(F32), False) for k in (3, 2, 1))
        dl, dr = ((a * diag).astype(F32) for a in (left, right))
        dl, dr = dl[:, 0] + dl[:, 1] + dl[:, 2], dr[:, 0] + dr[:, 1] + dr[:, 2]
        angle = np.array([acosf(a) + acosf(b) for a, b in zip(dl, dr)], F32)
        hit = ~found & (angle > F32(3.1415926538))
        start[hit], found = i, found | hit
    return start


def _ear_clip(p: np.ndarray) -> list[tuple[int, int, int]]:
    """assimp's ear cutting of one polygon (local indices), in its projection and precision."""
    num = len(p)
    ext = np.concatenate([p, p[:2]])
    s_xy = s_yz = s_zx = F32(0)
    for t in range(num):  # NewellNormal, float32
        s_xy = F32(s_xy + ext[t + 1, 0] * (ext[t + 2, 1] - ext[t, 1]))
        s_yz = F32(s_yz + ext[t + 1, 1] * (ext[t + 2, 2] - ext[t, 2]))
        s_zx = F32(s_zx + ext[t + 1, 2] * (ext[t + 2, 0] - ext[t, 0]))
    nx, ny, nz = s_yz, s_zx, s_xy
    ac, bc, inv = 0, 1, nz
    if abs(nx) > abs(ny):
        if abs(nx) > abs(nz):
            ac, bc, inv = 1, 2, nx
    elif abs(ny) > abs(nz):
        ac, bc, inv = 2, 0, ny
    if inv < 0:
        ac, bc = bc, ac
    pts = [(p[t, ac], p[t, bc]) for t in range(num)]
    done = [False] * num
    out: list[tuple[int, int, int]] = []
    prev, nxt, remaining = num - 1, 0, num
    while remaining > 3:
        found, ear = 0, nxt
        while True:
            nxt = ear + 1
            while True:
                nxt = 0 if nxt >= num else nxt
                if not done[nxt]:
                    break
                nxt += 1
            if nxt < ear:
                found += 1
                if found == 2:
                    break
            a, b, c = pts[prev], pts[ear], pts[nxt]
            if not _area2d(a, b, c) > 0 and not any(
                v != b and v != c and v != a and _in_triangle(a, b, c, v) for v in pts
            ):
                break
            prev, ear = ear, nxt
        if found == 2:  # not a simple polygon: assimp logs and drops the rest
            return out
        out.append((prev, ear, nxt))
        done[ear] = True
        remaining -= 1
    rest = [t for t in range(num) if not done[t]]
    return out + [tuple(rest)]


def _area2d(v1: tuple, v2: tuple, v3: tuple) -> float:
    """GetArea2D (double from float inputs); > 0 for (prev, ear, next) means 'not convex'."""
    return 0.5 * (float(v1[0]) * (float(v3[1]) - float(v2[1])) + float(v2[0]) * (float(v1[1]) - float(v3[1]))
                  + float(v3[0]) * (float(v2[1]) - float(v1[1])))  # fmt: skip


def _in_triangle(p0: tuple, p1: tuple, p2: tuple, pp: tuple) -> bool:
    """PointInTriangle2D: float32 differences and dot products, double barycentrics."""
    v0 = (F32(p1[0] - p0[0]), F32(p1[1] - p0[1]))
    v1 = (F32(p2[0] - p0[0]), F32(p2[1] - p0[1]))
    v2 = (F32(pp[0] - p0[0]), F32(pp[1] - p0[1]))

    def dot(a: tuple, b: tuple) -> float:
        return float(F32(a[0] * b[0] + a[1] * b[1]))

    d00, d11, d01, d02, d12 = dot(v0, v0), dot(v1, v1), dot(v0, v1), dot(v0, v2), dot(v1, v2)
    denom = d00 * d11 - d01 * d01
    if denom == 0.0:
        return False
    inv = 1.0 / denom
    u = (d11 * d02 - d01 * d12) * inv
    v = (d00 * d12 - d01 * d02) * inv
    return u > 0 and v > 0 and u + v < 1
