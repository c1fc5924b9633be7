"""CAD in, path out: the generated gearbox STEP (and IGES) imported, a part planned out of it.

Every planned path is checked by the independent FCL query (tests/fcl_reference.py) on the
scene's triangles, and the CAD path written back is checked against the planner's states.
"""

from __future__ import annotations

import csv
import math

import numpy as np
import pytest
from fcl_reference import FclChecker
from scipy.spatial.transform import Rotation

import irrt
from irrt.cad import Deflection, read_cad
from irrt.cad.demo import GEARBOX_PARTS, location, write_assembly, write_gearbox
from irrt.cad.goal import parse_goal
from irrt.cad.toscene import scene_from_cad
from irrt.cli import main
from irrt.errors import InputError
from irrt.io.pathfile import read_path
from irrt.scene.tomlfile import read_scene

EMPTY_STEP = """ISO-10303-21;
HEADER;
FILE_DESCRIPTION((''),'2;1');
FILE_NAME('empty','2026-01-01T00:00:00',(''),(''),'','','');
FILE_SCHEMA(('AUTOMOTIVE_DESIGN { 1 0 10303 214 1 1 1 1 }'));
ENDSEC;
DATA;
ENDSEC;
END-ISO-10303-21;
"""


@pytest.fixture(scope="module")
def cad_dir(tmp_path_factory):
    d = tmp_path_factory.mktemp("cad")
    write_gearbox(d / "gearbox.step")
    write_gearbox(d / "gearbox.igs")
    (d / "empty.step").write_text(EMPTY_STEP)
    from OCP.BRepBuilderAPI import BRepBuilderAPI_MakeFace
    from OCP.BRepPrimAPI import BRepPrimAPI_MakeBox
    from OCP.gp import gp_Pln

    sheet = BRepBuilderAPI_MakeFace(gp_Pln(), -5.0, 5.0, -5.0, 5.0).Face()
    block = BRepPrimAPI_MakeBox(10.0, 10.0, 10.0).Shape()
    write_assembly(str(d / "sheet.step"), "sheet_asm", [("block", block), ("sheet", sheet)],
                   [(0, location(0, 0, 0)), (1, location(0, 0, 30))])  # fmt: skip
    return d


@pytest.fixture(scope="module")
def gearbox(cad_dir):
    return read_cad(cad_dir / "gearbox.step")


def test_the_product_tree_has_names_placements_and_metres(gearbox):
    assert (
        gearbox.fmt == "STEP" and gearbox.unit == "millimetre" and gearbox.metres_per_unit == 1e-3
    )
    assert [p.product for p in gearbox.parts] == list(GEARBOX_PARTS)
    assert [n.depth for n in gearbox.tree] == [0, 1, 1, 1] and gearbox.tree[0].kind == "assembly"
    cover = gearbox.find("bearing_cover")
    assert cover.path == "gearbox/bearing_cover:3" and gearbox.find(cover.path) is cover
    np.testing.assert_allclose(cover.placement[:3, 3], [0, 0, 0.05], atol=1e-12)  # 50 mm -> m
    angle = Rotation.from_matrix(cover.placement[:3, :3]).magnitude()
    assert math.isclose(angle, math.radians(30), rel_tol=1e-9)
    housing = gearbox.find("housing")
    np.testing.assert_allclose(housing.vertices.min(axis=0), [-0.04, -0.03, 0.0], atol=1e-9)
    np.testing.assert_allclose(housing.vertices.max(axis=0), [0.04, 0.03, 0.05], atol=1e-9)
    assert all(p.solids == 1 and len(p.triangles) > 50 for p in gearbox.parts)
    lines = gearbox.describe_tree()
    assert len(lines) == 4 and "shaft:2" in lines[2] and "at 0 0 -10 millimetre" in lines[2]


