"""The ``udp`` device: a local binary protocol for an external device driver (a haptic arm).

The driver sends POSE packets (a state, optionally a force) at up to 1 kHz
to irrt's UDP port; irrt answers each valid one, to the address it came
from, with a FORCE packet holding ``gain · Fa``. docs/devices.md is the
reference; in short, all little-endian::

    header (20 bytes)  magic "IRRT" | version u8 = 1 | kind u8 | flags u8 | count u8 | seq u32 | t f64
    POSE  (kind 1)     header, count = state_len; state: count f64;
                       flags bit 0: Fu follows (dimension f64, metric tangent at the state)
    FORCE (kind 2)     header, count = dimension, seq and t echo the pose;
                       flags bit 0 solved, bit 1 paused, bit 2 planner failed;
                       iteration u64 | nodes u64 | force: count f64

A malformed packet (short, wrong magic/version/kind/width/length, NaN, a
zero quaternion) is dropped and counted by reason; the first of each reason
is reported once on stderr. If the driver goes quiet for ``quiet_s``, the
user is held where it last was with ``Fu = 0``; quiet for ``lost_s``, the
driver is reported lost (stderr and the panel's status) and the session goes
on with that user state, until a valid pose arrives ("reconnected").
"""

from __future__ import annotations

import errno
import math
import socket
import struct
import sys
import threading
import time
from collections import Counter

import numpy as np

from irrt.devices.base import Device
from irrt.devices.link import UserLink
from irrt.errors import InputError, IrrtError
from irrt.listen import check_host

MAGIC = b"IRRT"
VERSION = 1
KIND_POSE = 1
KIND_FORCE = 2
HEADER = struct.Struct("<4sBBBBId")
FORCE_TAIL = struct.Struct("<QQ")
FLAG_FU = 1
FLAG_SOLVED, FLAG_PAUSED, FLAG_FAILED = 1, 2, 4


def pack_pose(
    q: np.ndarray, fu: np.ndarray | None = None, *, seq: int = 0, t: float = 0.0
) -> bytes:
    """A POSE packet (what a driver sends)."""
    q = np.asarray(q, dtype="<f8").reshape(-1)
    flags = FLAG_FU if fu is not None else 0
    body = q.tobytes() + (
        np.asarray(fu, dtype="<f8").reshape(-1).tobytes() if fu is not None else b""
    )
    return HEADER.pack(MAGIC, VERSION, KIND_POSE, flags, len(q), seq & 0xFFFFFFFF, float(t)) + body


def pack_force(
    force: np.ndarray, *, seq: int, t: float, iteration: int, nodes: int, flags: int
) -> bytes:
    """A FORCE packet (what irrt answers)."""
    f = np.asarray(force, dtype="<f8").reshape(-1)
    return (
        HEADER.pack(MAGIC, VERSION, KIND_FORCE, flags, len(f), seq & 0xFFFFFFFF, float(t))
        + FORCE_TAIL.pack(iteration, nodes)
        + f.tobytes()
    )


def unpack_force(data: bytes) -> dict:
    """A FORCE packet's fields (for drivers written in Python, and the tests)."""
    magic, version, kind, flags, count, seq, t = HEADER.unpack_from(data)
    if magic != MAGIC or version != VERSION or kind != KIND_FORCE:
        raise ValueError("not an irrt FORCE packet")
    iteration, nodes = FORCE_TAIL.unpack_from(data, HEADER.size)
    force = np.frombuffer(data, dtype="<f8", count=count, offset=HEADER.size + FORCE_TAIL.size)
    return {
        "seq": seq,
        "t": t,
        "flags": flags,
        "iteration": iteration,
        "nodes": nodes,
        "force": force.copy(),
    }


class MalformedPacket(InputError):
    """A packet irrt drops; ``reason`` is the counter it goes to."""

    def __init__(self, reason: str, detail: str) -> None:
        super().__init__(detail)
        self.reason = reason


def unpack_pose(
    data: bytes, state_len: int, dimension: int
) -> tuple[int, float, np.ndarray, np.ndarray | None]:
    """(seq, t, q, fu or None) of a POSE packet, or MalformedPacket."""
    if len(data) < HEADER.size:
        raise MalformedPacket(
            "short", f"{len(data)} bytes, shorter than the {HEADER.size}-byte header"
        )
    magic, version, kind, flags, count, seq, t = HEADER.unpack_from(data)
    if magic != MAGIC:
        raise MalformedPacket("magic", f"magic {magic!r}, expected {MAGIC!r}")
    if version != VERSION:
        raise MalformedPacket("version", f"protocol version {version}, this irrt speaks {VERSION}")
    if kind != KIND_POSE:
        raise MalformedPacket("kind", f"packet kind {kind}, expected {KIND_POSE} (POSE)")
    if count != state_len:
        raise MalformedPacket("width", f"a state of {count} values, this problem's has {state_len}")
    has_fu = bool(flags & FLAG_FU)
    expected = HEADER.size + 8 * (state_len + (dimension if has_fu else 0))
    if len(data) != expected:
        raise MalformedPacket("length", f"{len(data)} bytes, expected {expected}")
    values = np.frombuffer(data, dtype="<f8", offset=HEADER.size)
    if not np.all(np.isfinite(values)) or not np.isfinite(t):
        raise MalformedPacket("nan", "NaN or infinity in the packet")
    q = values[:state_len].astype(np.float64)
    if (
        state_len == 7 and math.hypot(*q[3:]) < 1e-9
    ):  # hypot: a huge quaternion's squares would overflow
        raise MalformedPacket("quaternion", "a zero quaternion")
    fu = values[state_len:].astype(np.float64) if has_fu else None
    return seq, float(t), q, fu


