"""Which addresses irrt's servers may listen on: this machine only, unless remote access is asked for.

Whoever reaches the viewer (``irrt interact --host``) or the UDP device
(``--udp-host``) can drive the session, read its state and download its
paths; the UDP device has no authentication, and a viewer beyond loopback
asks for an access token (:mod:`irrt.viewer.remote`). They listen on 127.0.0.1 by default; any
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


def _resolves(host: str) -> bool:
    try:
        ipaddress.ip_address(host.strip("[]"))
        return True
    except ValueError:
        pass
    try:
        return bool(socket.getaddrinfo(host, None))
    except (socket.gaierror, UnicodeError, ValueError):
        return False


def check_host(host: str, allow_remote: bool, option: str) -> str | None:
    """None for a loopback ``host``; else an InputError naming ``option``, or with ``allow_remote`` the warning to print.

    A host that is no address and resolves to none is an InputError naming ``option`` too."""
    if host and not _resolves(host):
        raise InputError(f"{host!r} is not an address, and no address has that name", field=option)
    if is_loopback(host):
        return None
    if not allow_remote:
        raise InputError(f"{host or '(every interface)'!s} is reachable from other machines, and the session has no "
                         "authentication: add --allow-remote to listen there anyway", field=option)  # fmt: skip
    if option == "--host":  # the viewer: behind its token gate (irrt.viewer.remote)
        return (f"{option} {host or '(every interface)'}: listening beyond this machine; whoever has the link "
                "printed below (its token) can drive the session and download its paths (plain HTTP: use a "
                "trusted network or a tunnel)")  # fmt: skip
    return (f"{option} {host or '(every interface)'}: listening beyond this machine; anyone who can reach it can "
            "drive the session and download its paths (there is no authentication)")  # fmt: skip
