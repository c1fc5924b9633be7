"""The post-processing steps that decide assimp's vertex list: GenNormals and JoinIdenticalVertices.

OMPL.app's robot centre is the mean of assimp's vertex list after
``aiProcess_GenNormals`` (flat normals, the last face at a vertex winning)
and ``aiProcess_JoinIdenticalVertices``. Joining is not a plain "unique
rows": attributes compare within 1e-5, and candidates are only the vertices
in the same bucket of a ``std::unordered_map`` keyed by position, so which
nearly-equal vertices merge depends on libstdc++'s float hash and bucket
counts. Both steps are reproduced here, the hash buckets included. Written
from reading assimp 5.2.5 (``GenFaceNormalsProcess.cpp``,
``JoinVerticesProcess.cpp``) and libstdc++ (``std::hash<float>``, the
unordered containers' prime bucket counts), not copied.
"""

from __future__ import annotations

import numpy as np

from irrt.errors import MeshError
from irrt.io.assimp_math import cross, scale_by_inverse_length
from irrt.io.assimp_scene import AiMesh

F32 = np.float32
_EPS2 = F32(1e-5) * F32(
    1e-5
)  # JoinVerticesProcess: squared distance under which attributes are equal


def gen_face_normals(mesh: AiMesh) -> None:
    """aiProcess_GenNormals: flat normals for triangle meshes without normals (last face wins)."""
    if mesh.normals is not None or not (mesh.face_sizes >= 3).any():
        return
    starts = np.cumsum(mesh.face_sizes) - mesh.face_sizes
    normals = np.zeros_like(mesh.positions)
    big = mesh.face_sizes >= 3
    p = mesh.positions
    i0, i1 = mesh.face_index[starts[big]], mesh.face_index[starts[big] + 1]
    i2 = mesh.face_index[starts[big] + mesh.face_sizes[big] - 1]
    n = scale_by_inverse_length(cross(p[i1] - p[i0], p[i2] - p[i0]), only_positive=True)
    face_of = np.repeat(np.arange(len(mesh.face_sizes)), mesh.face_sizes)
    value = np.full((len(mesh.face_sizes), 3), np.nan, F32)  # points and lines in a mixed mesh
    value[big] = n
    flat = mesh.face_index
    last = len(flat) - 1 - np.unique(flat[::-1], return_index=True)[1]
    normals[flat[last]] = value[face_of[last]]
    mesh.normals = normals


def join_vertices(mesh: AiMesh) -> tuple[np.ndarray, np.ndarray]:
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
    if not len(
        mesh.face_sizes
    ):  # assimp skips meshes without faces (e.g. a polygon it failed to cut)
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
    _, first, cls = np.unique(
        _rows(np.concatenate(cols, axis=1)), return_index=True, return_inverse=True
    )
    order = np.argsort(first)  # classes of bit-identical vertices, by first appearance
    rank = np.empty_like(order)
    rank[order] = np.arange(len(order))
    rep = idx[first[order]]  # only the first vertex of a class can be kept
    bucket = _position_hash(mesh.positions[rep]) % np.uint64(_bucket_count(n))
    srt = np.lexsort((np.arange(len(rep)), bucket))
    pairs = [np.zeros((0, 2), np.int64)]
    for d in range(
        1, len(rep)
    ):  # every pair of representatives sharing a bucket, earlier one first
        same = np.flatnonzero(bucket[srt[:-d]] == bucket[srt[d:]])
        if not len(same):
            break
        pairs.append(np.stack([srt[same], srt[same + d]], axis=1))
    p = np.concatenate(pairs)
    equal = np.ones(len(p), bool)
    for a in [mesh.positions] + attrs:
        diff = (a[rep[p[:, 0]]] - a[rep[p[:, 1]]]).astype(F32)
        equal &= ~(
            (diff[:, 0] * diff[:, 0] + diff[:, 1] * diff[:, 1] + diff[:, 2] * diff[:, 2]) > _EPS2
        )
    p = p[equal][np.lexsort((p[equal][:, 0], p[equal][:, 1]))]
    keep = np.ones(len(rep), bool)
    for i, j in p:
        if keep[i]:
            keep[j] = False
    cls = rank[cls.ravel()]  # class of each used vertex, as an index into rep
    remap[idx] = rep[cls]
    merged = ~keep  # their vertices map to the latest kept equal vertex that precedes them
    fwd, back = merged[p[:, 1]] & keep[p[:, 0]], merged[p[:, 0]] & keep[p[:, 1]]
    key = np.concatenate([p[fwd, 1], p[back, 0]]) * (n + 1) + np.concatenate(
        [rep[p[fwd, 0]], rep[p[back, 1]]]
    )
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
            h = (_SEED ^ (np.uint64(4) * _MUL)) ^ p[:, c].astype(F32).view(np.uint32).astype(
                np.uint64
            )
            h = (h * _MUL ^ (h * _MUL >> np.uint64(47))) * _MUL
            h = np.where(p[:, c] == 0, np.uint64(0), h ^ (h >> np.uint64(47)))
            seed ^= h + np.uint64(0x9E3779B9) + (seed << np.uint64(6)) + (seed >> np.uint64(2))
    return seed


def _rows(a: np.ndarray) -> np.ndarray:
    """Each row of a float32 array as one opaque value (for exact row comparisons)."""
    a = np.ascontiguousarray(a, dtype=F32)
    return a.view(np.dtype((np.void, 4 * a.shape[1]))).ravel()
