"""OMPL.app ``.cfg`` problems: parsing, interpretation, errors naming the field, and the shared problems."""

from __future__ import annotations

import math

import numpy as np
import pytest
import trimesh

from conftest import omplapp_cfg
from irrt.errors import InputError, MeshError
from irrt.io.cfg import load_cfg_geometry, read_cfg
from irrt.io.mesh import assimp_vertex_mean, load_mesh

F32 = np.float32

SE2 = {
    "robot": "robot.stl", "world": "world.stl",
    "start.x": "1", "start.y": "-2", "start.theta": "0.5",
    "goal.x": "8", "goal.y": "7.25", "goal.theta": "-3",
    "volume.min.x": "-10", "volume.min.y": "-10", "volume.max.x": "10", "volume.max.y": "10",
}  # fmt: skip
SE3 = {
    "robot": "robot.stl", "world": "world.stl",
    "start.x": "1", "start.y": "2", "start.z": "3",
    "start.theta": "0", "start.axis.x": "1", "start.axis.y": "0", "start.axis.z": "0",
    "goal.x": "4", "goal.y": "5", "goal.z": "6",
    "goal.theta": "1.5707963267948966", "goal.axis.x": "0", "goal.axis.y": "0", "goal.axis.z": "2",
    "volume.min.x": "-10", "volume.min.y": "-10", "volume.min.z": "-10",
    "volume.max.x": "10", "volume.max.y": "10", "volume.max.z": "10",
}  # fmt: skip


@pytest.fixture()
def folder(tmp_path):
    robot = trimesh.creation.box((1.0, 0.5, 0.25))
    robot.apply_translation((0.3, 0.2, 0.1))
    world = trimesh.creation.box((4.0, 3.0, 2.0))
    world.apply_translation((20.0, 5.0, -1.0))
    robot.export(tmp_path / "robot.stl")
    world.export(tmp_path / "world.stl")
    return tmp_path


def cfg(
    folder,
    keys: dict,
    *,
    drop=(),
    planner: str = "",
    head: str = "[problem]\n",
    name: str = "p.cfg",
):
    body = head + "".join(f"{k} = {v}\n" for k, v in keys.items() if k not in drop) + planner
    path = folder / name
    path.write_text(body)
    return path


def test_se2_problem(folder):
    p = read_cfg(cfg(folder, SE2, planner="[planner]\nrrt=\nrrt.range=10\n"))
    assert p.space == "se2" and p.name == "p" and p.path == str(folder / "p.cfg")
    assert p.robot_mesh_path == str(folder / "robot.stl") and p.world_mesh_path == str(
        folder / "world.stl"
    )
    assert p.start.tolist() == [1.0, -2.0, 0.5] and p.goal.tolist() == [8.0, 7.25, -3.0]
    assert p.bounds_low.tolist() == [-10, -10] and p.bounds_high.tolist() == [10, 10]
    assert p.threshold == 1e-6 and p.planner_options == {"rrt": {"range": "10"}} and p.extra == {}
    assert not p.start.flags.writeable


def test_se3_problem_and_axis_angle_quaternions(folder):
    p = read_cfg(
        cfg(folder, SE3 | {"name": "my problem", "threshold": "0.01", "sampler": "obstacle_based"})
    )
    assert p.space == "se3" and p.name == "my problem" and p.threshold == 0.01
    assert p.start.tolist() == [1, 2, 3, 0, 0, 0, 1]
    half = math.pi / 4  # axis (0, 0, 2) is normalised as OMPL's setAxisAngle does
    np.testing.assert_allclose(
        p.goal, [4, 5, 6, 0, 0, math.sin(half), math.cos(half)], rtol=0, atol=1e-15
    )
    assert p.extra == {"sampler": "obstacle_based"}
    zero_axis = read_cfg(cfg(folder, SE3 | {"goal.axis.z": "0"}))
    assert zero_axis.goal[3:].tolist() == [0, 0, 0, 1]  # OMPL: identity for a (near) zero axis


def test_any_z_or_axis_key_makes_it_se3(folder):
    for key, value in [
        ("start.z", "0"),
        ("goal.z", "0"),
        ("start.axis.x", "1"),
        ("goal.axis.x", "1"),
    ]:
        with pytest.raises(InputError) as err:
            read_cfg(cfg(folder, SE2 | {key: value}))
        assert err.value.field.startswith("problem.")  # now SE(3): the other SE(3) keys are missing


