"""The interactive app without a browser: streaming, panel actions (simplify, parameters on Reset tree), runs and traces, bad input."""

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

from fcl_reference import FclChecker  # noqa: E402


def test_the_viewer_streams_the_tree_and_records_each_run(tmp_path):
    problem = irrt.load("slot")
    app = InteractiveApp(
        AppConfig(
            problem=problem,
            planner=irrt.IRRT(sampler="mag", sigma=0.5),
            port=0,
            record_dir=str(tmp_path),
        )
    )
    try:
        assert app.url.startswith("http://127.0.0.1:")
        wait_for(lambda: app.tree.count > 500, 20, "nodes in the viewer")
        assert app.toggle_pause() is True
        wait_for(lambda: app.session.feedback()["paused"], 10, "the pause")
        app.session.wait(0.2)  # the planner publishes its last iteration as it parks
        n = len(app.session.nodes()["parents"])
        wait_for(lambda: app.tree.count == n, 10, "the viewer to catch up")
        app.device.set_pose(np.array([-5.0, -3.0, 1.5]))  # reachable by MAG from the start
        wait_for(
            lambda: app.link.latest is not None and app.link.latest.q[0] == -5.0,
            10,
            "the device sample",
        )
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
    problem = irrt.load("labyrinth")
    app = InteractiveApp(
        AppConfig(problem=problem, seed=1, port=0, record_dir=None, device="autopilot")
    )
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

        # Simplify, pressed in the panel: a shorter path, still valid under an independent (FCL) check.
        original = app.path.path.copy()
        assert app.panel.simplify.disabled is False
        app.panel.simplify.value = True  # what a click does: the button's callbacks run
        note = app.panel.path_note.content
        assert note.startswith("simplified: "), note
        short = app.path.path
        assert app.path.simplified and len(short) <= len(original)
        assert problem.path_length(short) <= problem.path_length(original)
        np.testing.assert_array_equal(short[[0, -1]], original[[0, -1]])
        assert FclChecker(problem).path_is_valid(problem, short)
        assert app.export_path(None).startswith("exported labyrinth-run1-simplified.path")
    finally:
        app.close()


def _fa_of_nearest(problem, q_user, nodes, p):
    """``Fa`` recomputed from the nodes: the label-weighted centre of the ``p`` nodes nearest to ``q_user`` (SE(2))."""
    d = np.array([problem.native.distance(q_user, q) for q in nodes["states"]])
    nearest = np.argsort(d, kind="stable")[:p]
    goal_d = np.array([problem.native.distance(q, problem.goal) for q in nodes["states"][nearest]])
    span = goal_d.max() - goal_d.min()
    rel = (
        (goal_d - goal_d.min()) / span if span > 0 else np.zeros_like(goal_d)
    )  # relative among the p nodes
    w = (1.0 - nodes["collision_labels"][nearest]) * (1.0 - 0.9 * rel) + 1e-3
    offsets = nodes["states"][nearest] - q_user
    offsets[:, 2] = (
        (offsets[:, 2] + np.pi) % (2 * np.pi) - np.pi
    ) * problem.robot_radius  # rotation as displacement
    return (w[:, None] * offsets).sum(0) / w.sum()


def test_changed_parameters_apply_on_reset_tree(tmp_path):
    problem = irrt.load("slot")
    app = InteractiveApp(
        AppConfig(
            problem=problem,
            planner=irrt.IRRT(sampler="mag", sigma=0.5),
            port=0,
            record_dir=str(tmp_path),
        )
    )
    try:
        panel = app.panel
        assert "apply on **Reset tree**" in panel.pending.content
        wait_for(
            lambda: "sampler mag · α 0.5 · σ 0.5 · p 10" in panel.readout.content, 20, "the readout"
        )
        wait_for(lambda: app.tree.count > 300, 20, "nodes of the first run")
        start = problem.start
        near = lambda states: np.hypot(states[:, 0] - start[0], states[:, 1] - start[1]) < 2.0  # noqa: E731
        assert (
            near(app.session.nodes()["states"]).mean() > 0.7
        )  # MAG around the still user at the start

        panel.sampler.value = "uniform"
        panel.alpha.value = 0.2
        panel.p.value = 3
        assert panel.pending.content.startswith("**pending:**")
        assert (
            "sampler mag → uniform" in panel.pending.content
            and "α 0.5 → 0.2" in panel.pending.content
        )
        assert (
            app.session.planner.sampler == "mag" and app.runs == 1
        )  # nothing applies before Reset tree

        panel.reset.value = True  # press Reset tree
        assert app.runs == 2
        assert (app.session.planner.sampler, app.session.planner.alpha, app.session.planner.p) == (
            "uniform",
            0.2,
            3,
        )
        assert "apply on **Reset tree**" in panel.pending.content
        wait_for(
            lambda: "sampler uniform · α 0.2 · σ 0.5 · p 3" in panel.readout.content,
            20,
            "the readout of run 2",
        )
        wait_for(lambda: app.tree.count > 400, 20, "nodes of the second run")
        app.session.pause()
        wait_for(lambda: app.session.feedback()["paused"], 10, "the pause")
        app.session.wait(0.2)
        fb, nodes = app.session.feedback(), app.session.nodes()
        # The native planner runs the new config: uniform samples leave the start's neighbourhood,
        # Fa is the centre of the p = 3 nearest nodes, and Fr = α Fu' + (1 − α) Fa' with a still user
        # (Fu = 0) and Fa' = Fa / its saturation (the range): the forces in one unit.
        assert near(nodes["states"]).mean() < 0.5
        np.testing.assert_allclose(fb["q_user"], start)
        np.testing.assert_allclose(fb["fa"], _fa_of_nearest(problem, start, nodes, 3), atol=1e-5)
        saturation = app.session.planner.native(0).resolved(problem.native)[2]
        np.testing.assert_allclose(fb["fr"], 0.8 * np.asarray(fb["fa"]) / saturation, atol=1e-9)
        app.session.resume()

        panel.sigma.value = (
            -1.0
        )  # below the widget's minimum: the planner refuses it, run 2 goes on
        panel.reset.value = True
        assert app.runs == 2 and panel.pending.content.startswith("**not applied:**")
    finally:
        app.close()
    second = read_trace(app.trace_paths[1], problem)
    assert {k: second.header["planner"][k] for k in ("sampler", "alpha", "p", "sigma")} == {
        "sampler": "uniform",
        "alpha": 0.2,
        "p": 3,
        "sigma": 0.5,
    }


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

    monkeypatch.setattr(
        sm,
        "open_spacemouse",
        lambda device=None: (_ for _ in ()).throw(
            irrt.InputError(
                "no SpaceMouse found (No connected or supported devices found.)", field="--device"
            )
        ),
    )
    assert main(["interact", "slot", "--device", "spacemouse", "--port", "0", "--no-record"]) == 2
    err = capsys.readouterr().err
    assert "no SpaceMouse found" in err and len(err.strip().splitlines()) == 1


