"""assimp's in-memory scene (``aiScene``, ``aiMesh``, ``aiNode``), as far as the tool reads it.

The COLLADA importer (:mod:`irrt.io.collada`) builds it and the
post-processing steps (:mod:`irrt.io.assimp_graph`,
:mod:`irrt.io.assimp_triangulate`, :mod:`irrt.io.assimp_vertices`) rewrite
it as assimp's steps do, before :mod:`irrt.io.mesh` walks it. Only
what those steps read is kept: float32 per-vertex arrays (from COLLADA one
vertex per face corner, as assimp's importer makes them), faces as sizes plus
a flat index list, and the node tree with float32 local transforms.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass
class AiMesh:
    """One aiMesh: float32 per-vertex arrays and faces (sizes + flat vertex indices)."""

    positions: np.ndarray
    face_sizes: np.ndarray
    face_index: np.ndarray
    normals: np.ndarray | None = None
    tangents: np.ndarray | None = None
    bitangents: np.ndarray | None = None
    uv: np.ndarray | None = (
        None  #: first texture-coordinate set, the only one vertex joining compares
    )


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