def test_bounds_grow_to_contain_start_and_goal_but_never_shrink(folder):
    p = read_cfg(cfg(folder, SE2 | {"start.x": "-30", "goal.y": "12.5"}))
    assert p.bounds_low.tolist() == [-30, -10] and p.bounds_high.tolist() == [10, 12.5]
    p = read_cfg(cfg(folder, SE3 | {"goal.z": "-11"}))
    assert p.bounds_low.tolist() == [-10, -10, -11] and p.bounds_high.tolist() == [10, 10, 10]


def test_without_a_full_volume_bounds_are_the_environment_box(folder):
    # OMPL.app's fallback: the box of the environment's assimp vertices (float32 values), then grown
    p = read_cfg(cfg(folder, SE3, drop=("volume.max.z",)))
    env = load_mesh(folder / "world.stl").assimp_vertices
    assert p.bounds_low.tolist() == [1.0, 2.0, env[:, 2].min()]  # start (1, 2, 3) grows x and y
    assert p.bounds_high.tolist() == [22, 6.5, 6.0]  # goal z = 6 grows z
    p2 = read_cfg(cfg(folder, SE2, drop=("volume.min.y",)))
    assert p2.bounds_low.tolist() == [1.0, -2.0] and p2.bounds_high.tolist() == [22.0, 7.25]


def test_planner_options_take_the_first_instance_only(folder):
    planner = (
        "[planner]\nrrt.range=10\nrrt=\nrrtstar=\nrrtstar.name=RRT*\nrrtstar.range = 3 # first\n"
        "rrtstar=\nrrtstar.name=RRT*prune\nrrtstar.range=4\nrrtstar.tree_pruning=1\n"
        "spars2=\nspars2.stretch_factor=1.2\nspars=\n"
    )
    p = read_cfg(cfg(folder, SE2, planner=planner))
    assert p.planner_options == {
        "rrt": {"range": "10"}, "rrtstar": {"range": "3"}, "spars2": {"stretch_factor": "1.2"}, "spars": {},
    }  # fmt: skip


def test_readconfig_syntax(folder):
    text = (
        "# header comment\nignored = 1\n[benchmark]\nrun_count=3\n[ problem ]\n"
        "robot=robot.stl # trailing comment\n\t world =\tworld.stl  \nnot a key line\n"
        "start.x=5\nstart.x=1\n"
        + "".join(f"{k}={v}\n" for k, v in SE2.items() if k not in ("start.x", "robot", "world"))
    )
    path = folder / "syntax.cfg"
    path.write_text(text)
    p = read_cfg(path)
    assert p.start[0] == 1.0 and p.world_mesh_path == str(
        folder / "world.stl"
    )  # the last value wins
    assert p.extra == {} and p.planner_options == {}


@pytest.mark.parametrize(
    "change, drop, field",
    [
        ({}, ("start.x",), "problem.start.x"),
        ({}, ("goal.theta",), "problem.goal.theta"),
        ({"goal.y": "abc"}, (), "problem.goal.y"),
        ({"goal.y": "10abc"}, (), "problem.goal.y"),
        ({"start.theta": "nan"}, (), "problem.start.theta"),
        ({"start.y": "inf"}, (), "problem.start.y"),
        ({"start.y": "1e999"}, (), "problem.start.y"),
        ({}, ("robot",), "problem.robot"),
        ({"world": ""}, (), "problem.world"),
        ({"volume.min.x": "10"}, (), "problem.volume.min.x"),
        ({"volume.max.y": "-11"}, (), "problem.volume.min.y"),
        ({"volume.max.x": "x"}, (), "problem.volume.max.x"),
        ({"threshold": "-1"}, (), "problem.threshold"),
    ],
)
def test_bad_values_name_the_field(folder, change, drop, field):
    path = cfg(folder, SE2 | change, drop=drop)
    with pytest.raises(InputError) as err:
        read_cfg(path)
    assert err.value.field == field and err.value.file == str(path)
    assert field in str(err.value) and str(path) in str(err.value)


def test_missing_file_and_missing_problem_section(folder):
    with pytest.raises(InputError, match="no such problem file") as err:
        read_cfg(folder / "nope.cfg")
    assert err.value.file == str(folder / "nope.cfg")
    with pytest.raises(InputError) as err:
        read_cfg(cfg(folder, SE2, head="[benchmark]\n"))
    assert err.value.field == "problem"


def test_missing_mesh_raises_mesh_error_naming_the_mesh(folder):
    p = read_cfg(cfg(folder, SE2 | {"robot": "missing.stl"}))
    with pytest.raises(MeshError) as err:
        load_cfg_geometry(p)
    assert err.value.file == str(folder / "missing.stl")


