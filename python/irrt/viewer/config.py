"""What ``irrt interact`` decides before its session starts (:class:`AppConfig`), and the port check."""

from __future__ import annotations

import errno
import socket
from dataclasses import dataclass, field

from irrt.devices import DeviceOptions
from irrt.errors import InputError
from irrt.interactive import IRRT
from irrt.problem import Problem


@dataclass
class AppConfig:
    """Everything ``irrt interact`` decides before the session starts."""

    problem: Problem
    planner: IRRT = field(default_factory=IRRT)
    seed: int = 0
    device: str = "viewer"
    device_options: DeviceOptions = field(default_factory=DeviceOptions)
    host: str = "127.0.0.1"
    port: int = 8080
    #: The session's output folder (:mod:`irrt.viewer.outdir`): the trace of each planner run (when
    #: ``record``), saved sessions and exported ``.path`` files; the viewer writes nowhere else.
    #: None: it writes no file (Export .path then only downloads).
    record_dir: str | None = "traces"
    record: bool = True
    #: Let ``host`` be an address other machines reach (``--allow-remote``; see :mod:`irrt.listen`).
    allow_remote: bool = False
    #: The access token of a remote viewer (``--token``; None: a random one, irrt.viewer.remote).
    token: str | None = None
    #: A saved session (docs/session-format.md) the first run continues; its
    #: parameters and seed replace ``planner`` and ``seed``, the device is its user.
    resume: str | None = None
    time_limit: float | None = None
    max_nodes: int | None = None
    #: At most this many planner iterations per second (``--planner-rate``; None: no cap).
    planner_rate: float | None = None
    #: I-RRT-Connect's threads (``--threads``; None: the cores this process may use, at most 2).
    threads: int | None = None
    update_hz: float = 10.0
    #: At most this many new nodes go to the browser per frame.
    max_frame_nodes: int = 1024
    label_refresh_s: float = 2.0


def check_port(host: str, port: int) -> None:
    """One clear InputError when ``host:port`` cannot be listened on (viser would silently take the next port)."""
    if port == 0:
        return
    if not 0 < port <= 65535:  # socket's bind raises OverflowError, which is no input error
        raise InputError(f"must be a port from 0 to 65535, got {port}", field="--port")
    s = socket.socket(socket.AF_INET6 if ":" in host else socket.AF_INET, socket.SOCK_STREAM)
    try:
        s.bind((host, port))
    except OSError as e:
        why = "the port is in use" if e.errno == errno.EADDRINUSE else e.strerror or str(e)
        raise InputError(
            f"cannot listen on {host}:{port}: {why} (choose another with --port, or --port 0 for any free one)",
            field="--port",
        ) from None
    finally:
        s.close()
