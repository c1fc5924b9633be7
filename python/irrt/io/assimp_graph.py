"""assimp's scene-level post-processing: ``aiProcess_OptimizeGraph`` and ``aiProcess_SortByPType``.

The tool asks assimp for ``OptimizeGraph``, which flattens the node tree and
merges leaf nodes into one, moving their vertices into the first leaf's frame
with float32 matrix products and a float32 inverse. Those products round, so
they change the tool's triangle corners and its vertex list (and with it the
robot centre) in the last bits; this module reproduces the step, and
``SortByPType``, which splits meshes that mix points, lines and triangles
(copying their corners) and renumbers the nodes' mesh references. Written from
reading assimp 5.2.5 (``OptimizeGraph.cpp``, ``SortByPTypeProcess.cpp``,
``matrix4x4.inl``), not copied.
"""

from __future__ import annotations

import numpy as np

from irrt.io.assimp_math import det4, inv4, mat_mul, normal_matrix, transform_points
from irrt.io.assimp_scene import AiMesh, AiNode, AiScene
from irrt.io.collada_xml import ColladaFormatError

F32 = np.float32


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
            master, inv = None, None
            joined: list[AiNode] = []
            rest: list[AiNode] = []
            for c in kids:
                if not c.children and c.name not in locked and all(refs[m] <= 1 for m in c.meshes):
                    if master is not None:
                        c.transform = mat_mul(inv, c.transform)
                        joined.append(c)
                        continue
                    master, inv = c, inv4(c.transform)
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
    if det4(t) < 0:
        starts = np.concatenate([[0], np.cumsum(mesh.face_sizes)[:-1]])
        mesh.face_index = np.concatenate(
            [mesh.face_index[s : s + n][::-1] for s, n in zip(starts, mesh.face_sizes)]
            or [mesh.face_index]
        )
    it = normal_matrix(t)
    mesh.positions = transform_points(t, mesh.positions)
    lin = np.zeros((4, 4), F32)
    lin[:3, :3] = it
    if mesh.normals is not None:
        mesh.normals = transform_points(lin, mesh.normals)
    if mesh.tangents is not None and mesh.bitangents is not None:
        mesh.tangents, mesh.bitangents = (
            transform_points(lin, mesh.tangents),
            transform_points(lin, mesh.bitangents),
        )


def sort_by_primitive_type(scene: AiScene) -> None:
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
