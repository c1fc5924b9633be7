"""The ``udp`` device: a local binary protocol for an external device driver (a haptic arm).

The driver sends POSE packets (a state, optionally a force) at up to 1 kHz
to irrt's UDP port; irrt answers each valid one, to the address it came
from, with a FORCE packet. docs/devices.md is the reference; in short, all
little-endian::

    header (20 bytes)  magic "IRRT" | version u8 (1 or 2) | kind u8 | flags u8 | count u8 | seq u32 | t f64
    POSE  (kind 1)     header, count = state_len; state: count f64;
                       flags bit 0: Fu follows (dimension f64, metric tangent at the state);
                       version 2 only: bit 1 reply with Fa, bit 2 reply with the contact force,
                       bits 3-7 must be 0
    FORCE (kind 2)     header (the pose's version), seq and t echo the pose;
                       flags bit 0 solved, bit 1 paused, bit 2 planner failed;
                       iteration u64 | nodes u64 | count f64:
                       version 1: count = dimension, gain · Fa;
                       version 2: flags bit 3 Fa follows (dimension f64, gain · Fa), then
                       bit 4 contact follows (fx fy fz f64 in the environment frame and the
                       signed distance f64); count = dimension·[bit 3] + 4·[bit 4]

Protocol version 2 (issue 14) adds the contact force; a version-1 driver is
served exactly as before (its flags' other bits are ignored, as they were).
A version-2 driver chooses its reply in each POSE: Fa (bit 1), the contact
force (bit 2), both (Fa first), or neither (status only, count 0). The
contact force is :class:`irrt.devices.contact.ContactSpring`'s at the
pose the planner received (the problem's ``contact_force``; its band, gain
and saturation are the device's ``contact`` setting, scene-scaled by
default). It is computed only when asked for: a pose within the band costs
a band-limited distance query (~0.1 ms), a penetrating one the penetration
estimate (milliseconds), during which this thread answers no other pose.

A malformed packet (short, wrong magic/version/kind/width/length, NaN, a
zero quaternion, a version-2 reserved flag) is dropped and counted by
reason; the first of each reason is reported once on stderr. If the driver
goes quiet for ``quiet_s``, the user is held where it last was with ``Fu =
0``; quiet for ``lost_s``, the driver is reported lost (stderr and the
panel's status) and the session goes on with that user state, until a valid
pose arrives ("reconnected").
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
from irrt.devices.contact import ContactSpring
from irrt.devices.link import UserLink
from irrt.errors import InputError, IrrtError
from irrt.listen import check_host

MAGIC = b"IRRT"
VERSION = 2  #: the newest protocol version; every version in VERSIONS is served
VERSIONS = (1, 2)
KIND_POSE = 1
KIND_FORCE = 2
HEADER = struct.Struct("<4sBBBBId")
FORCE_TAIL = struct.Struct("<QQ")
FLAG_FU = 1
#: POSE flags of version 2: what the FORCE reply holds.
WANT_FA, WANT_CONTACT = 2, 4
POSE_FLAGS_V2 = FLAG_FU | WANT_FA | WANT_CONTACT
FLAG_SOLVED, FLAG_PAUSED, FLAG_FAILED = 1, 2, 4
#: FORCE flags of version 2: what follows the tail (Fa first, then the contact).
HAS_FA, HAS_CONTACT = 8, 16
CONTACT_LEN = 4  #: fx fy fz, signed distance


def pack_pose(q: np.ndarray, fu: np.ndarray | None = None, *, seq: int = 0, t: float = 0.0,
              version: int = 1, fa: bool = True, contact: bool = False) -> bytes:  # fmt: skip
    """A POSE packet (what a driver sends); version 2 asks for ``fa`` and/or ``contact``."""
    q = np.asarray(q, dtype="<f8").reshape(-1)
    flags = FLAG_FU if fu is not None else 0
    if version >= 2:
        flags |= (WANT_FA if fa else 0) | (WANT_CONTACT if contact else 0)
    body = q.tobytes() + (
        np.asarray(fu, dtype="<f8").reshape(-1).tobytes() if fu is not None else b""
    )
    return HEADER.pack(MAGIC, version, KIND_POSE, flags, len(q), seq & 0xFFFFFFFF, float(t)) + body


def pack_force(force: np.ndarray, *, seq: int, t: float, iteration: int, nodes: int, flags: int,
               version: int = 1) -> bytes:  # fmt: skip
    """A FORCE packet (what irrt answers): ``force`` is the payload after the tail."""
    f = np.asarray(force, dtype="<f8").reshape(-1)
    return (
        HEADER.pack(MAGIC, version, KIND_FORCE, flags, len(f), seq & 0xFFFFFFFF, float(t))
        + FORCE_TAIL.pack(iteration, nodes)
        + f.tobytes()
    )


def unpack_force(data: bytes, dimension: int | None = None) -> dict:
    """A FORCE packet's fields (for drivers written in Python, and the tests).

    ``force`` is the whole payload (version 1: ``gain · Fa``). Version 2 also
    gives ``fa`` (``dimension`` values; ``dimension`` defaults to the
    payload's length less the contact's), ``contact`` (3) and
    ``signed_distance``, each None when the reply does not hold it.
    """
    magic, version, kind, flags, count, seq, t = HEADER.unpack_from(data)
    if magic != MAGIC or version not in VERSIONS or kind != KIND_FORCE:
        raise ValueError("not an irrt FORCE packet")
    iteration, nodes = FORCE_TAIL.unpack_from(data, HEADER.size)
    force = np.frombuffer(data, dtype="<f8", count=count, offset=HEADER.size + FORCE_TAIL.size)
    out = {"version": version, "seq": seq, "t": t, "flags": flags, "iteration": iteration,
           "nodes": nodes, "force": force.copy()}  # fmt: skip
    if version >= 2:
        n_contact = CONTACT_LEN if flags & HAS_CONTACT else 0
        n_fa = (count - n_contact if dimension is None else dimension) if flags & HAS_FA else 0
        if n_fa + n_contact != count:
            raise ValueError(f"a FORCE payload of {count} values, expected {n_fa + n_contact}")
        contact = force[n_fa:]
        out["fa"] = force[:n_fa].copy() if flags & HAS_FA else None
        out["contact"] = contact[:3].copy() if n_contact else None
        out["signed_distance"] = float(contact[3]) if n_contact else None
    return out


class MalformedPacket(InputError):
    """A packet irrt drops; ``reason`` is the counter it goes to."""

    def __init__(self, reason: str, detail: str) -> None:
        super().__init__(detail)
        self.reason = reason


def unpack_pose(
    data: bytes, state_len: int, dimension: int
) -> tuple[int, float, np.ndarray, np.ndarray | None]:
    """(seq, t, q, fu or None) of a POSE packet, or MalformedPacket (see :func:`read_pose`)."""
    return read_pose(data, state_len, dimension)[2:]


def read_pose(
    data: bytes, state_len: int, dimension: int
) -> tuple[int, int, int, float, np.ndarray, np.ndarray | None]:
    """(version, flags, seq, t, q, fu or None) of a POSE packet, or MalformedPacket."""
    if len(data) < HEADER.size:
        raise MalformedPacket(
            "short", f"{len(data)} bytes, shorter than the {HEADER.size}-byte header"
        )
    magic, version, kind, flags, count, seq, t = HEADER.unpack_from(data)
    if magic != MAGIC:
        raise MalformedPacket("magic", f"magic {magic!r}, expected {MAGIC!r}")
    if version not in VERSIONS:
        speaks = " and ".join(str(v) for v in VERSIONS)
        raise MalformedPacket("version", f"protocol version {version}, this irrt speaks {speaks}")
    if kind != KIND_POSE:
        raise MalformedPacket("kind", f"packet kind {kind}, expected {KIND_POSE} (POSE)")
    if version >= 2 and flags & ~POSE_FLAGS_V2:
        raise MalformedPacket(
            "flags", f"POSE flags {flags:#04x}: bits 3-7 are reserved in version 2"
        )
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
    return version, flags, seq, float(t), q, fu


class UdpDevice(Device):
    """Listens for POSE packets on ``host:port`` and answers with ``gain · Fa``, the contact
    force (``contact``: its spring; the problem is the link's), or both."""

    name = "udp"
    gives_force = True

    def __init__(self, state_len: int, dimension: int, *, host: str = "127.0.0.1", port: int = 5005, gain: float = 1.0, quiet_s: float = 0.25, lost_s: float = 1.0,
                 allow_remote: bool = False, contact: ContactSpring = ContactSpring()) -> None:  # fmt: skip
        check_host(
            host, allow_remote, "--udp-host"
        )  # another machine's driver only when asked for (irrt.listen)
        self.state_len, self.dimension = state_len, dimension
        self.gain = float(gain)
        if not math.isfinite(self.gain):  # it scales Fa and, by default, the contact spring
            raise InputError(f"must be a finite number, got {gain}", field="--force-gain")
        self.contact = contact
        self.quiet_s = quiet_s
        self.lost_s = max(lost_s, quiet_s)
        self.rate_hz = 1000.0
        self.dropped: Counter[str] = Counter()
        self.received = 0
        self.contact_failures = 0  #: v2 poses answered without the contact they asked for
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
        self._say_once(
            e.reason,
            f"dropped a malformed packet from {peer[0]}:{peer[1]}: {e} (further ones are counted)",
        )

    def _say_once(self, reason: str, message: str) -> None:
        if (
            reason not in self._reported
        ):  # one clear message per kind of defect, then only the counter
            self._reported.add(reason)
            print(f"irrt: udp: {message}", file=sys.stderr)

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
            version, pose_flags, seq, t, q, fu = read_pose(data, self.state_len, self.dimension)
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
        payload = [self.gain * fa] if version == 1 else []  # version 2: what the pose asks for
        if version >= 2:
            if pose_flags & WANT_FA:
                flags |= HAS_FA
                payload.append(self.gain * fa)
            if pose_flags & WANT_CONTACT and s is not None:
                try:
                    force, signed = self.contact.force(link.problem, s.q, self.gain)
                except IrrtError as e:  # the reply then lacks flag 16: the driver sees no contact
                    self.contact_failures += 1
                    self._say_once(
                        "contact", f"no contact force for a pose (further ones counted): {e}"
                    )
                else:
                    flags |= HAS_CONTACT
                    payload.append(np.append(force, signed))
        return pack_force(
            np.concatenate(payload) if payload else np.zeros(0),
            seq=seq,
            t=t,
            iteration=s.iteration if s else 0,
            nodes=s.nodes if s else 0,
            flags=flags,
            version=version,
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
