"""User traces: the file format (docs/trace.md), its checks, and deterministic replay."""

from __future__ import annotations

import json

import numpy as np
import pytest

import irrt
from irrt.cli import main
from irrt.trace import TraceWriter, columns, read_trace

HEADER = {
    "problem": "slot",
    "source": "slot",
    "space": "se2",
    "seed": 3,
    "planner": {"sampler": "mag"},
    "device": "test",
    "rate_hz": 60.0,
    "fu_source": "velocity",
}


def write(path, rows, header=HEADER):
    w = TraceWriter(path, header)
    for t, it, q, fu in rows:
        w.append(t, it, np.array(q), np.array(fu))
    w.close({"solved": False})
    return w


def test_round_trip_keeps_every_value_exactly(tmp_path):
    rng = np.random.default_rng(1)
    rows = [(0.1 * i, 10 * i, rng.normal(size=3), rng.normal(size=3)) for i in range(50)]
    write(tmp_path / "a.trace", rows)
    tr = read_trace(tmp_path / "a.trace")
    assert tr.header["format"] == "irrt-trace" and tr.header["version"] == 1
    assert tr.header["seed"] == 3 and tr.header["planner"] == {"sampler": "mag"}
    assert tr.header["columns"] == columns("se2")
    np.testing.assert_array_equal(tr.times, [r[0] for r in rows])
    np.testing.assert_array_equal(tr.iterations, [r[1] for r in rows])
    np.testing.assert_array_equal(tr.states, np.array([r[2] for r in rows]))
    np.testing.assert_array_equal(tr.fu, np.array([r[3] for r in rows]))
    assert tr.footer == {"rows": 50, "samples": 50, "solved": False}


def test_a_still_user_keeps_only_the_ends_of_the_run(tmp_path):
    q, z = [1.0, 2.0, 0.5], [0.0, 0.0, 0.0]
    rows = (
        [(0.0, 0, [0.0, 0.0, 0.0], z)]
        + [(0.01 * i, i, q, z) for i in range(1, 500)]
        + [(5.0, 500, [2.0, 2.0, 0.5], z)]
    )
    w = write(tmp_path / "still.trace", rows)
    assert w.samples == 501 and w.rows == 4  # start, first still, last still, moved
    tr = read_trace(tmp_path / "still.trace")
    np.testing.assert_array_equal(tr.times, [0.0, 0.01, 4.99, 5.0])
    np.testing.assert_array_equal(tr.iterations, [0, 1, 499, 500])


def test_se3_trace_and_space_checks(tmp_path):
    header = dict(HEADER, space="se3", problem="keyhole")
    q = [0.0, 0.0, -5.0, 0.0, 0.0, 0.0, 1.0]
    write(
        tmp_path / "k.trace",
        [(0.0, 0, q, [0.0] * 6), (1.0, 100, [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 2.0], [0.1] * 6)],
        header,
    )
    tr = read_trace(tmp_path / "k.trace", irrt.load("keyhole"))
    np.testing.assert_allclose(tr.states[1, 3:], [0, 0, 0, 1])  # renormalised
    with pytest.raises(irrt.InputError, match="se3 problem .* cannot guide this se2 problem"):
        read_trace(tmp_path / "k.trace", irrt.load("slot"))


@pytest.mark.parametrize(
    "text, where, message",
    [
        ("hello\n", "line 1", "not an irrt trace"),
        ("# irrt-trace 2\n# {}\n", "line 1", "version 2"),
        ("# irrt-trace 1\n# {not json\n", "line 2", "not JSON"),
        ('# irrt-trace 1\n# {"space": "r7"}\n', "line 2", "unknown space"),
        ('# irrt-trace 1\n# {"space": "se2"}\n0 0 1 2 3 0 0\n', "line 3", "expected 8 numbers"),
        ('# irrt-trace 1\n# {"space": "se2"}\n0 0 1 2 nan 0 0 0\n', "line 3", "finite"),
        ('# irrt-trace 1\n# {"space": "se2"}\n0 0 1 2 x 0 0 0\n', "line 3", "not a number"),
        (
            '# irrt-trace 1\n# {"space": "se2"}\n1 5 1 2 3 0 0 0\n\n0.5 6 1 2 3 0 0 0\n',
            "line 5",
            "must not decrease",
        ),
        ('# irrt-trace 1\n# {"space": "se2"}\n1 2.5 1 2 3 0 0 0\n', "line 3", "integer"),
        ('# irrt-trace 1\n# {"space": "se2"}\n', None, "no samples"),
    ],
)
def test_malformed_files_name_the_file_and_line(tmp_path, text, where, message):
    path = tmp_path / "bad.trace"
    path.write_text(text)
    with pytest.raises(irrt.InputError, match=message) as e:
        read_trace(path)
    assert e.value.file == str(path)
    assert e.value.field == where or where is None


