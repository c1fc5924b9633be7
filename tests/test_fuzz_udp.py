"""Fuzzing the UDP device protocol (irrt.devices.udp): every datagram is answered or dropped and counted, never raised."""

from __future__ import annotations

import socket
import struct
import time

import numpy as np
import pytest
from fuzz_inputs import FUZZ, mutated, no_hang, run, ws  # noqa: F401  (fixtures)
from hypothesis import given
from hypothesis import strategies as st

from irrt.devices.udp import HEADER, MAGIC, pack_pose, unpack_force

DOUBLES = st.one_of(st.floats(), st.sampled_from([1e300, -1e300, 5e-324, 0.0, -0.0, 1.0]))


@st.composite
def packets(draw: st.DrawFn) -> bytes:
    """A header with each field right or wrong, a body of doubles (NaN, inf, huge included), maybe the wrong length."""
    count = draw(st.sampled_from([7, 7, 7, 3, 0, 255]))
    flags = draw(
        st.sampled_from([0, 1, 2, 4, 6, 7, 8, 255])
    )  # version 2: 2 Fa, 4 contact, 8+ reserved
    head = HEADER.pack(draw(st.sampled_from([MAGIC, MAGIC, MAGIC, b"IRR\0"])), draw(st.sampled_from([1, 1, 2, 2, 0, 3, 255])),
                       draw(st.sampled_from([1, 1, 2, 0])), flags, count, draw(st.integers(0, 2**32 - 1)), draw(DOUBLES))  # fmt: skip
    n = count + (6 if flags & 1 else 0) + draw(st.sampled_from([0, 0, 0, -1, 1]))
    body = b"".join(struct.pack("<d", draw(DOUBLES)) for _ in range(max(n, 0)))
    return (head + body)[: draw(st.integers(0, 1 << 16))]


@FUZZ
@given(data=packets())
def test_generated_packets_are_answered_or_dropped_and_counted(ws, data):
    run("udp", ws, data)


@FUZZ
@given(data=mutated("udp"))
def test_mutated_packets_are_answered_or_dropped_and_counted(ws, data):
    run("udp", ws, data)


def test_the_session_keeps_being_fed_after_any_packet(ws):
    """Found by fuzzing: a finite pose with a huge quaternion, or a jump to 1e308, made Fu non-finite; the
    planner refused it and the link marked the planner failed, so no later pose reached it."""
    device, link = ws.udp()
    q = np.array([-3.0, 0.0, 2.0, 0.0, 0.0, 0.0, 1.0])
    for bad in ([-3.0, 0.0, 2.0, 1e200, 0.0, 0.0, 0.0], [-3.0, 1e308, 2.0, 0.0, 0.0, 0.0, 1.0]):
        device.handle(pack_pose(np.array(bad)), ("127.0.0.1", 9), link)
        assert link.failure is None
        assert device.handle(pack_pose(q, seq=5), ("127.0.0.1", 9), link) is not None
        np.testing.assert_array_equal(link.latest.q, q)
    np.testing.assert_array_equal(link.metric.state_len, 7)
    device.handle(
        pack_pose(np.array([-3.0, 0.0, 2.0, 1e200, 0.0, 0.0, 0.0])), ("127.0.0.1", 9), link
    )
    np.testing.assert_allclose(
        link.latest.q[3:], [1.0, 0.0, 0.0, 0.0]
    )  # the huge quaternion is its rotation


#: Poses of the fuzz problem's unit cube from far to deep in its slab (z in [-1, -0.8]), and any doubles.
POSES = st.one_of(
    st.tuples(st.floats(-4, 4), st.floats(-4, 4), st.floats(-2, 1.5)).map(
        lambda p: [*p, 0, 0, 0, 1]
    ),
    st.lists(DOUBLES, min_size=7, max_size=7),
)


@FUZZ
@given(flags=st.integers(0, 255), q=POSES)
def test_version_2_flags_choose_the_reply_or_drop_a_reserved_bit(ws, flags, q):
    """Any flags byte on a version-2 POSE: reserved bits (3-7) drop it as "flags"; otherwise
    the reply holds Fa (6 values) if bit 1 asks, then the contact (4) if bit 2 asks."""
    device, link = ws.udp()
    packet = bytearray(pack_pose(np.array(q), np.zeros(6) if flags & 1 else None, version=2, seq=3))
    packet[6] = flags
    before = device.dropped["flags"]
    reply = device.handle(bytes(packet), ("127.0.0.1", 9), link)
    if flags & 0xF8:
        assert reply is None and device.dropped["flags"] == before + 1
        return
    if reply is None:  # a pose the link refuses (NaN, a zero quaternion, ...): dropped for that
        assert device.dropped["flags"] == before
        return
    out = unpack_force(reply, 6)
    assert out["version"] == 2 and out["flags"] & 0x18 == (flags & 6) << 2
    assert len(out["force"]) == 6 * bool(flags & 2) + 4 * bool(flags & 4)
    if flags & 4:
        assert np.all(np.isfinite(out["contact"])) and not np.isnan(out["signed_distance"])


@pytest.fixture()
def device(ws):
    from irrt.devices.udp import UdpDevice

    _, link = ws.udp()
    d = UdpDevice(7, 6, port=0)
    d.start(link)
    yield d
    d.stop()


@FUZZ
@given(batch=st.lists(packets(), min_size=1, max_size=30))
def test_a_listening_device_answers_a_good_pose_after_any_burst(device, batch):
    """Over a real socket: a burst of generated datagrams, then a good pose, which is answered."""
    before = device.received + sum(device.dropped.values())
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as client:
        client.settimeout(10.0)
        for packet in batch:
            client.sendto(packet[:65000], device.address)
        client.sendto(
            pack_pose(np.array([-3.0, 0.0, 2.0, 0.0, 0.0, 0.0, 1.0]), seq=424242), device.address
        )
        while True:  # replies to valid members of the burst may come first
            seq = struct.unpack_from("<I", client.recv(1 << 16), 8)[0]
            if seq == 424242:
                break
    for _ in range(500):  # safety net: the counters are the device thread's
        if device.received + sum(device.dropped.values()) == before + len(batch) + 1:
            break
        time.sleep(0.01)
    assert device.received + sum(device.dropped.values()) == before + len(batch) + 1
