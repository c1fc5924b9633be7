"""`irrt scene export`: the OMPL.app problem gives the scene's verdicts through from_cfg and the peer tool.

The peer side runs when ``ompl_fcl_bench`` is built (``$IRRT_PEER_BENCH`` or
``/tmp/ompl_fcl/ompl_fcl_bench``) and is skipped otherwise.
"""

from __future__ import annotations

import os
import re
import subprocess
from pathlib import Path

import numpy as np
import pytest

import irrt
from irrt.io.mesh import assimp_vertex_mean, load_mesh
from irrt.io.pathfile import read_path, write_path

PEER = Path(os.environ.get("IRRT_PEER_BENCH", "/tmp/ompl_fcl/ompl_fcl_bench"))
SCENES = [
    "labyrinth",
    "silencer",
    "analysis",
    "keyhole",
    "peg",
    "peg-slide",
]  # keyhole: a robot whose origin is not its centre


@pytest.fixture(scope="module")
def exported(tmp_path_factory):
    out = {}
    for name in SCENES:
        scene = irrt.load_scene(name)
        folder = tmp_path_factory.mktemp(name)
        out[name] = (scene, irrt.scene.export_ompl(scene, folder), folder)
    return out


def _inner_states(scene, export, n: int, seed: int) -> np.ndarray:
    """Uniform states whose reference point is at least |s| inside the bounds (bounds verdicts then agree)."""
    problem = scene.problem()
    states = problem.sample_uniform(n, seed)
    margin = float(np.linalg.norm(export.shift)) + 1e-9
    k = len(scene.bounds_low)
    keep = np.all((states[:, :k] > np.asarray(scene.bounds_low) + margin)
                  & (states[:, :k] < np.asarray(scene.bounds_high) - margin), axis=1)  # fmt: skip
    return states[keep]


@pytest.mark.parametrize("name", SCENES)
def test_from_cfg_gives_the_scenes_verdicts_on_mapped_states(exported, name):
    scene, export, _ = exported[name]
    cfg = irrt.Problem.from_cfg(export.cfg)
    problem = scene.problem()
    states = problem.sample_uniform(4000, seed=11)
    mapped = export.to_ompl(states)
    free = problem.is_collision_free(states)
    assert 0.05 < free.mean() < 0.99  # both verdicts occur
    np.testing.assert_array_equal(cfg.is_collision_free(mapped), free)
    inner = _inner_states(scene, export, 4000, seed=12)
    np.testing.assert_array_equal(cfg.is_valid(export.to_ompl(inner)), problem.is_valid(inner))
    np.testing.assert_allclose(cfg.start, export.to_ompl(scene.start)[0], atol=1e-12)
    np.testing.assert_allclose(cfg.goal, export.to_ompl(scene.goal)[0], atol=1e-12)
    for path_name, file in export.paths.items():
        states = read_path(file, scene.space)
        np.testing.assert_allclose(states, export.to_ompl(scene.user_paths[path_name]), atol=1e-12)
        assert (
            cfg.validate_path(states).valid
            == problem.validate_path(scene.user_paths[path_name]).valid
        )


def test_cfg_keys_and_centred_builtin_robots(exported):
    scene, export, folder = exported["labyrinth"]
    text = Path(export.cfg).read_text()
    for key in ("robot = labyrinth_robot.stl", "world = labyrinth_env.stl", "volume.max.x = 40.0",
                "longest_valid_segment_fraction = 0.0025", "start.theta = 0.0"):  # fmt: skip
        assert key in text, key
    assert "start.z" not in text  # SE(2) for OMPL.app: no z or axis keys
    assert sorted(p.name for p in folder.iterdir()) == sorted(
        ["labyrinth.cfg", "labyrinth_robot.stl", "labyrinth_env.stl", "labyrinth_success.path",
         "labyrinth_deadlock.path"])  # fmt: skip
    for name in (
        "labyrinth",
        "silencer",
    ):  # built-in robots sit on their assimp centre: states barely move
        assert np.linalg.norm(exported[name][1].shift) < 1e-6
    assert np.linalg.norm(exported["keyhole"][1].shift) > 0.5  # the general case is exercised too
    se3 = Path(exported["silencer"][1].cfg).read_text()
    assert "start.axis.x" in se3 and "goal.theta" in se3


def _peer(*args: str) -> subprocess.CompletedProcess:
    if not PEER.exists():
        pytest.skip(f"peer tool not built at {PEER}")
    return subprocess.run([str(PEER), *args], capture_output=True, text=True, timeout=120)


@pytest.mark.parametrize("name", SCENES)
def test_peer_tool_gives_the_same_verdicts_and_validates_the_user_paths(exported, tmp_path, name):
    scene, export, _ = exported[name]
    states = _inner_states(scene, export, 3000, seed=13)
    write_path(tmp_path / "states.path", export.to_ompl(states))
    run = _peer(
        export.cfg, "--states", str(tmp_path / "states.path"), str(tmp_path / "verdicts.txt")
    )
    assert run.returncode == 0, run.stderr
    peer = np.loadtxt(tmp_path / "verdicts.txt").astype(bool)
    np.testing.assert_array_equal(peer, scene.problem().is_valid(states))
    # The peer's robot centre is the one the exporter computed from the written mesh.
    centre = re.search(r"robot centre (\S+) (\S+) (\S+)", run.stderr)
    expected = assimp_vertex_mean(load_mesh(export.robot_mesh)).astype(float)
    if scene.space == "se2":
        expected[2] = 0.0
    np.testing.assert_allclose([float(v) for v in centre.groups()], expected, rtol=1e-7, atol=1e-9)
    for path_name, file in export.paths.items():
        out = _peer(export.cfg, "--path", file).stdout
        assert "invalid_states=0 invalid_motions=0" in out, (path_name, out)
        assert "start_valid=1 goal_valid=1" in out
