"""The one resolver (irrt/resolve.py, docs/scenes.md): a spec names the same thing for every caller."""

from __future__ import annotations

import numpy as np
import pytest

import irrt
from irrt.cli import main
from irrt.resolve import Source, resolve


def test_the_suffix_decides_then_a_builtin_name(tmp_path):
    assert resolve("maze.cfg") == Source("cfg", "maze.cfg")
    assert resolve(tmp_path / "s.toml") == Source("toml", str(tmp_path / "s.toml"))
    assert resolve("slot") == Source("builtin", "slot")


def test_a_file_named_like_a_builtin_does_not_shadow_it(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "slot").write_text("not a scene")
    assert irrt.load("slot").source == "builtin:slot"
    assert irrt.load_scene("slot").source == "builtin:slot"


@pytest.mark.parametrize("load", [irrt.load, irrt.load_scene])
def test_other_files_and_unknown_names_are_one_input_error_for_both(load, tmp_path):
    other = tmp_path / "scene.txt"
    other.write_text("")
    with pytest.raises(irrt.InputError, match="unsupported problem file") as e:
        load(other)
    assert str(other) in str(e.value)
    with pytest.raises(irrt.InputError, match="built-in: slot, keyhole"):
        load("no-such-scene")


def test_a_problem_and_its_scene_agree(tmp_path):
    for spec in ("labyrinth", tmp_path / "lab.toml"):
        if spec != "labyrinth":
            irrt.scene.write_scene(irrt.load_scene("labyrinth"), spec)
        problem, scene = irrt.load(spec), irrt.load_scene(spec)
        assert problem.fingerprint == scene.problem().fingerprint
        np.testing.assert_array_equal(problem.user_paths["success"], scene.user_paths["success"])


def test_every_command_resolves_the_same_way(tmp_path, capsys):
    other = tmp_path / "scene.txt"
    other.write_text("")
    for argv in (["plan", str(other)], ["validate", str(other), "x.path"],
                 ["scene", "render", str(other), "--out", str(tmp_path / "x.png")],
                 ["scene", "save", str(other), str(tmp_path / "x.toml")]):  # fmt: skip
        assert main(argv) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and "unsupported problem file" in err, (argv, err)


def test_a_user_path_is_a_name_of_the_problem_or_a_path_file(tmp_path):
    from irrt.resolve import user_path

    lab = irrt.load("labyrinth")
    assert user_path(lab, "success") is lab.user_paths["success"]
    np.savetxt(tmp_path / "u.path", lab.user_paths["success"][:3])
    np.testing.assert_allclose(
        user_path(lab, str(tmp_path / "u.path")), lab.user_paths["success"][:3]
    )
    with pytest.raises(irrt.InputError, match="this problem's: success, deadlock"):
        user_path(lab, "nowhere")
