"""A path as a glTF animation: the environment and the robot, the robot's node keyed at every state.

Written with pygltflib (the ``irrt[cad]`` extra) as one binary ``.glb``: two meshes (positions and
indices; no normals, so viewers shade flat, as the spec says), a root node turning irrt's z-up
world into glTF's y-up, and one animation with a translation and a rotation channel on the
robot's node. glTF's LINEAR interpolation is linear in translation and a slerp in rotation, which
is how irrt (and OMPL) interpolate an SE(3) motion, so the animation passes exactly through the
validated motions. Key times follow the path at a uniform speed (translation plus rotation angle
times the robot's radius), ``duration`` seconds in all. For a scene made from CAD the assembly
pose is keyed first (the leave-contact move).
"""

from __future__ import annotations

import math

import numpy as np

from irrt.scene import Scene

__all__ = ["DEFAULT_DURATION_S", "path_keys", "write_gltf"]

DEFAULT_DURATION_S = 5.0
ENV_COLOUR = (0.62, 0.64, 0.68, 1.0)
ROBOT_COLOUR = (0.95, 0.45, 0.1, 1.0)


def path_keys(
    scene: Scene, path: np.ndarray, duration: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(times, translations, quaternions x y z w) of the robot's node along ``path``."""
    from scipy.spatial.transform import Rotation

    states = np.atleast_2d(np.asarray(path, dtype=np.float64))
    if scene.space == "se2":
        t = np.column_stack([states[:, :2], np.zeros(len(states))])
        q = Rotation.from_euler("z", states[:, 2]).as_quat()
    else:
        if scene.cad is not None and not np.allclose(states[0], scene.cad.assembly_state()):
            states = np.vstack([scene.cad.assembly_state(), states])
        t, q = states[:, :3], Rotation.from_quat(states[:, 3:7]).as_quat()
    q[np.cumsum(np.r_[False, np.sum(q[1:] * q[:-1], axis=1) < 0]) % 2 == 1] *= -1  # shortest slerp
    radius = float(np.linalg.norm(scene.robot_mesh()[0], axis=1).max())
    angles = [Rotation.from_quat(a).inv() * Rotation.from_quat(b) for a, b in zip(q[:-1], q[1:])]
    steps = np.linalg.norm(np.diff(t, axis=0), axis=1) + radius * np.array(
        [a.magnitude() for a in angles]
    )
    total = float(steps.sum())
    times = np.r_[0.0, np.cumsum(steps)] * (duration / total if total > 0 else 0.0)
    if total == 0:
        times = np.linspace(0.0, duration, len(states))
    return times, t, q


def write_gltf(
    scene: Scene, path: np.ndarray, out: str, duration: float = DEFAULT_DURATION_S
) -> int:
    """Write the animation to ``out`` (.glb); returns the number of keys."""
    import pygltflib as g

    times, trans, quats = path_keys(scene, path, duration)
    blob = bytearray()
    views: list[g.BufferView] = []
    accessors: list[g.Accessor] = []

    def add(array: np.ndarray, kind: str, target: int | None = None, bounds: bool = False) -> int:
        data = np.ascontiguousarray(array)
        while len(blob) % 4:
            blob.append(0)
        views.append(
            g.BufferView(buffer=0, byteOffset=len(blob), byteLength=data.nbytes, target=target)
        )
        blob.extend(data.tobytes())
        comp = g.UNSIGNED_INT if data.dtype == np.uint32 else g.FLOAT
        acc = g.Accessor(bufferView=len(views) - 1, componentType=comp, count=len(data), type=kind)
        if bounds:
            acc.min = np.atleast_1d(data.min(axis=0)).tolist()
            acc.max = np.atleast_1d(data.max(axis=0)).tolist()
        accessors.append(acc)
        return len(accessors) - 1

    meshes: list[g.Mesh] = []
    for name, (v, tri), colour in (("environment", scene.environment_mesh(), ENV_COLOUR),
                                    ("robot", scene.robot_mesh(), ROBOT_COLOUR)):  # fmt: skip
        pos = add(np.asarray(v, dtype=np.float32), g.VEC3, g.ARRAY_BUFFER, bounds=True)
        idx = add(np.asarray(tri, dtype=np.uint32).reshape(-1), g.SCALAR, g.ELEMENT_ARRAY_BUFFER)
        meshes.append(g.Mesh(name=name, primitives=[g.Primitive(attributes=g.Attributes(POSITION=pos),
                                                               indices=idx, material=len(meshes))]))  # fmt: skip
    key_times = add(times.astype(np.float32), g.SCALAR, bounds=True)
    key_t = add(trans.astype(np.float32), g.VEC3)
    key_q = add(quats.astype(np.float32), g.VEC4)
    materials = [g.Material(name=n, doubleSided=True, pbrMetallicRoughness=g.PbrMetallicRoughness(
        baseColorFactor=list(c), metallicFactor=0.1, roughnessFactor=0.7))
        for n, c in (("environment", ENV_COLOUR), ("robot", ROBOT_COLOUR))]  # fmt: skip
    s = math.sqrt(0.5)
    nodes = [
        g.Node(
            name="z_up", rotation=[-s, 0.0, 0.0, s], children=[1, 2]
        ),  # irrt's z up -> glTF's y up
        g.Node(name="environment", mesh=0),
        g.Node(name="robot", mesh=1, translation=trans[0].tolist(), rotation=quats[0].tolist()),
    ]
    animation = g.Animation(
        name="path",
        samplers=[g.AnimationSampler(input=key_times, output=key_t, interpolation="LINEAR"),
                  g.AnimationSampler(input=key_times, output=key_q, interpolation="LINEAR")],
        channels=[g.AnimationChannel(sampler=0, target=g.AnimationChannelTarget(node=2, path="translation")),
                  g.AnimationChannel(sampler=1, target=g.AnimationChannelTarget(node=2, path="rotation"))],
    )  # fmt: skip
    doc = g.GLTF2(
        asset=g.Asset(generator="irrt export-gltf"),
        scene=0,
        scenes=[g.Scene(name=scene.name, nodes=[0])],
        nodes=nodes,
        meshes=meshes,
        materials=materials,
        accessors=accessors,
        bufferViews=views,
        buffers=[g.Buffer(byteLength=len(blob))],
        animations=[animation],
    )
    doc.set_binary_blob(bytes(blob))
    doc.save_binary(out)
    return len(times)