@pytest.mark.parametrize("keys", [SE2, SE3])
def test_geometry_is_the_robot_shifted_by_its_assimp_centre_in_float32(folder, keys):
    p = read_cfg(cfg(folder, keys))
    g = load_cfg_geometry(p)
    robot, env = load_mesh(p.robot_mesh_path), load_mesh(p.world_mesh_path)
    centre = assimp_vertex_mean(robot)
    if p.space == "se2":
        centre[2] = 0
    assert g.centre.dtype == F32 and np.array_equal(g.centre, centre)
    assert g.robot_vertices.dtype == np.float64
    assert np.array_equal(
        g.robot_vertices, (robot.vertices.astype(F32) - centre).astype(np.float64)
    )
    assert np.array_equal(g.robot_triangles, robot.triangles) and np.array_equal(
        g.env_triangles, env.triangles
    )
    assert np.array_equal(g.env_vertices, env.vertices)
    rv, rt, ev, et, c = g  # a plain tuple too
    assert rv is g.robot_vertices and c is g.centre
    np.testing.assert_allclose(
        g.robot_vertices.mean(axis=0)[:2], 0, atol=1e-6
    )  # the box is centred


# ------------------------------------------------------------------ the shared OMPL.app problems
# The peer tool's "extent" (OMPL's maximum extent of the space: translation diagonal + pi/2 rotation term).
TOOL_EXTENTS = {
    "2D/Barriers.cfg": 796.041, "2D/BugTrap_planar.cfg": 157.149, "2D/Maze_planar.cfg": 157.134,
    "2D/RandomPolygons_planar.cfg": 157.134, "2D/UniqueSolutionMaze.cfg": 142.960, "3D/Abstract.cfg": 820.775,
    "3D/Apartment.cfg": 517.059, "3D/Easy.cfg": 710.575, "3D/Home.cfg": 1014.441, "3D/Twistycool.cfg": 597.749,
    "3D/alpha-1.5.cfg": 665.367, "3D/bugtrap.cfg": 89.445, "3D/cubicles.cfg": 1149.425,
}  # fmt: skip
TOOL_TRIANGLES = {  # robot and environment triangles the tool hands to FCL
    "2D/Barriers.cfg": (100, 632), "2D/BugTrap_planar.cfg": (28, 264), "2D/Maze_planar.cfg": (40, 1892),
    "2D/RandomPolygons_planar.cfg": (40, 1644), "2D/UniqueSolutionMaze.cfg": (416, 1100),
    "3D/Abstract.cfg": (48, 1400), "3D/Apartment.cfg": (3364, 37114), "3D/Easy.cfg": (56, 176),
    "3D/Home.cfg": (120, 696), "3D/Twistycool.cfg": (56, 176), "3D/alpha-1.5.cfg": (2016, 2016),
    "3D/bugtrap.cfg": (264, 5212), "3D/cubicles.cfg": (40, 626),
}  # fmt: skip


@pytest.mark.parametrize("rel", sorted(TOOL_EXTENTS))
def test_every_shared_problem_parses_like_the_peer_tool(rel):
    path = omplapp_cfg(rel)  # skips when the shared folder is absent
    p = read_cfg(path)
    assert p.space == ("se2" if rel.startswith("2D") else "se3")
    k = 2 if p.space == "se2" else 3
    assert p.start.shape == p.goal.shape == (3 if k == 2 else 7,)
    assert (p.bounds_low <= p.start[:k]).all() and (p.start[:k] <= p.bounds_high).all()
    assert (p.bounds_low <= p.goal[:k]).all() and (p.goal[:k] <= p.bounds_high).all()
    if k == 3:
        assert np.allclose(np.linalg.norm(p.start[3:]), 1) and np.allclose(
            np.linalg.norm(p.goal[3:]), 1
        )
    extent = float(np.linalg.norm(p.bounds_high - p.bounds_low)) + math.pi / 2
    assert round(extent, 3) == pytest.approx(TOOL_EXTENTS[rel], abs=1.5e-3)
    g = load_cfg_geometry(p)
    assert (len(g.robot_triangles), len(g.env_triangles)) == TOOL_TRIANGLES[rel]
    if rel == "3D/alpha-1.5.cfg":
        assert p.planner_options["rrt"] == {"range": "10"} and p.extra == {
            "sampler": "obstacle_based"
        }
