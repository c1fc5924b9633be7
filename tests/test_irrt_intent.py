"""I-RRT carries the user's intent (issue: "A guiding person must pay off"):
rotations measured as robot displacement, the `path` sampler on the
predefined path, the adaptive mode's feedback and trace lines, and the bad
inputs of the new options."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

import irrt
from fcl_reference import FclChecker
from irrt.trace import TraceWriter, read_trace

USER_PATH = np.array(
    [[-6.0, -5.0, np.pi / 2], [-3.0, 0.0, 0.0], [3.0, 0.0, 0.0], [6.0, 5.0, np.pi / 2]]
)


def run(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "irrt", *args], capture_output=True, text=True, timeout=300
    )


def test_the_robot_radius_is_its_farthest_vertex_about_its_z_axis(slot):
    r = slot.robot_radius
    assert r is not None and r > 0
    # A quarter turn moves the farthest point by about r · π/2 (the chord is r √2).
    q0, q1 = np.array([0.0, 0.0, 0.0]), np.array([0.0, 0.0, np.pi / 2])
    assert slot.native.distance(q0, q1) > 0  # the space's own distance is unchanged
    sigma, _, _ = irrt.IRRT().native(0).resolved(slot.native)
    assert sigma == pytest.approx(min(0.02 * slot.maximum_extent, 0.05 * r))


def test_path_sampling_uses_the_predefined_path_and_needs_one(slot):
    user = irrt.SimulatedUser(USER_PATH, speed=0.01, jitter=0.05)
    r = irrt.plan(
        slot, irrt.IRRT(sampler="path", sigma=0.5), user=user, seed=2, max_iterations=100_000
    )
    assert r.solved and FclChecker(slot).path_is_valid(slot, r.path)
    with pytest.raises(irrt.InputError, match="predefined"):
        irrt.plan(slot, irrt.IRRT(sampler="path"), seed=1, max_iterations=10)
    live = irrt.plan(
        slot, irrt.IRRT(sampler="path-live", sigma=0.5), user=user, seed=2, max_iterations=100_000
    )
    assert live.solved and FclChecker(slot).path_is_valid(slot, live.path)


@pytest.mark.parametrize(
    "kwargs",
    [
        dict(k=0),
        dict(k=65),
        dict(sigma_rotation=-1.0),
        dict(collision_cost=-1.0),
        dict(alpha=1.5),
        dict(sigma=float("nan")),
        dict(fu_unit=0.0),
    ],
)
def test_bad_parameters_are_input_errors(slot, kwargs):
    with pytest.raises(irrt.InputError):
        irrt.plan(slot, irrt.IRRT(**kwargs), seed=1, max_iterations=10)


@pytest.mark.parametrize(
    "args, option",
    [
        (["--k", "65"], "--k"),
        (["--k", "0"], "--k"),
        (["--sigma-rotation", "-1"], "--sigma-rotation"),
        (["--collision-cost", "-2"], "--collision-cost"),
        (["--sampler", "path"], "--sampler"),
        (["--alpha", "2"], "--alpha"),
    ],
)
def test_bad_options_name_the_option_and_exit_2(args, option):
    p = run("plan", "slot", "--planner", "irrt", "--max-iterations", "10", *args)
    assert p.returncode == 2, p.stderr
    assert option in p.stderr and len(p.stderr.strip().splitlines()) == 1, p.stderr


def test_new_options_run_from_the_cli():
    p = run(
        "plan",
        "labyrinth",
        "--planner",
        "irrt",
        "--max-iterations",
        "30000",
        "--seed",
        "3",
        "--k",
        "4",
        "--adaptive",
        "--sigma-rotation",
        "0.05",
        "--user-path",
        "success",
        "--user-speed",
        "0.05",
        "--user-jitter",
        "0.02",
        "--json",
    )
    assert p.returncode == 0, p.stderr
    assert json.loads(p.stdout)["solved"]


def _adapted(slot, jitter: float, speed: float = 0.002) -> dict:
    user = irrt.SimulatedUser(USER_PATH, speed=speed, jitter=jitter)
    s = irrt.Session(
        slot, irrt.IRRT(sigma=0.1, adaptive=True), user=user, seed=5, max_iterations=3000
    )
    s.start()
    assert s.wait(60.0)
    fb = s.feedback()
    s.stop()
    return fb["adapted"]


def test_the_adaptive_mode_measures_the_user_and_sets_its_parameters_by_its_rules(slot):
    precise, shaky = _adapted(slot, 0.0), _adapted(slot, 0.2)
    assert precise["user_wobble"] < 1e-9 and precise["precision"] == pytest.approx(1.0)
    assert precise["user_speed"] == pytest.approx(0.002, rel=0.05)
    assert shaky["user_wobble"] > 0.1 and shaky["precision"] < 0.5
    assert (
        shaky["uniform_period_max"] < precise["uniform_period_max"]
    )  # an imprecise user: more exploration
    assert shaky["alpha"] <= precise["alpha"]  # ... and never more authority
    for a in (precise, shaky):
        assert 0.7 * 0.1 - 1e-12 <= a["sigma"] <= 1.3 * 0.1 + 1e-12
        # adaptive.rs: σ = σ₀ (0.7 + 0.6 c), c = clamp(1 − lead / 4σ₀, 0, 1)
        c = min(max(1.0 - a["user_lead"] / 0.4, 0.0), 1.0)
        assert a["sigma"] == pytest.approx(0.1 * (0.7 + 0.6 * c))


def test_a_fixed_run_reports_its_fixed_parameters(slot):
    s = irrt.Session(
        slot,
        irrt.IRRT(sigma=0.1, alpha=0.3),
        user=irrt.SimulatedUser(USER_PATH, speed=0.01, jitter=0.2),
        seed=5,
        max_iterations=500,
    )
    s.start()
    assert s.wait(60.0)
    a = s.feedback()["adapted"]
    s.stop()
    assert (a["sigma"], a["alpha"], a["uniform_period_max"]) == (
        pytest.approx(0.1),
        pytest.approx(0.3),
        20,
    )


def test_the_trace_keeps_the_adaptive_values_and_still_replays(tmp_path, slot):
    path = tmp_path / "run.trace"
    w = TraceWriter(path, {"space": "se2", "problem": "slot"})
    values = {"sigma": 0.1, "alpha": 0.5, "uniform_period_max": 20, "precision": 1.0}
    for i in range(5):
        t = 0.5 * i
        w.append(t, 10 * i, USER_PATH[0] + [0.1 * i, 0.0, 0.0], np.zeros(3))
        w.adapted(t, 10 * i, {**values, "sigma": 0.1 if i < 3 else 0.2})
    w.close()
    tr = read_trace(path, slot)
    assert len(tr) == 5
    # Once a second at most, and only on a change: t = 0 and the change at t = 1.5.
    assert [a["t"] for a in tr.adapted] == [0.0, 1.5]
    assert tr.adapted[1]["sigma"] == 0.2 and tr.adapted[1]["iteration"] == 30


def test_a_rate_cap_is_set_live_and_bad_rates_are_input_errors(slot):
    s = irrt.Session(slot, irrt.IRRT(), seed=1, max_iterations=50_000_000).start()
    try:
        for bad in (0.0, -5.0, float("nan"), float("inf")):
            with pytest.raises(irrt.InputError, match="iterations per second"):
                s.set_max_rate(bad)
        s.set_max_rate(200.0)
        s.wait(0.05)
        s.set_max_rate(None)
    finally:
        s.stop()


def test_interact_rejects_a_bad_planner_rate():
    p = run("interact", "labyrinth", "--planner-rate", "-3")
    assert p.returncode == 2 and "--planner-rate" in p.stderr
