"""`irrt bench`: planner specs, the terminal table, one log per problem, bad input."""

from __future__ import annotations

import pytest
from irrt.cli import main
from irrt.errors import InputError
from irrt.experiments.bench import PlannerSpec, parse_planners, user_of
from irrt.experiments.omplog import STATUS_CODES, format_value


def test_planner_specs_split_on_commas_with_option_continuation():
    specs = parse_planners(["rrt,irrt:sampler=mag,sigma=0.5,speed=0.01", "rrtconnect:range=3,irrt"])
    assert [s.label for s in specs] == ["rrt", "irrt:sampler=mag,sigma=0.5,speed=0.01", "rrtconnect:range=3.0", "irrt"]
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


def test_status_and_values_in_ompl_spelling():
    assert STATUS_CODES["exact_solution"] == 6 and STATUS_CODES["timeout"] == STATUS_CODES["iteration_limit"] == 4
    assert [format_value(v) for v in (True, False, None, 0.1, float("nan"), 3)] == ["1", "0", "", "0.1", "nan", "3"]


def test_two_problems_two_logs_and_a_table(tmp_path, capsys):
    log = tmp_path / "b.log"
    assert main(["bench", "slot", "analysis", "--planners", "rrtconnect", "--runs", "2", "--max-iterations", "3000",
                 "--log", str(log)]) == 0  # fmt: skip
    out = capsys.readouterr().out
    assert (tmp_path / "b.slot.log").exists() and (tmp_path / "b.analysis.log").exists() and not log.exists()
    assert "irrt bench" in out and "rrtconnect" in out and "/2" in out
    text = (tmp_path / "b.slot.log").read_text()
    assert text.startswith("irrt version ") and "\nExperiment slot\n" in text and text.endswith(".\n")


@pytest.mark.parametrize(
    "args, message",
    [
        (["analysis", "--planners", "prm"], "unknown planner"),
        (["analysis", "--planners", "irrt", "--user-path", "user"], "needs a positive speed"),
        (["analysis", "--planners", "irrt", "--user-path", "nope", "--user-speed", "0.1"], "no such file or named user path"),
        (["analysis", "--planners", "rrt", "--user-speed", "0.1"], "--user-speed needs an irrt planner"),
        (["nowhere", "--planners", "rrt"], "no such problem file"),
        (["analysis", "--planners", "rrt", "--log", "/no/such/dir/x.log"], "no such directory"),
    ],
)
def test_bad_input_is_one_line_exit_2(args, message, capsys):
    assert main(["bench", *args, "--runs", "1", "--max-iterations", "100"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and message in err[0], err