class UdpDevice(Device):
    """Listens for POSE packets on ``host:port`` and answers with ``gain · Fa``."""

    name = "udp"
    gives_force = True

    def __init__(self, state_len: int, dimension: int, *, host: str = "127.0.0.1", port: int = 5005, gain: float = 1.0, quiet_s: float = 0.25, lost_s: float = 1.0,
                 allow_remote: bool = False) -> None:  # fmt: skip
        check_host(
            host, allow_remote, "--udp-host"
        )  # another machine's driver only when asked for (irrt.listen)
        self.state_len, self.dimension = state_len, dimension
        self.gain = float(gain)
        self.quiet_s = quiet_s
        self.lost_s = max(lost_s, quiet_s)
        self.rate_hz = 1000.0
        self.dropped: Counter[str] = Counter()
        self.received = 0
        self.replies = 0
        self.peer: tuple[str, int] | None = None
        self._reported: set[str] = set()
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        try:
            self.sock.bind((host, port))
        except OSError as e:
            self.sock.close()
            why = "the port is in use" if e.errno == errno.EADDRINUSE else e.strerror or str(e)
            raise InputError(
                f"cannot listen on UDP {host}:{port}: {why} (choose another with --udp-port)",
                field="--udp-port",
            ) from None
        self.sock.settimeout(0.05)
        self.address = self.sock.getsockname()

    def start(self, link: UserLink) -> None:
        if self._thread is None:
            self._thread = threading.Thread(
                target=self._run, args=(link,), name="irrt-device-udp", daemon=True
            )
            self._thread.start()

    def _drop(self, e: MalformedPacket, peer: tuple[str, int]) -> None:
        self.dropped[e.reason] += 1
        if (
            e.reason not in self._reported
        ):  # one clear message per kind of defect, then only the counter
            self._reported.add(e.reason)
            print(
                f"irrt: udp: dropped a malformed packet from {peer[0]}:{peer[1]}: {e} (further ones are counted)",
                file=sys.stderr,
            )

    def _run(self, link: UserLink) -> None:
        last_valid = time.monotonic()
        held = False
        while not self._stop.is_set():
            try:
                data, peer = self.sock.recvfrom(65536)
            except socket.timeout:
                now = time.monotonic()
                if not held and link.latest is not None and now - last_valid > self.quiet_s:
                    held = True  # the driver went quiet: the user stays, and stops pushing
                    link.submit(link.latest.q, np.zeros(self.dimension), now=now)
                if held and self.peer is not None and now - last_valid > self.lost_s:
                    self.presence.lost(
                        f"no pose from the driver at {self.peer[0]}:{self.peer[1]} for {self.lost_s:g} s"
                    )
                continue
            except OSError:
                if self._stop.is_set():
                    return
                continue
            now = time.monotonic()
            reply = self.handle(data, peer, link, now=now)
            if reply is None:
                continue
            last_valid, held = now, False
            self.presence.back(f"reconnected (poses from {peer[0]}:{peer[1]} again)")
            try:
                self.sock.sendto(reply, peer)
                self.replies += 1
            except OSError:
                pass  # the driver's socket is gone; it will send again or not

    def handle(
        self, data: bytes, peer: tuple[str, int], link: UserLink, *, now: float | None = None
    ) -> bytes | None:
        """One datagram: the FORCE reply to a valid POSE, or None when it is dropped (and counted).

        Never raises for what a packet holds: a malformed one, or one the
        link refuses (e.g. a state that is finite but unusable), is dropped.
        """
        try:
            seq, t, q, fu = unpack_pose(data, self.state_len, self.dimension)
            fa = link.submit(q, fu, now=now)
        except MalformedPacket as e:
            self._drop(e, peer)
            return None
        except IrrtError as e:
            self._drop(MalformedPacket("value", str(e)), peer)
            return None
        self.received += 1
        self.peer = peer
        s = link.latest
        flags = (
            (FLAG_FAILED if link.failure else 0)
            | (FLAG_SOLVED if s and s.solved else 0)
            | (FLAG_PAUSED if s and s.paused else 0)
        )
        return pack_force(
            self.gain * fa,
            seq=seq,
            t=t,
            iteration=s.iteration if s else 0,
            nodes=s.nodes if s else 0,
            flags=flags,
        )

    def stop(self) -> None:
        self._stop.set()
        if self._thread is not None:
            self._thread.join(timeout=2.0)
            self._thread = None
        self.sock.close()

    def status(self) -> str:
        drops = sum(self.dropped.values())
        detail = ", ".join(f"{k} {v}" for k, v in sorted(self.dropped.items()))
        peer = f" from {self.peer[0]}:{self.peer[1]}" if self.peer else " (waiting for a driver)"
        line = (
            f"udp {self.address[0]}:{self.address[1]}{peer} · {self.received} poses · {drops} dropped"
            + (f" ({detail})" if drops else "")
        )
        return line + self.presence.describe()
