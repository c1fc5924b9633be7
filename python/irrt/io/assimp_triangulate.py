"""assimp's ``aiProcess_Triangulate``: quads split at their concave corner, n-gons ear-cut.

The tool collides exactly the triangles assimp makes, and which diagonal a
quad is cut along decides whether a grazing contact exists. assimp fans a quad
from the first corner whose angles to the far diagonal sum past pi (float32
``acosf``) and ear-cuts larger polygons in its own 2D projection and mixed
float32/double precision (dropping the rest of a polygon that is not simple);
this module reproduces both, including the rotation of triangles that
assimp's n-gon encoding applies. Written from reading assimp 5.2.5
(``TriangulateProcess.cpp``, ``PolyTools.h``), not copied.
"""

from __future__ import annotations

import numpy as np

from irrt.io.assimp_math import acosf, scale_by_inverse_length
from irrt.io.assimp_scene import AiMesh

F32 = np.float32


def triangulate(mesh: AiMesh) -> None:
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
            for ear in _ear_clip(mesh.positions[poly]):
                tri = [int(poly[i]) for i in ear]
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
        left, diag, right = (
            scale_by_inverse_length((p[q[:, (i + k) % 4]] - v).astype(F32), False)
            for k in (3, 2, 1)
        )
        dl, dr = ((a * diag).astype(F32) for a in (left, right))
        dl, dr = dl[:, 0] + dl[:, 1] + dl[:, 2], dr[:, 0] + dr[:, 1] + dr[:, 2]
        angle = np.array([acosf(a) + acosf(b) for a, b in zip(dl, dr)], F32)
        hit = ~found & (angle > F32(3.1415926538))
        start[hit], found = i, found | hit
    return start


def _ear_clip(p: np.ndarray) -> list[tuple[int, ...]]:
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
    out: list[tuple[int, ...]] = []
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
