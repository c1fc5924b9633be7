"""The SpaceMouse device: velocity integration, dead zone, Fu, unplugging — against fake HID readers."""

from __future__ import annotations

from types import SimpleNamespace

import irrt
import numpy as np
import pytest
from fake_hid import FakeHid, plug, x_report
from irrt.devices import Metric, UserLink
from irrt.devices.metric import FU_HORIZON_SECONDS
from irrt.devices.spacemouse import SpaceMouseDevice, dead_zone, open_spacemouse


def state(**axes):
    return SimpleNamespace(
        **{k: axes.get(k, 0.0) for k in ("x", "y", "z", "roll", "pitch", "yaw")}, buttons=[0, 0]
    )


class ScriptedReader:
    """Returns the scripted states in turn (the last forever); can be told to fail like an unplugged device."""

    def __init__(self, states):
        self.states, self.i, self.fail, self.closed = list(states), 0, False, False

    def read(self):
        if self.fail:
            raise OSError("device disconnected")
        s = self.states[min(self.i, len(self.states) - 1)]
        self.i += 1
        return s

    def close(self):
        self.closed = True


@pytest.fixture(scope="module")
def slot():
    return irrt.load("slot")


def test_dead_zone():
    np.testing.assert_allclose(
        dead_zone(np.array([0.04, -0.04, 0.525, -1.0, 2.0]), 0.05), [0, 0, 0.5, -1.0, 1.0]
    )


def test_velocity_is_integrated_into_the_pose_and_sent_as_fu(slot):
    reader = ScriptedReader([state(x=1.0), state(x=1.0), state(y=-0.5, yaw=1.0)])
    dev = SpaceMouseDevice(
        Metric(slot),
        np.array([0.0, 0.0, 0.0]),
        slot.bounds,
        reader=reader,
        max_speed=2.0,
        max_turn=1.0,
        deadzone=0.0,
    )
    q0, fu0 = dev.tick(0.0)  # first sample: no dt yet
    np.testing.assert_allclose(q0, [0, 0, 0])
    q1, fu1 = dev.tick(0.1)
    np.testing.assert_allclose(q1, [0.2, 0.0, 0.0])
    np.testing.assert_allclose(fu1, [2.0 * FU_HORIZON_SECONDS, 0, 0])
    q2, fu2 = dev.tick(0.2)
    np.testing.assert_allclose(q2, [0.2, -0.1, 0.1])
    q3, _ = dev.tick(5.0)  # a stalled thread: at most 0.1 s of motion, no jump
    np.testing.assert_allclose(q3, [0.2, -0.2, 0.2])
    w = Metric(slot).rotation_scale
    np.testing.assert_allclose(fu2, FU_HORIZON_SECONDS * np.array([0.0, -1.0, w * 1.0]))


def test_the_pose_stays_in_the_bounds_and_se3_rotates_about_world_axes():
    keyhole = irrt.load("keyhole")
    m = Metric(keyhole)
    reader = ScriptedReader([state(z=1.0, yaw=1.0)])
    dev = SpaceMouseDevice(
        m,
        keyhole.start,
        keyhole.bounds,
        reader=reader,
        max_speed=100.0,
        max_turn=np.pi / 2,
        deadzone=0.0,
    )
    dev.tick(0.0)
    q, fu = dev.tick(0.1)
    assert q[2] == pytest.approx(min(keyhole.start[2] + 10.0, keyhole.bounds[1][2]))
    np.testing.assert_allclose(q[3:], [0, 0, np.sin(np.pi / 40), np.cos(np.pi / 40)], atol=1e-12)
    assert fu.shape == (6,) and fu[5] == pytest.approx(
        FU_HORIZON_SECONDS * m.rotation_scale * np.pi / 2
    )


def test_unplugged_mid_session_holds_the_pose_and_reconnects(slot):
    reader = ScriptedReader([state(x=1.0)])
    spare = ScriptedReader([state(x=-1.0)])
    opened = []

    def opener():
        if not opened:
            opened.append(1)
            raise irrt.InputError("no SpaceMouse found", field="--device")
        return spare

    dev = SpaceMouseDevice(
        Metric(slot),
        np.zeros(3),
        slot.bounds,
        reader=reader,
        opener=opener,
        deadzone=0.0,
        reconnect_s=1.0,
    )
    dev.tick(0.0)
    q, _ = dev.tick(0.05)
    reader.fail = True
    held, fu = dev.tick(0.1)  # the last pose, no more push
    np.testing.assert_array_equal(held, q)
    assert not np.any(fu) and not dev.connected and reader.closed
    assert "disconnected" in dev.status() and "holding the last user state" in dev.status()
    assert dev.tick(0.5) is None  # before the retry time
    assert dev.tick(1.2) is None  # the retry finds nothing yet
    assert dev.tick(2.3) is not None and dev.connected  # plugged back in
    assert dev.reader is spare and "reconnected" in dev.status()


def test_not_plugged_in_is_one_clear_input_error(monkeypatch):
    try:
        import pyspacemouse
    except ImportError:
        pyspacemouse = None
    if pyspacemouse is not None:
        monkeypatch.setattr(
            pyspacemouse,
            "open",
            lambda **kw: (_ for _ in ()).throw(
                RuntimeError("No connected or supported devices found.")
            ),
        )
    with pytest.raises(
        irrt.InputError, match="no SpaceMouse found|needs the optional package pyspacemouse"
    ) as e:
        open_spacemouse()
    assert e.value.field == "--device"


def test_without_pyspacemouse_the_error_says_how_to_install(monkeypatch):
    import sys

    monkeypatch.setitem(sys.modules, "pyspacemouse", None)
    with pytest.raises(irrt.InputError, match=r"pip install 'irrt\[spacemouse\]'"):
        open_spacemouse()


def test_through_the_real_pyspacemouse_with_a_fake_hid_reader(monkeypatch, slot):
    pytest.importorskip("pyspacemouse")
    plug(monkeypatch, [FakeHid([x_report(350)] * 10)])  # full +x deflection
    reader = open_spacemouse()
    dev = SpaceMouseDevice(
        Metric(slot), np.zeros(3), slot.bounds, reader=reader, max_speed=1.0, deadzone=0.0
    )
    link = UserLink(slot)
    dev.tick(0.0)
    q, fu = dev.tick(0.1)
    assert q[0] == pytest.approx(0.1) and abs(q[1]) < 1e-12  # full +x deflection for 0.1 s
    link.submit(q, fu)
    assert link.latest.fu[0] == pytest.approx(FU_HORIZON_SECONDS)
