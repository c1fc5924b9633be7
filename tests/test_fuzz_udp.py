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

from irrt.devices.udp import HEADER, MAGIC, pack_pose

DOUBLES = st.one_of(st.floats(), st.sampled_from([1e300, -1e300, 5e-324, 0.0, -0.0, 1.0]))


@st.composite
def packets(draw: st.DrawFn) -> bytes:
    """A header with each field right or wrong, a body of doubles (NaN, inf, huge included), maybe the wrong length."""
    count = draw(st.sampled_from([7, 7, 7, 3, 0, 255]))
    flags = draw(st.sampled_from([0, 1, 2, 255]))
    head = HEADER.pack(draw(st.sampled_from([MAGIC, MAGIC, MAGIC, b"IRR\0"])), draw(st.sampled_from([1, 1, 0, 255])),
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
