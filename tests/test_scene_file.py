"""The .toml scene format: the documented example loads, files round-trip, bad input is one line + exit 2."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

import irrt
from irrt.cli import main
from irrt.geometry import box
from irrt.scene.export import write_stl
from irrt.scene.tomlfile import read_scene

DOCS = Path(__file__).resolve().parents[1] / "docs" / "scenes.md"


def docs_example(folder: Path) -> Path:
    """The complete example of docs/scenes.md, with the mesh and .path files it refers to."""
    text = DOCS.read_text(encoding="utf-8")
    block = re.search(r"```toml\n(.*?)```", text, re.S).group(1)
    (folder / "meshes").mkdir(exist_ok=True)
    write_stl(
        str(folder / "meshes" / "clamp.stl"), *box((-50, -50, -50), (50, 50, 50))
    )  # millimetres
    (folder / "bracket_success.path").write_text("0 0 1 0 0 0 1\n0 0 0 0 0 0.38268343236 0.92387953251\n"
                                                 "0 0 -1 0 0 0.70710678118 0.70710678118\n")  # fmt: skip
    out = folder / "bracket.toml"
    out.write_text(block, encoding="utf-8")
    return out


def test_documented_example_loads_with_every_part_type(tmp_path):
    scene = irrt.load_scene(docs_example(tmp_path))
    assert scene.name == "bracket" and scene.space == "se3"
    assert [p.kind for p in scene.robot] == ["extrusion", "cylinder"]
    assert {p.kind for p in scene.obstacles} == {"box", "cylinder", "mesh", "triangles"}
    assert scene.resolution == 0.005 and scene.rotation_weight == 1.0
    assert set(scene.user_paths) == {"success", "approach"}
    assert scene.user_paths["success"].shape == (3, 7) and scene.user_paths["approach"].shape == (
        2,
        7,
    )
    # The mesh was scaled from millimetres and posed: a 0.1 cube around (-1, -1, 0.5).
    clamp = next(p for p in scene.obstacles if p.kind == "mesh").mesh()[0]
    np.testing.assert_allclose(clamp.min(axis=0), [-1.05, -1.05, 0.45])
    np.testing.assert_allclose(clamp.max(axis=0), [-0.95, -0.95, 0.55])
    problem = irrt.load(str(tmp_path / "bracket.toml"))
    assert problem.is_valid(np.array([scene.start, scene.goal])).all()
    # The bracket cannot sit in the plate: a state in the plate's plane off the slot collides.
    assert not problem.is_valid(np.array([1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0]))[0]


@pytest.mark.parametrize(
    "name", ["slot", "keyhole", "labyrinth", "silencer", "analysis", "peg", "peg-slide"]
)
def test_builtin_scenes_round_trip_through_toml(tmp_path, name):
    scene = irrt.load_scene(name)
    out = tmp_path / f"{name}.toml"
    irrt.scene.write_scene(scene, out, user_path_files=(name == "labyrinth"))
    back = read_scene(out)
    assert (back.name, back.space, back.resolution, back.description) == (scene.name, scene.space,
                                                                           scene.resolution, scene.description)  # fmt: skip
    np.testing.assert_array_equal(back.start, scene.start)
    np.testing.assert_array_equal(back.goal, scene.goal)
    assert back.user_paths.keys() == scene.user_paths.keys()
    for key in scene.user_paths:  # floats are written in shortest round-trip form: exact
        np.testing.assert_array_equal(back.user_paths[key], scene.user_paths[key])
    for a, b in (
        (scene.robot_mesh(), back.robot_mesh()),
        (scene.environment_mesh(), back.environment_mesh()),
    ):
        np.testing.assert_array_equal(a[0], b[0])
        np.testing.assert_array_equal(a[1], b[1])
    p, q = scene.problem(), back.problem()
    states = p.sample_uniform(3000, seed=4)
    np.testing.assert_array_equal(p.is_valid(states), q.is_valid(states))


def test_mesh_parts_are_found_relative_to_the_scene_file_and_rewritten_on_save(tmp_path):
    src = docs_example(tmp_path)
    scene = irrt.load_scene(src)
    other = tmp_path / "elsewhere" / "deeper"
    other.mkdir(parents=True)
    irrt.scene.write_scene(scene, other / "copy.toml")
    text = (other / "copy.toml").read_text()
    assert 'file = "../../meshes/clamp.stl"' in text
    back = irrt.load_scene(other / "copy.toml")
    np.testing.assert_array_equal(back.environment_mesh()[0], scene.environment_mesh()[0])


# ---------------------------------------------------------------- bad input
BASE = """\
space = "se2"
start = [-3.0, 0.0, 0.0]
goal = [3.0, 0.0, 0.0]
[bounds]
low = [-5.0, -5.0]
high = [5.0, 5.0]
[[robot]]
type = "box"
size = [1.0, 0.5, 0.5]
[[obstacles]]
type = "box"
min = [-0.5, -5.0, -1.0]
max = [0.5, -1.0, 1.0]
"""


def bad(tmp_path: Path, text: str, capsys) -> str:
    """Run `irrt plan` on a scene file: must exit 2 with one line naming the file; returns that line."""
    f = tmp_path / "bad.toml"
    f.write_text(text)
    code = main(["plan", str(f), "--max-iterations", "10"])
    err = capsys.readouterr().err.strip()
    assert code == 2, err
    assert len(err.splitlines()) == 1 and str(f) in err, err
    return err


def test_the_base_file_is_good(tmp_path, capsys):
    f = tmp_path / "good.toml"
    f.write_text(BASE + "[user_paths]\nu = [[-3.0, 0.0, 0.0], [3.0, 0.0, 0.0]]\n")
    assert main(["plan", str(f), "--max-iterations", "20000", "--seed", "1"]) == 0
    assert irrt.load_scene(f).user_paths["u"].shape == (2, 3)


@pytest.mark.parametrize(
    ("edit", "field", "says"),
    [
        (
            lambda t: t.replace('space = "se2"', 'space = "se2"\ncolour = "red"'),
            "colour",
            "unknown key",
        ),
        (
            lambda t: t + '[[obstacles]]\ntype = "cylinder"\nraduis = 1.0\nlength = 1.0\n',
            "obstacles[1].raduis",
            "unknown key",
        ),
        (
            lambda t: t.replace("low = [-5.0, -5.0]", "low = [-5.0, -5.0]\nmiddle = 0"),
            "bounds.middle",
            "unknown key",
        ),
        (
            lambda t: t.replace("size = [1.0, 0.5, 0.5]", "size = [1.0, 0.0, 0.5]"),
            "robot[0].size",
            "positive",
        ),
        (
            lambda t: t + '[[obstacles]]\ntype = "cylinder"\nradius = -1.0\nlength = 1.0\n',
            "obstacles[1].radius",
            "positive",
        ),
        (
            lambda t: t
            + '[[obstacles]]\ntype = "extrusion"\npolygon = [[0, 0], [3, 3], [3, 0], [0, 1]]\nz = [0, 1]\n',
            "obstacles[1].polygon",
            "not simple",
        ),
        (
            lambda t: t
            + '[[obstacles]]\ntype = "extrusion"\npolygon = [[0, 0], [1, 0], [2, 0]]\nz = [0, 1]\n',
            "obstacles[1].polygon",
            "zero area",
        ),
        (
            lambda t: t + '[[obstacles]]\ntype = "mesh"\nfile = "nowhere.stl"\n',
            "obstacles[1].file",
            "no such mesh",
        ),
        (
            lambda t: t + '[[obstacles]]\ntype = "sphere"\n',
            "obstacles[1].type",
            "must be one of box, cylinder",
        ),
        (
            lambda t: t.replace("start = [-3.0, 0.0, 0.0]", "start = [-7.0, 0.0, 0.0]"),
            "start",
            "outside the bounds",
        ),
        (
            lambda t: t.replace("goal = [3.0, 0.0, 0.0]", "goal = [0.0, -3.0, 0.0]"),
            "goal",
            "in collision",
        ),
        (
            lambda t: t.replace("start = [-3.0, 0.0, 0.0]", "start = [-3.0, 0.0]"),
            "start",
            "3 numbers",
        ),
        (lambda t: t + "[user_paths]\nu = [[-3.0, 0.0, 0.0, 1.0]]\n", "user_paths.u", "3 numbers"),
        (lambda t: t.replace('space = "se2"', 'space = "se4"'), "space", "se2"),
        (
            lambda t: t.replace('[[robot]]\ntype = "box"\nsize = [1.0, 0.5, 0.5]\n', ""),
            "robot",
            "missing",
        ),
        (lambda t: t.replace("high = [5.0, 5.0]", "high = [5.0, nan]"), "bounds.high", "finite"),
    ],
)
def test_bad_scene_files_give_one_line_naming_file_and_key(tmp_path, capsys, edit, field, says):
    err = bad(tmp_path, edit(BASE), capsys)
    assert f": {field}: " in err, err
    assert says in err, err


def test_user_path_file_of_the_wrong_width_names_the_path_and_its_line(tmp_path, capsys):
    (tmp_path / "u.path").write_text("-3 0 0\n0 0 0 0 0 0 1\n")
    err = bad(tmp_path, BASE + '[user_paths]\nu = "u.path"\n', capsys)
    assert ": user_paths.u: " in err and "line 2" in err and "u.path" in err, err


def test_invalid_toml_and_missing_file(tmp_path, capsys):
    err = bad(tmp_path, BASE + "[[obstacles]\n", capsys)
    assert "not valid TOML" in err
    code = main(["plan", str(tmp_path / "missing.toml"), "--max-iterations", "10"])
    err = capsys.readouterr().err
    assert code == 2 and "no such scene file" in err


@pytest.mark.parametrize("ext", ["stl", "obj", "ply", "glb", "dae"])
def test_mesh_parts_in_every_supported_format(tmp_path, ext):
    import trimesh
    from mesh_files import export

    cube = trimesh.creation.box(
        extents=(1.0, 8.0, 1.0)
    )  # a wall across the plane, centred on the origin
    export(cube, tmp_path / f"wall.{ext}")
    text = BASE.replace("[[obstacles]]\ntype = \"box\"\nmin = [-0.5, -5.0, -1.0]\nmax = [0.5, -1.0, 1.0]\n",
                        f"[[obstacles]]\ntype = \"mesh\"\nfile = \"wall.{ext}\"\nposition = [0.0, -5.0, 0.0]\n")  # fmt: skip
    (tmp_path / "s.toml").write_text(text)
    scene = irrt.load_scene(tmp_path / "s.toml")
    v = scene.environment_mesh()[0]
    np.testing.assert_allclose(v.min(axis=0), [-0.5, -9.0, -0.5], atol=1e-6)
    np.testing.assert_allclose(v.max(axis=0), [0.5, -1.0, 0.5], atol=1e-6)
    problem = scene.problem()
    assert (
        not problem.is_valid(np.array([0.0, -3.0, 0.0]))[0]
        and problem.is_valid(np.array([0.0, 3.0, 0.0]))[0]
    )
