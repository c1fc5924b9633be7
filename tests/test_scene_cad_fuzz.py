"""Fuzzing the CAD import (irrt.cad): mutated STEP files, the product-tree walk, the options.

A mutated gearbox STEP gives a scene's problem or a one-line irrt error (OCCT runs in a child, so
a crash is an error too); the ``--goal`` and ``--deflection`` parsers give a value or a
ValueError; ``irrt scene from-cad`` with any option values exits 0 or 2 with one line.
"""

from __future__ import annotations

import pytest
from fuzz_inputs import FUZZ, NASTY_NUMBERS, mutated, run, ws  # noqa: F401  (fixtures)
from hypothesis import given, settings
from hypothesis import strategies as st

from irrt.cad.goal import Goal, parse_goal
from irrt.cad.reader import Deflection
from irrt.cli import main

#: A STEP read forks a child and tessellates: fewer examples than the text parsers.
CAD_FUZZ = settings(FUZZ, max_examples=min(FUZZ.max_examples, 40))
PIECES = st.sampled_from(["out:", "+", "-", "x", "y", "z", "w", ":", ",", "1", "0", "-1", "e", ".", " ",
                          "0.5", *NASTY_NUMBERS])  # fmt: skip
OPTION_TEXT = st.lists(PIECES, max_size=12).map("".join)


@CAD_FUZZ
@given(data=mutated("step"))
def test_mutated_step_files_give_a_problem_or_an_irrt_error(ws, data):  # noqa: F811 - the fixture
    run("step", ws, data)


@FUZZ
@given(text=OPTION_TEXT)
def test_goal_option_is_a_goal_or_a_value_error(text):
    try:
        goal = parse_goal(text)
    except ValueError as e:
        assert "\n" not in str(e)
        return
    assert isinstance(goal, Goal)
    assert (goal.axis is None) != (goal.displacement is None)
    if goal.displacement is not None:
        assert len(goal.displacement) == 7


@FUZZ
@given(text=OPTION_TEXT)
def test_deflection_option_is_positive_or_a_value_error(text):
    try:
        d = Deflection.parse(text)
    except ValueError as e:
        assert "\n" not in str(e)
        return
    assert d.linear > 0 and 0 < d.angular_deg < 180


@pytest.fixture(scope="module")
def gearbox_step(tmp_path_factory):
    from irrt.cad.demo import write_gearbox

    path = tmp_path_factory.mktemp("cadfuzz") / "gearbox.step"
    write_gearbox(path)
    return path


@CAD_FUZZ
@given(goal=OPTION_TEXT, deflection=OPTION_TEXT, part=st.sampled_from(["shaft", "housing", "", "x", "gearbox"]),
       leave=st.sampled_from(["0", "1", "-1", "nan", "1e300", "abc"]))  # fmt: skip
def test_from_cad_options_exit_0_or_2_with_one_line(gearbox_step, tmp_path_factory, capsys, goal, deflection, part, leave):  # fmt: skip
    out = tmp_path_factory.mktemp("o") / "s.toml"
    argv = ["scene", "from-cad", str(gearbox_step), "--part", part, f"--goal={goal}",
            f"--deflection={deflection}", f"--leave-contact={leave}", "--out", str(out)]  # fmt: skip
    try:
        code = main(argv)
    except SystemExit as e:  # argparse's own errors (one line, code 2)
        code = e.code
    err = capsys.readouterr().err
    assert code in (0, 2)
    if code == 2:
        assert err.count("\n") == 1 and not out.exists()
    else:
        assert out.exists()
