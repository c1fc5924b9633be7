"""Fuzzing the OMPL.app ``.cfg`` reader (irrt.io.cfg, Problem.from_cfg): a problem or an irrt error, never another exception.

Besides the generated inputs, each bug the fuzzing found has its own test
(docs/reliability.md lists them).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from fuzz_inputs import FUZZ, NASTY_NUMBERS, mutated, no_hang, run, seeds, ws  # noqa: F401  (fixtures)
from hypothesis import given
from hypothesis import strategies as st

import irrt
from irrt.errors import InputError, MeshError

KEYS = ["name", "robot", "world", "start.x", "start.y", "start.z", "start.theta", "start.axis.x", "start.axis.y",
        "start.axis.z", "goal.x", "goal.y", "goal.z", "goal.theta", "goal.axis.x", "goal.axis.y", "goal.axis.z",
        "volume.min.x", "volume.min.y", "volume.min.z", "volume.max.x", "volume.max.y", "volume.max.z", "threshold",
        "longest_valid_segment_fraction", "sampler"]  # fmt: skip
VALUES = st.one_of(st.sampled_from(NASTY_NUMBERS), st.floats(allow_nan=True, allow_infinity=True).map(repr),
                   st.sampled_from(["robot.stl", "world.stl", "missing.stl", "robot.stl\0", "../robot.stl", "/", ".", "#x"]),
                   st.text(max_size=12))  # fmt: skip


@st.composite
def generated_cfg(draw: st.DrawFn) -> bytes:
    """A [problem] section of random keys and values over a valid SE(2) problem."""
    lines = seeds.SE2_CFG.split("\n")
    for _ in range(draw(st.integers(1, 6))):
        line = f"{draw(st.sampled_from(KEYS))} = {draw(VALUES)}"
        lines.insert(draw(st.integers(0, len(lines))), line)
    return "\n".join(lines).encode("utf-8", "surrogatepass")


@FUZZ
@given(data=mutated("cfg"))
def test_mutated_cfg_files_give_a_problem_or_an_irrt_error(ws, data):
    run("cfg", ws, data)


@FUZZ
@given(data=generated_cfg())
def test_generated_cfg_values_give_a_problem_or_an_irrt_error(ws, data):
    run("cfg", ws, data)


def cfg_with(ws, *lines: str) -> str:
    """The SE(2) seed with ``lines`` added to [problem] (later keys win, as in OMPL.app)."""
    text = seeds.SE2_CFG.replace("[planner]", "\n".join(lines) + "\n\n[planner]")
    return ws.write("case.cfg", text.encode())


def test_a_nul_in_a_mesh_name_is_an_input_error(ws):
    """Found by fuzzing: os.stat raised ValueError ('embedded null byte') out of the mesh cache."""
    with pytest.raises(MeshError, match="no such mesh file"):
        irrt.Problem.from_cfg(cfg_with(ws, "world = world.stl\0"))


@pytest.mark.parametrize(
    "lines", [("volume.min.x = -1e308", "volume.max.x = 1e308"), ("start.x = -1e200",)]
)
def test_bounds_with_an_infinite_extent_are_refused(ws, lines):
    """Found by fuzzing: an extent of inf made the validation step inf, so a path through the walls validated."""
    with pytest.raises(InputError, match="diagonal") as e:
        irrt.Problem.from_cfg(cfg_with(ws, *lines))
    assert e.value.field == "bounds"


@pytest.mark.parametrize("value", ["1e-300", "0", "-0.5", "nan", "2"])
def test_a_resolution_below_the_minimum_is_refused_naming_the_field(ws, value):
    """Found by fuzzing: 1e-300 made the segment count overflow into one that checks nothing (path 'valid')."""
    path = cfg_with(ws, f"longest_valid_segment_fraction = {value}")
    with pytest.raises(InputError, match=r"must be in \[1e-06, 1\]") as e:
        irrt.Problem.from_cfg(path)
    assert e.value.file == path and e.value.field == "problem.longest_valid_segment_fraction"
    problem = irrt.Problem.from_cfg(cfg_with(ws, "longest_valid_segment_fraction = 1e-6"))
    assert problem.native.resolution == 1e-6


def test_the_start_goal_motion_of_the_seed_is_invalid_and_stays_so(ws):
    """The check the two fixes above restore: the slot's straight start-goal motion hits the wall."""
    problem = irrt.Problem.from_cfg(cfg_with(ws))
    assert problem.validate_path(np.stack([problem.start, problem.goal])).kind == "motion"


def test_a_huge_rotation_axis_gives_the_rotation_about_it(ws):
    """Found by fuzzing: the axis' squares overflowed and the rotation became the identity."""
    text = seeds.SE3_CFG.replace("goal.axis.x = 1.0", "goal.axis.x = 1e200").replace(
        "goal.theta = 0.0", "goal.theta = 1.0"
    )
    problem = irrt.Problem.from_cfg(ws.write("axis.cfg", text.encode()))
    np.testing.assert_allclose(
        problem.goal[3:], [math.sin(0.5), 0.0, 0.0, math.cos(0.5)], atol=1e-15
    )