def test_the_contact_layer_shows_clearance_closest_points_and_the_contact_force(tmp_path):
    problem = irrt.load("slot")  # the wall below the slot spans x in [-0.5, 0.5]
    app = InteractiveApp(AppConfig(problem=problem, planner=irrt.IRRT(sampler="mag", sigma=0.5), port=0,
                                   record_dir=str(tmp_path)))  # fmt: skip
    try:
        app.toggle_pause()
        band = app.contact.band
        near = np.array(
            [-2.6 - 0.4 * band, -5.0, 0.0]
        )  # the 4-long bar's tip 0.1 + 0.4 band from the wall
        app.device.set_pose(near)
        wait_for(lambda: app.contact.clearance is not None and app.contact.clearance < band, 10,
                 "the clearance of the pose near the wall")  # fmt: skip
        d = app.contact.clearance
        assert abs(d - (0.1 + 0.4 * band)) < 1e-6, (d, band)
        assert app.contact.in_band() and app.contact.segment.visible and app.contact.arrow.visible
        (a, b), = app.contact.segment.points  # fmt: skip
        assert abs(float(np.linalg.norm(a - b)) - d) < 1e-5 and abs(b[0] + 0.5) < 1e-6
        assert app.contact.force[0] < 0 and abs(app.contact.force[1]) < 1e-9  # away from the wall
        assert app.scene.user_mesh.color == (240, 210, 0)  # the contact-band colour
        assert "in contact band" in app.contact.readout()
        app.device.set_pose(np.array([-5.0, 3.0, np.pi / 2]))  # upright, 4 from every wall
        wait_for(lambda: app.contact.clearance is not None and app.contact.clearance > 3.5, 10,
                 "the clearance of the far pose")  # fmt: skip
        assert not app.contact.arrow.visible and not app.contact.segment.visible
        assert not app.contact.in_band() and float(np.linalg.norm(app.contact.force)) == 0.0
    finally:
        app.close()


def test_the_authority_slider_applies_at_once_and_keeps_the_trees(tmp_path):
    problem = irrt.load("slot")
    app = InteractiveApp(
        # Capped, so that the run is still going when the slider moves.
        AppConfig(problem=problem, planner=irrt.IRRTConnect(authority=1.0), port=0, record_dir=str(tmp_path),
                  planner_rate=2000.0)
    )  # fmt: skip
    try:
        panel = app.panel
        assert "Authority applies at once" in panel.pending.content
        wait_for(lambda: app.tree.count > 50, 20, "nodes of the first run")
        panel.authority.value = 0.25
        assert app.runs == 1, "no new run"
        assert not panel.pending.content.startswith("**pending:**")
        assert "authority 0.25" in app.readout.active
        session = app.session
        i0 = session.feedback()["iteration"]
        wait_for(
            lambda: session.feedback()["iteration"] > i0 + 100, 20, "iterations after the change"
        )
        session.pause()
        wait_for(lambda: session.feedback()["paused"], 10, "the pause")
        saved = session.save(tmp_path / "live.irrts")
        assert saved["iterations"] > i0
        resumed = irrt.Session.load(tmp_path / "live.irrts", problem)
        assert resumed.planner.authority == 0.25, "the saved session holds the new share"
        panel.reset.value = True  # the next run keeps the slider's value
        assert app.runs == 2 and app.session.planner.authority == 0.25
    finally:
        app.close()
