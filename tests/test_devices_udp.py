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


# ---------------------------------------------------------------- protocol version 2: contact force
WANT_FA, WANT_CONTACT = 2, 4  # POSE flags of version 2, as documented
HAS_FA, HAS_CONTACT = 8, 16  # FORCE flags of version 2


def pose_packet_v2(q, want, fu=None, seq=0, t=0.0):
    """A version-2 POSE from the documented layout: ``want`` holds the reply bits."""
    body = struct.pack(f"<{len(q)}d", *q) + (struct.pack(f"<{len(fu)}d", *fu) if fu else b"")
    return struct.pack(HEADER, b"IRRT", 2, 1, want | (1 if fu else 0), len(q), seq, t) + body


def read_force_v2(data, dimension):
    """(flags, Fa or None, contact force or None, signed distance or None) by the documented layout."""
    magic, version, kind, flags, count, seq, t = struct.unpack_from(HEADER, data)
    assert (magic, version, kind) == (b"IRRT", 2, 2) and len(data) == 36 + 8 * count
    values = np.array(struct.unpack_from(f"<{count}d", data, 36))
    n_fa = dimension if flags & HAS_FA else 0
    assert count == n_fa + (4 if flags & HAS_CONTACT else 0)
    fa = values[:n_fa] if flags & HAS_FA else None
    contact = values[n_fa:] if flags & HAS_CONTACT else None
    return (
        flags,
        fa,
        None if contact is None else contact[:3],
        None if contact is None else contact[3],
    )


#: slot's bar (4 x 1) lying along x, at y = -5, left of the wall face x = -0.5: far, 0.2 from the
#: wall (within the default band, 1 % of the extent: 0.30) and 0.2 into it.
FAR, NEAR, INSIDE = [-6.0, -5.0, np.pi / 2], [-2.7, -5.0, 0.0], [-2.3, -5.0, 0.0]
PEER = ("127.0.0.1", 9)


@pytest.fixture()
def offline(slot):
    """A device and a link with no planner yet (Fa = 0): handle() answers without a socket."""
    device = UdpDevice(3, 3, host="127.0.0.1", port=0, gain=2.0)
    yield device, UserLink(slot)
    device.stop()


def test_a_version_1_driver_gets_exactly_the_version_1_reply(running):
    device, link, session, client = running
    q = [-6.0, -5.0, np.pi / 2]
    for flags in (0, WANT_CONTACT, WANT_FA | WANT_CONTACT | 0xF0):  # v1 ignores bits beyond Fu
        packet = bytearray(pose_packet(q, seq=11, t=0.25))
        packet[6] = flags
        client.sendto(bytes(packet), device.address)
        reply = client.recv(4096)
        s = link.latest
        want = (
            struct.pack(HEADER, b"IRRT", 1, 2, reply[6], 3, 11, 0.25)
            + struct.pack("<QQ", s.iteration, s.nodes)
            + struct.pack("<3d", *(2.0 * s.fa))
        )
        assert reply == want and reply[6] & ~7 == 0 and len(reply) == 36 + 24


def test_a_version_2_driver_asking_for_contact_is_pushed_away_from_the_wall(offline, slot):
    device, link = offline
    band = 0.01 * slot.maximum_extent  # the documented defaults: k = gain = 2, F_max = 2 k band
    replies = {}
    for name, q in (("far", FAR), ("near", NEAR), ("inside", INSIDE)):
        reply = device.handle(pose_packet_v2(q, WANT_CONTACT, seq=4), PEER, link)
        flags, fa, force, signed = read_force_v2(reply, 3)
        assert flags & HAS_CONTACT and not flags & HAS_FA and fa is None
        replies[name] = (force, signed)
    force, signed = replies["far"]
    assert np.all(force == 0.0) and signed == np.inf
    force, signed = replies["near"]
    assert signed == pytest.approx(0.2, rel=1e-9) and 0.2 < band
    np.testing.assert_allclose(force, [-2.0 * (band - 0.2), 0.0, 0.0], atol=1e-12)
    force, signed = replies["inside"]  # penetrating by 0.2: pushed out along -x, harder
    assert signed == pytest.approx(-0.2, rel=1e-6)
    assert force[0] == pytest.approx(-2.0 * (band + 0.2), rel=1e-6) and abs(force[1]) < 1e-9
    # The documented defaults are the spring's.
    assert device.contact.parameters(slot, 2.0) == (band, 2.0, 4.0 * band)


def test_a_version_2_driver_chooses_fa_contact_both_or_neither(running):
    device, link, session, client = running
    for want, count in ((WANT_FA, 3), (WANT_CONTACT, 4), (WANT_FA | WANT_CONTACT, 7), (0, 0)):
        client.sendto(pose_packet_v2(NEAR, want, seq=want), device.address)
        reply = client.recv(4096)
        flags, fa, force, signed = read_force_v2(reply, 3)
        assert struct.unpack_from("<I", reply, 8)[0] == want and reply[7] == count
        assert (fa is not None) == bool(want & WANT_FA)
        assert (force is not None) == bool(want & WANT_CONTACT)
        if fa is not None:
            np.testing.assert_allclose(fa, 2.0 * link.latest.fa)
        if force is not None:
            assert force[0] < 0 and signed == pytest.approx(0.2, rel=1e-9)
        parsed = unpack_force(reply, 3)  # irrt's own parser reads the same fields
        assert parsed["version"] == 2 and (parsed["fa"] is None) == (fa is None)
        if force is not None:
            np.testing.assert_array_equal(parsed["contact"], force)
    np.testing.assert_allclose(link.latest.q, NEAR)
    # pack_pose writes the same version-2 POSE.
    assert pack_pose(np.array(NEAR), version=2, fa=True, contact=True, seq=6) == pose_packet_v2(
        NEAR, WANT_FA | WANT_CONTACT, seq=6
    )


def test_a_version_2_pose_with_a_reserved_flag_is_dropped_and_counted(offline):
    device, link = offline
    for bit in (8, 16, 128):
        assert device.handle(pose_packet_v2(NEAR, WANT_CONTACT | bit), PEER, link) is None
    assert device.dropped == {"flags": 3} and device.received == 0
    assert device.handle(pose_packet_v2(NEAR, WANT_CONTACT, fu=[0.1, 0, 0]), PEER, link) is not None


@pytest.mark.parametrize(
    "field, kwargs",
    [("contact_band", {"band": 0.0}), ("contact_gain", {"gain": -1.0}),
     ("contact_saturation", {"saturation": float("nan")})],
)  # fmt: skip
def test_a_bad_contact_spring_is_an_input_error_naming_it(field, kwargs):
    from irrt.devices.contact import ContactSpring

    with pytest.raises(irrt.InputError) as e:
        ContactSpring(**kwargs)
    assert e.value.field == field


def test_a_contact_the_core_cannot_give_is_left_out_of_the_reply(offline, capsys):
    from irrt.devices.contact import ContactSpring

    class Failing(ContactSpring):
        def force(self, problem, q, force_gain):
            raise irrt.InputError("cannot", field="contact")

    device, link = offline
    device.contact = Failing()
    for _ in range(2):
        flags, fa, force, _ = read_force_v2(
            device.handle(pose_packet_v2(NEAR, WANT_FA | WANT_CONTACT), PEER, link), 3
        )
        assert flags & HAS_FA and not flags & HAS_CONTACT and force is None
    assert device.contact_failures == 2 and not device.dropped
    assert capsys.readouterr().err.count("no contact force") == 1
