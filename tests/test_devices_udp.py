"""The UDP device protocol (docs/devices.md) with a client written from the documented layout."""

from __future__ import annotations

import socket
import struct
import time

import numpy as np
import pytest

import irrt
from irrt.devices import UserLink
from irrt.devices.udp import UdpDevice, pack_pose, unpack_force

HEADER = "<4sBBBBId"  # magic, version, kind, flags, count, seq, t — as documented


def pose_packet(q, fu=None, seq=0, t=0.0):
    """A POSE packet built from the documentation, independently of irrt's own packer."""
    flags = 1 if fu is not None else 0
    body = struct.pack(f"<{len(q)}d", *q) + (
        struct.pack(f"<{len(fu)}d", *fu) if fu is not None else b""
    )
    return struct.pack(HEADER, b"IRRT", 1, 1, flags, len(q), seq, t) + body


def read_force(data, dimension):
    magic, version, kind, flags, count, seq, t = struct.unpack_from(HEADER, data)
    iteration, nodes = struct.unpack_from("<QQ", data, 20)
    force = struct.unpack_from(f"<{count}d", data, 36)
    assert (magic, version, kind, count) == (b"IRRT", 1, 2, dimension) and len(
        data
    ) == 36 + 8 * count
    return seq, flags, iteration, nodes, np.array(force)


@pytest.fixture()
def running(slot):
    device = UdpDevice(3, 3, host="127.0.0.1", port=0, gain=2.0)
    link = UserLink(slot)
    session = irrt.Session(
        slot, irrt.IRRT(sampler="mag", sigma=0.5), seed=3, max_iterations=100_000_000
    ).start()
    link.attach(session)
    device.start(link)
    client = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    client.settimeout(5.0)
    yield device, link, session, client
    client.close()
    device.stop()
    session.stop()
    session.wait(5)


def test_poses_in_forces_out_at_a_haptic_rate(running):
    device, link, session, client = running
    start = np.array([-6.0, -5.0, np.pi / 2])
    replies = []
    for seq in range(
        300
    ):  # a driver's loop: send a pose, read the force (1 kHz pacing is the driver's job)
        q = start + [0.002 * seq, 0.0, 0.0]
        client.sendto(pose_packet(q, seq=seq, t=seq / 1000.0), device.address)
        replies.append(read_force(client.recv(4096), 3))
    assert [r[0] for r in replies] == list(range(300))  # every pose answered, in order
    seq, flags, iteration, nodes, force = replies[-1]
    assert iteration > 0 and nodes > 0 and flags & 4 == 0
    np.testing.assert_allclose(force, 2.0 * link.latest.fa)  # force = gain · Fa
    np.testing.assert_allclose(link.latest.q, start + [0.598, 0.0, 0.0])
    assert device.received == 300 and not device.dropped
    # Fu from the driver is used as given
    client.sendto(pose_packet(start, fu=[0.5, 0.0, 0.0], seq=999), device.address)
    assert read_force(client.recv(4096), 3)[0] == 999
    np.testing.assert_allclose(link.latest.fu, [0.5, 0.0, 0.0])
    # the driver's own helpers agree with the documented layout
    assert pack_pose(start, seq=7, t=1.5) == pose_packet(start, seq=7, t=1.5)
    client.sendto(pack_pose(start, seq=8), device.address)
    assert unpack_force(client.recv(4096))["seq"] == 8


def test_malformed_packets_are_dropped_and_counted_and_the_session_keeps_running(running, capsys):
    device, link, session, client = running
    good = pose_packet([-6.0, -5.0, 0.0], seq=1)
    bad = {
        "short": b"IRRT",
        "magic": b"XXXX" + good[4:],
        "version": good[:4] + bytes([9]) + good[5:],
        "kind": good[:5] + bytes([2]) + good[6:],
        "width": pose_packet([0.0] * 7),
        "length": good + b"\x00" * 8,
        "nan": pose_packet([np.nan, 0.0, 0.0]),
    }
    for packet in list(bad.values()) * 3:
        client.sendto(packet, device.address)
    client.sendto(good, device.address)
    assert read_force(client.recv(4096), 3)[0] == 1  # only the good one is answered
    for _ in range(200):  # safety net: the counters are updated by the device thread
        if sum(device.dropped.values()) == 3 * len(bad):
            break
        time.sleep(0.01)
    assert device.dropped == {k: 3 for k in bad}
    err = capsys.readouterr().err
    assert err.count("dropped a malformed packet") == len(bad)  # one message per kind, then counted
    it = session.feedback()["iteration"]
    session.wait(0.2)
    assert session.feedback()["iteration"] > it and not session.finished
    assert "21 dropped" in device.status()


def test_a_quiet_driver_leaves_the_user_still(running):
    device, link, session, client = running
    client.sendto(pose_packet([-6.0, -5.0, 0.0], fu=[1.0, 0.0, 0.0]), device.address)
    client.recv(4096)
    for _ in range(200):  # safety net: quiet_s is 0.25 s
        if link.latest is not None and not np.any(link.latest.fu):
            break
        time.sleep(0.01)
    np.testing.assert_allclose(link.latest.fu, 0.0)
    np.testing.assert_allclose(link.latest.q, [-6.0, -5.0, 0.0])


def test_a_busy_port_is_one_clear_input_error():
    first = UdpDevice(3, 3, port=0)
    try:
        with pytest.raises(
            irrt.InputError, match=r"cannot listen on UDP 127\.0\.0\.1:\d+: the port is in use"
        ) as e:
            UdpDevice(3, 3, port=first.address[1])
        assert e.value.field == "--udp-port"
    finally:
        first.stop()
