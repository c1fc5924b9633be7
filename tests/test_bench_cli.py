"""`irrt bench`: planner specs, the terminal table, one log per problem, bad input."""

from __future__ import annotations

import pytest
from irrt.cli import main
from irrt.errors import InputError
from irrt.experiments.bench import PlannerSpec, parse_planners, user_of
from irrt.experiments.omplog import STATUS_CODES, format_value


def test_planner_specs_split_on_commas_with_option_continuation():
    specs = parse_planners(["rrt,irrt:sampler=mag,sigma=0.5,speed=0.01", "rrtconnect:range=3,irrt"])
    assert [s.label for s in specs] == [
        "rrt",
        "irrt:sampler=mag,sigma=0.5,speed=0.01",
        "rrtconnect:range=3.0",
        "irrt",
    ]
    assert specs[1].opts == {"sampler": "mag", "sigma": 0.5, "speed": 0.01}
    assert specs[0].ompl_name == "geometric_RRT" and specs[3].ompl_name == "geometric_IRRT"


@pytest.mark.parametrize(
    "text, message",
    [
        ("prm", "unknown planner 'prm'"),
        ("irrt:sampler=bogus", "unknown sampler 'bogus'"),
        ("rrtconnect:goal_bias=0.1", "unknown option 'goal_bias' for rrtconnect"),
        ("irrt:sigma=abc", "not a number"),
        ("irrt:sigma=nan", "finite"),
        ("sigma=1", "before any planner"),
        ("rrt,rrt", "given twice"),
        (",", "no planner given"),
        ("irrt:sigma", "expected KEY=VALUE"),
    ],
)
def test_bad_planner_specs(text, message):
    with pytest.raises(InputError, match=message):
        parse_planners(text)


def test_user_of_needs_a_speed_with_a_path():
    assert user_of(PlannerSpec("rrt"), "user", 0.1) == (None, None)
    assert user_of(PlannerSpec("irrt"), None, None) == (None, None)
    assert user_of(PlannerSpec("irrt", (("speed", 0.2),)), "user", 0.1) == ("user", 0.2)
    with pytest.raises(InputError, match="needs a positive speed"):
        user_of(PlannerSpec("irrt"), "user", None)


def test_an_irrt_spec_builds_its_users_jitter_and_leash():
    import irrt
    from irrt.experiments.bench import BenchTask, build

    (spec,) = parse_planners(["irrt:sampler=mag,speed=0.05,path=user,jitter=0.1,leash=0.5"])
    task = BenchTask(problem="analysis", planner=spec, run=0, seed=1, time_limit=None, max_iterations=10,
                     user_path="user", user_speed=0.05)  # fmt: skip
    _, user, _ = build(irrt.load("analysis"), task)
    assert (user.jitter, user.leash, user.speed) == (0.1, 0.5, 0.05)


def test_status_and_values_in_ompl_spelling():
    assert (
        STATUS_CODES["exact_solution"] == 6
        and STATUS_CODES["timeout"] == STATUS_CODES["iteration_limit"] == 4
    )
    assert [format_value(v) for v in (True, False, None, 0.1, float("nan"), 3)] == [
        "1",
        "0",
        "",
        "0.1",
        "nan",
        "3",
    ]


def test_two_problems_two_logs_and_a_table(tmp_path, capsys):
    log = tmp_path / "b.log"
    assert main(["bench", "slot", "analysis", "--planners", "rrtconnect", "--runs", "2", "--max-iterations", "3000",
                 "--log", str(log)]) == 0  # fmt: skip
    out = capsys.readouterr().out
    assert (
        (tmp_path / "b.slot.log").exists()
        and (tmp_path / "b.analysis.log").exists()
        and not log.exists()
    )
    assert "irrt bench" in out and "rrtconnect" in out and "/2" in out
    text = (tmp_path / "b.slot.log").read_text()
    assert (
        text.startswith("irrt version ") and "\nExperiment slot\n" in text and text.endswith(".\n")
    )


