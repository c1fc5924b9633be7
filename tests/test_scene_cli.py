"""`irrt scene list | export | render | save`, and scene files wherever a PROBLEM is taken."""

from __future__ import annotations

import json

import numpy as np
import pytest
from matplotlib.image import imread

import irrt
from irrt import scenes
from irrt.cli import main

BUILTIN = ["slot", "keyhole", "labyrinth", "silencer", "analysis", "peg", "peg-slide"]


def test_list_names_every_builtin_with_space_dof_and_description(capsys):
    assert main(["scene", "list"]) == 0
    out = capsys.readouterr().out
    for name, space, text in scenes.describe():
        row = next(line for line in out.splitlines() if f" {name} " in line)
        assert space in row and ("3" if space == "se2" else "6") in row
        assert text.split()[0] in row
    assert scenes.names() == BUILTIN


@pytest.mark.parametrize("name", ["labyrinth", "silencer", "analysis"])
def test_render_draws_obstacles_start_goal_and_paths(tmp_path, capsys, name):
    out = tmp_path / f"{name}.png"
    assert main(["scene", "render", name, "--out", str(out)]) == 0
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    img = imread(out)[:, :, :3]
    assert img.shape[0] > 600 and img.shape[1] > 600

    def share(rgb: str) -> float:
        target = np.array([int(rgb[i : i + 2], 16) for i in (1, 3, 5)]) / 255.0
        return float(np.mean(np.all(np.abs(img - target) < 0.08, axis=2)))

    assert (
        share("#2ca02c") > 1e-4 and share("#d62728") > 1e-4
    )  # start (green) and goal (red) are drawn
    assert share("#1f77b4") > 1e-4  # the first user path


def test_render_rejects_a_bad_output_name_and_an_unknown_path(tmp_path, capsys):
    assert main(["scene", "render", "slot", "--out", str(tmp_path / "x.jpg")]) == 2
    assert "--out" in capsys.readouterr().err
    assert (
        main(["scene", "render", "labyrinth", "--out", str(tmp_path / "x.png"), "--path", "nope"])
        == 2
    )
    assert "no such user path" in capsys.readouterr().err


def test_export_then_plan_and_validate_the_exported_cfg(tmp_path, capsys):
    assert main(["scene", "export", "analysis", str(tmp_path)]) == 0
    assert "analysis.cfg" in capsys.readouterr().out
    cfg = tmp_path / "analysis.cfg"
    assert main(["validate", str(cfg), str(tmp_path / "analysis_user.path")]) == 0
    capsys.readouterr()
    # Automatic planners do not get through this scene: a user walking the exported path (2000 iterations) guides I-RRT.
    assert main(["plan", str(cfg), "--planner", "irrt", "--user-path", str(tmp_path / "analysis_user.path"),
                 "--user-speed", "0.014", "--seed", "2", "--max-iterations", "20000", "--json"]) == 0  # fmt: skip
    assert json.loads(capsys.readouterr().out)["solved"]


def test_save_gives_a_scene_file_every_command_takes(tmp_path, capsys):
    out = tmp_path / "lab.toml"
    assert main(["scene", "save", "labyrinth", str(out), "--path-files"]) == 0
    assert (tmp_path / "lab_success.path").exists() and (tmp_path / "lab_deadlock.path").exists()
    assert main(["validate", str(out), str(tmp_path / "lab_success.path")]) == 0
    assert main(["scene", "export", str(out), str(tmp_path / "export")]) == 0
    assert (tmp_path / "export" / "labyrinth.cfg").exists()
    problem = irrt.load(str(out))
    assert problem.name == "labyrinth" and problem.source == str(out)
    assert set(problem.user_paths) == {"success", "deadlock"}


def test_scene_api_is_exported_and_unknown_names_are_input_errors():
    assert irrt.Scene is irrt.scene.Scene
    with pytest.raises(irrt.InputError, match="built-in"):
        irrt.load_scene("no-such-scene")
    with pytest.raises(irrt.InputError, match="built-in"):
        irrt.load("no-such-scene")


def test_an_omplapp_cfg_is_a_scene_too(tmp_path, capsys):
    from conftest import omplapp_cfg

    cfg = omplapp_cfg("2D/Maze_planar.cfg")
    scene = irrt.load_scene(cfg)
    ref = irrt.Problem.from_cfg(cfg)
    states = ref.sample_uniform(3000, seed=3)
    np.testing.assert_array_equal(scene.problem().is_valid(states), ref.is_valid(states))
    assert main(["scene", "render", str(cfg), "--out", str(tmp_path / "maze.png")]) == 0
    assert main(["scene", "save", str(cfg), str(tmp_path / "maze.toml")]) == 0
    back = irrt.load(str(tmp_path / "maze.toml"))
    np.testing.assert_array_equal(back.is_valid(states), ref.is_valid(states))
