"""Remote viewing with an access token: a gate in front of the viewer, as Jupyter's token.

With ``--allow-remote`` and a ``--host`` other machines reach, viser listens on 127.0.0.1 only and
this gate listens on ``--host:--port``. Every connection's first request is checked before a byte
reaches viser: ``?token=T`` in the URL (the link ``irrt interact`` prints once) is answered with a
redirect to the same page without it and a cookie (HttpOnly, SameSite=Strict) holding the token;
a request with the cookie is passed through, the connection then piped both ways as it is (a
WebSocket upgrade included: the browser sends the cookie with it). Anything else, a WebSocket
upgrade too, gets 403 Forbidden and is closed. Tokens are compared in constant time. Loopback
viewers have no gate and no token (this machine's users are trusted, as before).
"""

from __future__ import annotations

import asyncio
import hmac
import re
import secrets
import socket
import threading
from http.cookies import SimpleCookie
from urllib.parse import parse_qsl, urlencode, urlsplit, urlunsplit

__all__ = ["COOKIE", "TOKEN_PATTERN", "TokenGate", "new_token"]

COOKIE = "irrt_token"
#: A token a user may give (``--token``): 16 to 128 URL-safe characters.
TOKEN_PATTERN = re.compile(r"[A-Za-z0-9_-]{16,128}")
MAX_HEAD = 64 * 1024


def new_token() -> str:
    """A random token: 32 bytes of the OS's randomness, URL-safe."""
    return secrets.token_urlsafe(32)


class TokenGate:
    """Listens on ``(host, port)`` (bound in the constructor: OSError there), admits ``token``'s
    holders to 127.0.0.1:``upstream_port``."""

    def __init__(self, host: str, port: int, upstream_port: int, token: str) -> None:
        self.token = token
        self.upstream_port = upstream_port
        family = socket.AF_INET6 if ":" in host else socket.AF_INET
        self._sock = socket.socket(family, socket.SOCK_STREAM)
        self._sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        try:
            self._sock.bind((host.strip("[]"), port))
            self._sock.listen(64)
        except OSError:
            self._sock.close()
            raise
        self.port = int(self._sock.getsockname()[1])
        self.refused = 0  # requests answered 403 (tests read it)
        self._loop = asyncio.new_event_loop()
        self._ready = threading.Event()
        self._thread = threading.Thread(target=self._run, name="irrt-token-gate", daemon=True)
        self._thread.start()
        self._ready.wait(10.0)

    def _run(self) -> None:
        asyncio.set_event_loop(self._loop)
        self._server = self._loop.run_until_complete(
            asyncio.start_server(self._handle, sock=self._sock)
        )
        self._ready.set()
        self._loop.run_forever()

    def stop(self) -> None:
        def shutdown() -> None:
            self._server.close()
            self._loop.stop()

        if self._loop.is_running():
            self._loop.call_soon_threadsafe(shutdown)
            self._thread.join(timeout=5.0)

    # ------------------------------------------------------------ one connection
    async def _handle(self, reader: asyncio.StreamReader, writer: asyncio.StreamWriter) -> None:
        try:
            head = await asyncio.wait_for(reader.readuntil(b"\r\n\r\n"), timeout=30.0)
        except (
            asyncio.IncompleteReadError,
            asyncio.LimitOverrunError,
            TimeoutError,
            ConnectionError,
        ):
            writer.close()
            return
        if len(head) > MAX_HEAD:
            await self._refuse(writer, 431, "Request Header Fields Too Large")
            return
        target, cookie = _target_and_cookie(head)
        split = urlsplit(target)
        query = parse_qsl(split.query, keep_blank_values=True)
        given = next((v for k, v in query if k == "token"), None)
        if given is not None and self._valid(given) and not _is_upgrade(head):
            rest = urlencode([(k, v) for k, v in query if k != "token"])
            location = urlunsplit(("", "", split.path or "/", rest, ""))
            writer.write(
                b"HTTP/1.1 302 Found\r\n"
                + f"Location: {location}\r\n".encode()
                + f"Set-Cookie: {COOKIE}={self.token}; HttpOnly; SameSite=Strict; Path=/\r\n".encode()
                + b"Content-Length: 0\r\nConnection: close\r\n\r\n"
            )
            await _close(writer)
            return
        if not (cookie is not None and self._valid(cookie)) and not (given and self._valid(given)):
            await self._refuse(writer, 403, "Forbidden")
            return
        try:
            up_reader, up_writer = await asyncio.open_connection("127.0.0.1", self.upstream_port)
        except OSError:
            await self._refuse(writer, 502, "Bad Gateway")
            return
        up_writer.write(head)
        await asyncio.gather(_pipe(reader, up_writer), _pipe(up_reader, writer))

    def _valid(self, token: str) -> bool:
        return hmac.compare_digest(token.encode(), self.token.encode())

    async def _refuse(self, writer: asyncio.StreamWriter, code: int, reason: str) -> None:
        self.refused += 1
        body = (f"{code} {reason}: this irrt viewer needs the access token of the link that "
                "irrt interact printed\n").encode()  # fmt: skip
        writer.write(f"HTTP/1.1 {code} {reason}\r\nContent-Type: text/plain; charset=utf-8\r\n"
                     f"Content-Length: {len(body)}\r\nConnection: close\r\n\r\n".encode() + body)  # fmt: skip
        await _close(writer)


def _target_and_cookie(head: bytes) -> tuple[str, str | None]:
    lines = head.decode("latin-1").split("\r\n")
    parts = lines[0].split(" ")
    target = parts[1] if len(parts) == 3 else "/"
    cookie = None
    for line in lines[1:]:
        name, _, value = line.partition(":")
        if name.strip().lower() == "cookie":
            jar: SimpleCookie = SimpleCookie()
            try:
                jar.load(value.strip())
            except Exception:  # noqa: BLE001 - a malformed cookie header is no token
                continue
            if COOKIE in jar:
                cookie = jar[COOKIE].value
    return target, cookie


def _is_upgrade(head: bytes) -> bool:
    return b"\r\nupgrade:" in head.lower()


async def _pipe(reader: asyncio.StreamReader, writer: asyncio.StreamWriter) -> None:
    try:
        while data := await reader.read(1 << 16):
            writer.write(data)
            await writer.drain()
    except (ConnectionError, asyncio.CancelledError):
        pass
    finally:
        await _close(writer)


async def _close(writer: asyncio.StreamWriter) -> None:
    try:
        await writer.drain()
        writer.close()
        await writer.wait_closed()
    except (ConnectionError, OSError):
        pass