@pytest.mark.parametrize(
    "args, message",
    [
        (["analysis", "--planners", "prm"], "unknown planner"),
        (["analysis", "--planners", "irrt", "--user-path", "user"], "needs a positive speed"),
        (
            ["analysis", "--planners", "irrt", "--user-path", "nope", "--user-speed", "0.1"],
            "no such file or named user path",
        ),
        (
            ["analysis", "--planners", "rrt", "--user-speed", "0.1"],
            "--user-speed needs an irrt planner",
        ),
        (["nowhere", "--planners", "rrt"], "no such problem file"),
        (["analysis", "--planners", "rrt", "--log", "/no/such/dir/x.log"], "no such directory"),
    ],
)
def test_bad_input_is_one_line_exit_2(args, message, capsys):
    assert main(["bench", *args, "--runs", "1", "--max-iterations", "100"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and message in err[0], err


def _planner_blocks(text: str) -> dict[str, tuple[dict[str, str], list[dict[str, str]]]]:
    """OMPL log planner blocks: name -> (common properties, runs as {property: value})."""
    lines = text.splitlines()
    i = next(k for k, line in enumerate(lines) if line.endswith(" planners")) + 1
    blocks = {}
    while i < len(lines) and lines[i] != "":
        name, n_common = lines[i], int(lines[i + 1].split()[0])
        common = dict(line.split(" = ", 1) for line in lines[i + 2 : i + 2 + n_common])
        i += 2 + n_common
        n_props = int(lines[i].split()[0])
        props = lines[i + 1 : i + 1 + n_props]
        i += 1 + n_props
        n_runs = int(lines[i].split()[0])
        runs = [dict(zip(props, line.split("; "))) for line in lines[i + 1 : i + 1 + n_runs]]
        i += 1 + n_runs + 1  # the runs, then "."
        blocks[name] = (common, runs)
    return blocks


def test_a_recorded_user_trace_guides_the_irrt_runs(tmp_path, capsys):
    import irrt
    import irrt.devices.metric  # noqa: F401
    import numpy as np
    from fcl_reference import FclChecker
    from irrt.trace import load_user
    from test_trace_format import _slot_trace

    trace = tmp_path / "slot.trace"
    _slot_trace(trace)  # a user sweeping the slot's passage, written as a session records it
    log = tmp_path / "b.log"
    planners = "rrtconnect,irrt:sampler=mag,sigma=0.5"
    assert main(["bench", "slot", "--planners", planners, "--user-trace", str(trace), "--runs", "2",
                 "--max-iterations", "300000", "--seed", "5", "--log", str(log)]) == 0  # fmt: skip
    out = capsys.readouterr().out
    assert "irrt:sampler=mag,sigma=0.5 + trace slot.trace (iterations)" in out  # the table row
    blocks = _planner_blocks(log.read_text())
    common, runs = blocks["geometric_IRRT[sampler=mag,sigma=0.5]"]
    assert common["user_trace"] == str(trace) and common["user_clock"] == "iterations"
    assert common["user_path"] == "none" and common["sampler"] == "mag"
    assert "user_trace" not in blocks["geometric_RRTConnect"][0]
    # Each run is the run `irrt plan --user-trace` makes with the same seed, and its path is valid under FCL.
    slot = irrt.load("slot")
    user = load_user(slot, trace, "iterations")
    fcl = FclChecker(slot)
    for r, run in enumerate(runs):
        result = irrt.plan(
            slot, irrt.IRRT(sampler="mag", sigma=0.5), user=user, seed=5 + r, max_iterations=300000
        )
        assert (
            result.solved
            and run["solved BOOLEAN"] == "1"
            and run["correct solution BOOLEAN"] == "1"
        )
        assert (
            int(run["iterations INTEGER"]) == result.iterations
            and int(run["graph states INTEGER"]) == result.nodes
        )
        assert float(run["solution length REAL"]) == result.path_length
        assert fcl.path_is_valid(slot, result.path)
        alone = irrt.plan(
            slot, irrt.IRRT(sampler="mag", sigma=0.5), seed=5 + r, max_iterations=result.iterations
        )
        # The runs did follow the user: without it, the same seed does not solve on the same budget.
        assert not alone.solved
    # By seconds, as it happened: the same trace replayed on the wall clock.
    assert main(["bench", "slot", "--planners", "irrt:sampler=mag,sigma=0.5", "--user-trace", str(trace),
                 "--user-clock", "seconds", "--runs", "1", "--time-limit", "20", "--log", str(log)]) == 0  # fmt: skip
    common, runs = _planner_blocks(log.read_text())["geometric_IRRT[sampler=mag,sigma=0.5]"]
    assert (
        common["user_clock"] == "seconds"
        and runs[0]["solved BOOLEAN"] == "1"
        and runs[0]["correct solution BOOLEAN"] == "1"
    )
    assert np.isfinite(float(runs[0]["solution length REAL"]))


@pytest.mark.parametrize(
    "problem, args, message",
    [
        (
            "slot",
            ["--planners", "irrt", "--user-path", "user", "--user-speed", "0.1"],
            "drop --user-path/--user-speed",
        ),
        (
            "slot",
            ["--planners", "rrt,irrt:path=user,speed=0.1"],
            "--user-trace needs an irrt planner without a path=",
        ),
        (
            "keyhole",
            ["--planners", "irrt"],
            "cannot guide this se3 problem",
        ),  # the slot's trace is SE(2)
    ],
)
def test_bad_trace_options_are_one_line_exit_2(tmp_path, capsys, problem, args, message):
    from test_trace_format import _slot_trace

    trace = tmp_path / "slot.trace"
    _slot_trace(trace)
    assert (
        main(
            [
                "bench",
                problem,
                *args,
                "--user-trace",
                str(trace),
                "--runs",
                "1",
                "--max-iterations",
                "100",
            ]
        )
        == 2
    )
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and message in err[0], err


def test_user_clock_needs_a_trace(capsys):
    assert (
        main(
            [
                "bench",
                "slot",
                "--planners",
                "irrt",
                "--user-clock",
                "seconds",
                "--runs",
                "1",
                "--max-iterations",
                "100",
            ]
        )
        == 2
    )
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--user-clock needs --user-trace" in err[0], err