def test_a_finer_deflection_gives_more_triangles_closer_to_the_circle(cad_dir):
    coarse = read_cad(cad_dir / "gearbox.step", Deflection(1.0, 30.0)).find("shaft")
    fine = read_cad(cad_dir / "gearbox.step", Deflection(0.01, 5.0)).find("shaft")
    assert len(fine.triangles) > 2 * len(coarse.triangles)

    def worst_gap(p):  # how far the chords of the shaft's top circle (r = 11 mm, z = 100 mm) cut in
        v = p.vertices[np.abs(p.vertices[:, 2] - 0.1) < 1e-9]
        v = v[np.abs(np.hypot(v[:, 0], v[:, 1]) - 0.011) < 1e-9]
        angles = np.sort(np.unique(np.round(np.arctan2(v[:, 1], v[:, 0]), 12)))
        step = np.diff(np.append(angles, angles[0] + 2 * np.pi)).max()
        return 0.011 * (1 - np.cos(step / 2))

    assert worst_gap(fine) < worst_gap(coarse)
    assert worst_gap(fine) <= 0.01e-3 + 1e-12  # the linear deflection bounds it


def test_unknown_part_lists_the_closest_names(gearbox):
    with pytest.raises(InputError, match=r"--part: no part 'shat'; closest: shaft"):
        gearbox.find("shat")


@pytest.mark.parametrize(("part", "goal", "lifted"), [("bearing_cover", "out:+z", True),
                                                      ("shaft", "out:-z:20", False)])  # fmt: skip
def test_plan_a_part_out_of_the_assembly_validated_by_fcl(gearbox, part, goal, lifted):
    made = scene_from_cad(gearbox, [part], parse_goal(goal))
    assert (made.lifted > 0) == lifted  # the cover rests on the housing: the leave-contact rule
    problem = made.scene.problem()
    fcl = FclChecker(problem)
    assert fcl.collides(made.assembly_state) == lifted
    for seed in (1, 2):
        r = irrt.plan(problem, planner="rrt", seed=seed, max_iterations=20_000)
        assert r.solved, (part, seed)
        assert fcl.path_is_valid(problem, r.path)
        assert problem.validate_path(r.path).valid
    robot_low = problem.robot_mesh[0].min(axis=0) + r.path[-1][:3]
    robot_high = problem.robot_mesh[0].max(axis=0) + r.path[-1][:3]
    env = problem.env_mesh[0]
    if part == "bearing_cover":  # out of the whole bounding box, above it
        assert robot_low[2] > env[:, 2].max()
    else:
        assert robot_high[2] < min(env[:, 2].min(), made.scene.start[2]) + 1e-9


def test_cli_from_cad_plan_and_cad_path_out(cad_dir, tmp_path, capsys):
    scene = tmp_path / "cover.toml"
    args = ["scene", "from-cad", str(cad_dir / "gearbox.step"), "--part", "bearing_cover"]
    assert main([*args, "--out", str(scene), "--deflection", "0.2,15"]) == 0
    out = capsys.readouterr().out
    assert "unit millimetre (lengths x 0.001 -> metres)" in out and "leave-contact" in out
    assert "deflection 0.2 millimetre, 15 deg" in out and "triangles in" in out
    loaded = read_scene(scene)
    assert loaded.cad is not None and loaded.cad.parts == ("gearbox/bearing_cover:3",)
    csv_out, path_out, plain = (
        tmp_path / "cover.csv",
        tmp_path / "cover_cad.path",
        tmp_path / "p.path",
    )
    for f in (csv_out, path_out):
        plan = ["plan", str(scene), "--planner", "rrt", "--seed", "3", "--max-iterations", "20000"]
        assert main([*plan, "--cad-path-out", str(f), "--path-out", str(plain)]) == 0
    states = read_path(plain, "se3")
    rows = list(csv.reader(x for x in csv_out.read_text().splitlines() if not x.startswith("#")))
    assert rows[0] == ["dx_millimetre", "dy_millimetre", "dz_millimetre", "qx", "qy", "qz", "qw"]
    cad = np.array(rows[1:], dtype=float)
    np.testing.assert_allclose(cad, np.loadtxt(path_out), rtol=0, atol=0)
    np.testing.assert_allclose(cad[0], [0, 0, 0, 0, 0, 0, 1])  # the assembly pose
    assert len(cad) == len(states) + 1  # then the leave-contact move to the scene's start
    # the displacement moves the cover's assembly triangles onto the planner's posed robot
    cover = read_cad(cad_dir / "gearbox.step", Deflection(0.2, 15)).find("bearing_cover")
    problem = loaded.problem()
    for row, state in zip(cad[1:], states):
        r = Rotation.from_quat(row[3:])
        moved = r.apply(cover.vertices) + row[:3] * 1e-3
        posed = Rotation.from_quat(state[3:]).apply(problem.robot_mesh[0]) + state[:3]
        np.testing.assert_allclose(moved, posed, atol=1e-9)
    assert main(["scene", "export", str(scene), str(tmp_path / "ompl")]) == 0  # OMPL.app takes it
    assert (tmp_path / "ompl" / "bearing_cover_out.cfg").exists()


