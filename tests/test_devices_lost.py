"""A device that stops delivering mid-session: the planner goes on with the last user state, and irrt says so.

A silent UDP driver, an unplugged SpaceMouse (a fake HID device under the
real pyspacemouse) and a closed browser each log one line, show the loss
in the device's status, hold the user where they were with no push, and
log "reconnected" when input comes back. Waits poll with generous safety
timeouts; what is asserted is the state reached.
"""

from __future__ import annotations

import socket

import irrt
import numpy as np
import pytest
from fake_hid import FakeHid, plug, x_report
from irrt.devices import Metric, UserLink
from irrt.devices.udp import UdpDevice, pack_pose
from irrt.devices.viewer import ViewerDevice
from irrt.viewer.browser import wait_for

SAFETY = 30.0


@pytest.fixture()
def session(slot):
    s = irrt.Session(
        slot, irrt.IRRT(sampler="mag", sigma=0.5), seed=3, max_iterations=100_000_000
    ).start()
    link = UserLink(slot)
    link.attach(s)
    yield s, link
    s.stop()
    s.wait(5)


def keeps_planning(s: irrt.Session) -> bool:
    it = s.feedback()["iteration"]
    wait_for(lambda: s.feedback()["iteration"] > it, SAFETY, "the planner to iterate")
    return not s.finished


def test_a_silent_udp_driver_is_lost_then_reconnected(session, capfd):
    s, link = session
    device = UdpDevice(3, 3, port=0, quiet_s=0.05, lost_s=0.2)
    client = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    client.settimeout(5.0)
    try:
        device.start(link)
        q = np.array([-6.0, -5.0, 0.3])
        client.sendto(pack_pose(q, [0.5, 0.0, 0.0], seq=1), device.address)
        client.recv(4096)
        wait_for(lambda: device.presence.is_lost, SAFETY, "the driver to be reported lost")
        assert "lost" in device.status() and "holding the last user state" in device.status()
        np.testing.assert_allclose(link.latest.q, q)
        assert not np.any(link.latest.fu)  # held where it was, no push
        np.testing.assert_allclose(s.feedback()["q_user"], q)
        assert keeps_planning(s)
        client.sendto(pack_pose(q + [0.1, 0.0, 0.0], seq=2), device.address)
        assert client.recv(4096)  # answered as before
        wait_for(lambda: not device.presence.is_lost, SAFETY, "the reconnection")
        assert "reconnected" in device.status() and device.presence.losses == 1
    finally:
        client.close()
        device.stop()
    err = capfd.readouterr().err
    assert (
        err.count("irrt: udp: no pose from the driver") == 1
        and "the session goes on with the last user state" in err
    )
    assert "irrt: udp: reconnected" in err


def test_an_unplugged_spacemouse_is_lost_then_reconnected(session, capfd, monkeypatch):
    pytest.importorskip("pyspacemouse")
    from irrt.devices.spacemouse import SpaceMouseDevice, open_spacemouse

    s, link = session
    slow_x = x_report(35)  # a tenth of full +x
    plugged = [FakeHid(idle=slow_x)]
    plug(monkeypatch, plugged)
    slot = s.problem
    dev = SpaceMouseDevice(Metric(slot), slot.start, slot.bounds, opener=open_spacemouse, max_speed=0.2, deadzone=0.0,
                           reconnect_s=0.05)  # fmt: skip
    try:
        dev.start(link)
        wait_for(
            lambda: link.latest is not None and np.any(link.latest.fu),
            SAFETY,
            "the SpaceMouse pushing",
        )
        first = plugged.pop()
        first.unplugged = True
        wait_for(lambda: dev.presence.is_lost, SAFETY, "the SpaceMouse to be reported lost")
        wait_for(lambda: not np.any(link.latest.fu), SAFETY, "the push to stop")
        held = link.latest.q.copy()
        assert "disconnected" in dev.status() and "holding the last user state" in dev.status()
        assert keeps_planning(s)
        np.testing.assert_allclose(link.latest.q, held)  # nothing moves the user while it is gone
        plugged.append(FakeHid(idle=slow_x))  # plugged back in
        wait_for(lambda: not dev.presence.is_lost and dev.connected, SAFETY, "the reconnection")
        wait_for(
            lambda: link.latest.q[0] > held[0], SAFETY, "the SpaceMouse to move the user again"
        )
        assert "reconnected" in dev.status()
    finally:
        dev.stop()
    err = capfd.readouterr().err
    assert (
        err.count("irrt: spacemouse: SpaceMouse read failed") == 1 and "the session goes on" in err
    )
    assert "irrt: spacemouse: reconnected" in err


def test_the_viewer_device_is_lost_with_its_last_browser(slot, capfd):
    dev = ViewerDevice(Metric(slot), slot.start)
    dev.browser_joined(1)
    dev.browser_joined(2)
    dev.browser_left(1)
    assert not dev.presence.is_lost  # one tab is still open
    dev.browser_left(2)
    assert dev.presence.is_lost and "the last browser disconnected" in dev.status()
    dev.browser_joined(3)
    assert not dev.presence.is_lost and "reconnected (lost 1×)" in dev.status()
    err = capfd.readouterr().err.splitlines()
    assert err == [
        "irrt: viewer: the last browser disconnected; the session goes on with the last user state",
        "irrt: viewer: reconnected (a browser is connected again)",
    ]
