"""The CLI: plan/validate round trip, JSON fields, and one clear line with exit 2 for bad input."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import trimesh

from fcl_reference import FclChecker
from mesh_files import write_cfg


def run(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "irrt", *args], capture_output=True, text=True, timeout=300
    )


def test_plan_json_and_path_file_round_trip(tmp_path, slot):
    out = tmp_path / "slot.path"
    p = run(
        "plan",
        "slot",
        "--planner",
        "rrtconnect",
        "--seed",
        "2",
        "--max-iterations",
        "200000",
        "--json",
        "--path-out",
        str(out),
    )
    assert p.returncode == 0, p.stderr
    doc = json.loads(p.stdout)
    for key in (
        "solved",
        "status",
        "time_s",
        "iterations",
        "nodes",
        "checks",
        "path_length",
        "space",
        "path",
    ):
        assert key in doc
    assert doc["solved"] and doc["space"] == "se2"
    rows = np.loadtxt(out)
    np.testing.assert_allclose(rows, np.array(doc["path"]), rtol=0, atol=0)
    assert FclChecker(slot).path_is_valid(slot, rows)
    v = run("validate", "slot", str(out), "--json")
    assert v.returncode == 0, v.stdout + v.stderr
    assert json.loads(v.stdout)["valid"]


def test_validate_reports_first_bad_index(tmp_path):
    path = tmp_path / "bad.path"
    path.write_text("-6 -5 1.5707963\n0 5 0\n6 5 1.5707963\n")  # state 1 lies in the wall
    v = run("validate", "slot", str(path))
    assert v.returncode == 1
    assert "state 1" in v.stdout


def test_help_on_every_command():
    for args in ([], ["plan"], ["validate"], ["scene"], ["scene", "list"]):
        p = run(*args, "--help")
        assert p.returncode == 0 and "usage" in p.stdout.lower()


def _write_cfg(tmp_path: Path, **overrides: str) -> Path:
    """A small SE(2) OMPL.app-style problem with generated meshes."""
    robot = trimesh.creation.box((1.0, 0.5, 0.5))
    world = trimesh.creation.box((1.0, 1.0, 1.0))
    world.apply_translation((0.0, 5.0, 0.0))
    keys: dict[str, object] = {
        "robot": "robot.stl",
        "world": "world.stl",
        "start.x": "0",
        "start.y": "0",
        "start.theta": "0",
        "goal.x": "8",
        "goal.y": "8",
        "goal.theta": "0",
        "volume.min.x": "-10",
        "volume.min.y": "-10",
        "volume.max.x": "10",
        "volume.max.y": "10",
    }
    keys.update(overrides)
    return write_cfg(tmp_path, {"robot.stl": robot, "world.stl": world}, keys)


def test_generated_cfg_plans(tmp_path):
    p = run("plan", str(_write_cfg(tmp_path)), "--max-iterations", "100000", "--json")
    assert p.returncode == 0, p.stderr
    assert json.loads(p.stdout)["solved"]


@pytest.mark.parametrize(
    "overrides, extra_args, expect",
    [
        ({"robot": "missing.stl"}, [], "missing.stl"),
        ({"goal.x": None}, [], "goal.x"),
        ({"start.y": "abc"}, [], "start.y"),
        ({"start.x": "nan"}, [], "start.x"),
        ({"goal.x": "0", "goal.y": "5"}, [], "goal"),
        ({"start.y": "5"}, [], "start"),
        ({}, ["--planner", "prm"], "prm"),
        ({}, ["--range", "nan"], "range"),
        ({}, ["--time-limit", "-1"], "time-limit"),
    ],
)
def test_bad_input_one_line_exit_2(tmp_path, overrides, extra_args, expect):
    cfg = _write_cfg(tmp_path, **overrides)
    p = run("plan", str(cfg), "--max-iterations", "100", *extra_args)
    assert p.returncode == 2, (p.stdout, p.stderr)
    lines = [ln for ln in p.stderr.splitlines() if ln.strip()]
    assert "Traceback" not in p.stderr
    assert expect in p.stderr, p.stderr
    assert len(lines) == 1, p.stderr


def test_missing_problem_file_exit_2():
    p = run("plan", "/nonexistent/problem.cfg", "--max-iterations", "10")
    assert p.returncode == 2 and "problem.cfg" in p.stderr and "Traceback" not in p.stderr


def test_scene_list_names_the_builtins():
    p = run("scene", "list")
    assert p.returncode == 0
    from irrt import scenes

    for name in scenes.names():
        assert name in p.stdout


def test_plan_irrt_with_a_user_path_file(tmp_path, slot):
    user = tmp_path / "user.path"
    user.write_text("-6 -5 1.5707963\n-3 0 0\n3 0 0\n6 5 1.5707963\n")
    out = tmp_path / "irrt.path"
    p = run(
        "plan",
        "slot",
        "--planner",
        "irrt",
        "--sampler",
        "mag",
        "--sigma",
        "0.5",
        "--user-path",
        str(user),
        "--user-speed",
        "0.005",
        "--user-jitter",
        "0.05",
        "--seed",
        "1",
        "--max-iterations",
        "200000",
        "--json",
        "--path-out",
        str(out),
    )
    assert p.returncode == 0, p.stderr
    doc = json.loads(p.stdout)
    assert doc["solved"] and doc["planner"] == "irrt"
    assert sum(doc["extensions"].values()) == doc["iterations"]
    assert FclChecker(slot).path_is_valid(slot, np.loadtxt(out))


def test_plan_irrt_with_a_leashed_user_is_led_through(tmp_path, slot):
    user = tmp_path / "user.path"
    user.write_text("-6 -5 1.5707963\n-3 0 0\n3 0 0\n6 5 1.5707963\n")
    out = tmp_path / "irrt.path"
    p = run(
        "plan",
        "slot",
        "--planner",
        "irrt",
        "--sampler",
        "mag",
        "--sigma",
        "0.5",
        "--user-path",
        str(user),
        "--user-speed",
        "0.05",
        "--user-jitter",
        "0.05",
        "--user-leash",
        "0.5",
        "--seed",
        "1",
        "--max-iterations",
        "50000",
        "--json",
        "--path-out",
        str(out),
    )
    assert p.returncode == 0, p.stderr
    assert json.loads(p.stdout)["solved"]
    assert FclChecker(slot).path_is_valid(slot, np.loadtxt(out))


@pytest.mark.parametrize(
    "args, expect",
    [
        (["--user-path", "nowhere.path", "--user-speed", "0.1"], "nowhere.path"),
        (["--sampler", "magic"], "magic"),
        (["--alpha", "2"], "alpha"),
        (["--user-speed", "0.1"], "--user-path"),
        (["--user-leash", "0.5"], "--user-leash needs --user-path"),
        (["--user-path", "user", "--user-speed", "0.1", "--user-leash", "0"], "--user-leash"),
    ],
)
def test_plan_irrt_bad_input_exit_2(args, expect):
    p = run("plan", "slot", "--planner", "irrt", "--max-iterations", "10", *args)
    assert p.returncode == 2 and expect in p.stderr and "Traceback" not in p.stderr, p.stderr


def test_interact_points_a_user_leash_at_the_autopilot():
    p = run("interact", "labyrinth", "--user-leash", "1.0")
    assert (
        p.returncode == 2 and "--autopilot-leash" in p.stderr and "Traceback" not in p.stderr
    ), p.stderr


def test_plan_and_bench_take_the_dynamic_domain_rrt(tmp_path, slot):
    """`--planner ddrrt` plans a path FCL accepts; `irrt bench` logs it with its domain settings."""
    out = tmp_path / "dd.path"
    p = run("plan", "slot", "--planner", "ddrrt", "--extend", "ompl", "--seed", "3",
            "--max-iterations", "200000", "--json", "--path-out", str(out))  # fmt: skip
    assert p.returncode == 0, p.stderr
    doc = json.loads(p.stdout)
    assert doc["planner"] == "ddrrt" and doc["solved"]
    assert FclChecker(slot).path_is_valid(slot, np.loadtxt(out))
    log = tmp_path / "bench.log"
    p = run("bench", "slot", "--planners", "rrt,ddrrt:extend=ompl", "--runs", "2",
            "--max-iterations", "200000", "--log", str(log))  # fmt: skip
    assert p.returncode == 0, p.stderr
    text = log.read_text()
    assert "geometric_DDRRT[extend=ompl]" in text
    assert "domain_alpha = 0.1" in text and "extend = ompl" in text
