"""Remote viewing with a token (irrt.viewer.remote): 403 without it, WebSocket upgrades refused,
the token's link admitted through a cookie; loopback tokenless; the network options' bad input.
The browser half runs in Debian's Chromium (skipped without it or playwright)."""

from __future__ import annotations

import http.client

import pytest
import viser
import websockets
from websockets.sync.client import connect

import irrt
from irrt.cli import main
from irrt.viewer import AppConfig, InteractiveApp
from irrt.viewer import browser as B
from irrt.viewer.remote import COOKIE

SLOW = 30.0


@pytest.fixture
def remote_app(slot):
    app = InteractiveApp(
        AppConfig(problem=slot, host="0.0.0.0", port=0, allow_remote=True, record_dir=None)
    )
    app.toggle_pause()
    yield app
    app.close()


def _get(port: int, target: str, cookie: str | None = None) -> http.client.HTTPResponse:
    conn = http.client.HTTPConnection("127.0.0.1", port, timeout=10)
    conn.request("GET", target, headers={"Cookie": cookie} if cookie else {})
    response = conn.getresponse()
    response.read()
    conn.close()
    return response


def _ws(port: int, cookie: str | None = None):  # type: ignore[no-untyped-def]
    return connect(f"ws://127.0.0.1:{port}/", additional_headers={"Cookie": cookie} if cookie else {},
                   subprotocols=[f"viser-v{viser.__version__}"], open_timeout=10)  # fmt: skip


def test_without_the_token_403_and_no_websocket(remote_app):
    gate, token = remote_app.gate, remote_app.token
    assert gate is not None and token and remote_app.url.endswith(f"/?token={token}")
    assert len(token) >= 40  # 32 random bytes
    for target, cookie in (("/", None), ("/index.html", None), ("/?token=wrong", None),
                           ("/", f"{COOKIE}=wrong"), ("/", f"{COOKIE}={token[:-1]}")):  # fmt: skip
        assert _get(gate.port, target, cookie).status == 403
    with pytest.raises(websockets.exceptions.InvalidStatus) as e:
        _ws(gate.port).close()
    assert e.value.response.status_code == 403
    assert gate.refused == 6


def test_the_token_link_sets_a_cookie_that_admits_pages_and_the_websocket(remote_app):
    gate, token = remote_app.gate, remote_app.token
    first = _get(gate.port, f"/?token={token}")
    assert first.status == 302 and first.getheader("Location") == "/"
    cookie = first.getheader("Set-Cookie")
    assert (
        cookie.startswith(f"{COOKIE}={token};")
        and "HttpOnly" in cookie
        and "SameSite=Strict" in cookie
    )
    page = _get(gate.port, "/", f"{COOKIE}={token}")
    assert page.status == 200 and "html" in page.getheader("Content-Type")
    with _ws(gate.port, f"{COOKIE}={token}") as ws:
        assert ws.subprotocol == f"viser-v{viser.__version__}"
        assert isinstance(ws.recv(timeout=SLOW), bytes)  # viser's first message, through the gate
    assert gate.refused == 0


def test_loopback_is_tokenless(slot):
    app = InteractiveApp(AppConfig(problem=slot, port=0, record_dir=None))
    try:
        assert app.gate is None and app.token is None and "token" not in app.url
        assert _get(app.server.get_port(), "/").status == 200
    finally:
        app.close()


@pytest.mark.parametrize(("args", "field"), [
    (["--port", "99999"], "--port"), (["--port", "-1"], "--port"), (["--port", "http"], "--port"),
    (["--device", "udp", "--udp-port", "70000"], "--udp-port"),
    (["--host", "no-such-host.invalid", "--allow-remote"], "--host"),
    (["--device", "udp", "--udp-host", "no-such-host.invalid"], "--udp-host"),
    (["--host", "0.0.0.0", "--allow-remote", "--token", "short"], "--token"),
    (["--host", "0.0.0.0", "--allow-remote", "--token", "x" * 20 + "/?"], "--token"),
    (["--token", "a" * 20], "--token"),
])  # fmt: skip
def test_bad_network_options_are_one_line_and_exit_2(args, field, capsys, tmp_path):
    try:
        code = main(["interact", "slot", "--duration", "0.1", "--out", str(tmp_path / "o"), *args])
    except SystemExit as e:  # argparse's type errors
        code = e.code
    err = capsys.readouterr().err.strip()
    assert code == 2 and err.count("\n") == 0 and field in err, err
    assert not (tmp_path / "o").exists()


@pytest.mark.skipif(B.unavailable() is not None, reason=B.unavailable() or "")
def test_chromium_opens_the_token_link_and_is_refused_without_it(remote_app):
    gate = remote_app.gate
    with B.chromium() as browser:
        bare = browser.new_page()
        response = bare.goto(f"http://127.0.0.1:{gate.port}/")
        assert response.status == 403 and "access token" in bare.content()
        assert not remote_app.server.get_clients()
        page = browser.new_page()
        before = set(remote_app.server.get_clients())
        page.goto(remote_app.url.replace("0.0.0.0", "127.0.0.1"))
        B.wait_for(
            lambda: set(remote_app.server.get_clients()) - before, SLOW, "the browser to connect"
        )
        page.wait_for_selector("canvas", state="attached", timeout=SLOW * 1000)
        assert "token" not in page.url  # redirected: the token left the address bar for a cookie
        assert irrt  # the package under test
