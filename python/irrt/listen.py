"""Which addresses irrt's servers may listen on: this machine only, unless remote access is asked for.

The viewer (``irrt interact --host``) and the UDP device (``--udp-host``)
have no authentication: whoever reaches them can drive the session, read
its state and download its paths. They listen on 127.0.0.1 by default; any
address that is not loopback (``0.0.0.0``, ``::``, a LAN address, a host
name that resolves to one) is refused unless the caller says
``allow_remote`` (``--allow-remote`` on the command line), and is then
worth a warning, which :func:`check_host` returns.
"""

from __future__ import annotations

import ipaddress
import socket

from irrt.errors import InputError


def is_loopback(host: str) -> bool:
    """Whether listening on ``host`` reaches this machine only (every address a name resolves to is loopback)."""
    if not host:
        return False  # "" listens on every interface
    try:
        return ipaddress.ip_address(host.strip("[]")).is_loopback
    except ValueError:
        pass
    try:
        infos = socket.getaddrinfo(host, None)
    except (socket.gaierror, UnicodeError, ValueError):
        return False
    return bool(infos) and all(
        ipaddress.ip_address(str(info[4][0]).partition("%")[0]).is_loopback for info in infos
    )


def check_host(host: str, allow_remote: bool, option: str) -> str | None:
    """None for a loopback ``host``; else an InputError naming ``option``, or with ``allow_remote`` the warning to print."""
    if is_loopback(host):
        return None
    if not allow_remote:
        raise InputError(f"{host or '(every interface)'!s} is reachable from other machines, and the session has no "
                         "authentication: add --allow-remote to listen there anyway", field=option)  # fmt: skip
    return (f"{option} {host or '(every interface)'}: listening beyond this machine; anyone who can reach it can "
            "drive the session and download its paths (there is no authentication)")  # fmt: skip