def test_missing_file_is_an_input_error(tmp_path):
    with pytest.raises(irrt.InputError, match="no such trace file"):
        read_trace(tmp_path / "nope.trace")


def _slot_trace(path):
    """A user sweeping the slot scene's passage, as a session would record it."""
    path_states = np.array(
        [[-6.0, -5.0, np.pi / 2], [-3.0, 0.0, 0.0], [3.0, 0.0, 0.0], [6.0, 5.0, np.pi / 2]]
    )
    user = irrt.SimulatedUser(path_states, speed=0.002)
    rows, its = [], np.arange(0, 12000, 50)
    cursor = irrt.devices.metric.PathCursor(irrt.load("slot"), path_states)
    for it in its:
        q = cursor.state_at(user.speed * it)
        rows.append((it / 1000.0, int(it), q, np.zeros(3)))
    write(path, rows)


def test_replay_by_iterations_is_deterministic(tmp_path, slot):
    import irrt.devices.metric  # noqa: F401

    _slot_trace(tmp_path / "slot.trace")
    user = irrt.trace.load_user(slot, tmp_path / "slot.trace", "iterations")
    a = irrt.plan(
        slot, irrt.IRRT(sampler="mag", sigma=0.5), user=user, seed=5, max_iterations=300_000
    )
    b = irrt.plan(
        slot, irrt.IRRT(sampler="mag", sigma=0.5), user=user, seed=5, max_iterations=300_000
    )
    assert a.solved, a.status
    assert a.iterations == b.iterations and np.array_equal(a.path, b.path)
    assert slot.validate_path(a.path).valid


def test_cli_plan_replays_a_trace(tmp_path, capsys):
    import irrt.devices.metric  # noqa: F401

    _slot_trace(tmp_path / "slot.trace")
    argv = ["plan", "slot", "--planner", "irrt", "--sampler", "mag", "--sigma", "0.5", "--seed", "5",
            "--user-trace", str(tmp_path / "slot.trace"), "--max-iterations", "300000", "--json"]  # fmt: skip
    assert main(argv) == 0
    first = json.loads(capsys.readouterr().out)
    assert main(argv) == 0
    second = json.loads(capsys.readouterr().out)
    assert (
        first["solved"]
        and first["iterations"] == second["iterations"]
        and first["path"] == second["path"]
    )
    assert main(argv[:-3] + ["--user-clock", "seconds", "--time-limit", "20", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["planner"] == "irrt"


@pytest.mark.parametrize(
    "extra, message",
    [
        (["--planner", "rrt"], "a simulated user needs --planner irrt"),
        (["--planner", "irrt", "--user-path", "x", "--user-speed", "1"], "drop --user-path"),
    ],
)
def test_cli_rejects_bad_trace_use_in_one_line(tmp_path, capsys, extra, message):
    _slot_trace(tmp_path / "slot.trace")
    code = main(
        [
            "plan",
            "slot",
            "--user-trace",
            str(tmp_path / "slot.trace"),
            "--max-iterations",
            "10",
            *extra,
        ]
    )
    err = capsys.readouterr().err
    assert code == 2 and message in err and len(err.strip().splitlines()) == 1


def test_cli_rejects_a_trace_of_another_space(tmp_path, capsys):
    _slot_trace(tmp_path / "slot.trace")
    code = main(
        [
            "plan",
            "keyhole",
            "--planner",
            "irrt",
            "--user-trace",
            str(tmp_path / "slot.trace"),
            "--max-iterations",
            "10",
        ]
    )
    err = capsys.readouterr().err
    assert (
        code == 2 and "cannot guide this se3 problem" in err and len(err.strip().splitlines()) == 1
    )
