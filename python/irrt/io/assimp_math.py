"""assimp's float32 maths: the libm calls, matrix and vector operations it makes.

Every number assimp hands the peer tool went through float32 arithmetic in a
fixed operation order; a last-bit difference moves a vertex and can flip a
grazing contact, so the operations are reproduced term by term rather than
with numpy's (differently ordered, often float64) linear algebra:
glibc's ``powf``/``cosf``/``sinf``/``acosf`` (which assimp calls),
``aiMatrix4x4`` product, point transform, determinant and inverse
(``matrix4x4.inl``), ``aiMatrix3x3`` inverse-transpose (the normal matrix),
and ``aiVector3D`` cross product and normalisation (``vector3.inl``).
Written from reading assimp 5.2.5, not copied.
"""

from __future__ import annotations

import ctypes
import ctypes.util
from collections.abc import Callable

import numpy as np

F32 = np.float32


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


powf, cosf, sinf, acosf = (
    _libm(n, k) for n, k in (("powf", 2), ("cosf", 1), ("sinf", 1), ("acosf", 1))
)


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
    return np.stack(
        [m[r, 0] * x + m[r, 1] * y + m[r, 2] * z + m[r, 3] for r in range(3)], axis=1
    ).astype(F32)


def det4(m: np.ndarray) -> np.float32:
    """aiMatrix4x4::Determinant: the 24-term expansion, left to right."""
    (a1, a2, a3, a4), (b1, b2, b3, b4), (c1, c2, c3, c4), (d1, d2, d3, d4) = m
    return (a1*b2*c3*d4 - a1*b2*c4*d3 + a1*b3*c4*d2 - a1*b3*c2*d4 + a1*b4*c2*d3 - a1*b4*c3*d2
            - a2*b3*c4*d1 + a2*b3*c1*d4 - a2*b4*c1*d3 + a2*b4*c3*d1 - a2*b1*c3*d4 + a2*b1*c4*d3
            + a3*b4*c1*d2 - a3*b4*c2*d1 + a3*b1*c2*d4 - a3*b1*c4*d2 + a3*b2*c4*d1 - a3*b2*c1*d4
            - a4*b1*c2*d3 + a4*b1*c3*d2 - a4*b2*c3*d1 + a4*b2*c1*d3 - a4*b3*c1*d2 + a4*b3*c2*d1)  # fmt: skip


def inv4(m: np.ndarray) -> np.ndarray:
    """aiMatrix4x4::Inverse: each cofactor with assimp's term order, times +-1/det (float32)."""
    det = det4(m)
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


def normal_matrix(m: np.ndarray) -> np.ndarray:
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


# ------------------------------------------------------- float32 vectors
def normalize(v: np.ndarray) -> np.ndarray:
    """aiVector3D::Normalize (multiply by 1/length; zero stays zero)."""
    n = np.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
    return v if n == 0 else (v * (F32(1) / n)).astype(F32)


def cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise aiVector3D cross product (operator^), float32."""
    return np.stack([a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1], a[:, 2] * b[:, 0] - a[:, 0] * b[:, 2],
                     a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]], axis=1).astype(F32)  # fmt: skip


def scale_by_inverse_length(v: np.ndarray, only_positive: bool) -> np.ndarray:
    """aiVector3D Normalize/NormalizeSafe: v * (1/|v|), left alone when |v| is 0 (or not > 0)."""
    n = np.sqrt(v[:, 0] * v[:, 0] + v[:, 1] * v[:, 1] + v[:, 2] * v[:, 2])
    ok = n > 0 if only_positive else n != 0
    out = v.copy()
    out[ok] = v[ok] * (F32(1) / n[ok])[:, None]
    return out.astype(F32)
