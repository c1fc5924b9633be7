"""A minimal external device driver for `irrt interact PROBLEM --device udp` (docs/devices.md).

Sends a pose at 500 Hz along a circle and prints the force irrt sends back
(gain · Fa). Start `irrt interact labyrinth --device udp` first, then run
python examples/04_udp_driver.py [PORT] (the --udp-port, default 5005).
"""

import math
import os
import socket
import struct
import sys
import time

SMOKE = os.environ.get("IRRT_EXAMPLE_BUDGET") == "smoke"  # tests/test_examples.py: small budgets
ADDRESS = ("127.0.0.1", int(sys.argv[1]) if len(sys.argv) > 1 else 5005)
sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
sock.settimeout(0.5)
t0 = time.monotonic()
for seq in range(250 if SMOKE else 5000):
    t = time.monotonic() - t0
    q = (6.0 + 2.0 * math.cos(0.5 * t), 5.0 + 2.0 * math.sin(0.5 * t), 0.0)  # x y theta
    sock.sendto(struct.pack("<4sBBBBId3d", b"IRRT", 1, 1, 0, 3, seq, t, *q), ADDRESS)
    try:
        reply = sock.recv(4096)
    except socket.timeout:
        sys.exit(f"no answer from {ADDRESS}: is `irrt interact ... --device udp` running?")
    _, _, _, flags, count, echo, _ = struct.unpack_from("<4sBBBBId", reply)
    iteration, nodes = struct.unpack_from("<QQ", reply, 20)
    force = struct.unpack_from(f"<{count}d", reply, 36)
    if seq % 500 == 0:
        print(
            f"seq {echo}: iteration {iteration}, {nodes} nodes, force {tuple(round(f, 3) for f in force)}, solved={bool(flags & 1)}"
        )
    time.sleep(0.002)