def test_cli_list_prints_the_tree(cad_dir, capsys):
    assert main(["scene", "from-cad", str(cad_dir / "gearbox.step"), "--list"]) == 0
    out = capsys.readouterr().out
    assert (
        "gearbox  (assembly 'gearbox')" in out and "  bearing_cover:3  (part 'bearing_cover'" in out
    )


def test_iges_is_read_with_its_unit_and_a_part_planned_out(cad_dir):
    asm = read_cad(cad_dir / "gearbox.igs")
    assert asm.fmt == "IGES" and asm.unit == "millimetre" and len(asm.parts) == 3
    # IGES has no names: the cover is the instance whose triangles reach z = 56 mm
    cover = next(p.path for p in asm.parts if abs(p.vertices[:, 2].max() - 0.056) < 1e-9)
    made = scene_from_cad(asm, [cover], parse_goal("out:+z"))
    problem = made.scene.problem()
    r = irrt.plan(problem, planner="rrt", seed=1, max_iterations=20_000)
    assert r.solved and FclChecker(problem).path_is_valid(problem, r.path)


BAD = [
    ("not-step.step", [], "not a STEP file"),
    ("truncated.step", [], "not a readable STEP file"),
    ("gearbox.step", ["--part", "shat"], "--part: no part 'shat'; closest: shaft"),
    ("sheet.step", ["--part", "sheet"], "--part: part 'sheet_asm/sheet:2' has no solid"),
    ("empty.step", [], "empty assembly"),
    ("gearbox.step", ["--deflection", "0"], "--deflection: the linear deflection must be a positive"),
    ("gearbox.step", ["--deflection=-1,5"], "--deflection: the linear deflection must be a positive"),
    ("gearbox.step", ["--deflection", "0.1,0"], "--deflection: the angular deflection"),
    ("gearbox.step", ["--goal", "0,0,0"], "--goal: the goal is in collision"),
    ("gearbox.step", ["--goal", "out:+w"], "--goal: expected out:+x"),
    ("gearbox.step", ["--part", "housing", "--leave-contact", "0.5"], "start: gearbox/housing:1 collide(s) with"),
    ("missing.step", [], "no such CAD file"),
]  # fmt: skip


@pytest.mark.parametrize(("name", "extra", "message"), BAD)
def test_bad_input_is_one_line_naming_the_file_exit_2_nothing_written(cad_dir, tmp_path, capsys, name, extra, message):  # fmt: skip
    (tmp_path / "not-step.step").write_bytes(b"solid cube\nendsolid\n")
    (tmp_path / "truncated.step").write_bytes((cad_dir / "gearbox.step").read_bytes()[:4000])
    src = (
        tmp_path / name if (tmp_path / name).exists() or name == "missing.step" else cad_dir / name
    )
    out = tmp_path / "out.toml"
    part = [] if "--part" in extra else ["--part", "bearing_cover"]
    assert main(["scene", "from-cad", str(src), *part, *extra, "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and str(src) in err and message in err, err
    assert not out.exists()
