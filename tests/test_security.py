"""Security of the interactive session: where it listens, and where it writes.

- The viewer and the UDP device listen on loopback unless --allow-remote is
  given (then with a warning); other addresses are one InputError, exit 2.
- Every file the viewer writes (traces, saved sessions, exported paths) goes
  to the session's output folder, under a sanitised name: a crafted name
  from the panel's "file name" field or from a problem file cannot leave it.
- The viewer's HTTP server serves its client files only: traversal URLs are 404.
"""

from __future__ import annotations

import os
import socket

import numpy as np
import pytest

import irrt
from irrt.cli import main
from irrt.devices.udp import UdpDevice
from irrt.errors import InputError
from irrt.listen import check_host, is_loopback
from irrt.session_file import SUFFIX as SESSION_SUFFIX
from irrt.viewer import AppConfig, InteractiveApp
from irrt.viewer.outdir import OutputFolder, default_folder, safe_name

CRAFTED = [
    "../../etc/x",
    "/etc/passwd",
    "..",
    "sub/../../up",
    "a\0b\nc",
    "C:\\Windows\\x",
    "~/.ssh/authorized_keys",
    " ../x ",
]


# ------------------------------------------------------------------ listening
@pytest.mark.parametrize("host", ["127.0.0.1", "127.0.0.2", "::1", "[::1]", "localhost"])
def test_loopback_addresses_are_local(host):
    assert is_loopback(host) and check_host(host, False, "--host") is None


@pytest.mark.parametrize("host", ["0.0.0.0", "::", "", "192.168.1.10", "8.8.8.8"])
def test_other_addresses_need_allow_remote_and_then_warn(host):
    assert not is_loopback(host)
    with pytest.raises(InputError, match="--allow-remote") as e:
        check_host(host, False, "--udp-host")
    assert e.value.field == "--udp-host"
    assert "no authentication" in check_host(host, True, "--udp-host")
    assert "token" in check_host(host, True, "--host")  # the viewer asks for its token


@pytest.mark.parametrize("allow", [False, True])
def test_a_name_that_resolves_to_no_address_is_refused(allow):
    assert not is_loopback("no-such-host.invalid")
    with pytest.raises(InputError, match="no address has that name") as e:
        check_host("no-such-host.invalid", allow, "--udp-host")
    assert e.value.field == "--udp-host"


