"""The autopilot and viewer devices: a simulated user on a named path, the gizmo and the keys."""

from __future__ import annotations

import numpy as np
import pytest

import irrt
from irrt.devices import Metric, UserLink
from irrt.devices.autopilot import AutopilotDevice
from irrt.devices.viewer import ViewerDevice


@pytest.fixture(scope="module")
def labyrinth():
    return irrt.load("labyrinth")


def test_autopilot_walks_its_path_at_its_speed_and_stops_at_the_end(labyrinth):
    path = labyrinth.user_paths["success"]
    dev = AutopilotDevice(labyrinth, path, speed=2.0, path_name="success")
    np.testing.assert_allclose(dev.tick(10.0)[0], path[0])
    assert dev.length > 2.0  # so that one second at 2 units/s ends inside the path
    q = dev.tick(11.0)[0]  # one second at 2 units/s
    assert labyrinth.native.distance(path[0], q) == pytest.approx(2.0, rel=1e-6, abs=1e-6)
    dev.speed = 0.0
    np.testing.assert_allclose(dev.tick(12.0)[0], q)
    dev.speed = 1e6
    np.testing.assert_allclose(dev.tick(13.0)[0], path[-1])
    assert dev.progress == 1.0 and "done" in dev.status()
    dev.restart()
    np.testing.assert_allclose(dev.tick(14.0)[0], path[0])
    with pytest.raises(irrt.InputError):
        dev.speed = -1.0


def test_a_leashed_autopilot_walks_back_while_fa_pulls_harder_than_its_leash(labyrinth):
    path = labyrinth.user_paths["success"]
    dev = AutopilotDevice(labyrinth, path, speed=2.0, path_name="success", leash=1.0)
    dev.tick(0.0)
    dev.on_fa(np.array([0.5, 0.0, 0.0]))  # within the leash: walks on
    dev.tick(2.0)
    ahead = dev.progress * dev.length
    assert ahead == pytest.approx(min(4.0, dev.length))
    dev.on_fa(np.array([0.0, 3.0, 0.0]))  # the tree pulls back
    dev.tick(3.0)
    assert dev.progress * dev.length == pytest.approx(ahead - 2.0) and "pulled back" in dev.status()
    dev.tick(10.0)
    assert dev.progress == 0.0  # never behind the start
    with pytest.raises(irrt.InputError, match="autopilot-leash"):
        AutopilotDevice(labyrinth, path, speed=2.0, leash=0.0)


def test_autopilot_drives_a_session_through_its_thread(labyrinth):
    dev = AutopilotDevice(labyrinth, labyrinth.user_paths["deadlock"], speed=5.0, rate_hz=200)
    link = UserLink(labyrinth)
    with irrt.Session(labyrinth, irrt.IRRT(sampler="mag"), seed=2, max_iterations=100_000_000) as s:
        link.attach(s)
        dev.start(link)
        for _ in range(400):  # safety net
            if link.samples > 50:
                break
            s.wait(0.01)
        dev.stop()
        assert dev.errors == 0, dev.last_error
        q = s.feedback()["q_user"]
        assert (
            q is not None and labyrinth.native.distance(q, labyrinth.user_paths["deadlock"][0]) > 0
        )


def test_viewer_device_takes_gizmo_poses_and_key_steps():
    slot = irrt.load("slot")
    dev = ViewerDevice(Metric(slot), slot.start, step=0.5)
    dev.set_pose(np.array([1.0, 2.0, 0.0]))
    np.testing.assert_allclose(dev.tick(0.0)[0], [1.0, 2.0, 0.0])
    np.testing.assert_allclose(dev.nudge("x", 1), [1.5, 2.0, 0.0])
    np.testing.assert_allclose(dev.nudge("y", -1), [1.5, 1.5, 0.0])
    np.testing.assert_allclose(dev.nudge("yaw", 1), [1.5, 1.5, np.radians(5)])
    np.testing.assert_allclose(dev.nudge("z", 1), [1.5, 1.5, np.radians(5)])  # SE(2) has no z
    assert dev.tick(1.0)[1] is None and dev.moves == 4  # the ignored z step is not a move
    keyhole = irrt.load("keyhole")
    d3 = ViewerDevice(Metric(keyhole), keyhole.start, step=0.25)
    q = d3.nudge("z", 1)
    np.testing.assert_allclose(q[:3], keyhole.start[:3] + [0, 0, 0.25])
    q = d3.nudge("roll", 1)
    assert keyhole.native.distance(q, d3.nudge("roll", -1)) > 0
    np.testing.assert_allclose(np.linalg.norm(q[3:]), 1.0)
