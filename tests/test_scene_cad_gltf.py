"""`irrt export-gltf`: the path as a glTF animation, read back with pygltflib and trimesh."""

from __future__ import annotations

import numpy as np
import pygltflib
import pytest
import trimesh

import irrt
from irrt.cli import main
from irrt.io.pathfile import write_path


def _accessor(doc: pygltflib.GLTF2, index: int) -> np.ndarray:
    acc = doc.accessors[index]
    view = doc.bufferViews[acc.bufferView]
    width = {"SCALAR": 1, "VEC3": 3, "VEC4": 4}[acc.type]
    data = doc.binary_blob()[view.byteOffset : view.byteOffset + view.byteLength]
    return np.frombuffer(data, dtype=np.float32).reshape(acc.count, width)


@pytest.fixture(scope="module")
def cover_scene(tmp_path_factory):
    from irrt.cad.demo import write_gearbox

    d = tmp_path_factory.mktemp("gltf")
    write_gearbox(d / "gearbox.step")
    scene = d / "cover.toml"
    assert (
        main(
            [
                "scene",
                "from-cad",
                str(d / "gearbox.step"),
                "--part",
                "bearing_cover",
                "--out",
                str(scene),
            ]
        )
        == 0
    )
    return scene


def test_the_animation_keys_the_robot_at_every_state_of_the_path(cover_scene, tmp_path, capsys):
    scene = irrt.load_scene(cover_scene)
    problem = scene.problem()
    result = irrt.plan(problem, planner="rrt", seed=4, max_iterations=20_000)
    assert result.solved
    path = tmp_path / "p.path"
    write_path(path, result.path)
    out = tmp_path / "anim.glb"
    assert (
        main(["export-gltf", str(cover_scene), str(path), "--out", str(out), "--duration", "3"])
        == 0
    )
    doc = pygltflib.GLTF2().load(str(out))
    (anim,) = doc.animations
    robot = next(i for i, n in enumerate(doc.nodes) if n.name == "robot")
    paths = {
        c.target.path: doc.animations[0].samplers[c.sampler]
        for c in anim.channels
        if c.target.node == robot
    }
    assert set(paths) == {"translation", "rotation"}
    times = _accessor(doc, paths["translation"].input)[:, 0]
    assert times[0] == 0 and np.isclose(times[-1], 3.0) and np.all(np.diff(times) >= 0)
    keyed = np.hstack(
        [_accessor(doc, paths["translation"].output), _accessor(doc, paths["rotation"].output)]
    )
    expected = np.vstack([scene.cad.assembly_state(), result.path])  # the leave-contact move first
    signs = np.sign(np.sum(keyed[:, 3:] * expected[:, 3:], axis=1))[:, None]
    np.testing.assert_allclose(keyed[:, :3], expected[:, :3], atol=1e-6)
    np.testing.assert_allclose(keyed[:, 3:] * signs, expected[:, 3:], atol=1e-6)
    loaded = trimesh.load(out)  # another reader sees both meshes
    assert {"environment", "robot"} <= set(loaded.geometry)
    assert len(loaded.geometry["robot"].faces) == len(problem.robot_mesh[1])


def test_bad_input_exit_2(cover_scene, tmp_path, capsys):
    bad = tmp_path / "bad.path"
    scene = irrt.load_scene(cover_scene)
    write_path(bad, np.array([scene.start, scene.cad.assembly_state()]))  # into the housing's top
    assert main(["export-gltf", str(cover_scene), str(bad), "--out", str(tmp_path / "a.glb")]) == 2
    assert "is invalid" in capsys.readouterr().err and not (tmp_path / "a.glb").exists()
    assert main(["export-gltf", str(cover_scene), str(bad), "--out", str(tmp_path / "a.gltf")]) == 2
    assert ".glb" in capsys.readouterr().err
