"""I-RRT-Connect through the Python API and the CLI: valid paths (checked by FCL), determinism, the
computer's share, saved sessions, and bad input."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

import irrt
from conftest import omplapp_cfg
from fcl_reference import FclChecker

USER_PATH = np.array(
    [[-6.0, -5.0, np.pi / 2], [-3.0, 0.0, 0.0], [3.0, 0.0, 0.0], [6.0, 5.0, np.pi / 2]]
)


def cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "irrt", *args], capture_output=True, text=True, timeout=300
    )


@pytest.mark.parametrize("authority", [0.0, 0.5, 1.0])
def test_a_guided_irrt_connect_finds_valid_paths_deterministically(slot, authority):
    user = irrt.SimulatedUser(USER_PATH, speed=0.002, jitter=0.05)
    config = irrt.IRRTConnect(authority=authority, sigma=0.5)
    a = irrt.plan(slot, config, user=user, seed=3, max_iterations=300_000, tree=True, threads=1)
    b = irrt.plan(slot, config, user=user, seed=3, max_iterations=300_000, threads=1)
    assert a.solved and a.planner == "irrt-connect", a.status
    assert a.iterations == b.iterations and np.array_equal(a.path, b.path)
    assert FclChecker(slot).path_is_valid(slot, a.path)
    np.testing.assert_allclose(a.path[0], slot.start)
    np.testing.assert_allclose(a.path[-1], slot.goal)
    assert set(np.unique(a.tree.sides)) == {0, 1}


def test_with_no_user_it_is_rrt_connect_extending_to_the_obstacle(slot):
    for seed in range(3):
        c = irrt.plan(slot, "irrt-connect", seed=seed, max_iterations=300_000, threads=1)
        r = irrt.plan(slot, "rrtconnect", extend="to-obstacle", seed=seed, max_iterations=300_000)
        assert c.solved and c.iterations == r.iterations and np.array_equal(c.path, r.path)


def test_on_an_ompl_app_problem_every_path_is_valid_for_fcl():
    cfg = omplapp_cfg("3D/Twistycool.cfg")
    problem = irrt.load(str(cfg))
    checker = FclChecker(problem)
    for seed in range(2):
        r = irrt.plan(problem, irrt.IRRTConnect(), seed=seed, max_iterations=400_000)
        assert r.solved, r.status
        assert checker.path_is_valid(problem, r.path)


def test_a_saved_irrt_connect_session_resumes_exactly(tmp_path, slot):
    user = irrt.SimulatedUser(USER_PATH, speed=0.002)
    config = irrt.IRRTConnect(authority=0.25, sigma=0.5)
    whole = irrt.Session(slot, config, user=user, seed=5, max_iterations=3000, threads=1)
    whole.start()
    assert whole.wait(60)
    first = irrt.Session(slot, config, user=user, seed=5, max_iterations=1200, threads=1)
    first.start()
    assert first.wait(60)
    path = tmp_path / "s.irrts"
    first.save(path)
    resumed = irrt.load_session(str(path), slot, max_iterations=1800, threads=1)
    assert resumed.planner.connect and resumed.planner.authority == 0.25
    resumed.start()
    assert resumed.wait(60)
    a, b = whole.result(), resumed.result()
    assert a.planner == b.planner == "irrt-connect"
    assert a.nodes == b.nodes and a.solved == b.solved and np.array_equal(a.path, b.path)
    na, nb = whole.nodes(), resumed.nodes()
    np.testing.assert_array_equal(na.states, nb.states)
    np.testing.assert_array_equal(na.sides, nb.sides)


@pytest.mark.parametrize("threads", [1, 2])
def test_two_threads_find_valid_paths_on_both_trees(slot, threads):
    user = irrt.SimulatedUser(USER_PATH, speed=0.002, jitter=0.05)
    r = irrt.plan(slot, irrt.IRRTConnect(sigma=0.5), user=user, seed=2, max_iterations=300_000,
                  tree=True, threads=threads)  # fmt: skip
    assert r.solved and FclChecker(slot).path_is_valid(slot, r.path)
    assert len(r.tree) == r.nodes and set(np.unique(r.tree.sides)) == {0, 1}
    parents = r.tree.parents
    children = np.nonzero(parents >= 0)[0]
    assert np.all(parents[children] < children)
    assert np.array_equal(r.tree.sides[parents[children]], r.tree.sides[children])


def test_the_cli_plans_with_irrt_connect_and_reports_it(slot):
    p = cli("plan", "slot", "--planner", "irrt-connect", "--authority", "0.3", "--seed", "1",
            "--max-iterations", "300000", "--json")  # fmt: skip
    assert p.returncode == 0, p.stderr
    doc = json.loads(p.stdout)
    assert doc["planner"] == "irrt-connect" and doc["solved"]


@pytest.mark.parametrize(
    "args, needle",
    [
        (["--planner", "irrt-connect", "--authority", "1.5"], "--authority"),
        (["--planner", "irrt", "--authority", "0.5"], "--authority"),
        (["--planner", "irrt-connect", "--threads", "0"], "--threads"),
        (["--planner", "irrt", "--threads", "2"], "--threads"),
    ],
)
def test_bad_authority_is_one_line_and_exit_2(args, needle):
    p = cli("plan", "slot", "--max-iterations", "10", *args)
    assert p.returncode == 2, p.stderr
    assert needle in p.stderr and len(p.stderr.strip().splitlines()) == 1, p.stderr


def test_a_session_of_another_planner_is_not_resumed_as_this_one(tmp_path):
    saved = tmp_path / "irrt.irrts"
    p = cli(
        "plan", "slot", "--planner", "irrt", "--max-iterations", "200", "--save-session", str(saved)
    )
    assert p.returncode == 0, p.stderr
    before = saved.read_bytes()
    p = cli(
        "plan",
        "slot",
        "--planner",
        "irrt-connect",
        "--resume",
        str(saved),
        "--max-iterations",
        "10",
    )
    assert p.returncode == 2 and str(saved) in p.stderr and "--planner" in p.stderr, p.stderr
    assert len(p.stderr.strip().splitlines()) == 1 and saved.read_bytes() == before
    p = cli("plan", "slot", "--resume", str(saved), "--max-iterations", "10", "--json")
    assert p.returncode == 0 and json.loads(p.stdout)["planner"] == "irrt", p.stderr


def test_bench_and_analysis_take_irrt_connect(tmp_path):
    log = tmp_path / "bench.log"
    p = cli("bench", "slot", "--planners", "rrtconnect,irrt-connect:authority=0.5", "--runs", "2",
            "--max-iterations", "200000", "--log", str(log))  # fmt: skip
    assert p.returncode == 0, p.stderr
    text = log.read_text()
    assert "geometric_IRRTConnect[authority=0.5]" in text and "authority = 0.5" in text
    out = tmp_path / "an"
    p = cli("analysis", "--planner", "irrt-connect", "--quick", "--samplers", "mag", "--sigmas", "0.1",
            "--speeds", "0.001", "--runs", "1", "--workers", "1", "--out", str(out), "--no-progress")  # fmt: skip
    assert p.returncode == 0, p.stderr
    assert (out / "results.sqlite").exists()


def test_a_recorded_trace_replays_under_irrt_connect_repeatably():
    from pathlib import Path

    trace = Path(__file__).resolve().parent / "fixtures" / "pre-seams" / "labyrinth-v1.trace"
    args = ("plan", "labyrinth", "--planner", "irrt-connect", "--user-trace", str(trace),
            "--threads", "1", "--max-iterations", "100000", "--seed", "3", "--json")  # fmt: skip
    a, b = cli(*args), cli(*args)
    assert a.returncode == 0 and b.returncode == 0, a.stderr
    ra, rb = json.loads(a.stdout), json.loads(b.stdout)
    assert ra["planner"] == "irrt-connect" and ra["solved"]
    assert (ra["iterations"], ra["nodes"], ra["path_length"]) == (
        rb["iterations"],
        rb["nodes"],
        rb["path_length"],
    )


def test_the_authority_changes_live_and_bad_values_are_refused(slot):
    session = irrt.Session(slot, irrt.IRRTConnect(authority=1.0), seed=2, max_iterations=10**8)
    session.start()
    try:
        session.set_max_rate(5000.0)  # still running when the share changes
        for bad in (-0.1, 1.01, float("nan")):
            with pytest.raises(irrt.errors.InputError, match="authority") as e:
                session.set_authority(bad)
            assert e.value.field == "authority"
        session.set_authority(0.0)
        assert session.planner.authority == 0.0
    finally:
        session.stop()
        session.wait(30)
    one_tree = irrt.Session(slot, irrt.IRRT(), seed=2, max_iterations=100)
    one_tree.start()
    with pytest.raises(irrt.errors.InputError, match="I-RRT-Connect"):
        one_tree.set_authority(0.5)
    one_tree.wait(30)
