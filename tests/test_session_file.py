"""Save and resume: a resumed session continues bit for bit; bad files are refused naming them (docs/session-format.md)."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

import irrt

USER_PATH = np.array(
    [[-6.0, -5.0, np.pi / 2], [-3.0, 0.0, 0.0], [3.0, 0.0, 0.0], [6.0, 5.0, np.pi / 2]]
)
CFG = irrt.IRRT(sampler="mag", sigma=0.5)


@pytest.fixture()
def problem():
    # A problem of its own: validity checks are counted per problem.
    return irrt.load("slot")


def _user(speed: float = 0.001) -> irrt.SimulatedUser:
    return irrt.SimulatedUser(USER_PATH, speed=speed, jitter=0.05)


def _run(problem, n: int, user=None, seed: int = 3) -> irrt.Session:
    s = irrt.Session(problem, CFG, user=user or _user(), seed=seed, max_iterations=n).start()
    assert s.wait(120)
    return s


def _state(s: irrt.Session) -> dict:
    """Everything a session shows, as bytes (bit-for-bit comparison)."""
    nodes, fb = s.nodes(), s.feedback()
    out = {k: v.tobytes() for k, v in nodes.items() if isinstance(v, np.ndarray)}
    for k in ("fa", "fr", "com", "q_user"):
        out[k] = None if fb[k] is None else fb[k].tobytes()
    out.update(
        {
            k: fb[k]
            for k in ("iteration", "nodes", "extensions", "checks", "solved", "solved_at_iteration")
        }
    )
    return out


def test_run_save_load_run_equals_the_uninterrupted_run(problem, tmp_path):
    n, m = 1500, 1800
    whole = _state(_run(problem, n + m))
    assert not whole["solved"], "the test needs a run that is still growing at the end"
    first = _run(problem, n)
    info = first.save(tmp_path / "s.irrts")
    assert info["iterations"] == n and info["nodes"] == first.feedback()["nodes"]
    resumed = irrt.Session.load(tmp_path / "s.irrts", problem, max_iterations=m)
    assert resumed.planner == CFG and resumed.seed == 3
    assert isinstance(resumed.user, irrt.SimulatedUser) and resumed.user.speed == 0.001
    resumed.start()
    assert resumed.nodes()["states"].shape[0] >= info["nodes"], "the saved tree is shown at once"
    assert resumed.wait(120)
    assert resumed.result().iterations == m
    assert _state(resumed) == whole


def test_a_resumed_session_solves_where_the_uninterrupted_one_does(problem, tmp_path):
    whole = _run(problem, 200_000, user=_user(0.005)).result()
    assert whole.solved
    first = _run(problem, whole.iterations // 2, user=_user(0.005))
    first.save(tmp_path / "half.irrts")
    resumed = irrt.load_session(
        tmp_path / "half.irrts", max_iterations=200_000
    ).start()  # problem from the file
    assert resumed.problem.name == "slot"
    assert resumed.wait(120)
    r = resumed.result()
    assert r.solved and resumed.feedback()["solved_at_iteration"] == whole.iterations
    np.testing.assert_array_equal(r.path, whole.path)


def test_save_while_running_keeps_the_planner_going_and_resumes_a_live_user(problem, tmp_path):
    s = irrt.Session(problem, CFG, seed=1, max_iterations=50_000_000).start()
    s.set_user([-2.0, 3.0, 0.0])
    try:
        saves = [s.save(tmp_path / f"live{i}.irrts") for i in range(3)]
        assert [x["iterations"] for x in saves] == sorted(x["iterations"] for x in saves)
        for _ in range(2000):  # the planner goes on (a safety net, not a timing assertion)
            if s.feedback()["iteration"] > saves[-1]["iterations"] + 200:
                break
            s.wait(0.005)
        assert s.feedback()["iteration"] > saves[-1]["iterations"] + 200
        s.pause()
        paused = s.save(tmp_path / "paused.irrts")
        assert s.feedback()["paused"] and paused["iterations"] == s.feedback()["iteration"]
    finally:
        s.stop()
        s.wait(10)
    saved = s.nodes()
    r = irrt.Session.load(tmp_path / "paused.irrts", problem, max_iterations=500)
    assert r.user is None, "a live user has no model: the resumed session takes a device"
    r.start()
    assert r.wait(60)
    grown = r.nodes()
    k = paused["nodes"]
    assert grown["states"].shape[0] > k
    np.testing.assert_array_equal(grown["states"][:k], saved["states"][:k])
    assert r.feedback()["q_user"] is not None, "the live user's last state was saved"


def _saved(problem, tmp_path) -> bytes:
    path = tmp_path / "good.irrts"
    _run(problem, 300).save(path)
    return path.read_bytes()


def _refused(tmp_path, data: bytes, problem, kind: str, *words: str) -> None:
    path = tmp_path / "bad.irrts"
    path.write_bytes(data)
    with pytest.raises(irrt.SessionFileError) as e:
        irrt.Session.load(path, problem)
    assert e.value.kind == kind and e.value.file == str(path), str(e.value)
    assert str(e.value).startswith(str(path)), "the error names the file"
    for w in words:
        assert w in str(e.value), str(e.value)


def test_a_file_from_another_problem_is_refused(problem, tmp_path):
    data = _saved(problem, tmp_path)
    assert (
        irrt._core.NativeSavedSession.read(str(tmp_path / "good.irrts")).fingerprint
        == problem.fingerprint
    )
    assert irrt.load("slot").fingerprint == problem.fingerprint != irrt.load("keyhole").fingerprint
    _refused(tmp_path, data, irrt.load("keyhole"), "problem", "another problem 'slot'", "differs")
    moved = irrt.Problem.from_arrays(
        space="se2",
        bounds_low=problem.bounds[0],
        bounds_high=problem.bounds[1],
        robot=problem.robot_mesh,
        environment=problem.env_mesh,
        start=problem.start,
        goal=problem.goal + np.array([0.0, 0.0, 0.1]),
    )
    _refused(tmp_path, data, moved, "problem", "differs")


def test_a_newer_format_version_is_refused_naming_it(problem, tmp_path):
    data = bytearray(_saved(problem, tmp_path))
    data[8:12] = (99).to_bytes(4, "little")
    _refused(tmp_path, bytes(data), problem, "version", "version 99", "upgrade irrt")


def test_truncated_damaged_and_foreign_files_are_clear_errors(problem, tmp_path):
    data = _saved(problem, tmp_path)
    for cut in (len(data) - 1, len(data) // 2, 20):
        _refused(tmp_path, data[:cut], problem, "corrupt", "truncated")
    flipped = bytearray(data)
    flipped[len(data) // 2] ^= 0xFF
    _refused(tmp_path, bytes(flipped), problem, "corrupt", "checksum")
    _refused(tmp_path, b"# irrt-trace\n{}\n", problem, "format", "not an irrt session file")
    with pytest.raises(irrt.SessionFileError, match="cannot read") as e:
        irrt.Session.load(tmp_path / "missing.irrts", problem)
    assert e.value.kind == "io"


def test_load_without_a_problem_needs_one_it_can_find(problem, tmp_path):
    arrays = irrt.Problem.from_arrays(
        space="se2",
        bounds_low=problem.bounds[0],
        bounds_high=problem.bounds[1],
        robot=problem.robot_mesh,
        environment=problem.env_mesh,
        start=problem.start,
        goal=problem.goal,
    )
    s = irrt.Session(arrays, CFG, seed=1, max_iterations=50).start()
    s.wait(30)
    s.save(tmp_path / "arrays.irrts")
    with pytest.raises(irrt.SessionFileError, match="give the problem") as e:
        irrt.load_session(tmp_path / "arrays.irrts")
    assert e.value.kind == "problem"
    assert irrt.load_session(tmp_path / "arrays.irrts", arrays).saved.iterations == 50
    assert irrt.Session.load(tmp_path / "arrays.irrts", arrays).saved.iterations == 50


def _cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "irrt", *args], capture_output=True, text=True, timeout=300
    )


def test_cli_plan_saves_and_resumes_a_session(tmp_path):
    f = str(tmp_path / "cli.irrts")
    user = [
        "--planner",
        "irrt",
        "--sampler",
        "mag",
        "--sigma",
        "0.5",
        "--user-path",
        str(tmp_path / "u.path"),
        "--user-speed",
        "0.001",
        "--seed",
        "3",
    ]
    np.savetxt(tmp_path / "u.path", USER_PATH)
    a = _cli("plan", "slot", *user, "--max-iterations", "1000", "--save-session", f, "--json")
    assert a.returncode == 0, a.stderr
    assert json.loads(a.stdout)["iterations"] == 1000 and "saved session" in a.stderr
    b = _cli(
        "plan", "slot", "--planner", "irrt", "--resume", f, "--max-iterations", "700", "--json"
    )
    assert b.returncode == 0, b.stderr
    whole = _cli("plan", "slot", *user, "--max-iterations", "1700", "--json")
    resumed, uninterrupted = json.loads(b.stdout), json.loads(whole.stdout)
    assert resumed["iterations"] == 700 and resumed["nodes"] == uninterrupted["nodes"]
    assert resumed["extensions"] == uninterrupted["extensions"]
    bad = _cli("plan", "keyhole", "--planner", "irrt", "--resume", f, "--max-iterations", "10")
    assert bad.returncode == 2
    assert (
        bad.stderr.count("\n") == 1 and f in bad.stderr and "another problem" in bad.stderr
    ), bad.stderr
    mixed = _cli(
        "plan",
        "slot",
        "--planner",
        "irrt",
        "--resume",
        f,
        "--user-speed",
        "0.1",
        "--max-iterations",
        "10",
    )
    assert mixed.returncode == 2 and "--resume" in mixed.stderr, mixed.stderr


@pytest.mark.parametrize(
    "given",
    [
        ["--alpha", "0.5"],  # each equal to its default: given explicitly all the same
        ["--seed", "0"],
        ["--p", "10"],
        ["--sampler", "irrt"],
        ["--k", "1"],
        ["--collision-cost", "1"],
        ["--adaptive"],
        ["--no-adaptive"],
        ["--user-clock", "iterations"],
        ["--user-jitter", "0"],
        ["--alpha", "0.7"],
    ],
)
@pytest.mark.parametrize("command", ["plan", "interact"])
def test_resume_refuses_an_option_given_explicitly_even_at_its_default(command, given, capsys):
    from irrt.cli import main

    if command == "interact":
        pytest.importorskip("viser")
    assert main([command, "slot", "--resume", "never-read.irrts", *given]) == 2
    err = capsys.readouterr().err
    assert (
        err.count("\n") == 1 and "--resume" in err and f"drop {given[0].replace('no-', '')}" in err
    ), err


def test_resume_names_every_option_given(capsys):
    from irrt.cli import main

    assert main(["plan", "slot", "--resume", "f.irrts", "--seed", "0", "--alpha", "0.5"]) == 2
    assert "drop --seed, --alpha" in capsys.readouterr().err


def test_the_viewer_saves_a_running_session_and_interact_resumes_it(tmp_path):
    pytest.importorskip("viser")
    from irrt.viewer import AppConfig, InteractiveApp
    from irrt.viewer.browser import wait_for

    problem = irrt.load("slot")
    cfg = AppConfig(problem=problem, planner=CFG, seed=5, port=0, record_dir=str(tmp_path))
    app = InteractiveApp(cfg)
    try:
        wait_for(lambda: app.session.feedback()["nodes"] > 300, 20, "a tree")
        note = app.save_session()  # what the panel's "Save session" button does
        assert note.startswith("saved") and app.session_paths, note
        assert app.session.feedback()["finished"] is False, "saving does not stop the run"
    finally:
        app.close()
    saved = app.session_paths[0]
    assert saved.startswith(str(tmp_path)) and saved.endswith(".irrts")
    nodes = irrt.Session.load(saved, problem).saved.nodes
    again = InteractiveApp(
        AppConfig(problem=problem, port=0, record_dir=str(tmp_path), resume=saved)
    )
    try:
        assert (
            again.planner == CFG and again.config.seed == 5
        ), "parameters and seed come from the file"
        assert again.session.feedback()["nodes"] >= nodes
        wait_for(lambda: again.tree.count >= nodes, 20, "the resumed tree in the viewer")
    finally:
        again.close()
    with pytest.raises(irrt.SessionFileError, match="another problem"):
        InteractiveApp(
            AppConfig(problem=irrt.load("keyhole"), port=0, record_dir=None, resume=saved)
        )