@pytest.mark.parametrize(
    "args", [["--host", "0.0.0.0"], ["--host", "::"], ["--device", "udp", "--udp-host", "0.0.0.0"]]
)
def test_interact_refuses_a_remote_address_without_allow_remote(args, capsys, tmp_path):
    assert main(["interact", "slot", "--port", "0", "--out", str(tmp_path), *args]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "--allow-remote" in err and args[-2] in err
    assert not os.listdir(tmp_path)  # refused before anything started or was written


def test_interact_listens_remotely_with_allow_remote_and_warns(capsys, tmp_path):
    code = main(["interact", "slot", "--host", "0.0.0.0", "--allow-remote", "--port", "0", "--duration", "0.5",
                 "--out", str(tmp_path / "out")])  # fmt: skip
    assert code == 0
    captured = capsys.readouterr()
    warnings = [line for line in captured.err.splitlines() if line.startswith("irrt: warning:")]
    assert len(warnings) == 1 and "--host 0.0.0.0" in warnings[0] and "token" in warnings[0]
    assert f"files go to {tmp_path / 'out'}/" in captured.out
    urls = [w for w in captured.out.split() if w.startswith("http://")]
    assert len(urls) == 1 and "/?token=" in urls[0]  # the token, printed once


def test_the_library_refuses_remote_addresses_too(slot):
    with pytest.raises(InputError, match="--allow-remote") as e:
        UdpDevice(3, 3, host="0.0.0.0", port=0)
    assert e.value.field == "--udp-host"
    device = UdpDevice(3, 3, host="0.0.0.0", port=0, allow_remote=True)
    try:
        assert device.address[0] == "0.0.0.0"
    finally:
        device.stop()
    with pytest.raises(InputError, match="--allow-remote") as e:
        InteractiveApp(AppConfig(problem=slot, host="0.0.0.0", port=0, record_dir=None))
    assert e.value.field == "--host"


def test_the_default_is_loopback_only(slot, tmp_path):
    app = InteractiveApp(AppConfig(problem=slot, port=0, record_dir=str(tmp_path)))
    try:
        assert app.server.get_host() == "127.0.0.1" and app.url.startswith("http://127.0.0.1:")
    finally:
        app.close()
    device = UdpDevice(3, 3, port=0)
    try:
        assert device.address[0] == "127.0.0.1"
    finally:
        device.stop()


# ------------------------------------------------------------------ names and the output folder
@pytest.mark.parametrize("name", CRAFTED)
def test_safe_names_have_no_separators_or_leading_dots(name):
    s = safe_name(name)
    assert (
        s
        and "/" not in s
        and "\\" not in s
        and not s.startswith(".")
        and s.isprintable()
        and os.path.basename(s) == s
    )


def test_safe_names_keep_ordinary_names_and_limit_the_length():
    assert safe_name("labyrinth-20260101-120000-run1") == "labyrinth-20260101-120000-run1"
    assert safe_name("../../etc/x") == "etc_x" and safe_name("/etc/passwd") == "etc_passwd"
    assert len(safe_name("x" * 1000)) == 120
    assert default_folder("../../evil").startswith(os.path.join("sessions", "evil-"))


def test_the_output_folder_refuses_a_planted_symbolic_link(tmp_path):
    out, outside = tmp_path / "out", tmp_path / "outside"
    out.mkdir()
    outside.mkdir()
    os.symlink(outside / "stolen.path", out / "evil.path")
    folder = OutputFolder(str(out))
    with pytest.raises(InputError, match="outside the session's output folder"):
        folder.file("evil", ".path")
    assert folder.file("fine", ".path") == str(out / "fine.path")


@pytest.fixture()
def app(slot, tmp_path):
    a = InteractiveApp(AppConfig(problem=slot, planner=irrt.IRRT(sampler="mag", sigma=0.5), port=0,
                                 record_dir=str(tmp_path / "session" / "out")))  # fmt: skip
    yield a
    a.close()


def files_under(root) -> set[str]:
    return {os.path.relpath(os.path.join(d, f), root) for d, _, fs in os.walk(root) for f in fs}


@pytest.mark.parametrize("name", CRAFTED)
def test_a_crafted_panel_file_name_cannot_leave_the_output_folder(app, tmp_path, name):
    """What the browser sends when someone types into the panel's "file name" field, then saves and exports."""
    app.panel.file_name.value = name
    assert app.save_session().startswith("saved ")
    app.path.show(np.stack([app.problem.start, app.problem.goal]))  # a path to export
    note = app.export_path(None)
    assert "saved `" in note, note
    out = tmp_path / "session" / "out"
    written = files_under(tmp_path)
    assert all(f.startswith(os.path.join("session", "out") + os.sep) for f in written), written
    stem = safe_name(name.strip())
    assert {f"{stem}{SESSION_SUFFIX}", f"{stem}.path"} <= set(os.listdir(out))
    assert not os.path.exists("/etc/x") or os.path.getmtime("/etc/x") < os.path.getmtime(out)


def test_a_problem_named_like_a_path_still_writes_inside(slot, tmp_path):
    import dataclasses

    evil = dataclasses.replace(
        slot, name="../../../evil"
    )  # as a .cfg's or .toml's `name` could set it
    a = InteractiveApp(AppConfig(problem=evil, port=0, record_dir=str(tmp_path / "out")))
    try:
        a.save_session()
    finally:
        a.close()
    assert all(f.startswith("out" + os.sep) for f in files_under(tmp_path)), files_under(tmp_path)
    assert any(f.startswith("evil-") and f.endswith(".trace") for f in os.listdir(tmp_path / "out"))


def test_without_an_output_folder_nothing_is_written(slot, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    a = InteractiveApp(AppConfig(problem=slot, port=0, record_dir=None))
    try:
        assert a.save_session().startswith("**not saved:** no output folder")
        a.path.show(np.stack([slot.start, slot.goal]))
        assert a.export_path(None) == "exported slot-run1.path (2 states)"  # a download only
    finally:
        a.close()
    assert files_under(tmp_path) == set()


# ------------------------------------------------------------------ the HTTP server
@pytest.mark.parametrize("target", ["/../../../../etc/passwd", "/%2e%2e/%2e%2e/%2e%2e/etc/passwd", "/..%2f..%2f..%2fetc%2fpasswd",
                                    "//etc/passwd", "/..\\..\\..\\etc\\passwd", "/static/../../../../etc/passwd"])  # fmt: skip
def test_the_viewer_serves_no_file_outside_its_client(app, target):
    host, port = "127.0.0.1", app.server.get_port()
    with socket.create_connection((host, port), timeout=10) as s:
        s.sendall(
            f"GET {target} HTTP/1.1\r\nHost: {host}:{port}\r\nConnection: close\r\n\r\n".encode()
        )
        reply = b""
        while chunk := s.recv(65536):
            reply += chunk
    status = reply.split(b"\r\n", 1)[0]
    assert b" 404 " in status or b" 400 " in status, status
    assert b"root:" not in reply
