"""The device interface: metric tangent arithmetic, Fu from velocity, and UserLink into a live Session."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import irrt
from irrt.devices import Metric, UserLink, VelocityForce, make_device
from irrt.devices.metric import FU_HORIZON_SECONDS
from irrt.trace import TraceWriter, read_trace


@pytest.fixture(scope="module")
def se2():
    return irrt.load("slot")


@pytest.fixture(scope="module")
def se3():
    return irrt.load("keyhole")


def _quat(v):
    q = np.asarray(v, dtype=np.float64)
    return q / np.linalg.norm(q)


angles = st.floats(-math.pi, math.pi)
coords = st.floats(-5, 5)


@settings(max_examples=60, deadline=None)
@given(coords, coords, angles, coords, coords, angles)
def test_se2_log_length_is_the_native_distance(se2, x0, y0, t0, x1, y1, t1):
    # The metric counts a rotation as the displacement of the robot's points
    # (angle x robot radius, as the core's metric.rs); the native distance
    # weighs it by the space's rotation weight w instead.
    m = Metric(se2)
    a, b = np.array([x0, y0, t0]), np.array([x1, y1, t1])
    v = m.log(a, b)
    trans, rot = float(np.linalg.norm(v[:2])), abs(v[2])
    assert m.rotation_scale == se2.robot_radius
    w = se2.native.distance(np.zeros(3), np.array([0.0, 0.0, 1.0]))
    assert trans + rot * w / se2.robot_radius == pytest.approx(se2.native.distance(a, b), abs=1e-9)
    back = m.retract(a, v)
    assert se2.native.distance(back, b) < 1e-9


@settings(max_examples=60, deadline=None)
@given(st.lists(st.floats(-1, 1), min_size=4, max_size=4).filter(lambda v: np.linalg.norm(v) > 0.1),
       st.lists(st.floats(-1, 1), min_size=4, max_size=4).filter(lambda v: np.linalg.norm(v) > 0.1))  # fmt: skip
def test_se3_log_rotation_length_is_the_native_distance(se3, qa, qb):
    m = Metric(se3)
    a = np.concatenate([[0.0, 0.0, 0.0], _quat(qa)])
    b = np.concatenate([[0.0, 0.0, 0.0], _quat(qb)])
    v = m.log(a, b)
    # The native SO(3) distance is w/2 x the angle, the metric's r x the angle.
    unit = (
        se3.native.distance(
            np.array([0.0] * 6 + [1.0]), np.array([0.0] * 5 + [math.sin(0.25), math.cos(0.25)])
        )
        / 0.5
    )
    k = se3.robot_radius / unit
    # OMPL reports 0 when |qa . qb| > 1 - 1e-9, i.e. below an angle of acos(1 - 1e-9) = 4.47e-5
    assert np.linalg.norm(v[3:]) == pytest.approx(k * se3.native.distance(a, b), abs=4.5e-5 * k)
    assert se3.native.distance(m.retract(a, v), b) < 1e-7


def test_pose_round_trip(se2, se3):
    for problem, q in (
        (se2, np.array([1.0, -2.0, 2.5])),
        (se3, np.concatenate([[1.0, 2.0, 3.0], _quat([0.1, 0.2, 0.3, 0.9])])),
    ):
        m = Metric(problem)
        pos, wxyz = m.pose(q)
        np.testing.assert_allclose(m.state(pos, wxyz), q, atol=1e-12)


def test_velocity_force_is_velocity_times_horizon_and_decays_when_still(se2):
    m = Metric(se2)
    vf = VelocityForce(m, window_s=0.1)
    for i in range(20):  # 2 units/s along x
        fu = vf.update(0.01 * i, np.array([0.02 * i, 0.0, 0.0]))
    np.testing.assert_allclose(fu, [2.0 * FU_HORIZON_SECONDS, 0.0, 0.0], atol=1e-9)
    for i in range(20, 40):  # still
        fu = vf.update(0.01 * i, np.array([0.38, 0.0, 0.0]))
    np.testing.assert_allclose(fu, 0.0, atol=1e-12)


def _wait_iterations(session, count):
    for _ in range(2000):  # a safety net, not a timing assertion
        if session.feedback()["iteration"] >= count:
            return
        session.wait(0.005)


def test_link_feeds_the_session_records_the_trace_and_returns_fa(se2, tmp_path):
    link = UserLink(se2)
    session = irrt.Session(
        se2, irrt.IRRT(sampler="mag", sigma=0.5), seed=1, max_iterations=10_000_000
    ).start()
    writer = TraceWriter(tmp_path / "t.trace", {"space": "se2", "problem": "slot", "seed": 1})
    try:
        link.attach(session, writer)
        q = np.array([-6.0, -5.0, 1.0])
        for i in range(30):
            fa = link.submit(q + [0.01 * i, 0.0, 0.0], now=100.0 + 0.01 * i)
            _wait_iterations(session, 200 * (i + 1))
        assert fa.shape == (3,)
        for _ in range(
            2000
        ):  # the planner picks the last sample up at its next iteration (a safety net)
            fb = session.feedback()
            if np.allclose(fb["q_user"], q + [0.29, 0.0, 0.0]):
                break
            session.wait(0.005)
        np.testing.assert_allclose(fb["q_user"], q + [0.29, 0.0, 0.0])
        assert np.linalg.norm(fb["fa"]) > 0  # the tree is there, Fa pulls towards its COM
        assert link.latest.iteration > 0 and link.latest.nodes > 0
    finally:
        session.stop()
        session.wait(5)
        link.detach()
        writer.close()
    tr = read_trace(tmp_path / "t.trace", se2)
    assert len(tr) == 30
    assert np.all(np.diff(tr.iterations) >= 0) and tr.iterations[-1] > tr.iterations[0]
    np.testing.assert_allclose(
        tr.fu[-1], [0.1 * FU_HORIZON_SECONDS / 0.1, 0, 0], rtol=1e-6
    )  # 1 unit/s, 0.5 s horizon


def test_link_rejects_malformed_samples_and_survives_a_planner_failure(se2):
    link = UserLink(se2)
    with pytest.raises(irrt.InputError, match="3 finite values"):
        link.submit([0.0, np.nan, 0.0])
    with pytest.raises(irrt.InputError, match="fu"):
        link.submit([0.0, 0.0, 0.0], [1.0, 2.0])
    session = irrt.Session(
        se2, irrt.IRRT(), seed=1, max_iterations=10_000_000, _panic_at_iteration=50
    ).start()
    link.attach(session)
    session.wait(10)
    fa = link.submit([-6.0, -5.0, 0.0])  # does not raise: the device keeps running
    assert np.all(fa == 0) and "panicked" in link.failure


def test_make_device_errors_are_one_clear_input_error(se2):
    m = Metric(se2)
    with pytest.raises(irrt.InputError, match="unknown device 'joystick'"):
        make_device("joystick", se2, m)
    with pytest.raises(irrt.InputError, match="no named user path"):
        make_device("autopilot", se2, m)
    lab = irrt.load("labyrinth")
    from irrt.devices import DeviceOptions

    with pytest.raises(irrt.InputError, match="no user path 'nope'"):
        make_device("autopilot", lab, Metric(lab), DeviceOptions(autopilot_path="nope"))
