"""The interactive app without a browser: streaming, panel actions, runs and traces, bad input."""

from __future__ import annotations

import socket

import numpy as np
import pytest

pytest.importorskip("viser")

import irrt  # noqa: E402
from irrt.cli import main  # noqa: E402
from irrt.io.pathfile import read_path  # noqa: E402
from irrt.trace import read_trace  # noqa: E402
from irrt.viewer import AppConfig, InteractiveApp  # noqa: E402
from irrt.viewer.browser import wait_for  # noqa: E402


def test_the_viewer_streams_the_tree_and_records_each_run(tmp_path):
    problem = irrt.Problem.load("slot")
    app = InteractiveApp(AppConfig(problem=problem, planner=irrt.IRRT(sampler="mag", sigma=0.5), port=0, record_dir=str(tmp_path)))
    try:
        assert app.url.startswith("http://127.0.0.1:")
        wait_for(lambda: app.tree.count > 500, 20, "nodes in the viewer")
        assert app.toggle_pause() is True
        wait_for(lambda: app.session.feedback()["paused"], 10, "the pause")
        app.session.wait(0.2)  # the planner publishes its last iteration as it parks
        n = len(app.session.nodes()["parents"])
        wait_for(lambda: app.tree.count == n, 10, "the viewer to catch up")
        app.device.set_pose(np.array([-5.0, -3.0, 1.5]))  # reachable by MAG from the start
        wait_for(lambda: app.link.latest is not None and app.link.latest.q[0] == -5.0, 10, "the device sample")
        assert app.toggle_pause() is False
        app.reset()
        assert app.runs == 2 and app.tree.count <= app.session.feedback()["nodes"]
        wait_for(lambda: app.tree.count > 100, 20, "nodes of the second run")
    finally:
        app.close()
    assert len(app.trace_paths) == 2
    first = read_trace(app.trace_paths[0], problem)
    assert first.header["planner"]["sampler"] == "mag" and first.header["device"] == "viewer"
    assert first.footer is not None and first.footer["nodes"] >= n
    assert np.any(np.isclose(first.states[:, 0], -5.0))


def test_a_solved_run_shows_plays_and_exports_the_path(tmp_path):
    problem = irrt.Problem.load("labyrinth")
    app = InteractiveApp(AppConfig(problem=problem, seed=1, port=0, record_dir=None, device="autopilot"))
    try:
        wait_for(lambda: app.path.path is not None, 60, "the solution path")
        assert app.play_path() is True
        wait_for(lambda: app.path._s > 0, 10, "the animation to move")
        message = app.export_path(None)
        assert message.startswith("exported labyrinth-run1.path")
        from irrt.viewer.playback import path_text

        (tmp_path / "p.path").write_text(path_text(app.path.path))
        np.testing.assert_array_equal(read_path(tmp_path / "p.path", "se2"), app.path.path)
        assert problem.validate_path(app.path.path).valid
        assert app.panel.export.disabled is False
    finally:
        app.close()


def test_bad_input_is_one_line_and_exit_2(capsys):
    assert main(["interact", "labyrinth", "--device", "joystick"]) == 2
    err = capsys.readouterr().err
    assert "unknown device 'joystick'" in err and len(err.strip().splitlines()) == 1
    holder = socket.socket()
    holder.bind(("127.0.0.1", 0))
    holder.listen()
    try:
        port = holder.getsockname()[1]
        assert main(["interact", "slot", "--port", str(port), "--no-record"]) == 2
        err = capsys.readouterr().err
        assert f"127.0.0.1:{port}: the port is in use" in err and len(err.strip().splitlines()) == 1
    finally:
        holder.close()
    assert main(["interact", "slot", "--device", "autopilot", "--no-record"]) == 2
    assert "no named user path" in capsys.readouterr().err


def test_a_missing_spacemouse_is_one_line_and_exit_2(capsys, monkeypatch):
    import irrt.devices.spacemouse as sm

    monkeypatch.setattr(sm, "open_spacemouse", lambda device=None: (_ for _ in ()).throw(irrt.InputError("no SpaceMouse found (No connected or supported devices found.)", field="--device")))
    assert main(["interact", "slot", "--device", "spacemouse", "--port", "0", "--no-record"]) == 2
    err = capsys.readouterr().err
    assert "no SpaceMouse found" in err and len(err.strip().splitlines()) == 1
