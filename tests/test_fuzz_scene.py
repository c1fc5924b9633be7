"""Fuzzing the ``.toml`` scene reader (irrt.scene): a problem or an irrt error, never another exception."""

from __future__ import annotations

import numpy as np
import pytest
from fuzz_inputs import FUZZ, NASTY_NUMBERS, mutated, no_hang, run, seeds, ws  # noqa: F401  (fixtures)
from hypothesis import given
from hypothesis import strategies as st

from irrt.errors import InputError
from irrt.scene.tomlfile import read_scene

SCALARS = st.one_of(st.sampled_from(NASTY_NUMBERS[:14]), st.integers(-3, 1 << 70).map(str),
                    st.floats(allow_nan=False, allow_infinity=False).map(repr), st.sampled_from(['"x"', "true", '""']))  # fmt: skip
VALUES = st.recursive(
    SCALARS,
    lambda inner: st.lists(inner, max_size=8).map(lambda v: f"[{', '.join(v)}]"),
    max_leaves=30,
)
PART_KEYS = ["type", "size", "min", "max", "radius", "radii", "length", "segments", "polygon", "z", "file", "scale",
             "vertices", "triangles", "position", "axis", "angle_deg", "name"]  # fmt: skip
TYPES = ['"box"', '"cylinder"', '"extrusion"', '"mesh"', '"triangles"', '"sphere"']


@st.composite
def generated_scene(draw: st.DrawFn) -> bytes:
    """The SE(3) seed with extra parts of random keys and values, and random top-level values."""
    text = seeds.SCENE_TOML
    for key in draw(
        st.lists(
            st.sampled_from(
                ["space", "start", "goal", "resolution", "rotation_weight", "goal_threshold"]
            ),
            max_size=2,
        )
    ):
        text = "\n".join(
            f"{key} = {draw(VALUES)}" if line.startswith(f"{key} =") else line
            for line in text.split("\n")
        )
    for _ in range(draw(st.integers(0, 3))):
        table = draw(st.sampled_from(["robot", "obstacles"]))
        body = [f"type = {draw(st.one_of(st.sampled_from(TYPES), VALUES, st.just('{dae = 1}')))}"]
        body += [
            f"{k} = {draw(VALUES)}"
            for k in draw(st.lists(st.sampled_from(PART_KEYS[1:]), max_size=4, unique=True))
        ]
        text = text.replace("[user_paths]", f"[[{table}]]\n" + "\n".join(body) + "\n\n[user_paths]")
    return text.encode()


@FUZZ
@given(data=mutated("scene"))
def test_mutated_scene_files_give_a_problem_or_an_irrt_error(ws, data):
    run("scene", ws, data)


@FUZZ
@given(data=generated_scene())
def test_generated_scene_parts_give_a_problem_or_an_irrt_error(ws, data):
    run("scene", ws, data)


def scene_with(ws, old: str, new: str) -> str:
    assert old in seeds.SCENE_TOML
    return ws.write(
        "case.toml", seeds.SCENE_TOML.replace(old, new).encode("utf-8", "surrogateescape")
    )


def test_a_scene_file_that_is_not_utf8_is_an_input_error(ws):
    """Found by fuzzing: tomllib's UnicodeDecodeError escaped read_scene."""
    path = ws.write(
        "latin1.toml", seeds.SCENE_TOML.replace('"every part type"', '"caf\xe9"').encode("latin-1")
    )
    with pytest.raises(InputError, match="not UTF-8") as e:
        read_scene(path)
    assert e.value.file == path


@pytest.mark.parametrize(("old", "new", "field"), [('type = "box"\nsize', 'type.dae = "x"\nsize', "robot[0].type"),
                                                   ('type = "box"\nsize', "type = [1]\nsize", "robot[0].type"),
                                                   ('space = "se3"', "space = {a = 1}", "space")])  # fmt: skip
def test_a_table_or_array_where_a_name_belongs_is_an_input_error(ws, old, new, field):
    """Found by atheris: `type.dae = ...` makes `type` a table, and `kind not in SCHEMA` raised TypeError (unhashable)."""
    path = scene_with(ws, old, new)
    with pytest.raises(InputError, match="must be") as e:
        read_scene(path)
    assert (e.value.file, e.value.field) == (path, field)


def test_a_box_too_small_to_halve_is_an_input_error(ws):
    """Found by hypothesis: size 5e-324 passed as positive, its half rounded to 0 and geometry.box's ValueError escaped."""
    path = scene_with(ws, "size = [0.2, 0.2, 0.2]", "size = [5e-324, 0.2, 0.2]")
    with pytest.raises(InputError, match="low < high") as e:
        read_scene(path)
    assert (e.value.file, e.value.field) == (path, "robot[0].size")


@pytest.mark.parametrize(("old", "new", "field"), [("radius = 0.05", "radius = 1e305", "robot[1].radius"),
                                                   ("[2.0, 2.0], [3.0, 2.0]", "[2.0, 2.0], [3e200, 2.0]", "obstacles[1].polygon")])  # fmt: skip
def test_huge_outlines_are_input_errors(ws, old, new, field):
    """Found by atheris: a cylinder of radius 1e305 squared its outline's size in Python floats: OverflowError."""
    path = scene_with(ws, old, new)
    with pytest.raises(InputError, match="beyond ±1e\\+50") as e:
        read_scene(path)
    assert (e.value.file, e.value.field) == (path, field)


@pytest.mark.parametrize("segments", ["8888888888888888", "1025", "2"])
def test_a_cylinder_needs_3_to_1024_segments(ws, segments):
    """Found by atheris: segments = 8888888888888888 asked numpy for 63 PiB (MemoryError)."""
    path = scene_with(ws, "segments = 8", f"segments = {segments}")
    with pytest.raises(InputError, match="from 3 to 1024") as e:
        read_scene(path)
    assert (e.value.file, e.value.field) == (path, "robot[1].segments")


def test_a_resolution_below_the_minimum_is_refused(ws):
    path = scene_with(ws, "resolution = 0.01", "resolution = 1e-300")
    with pytest.raises(InputError, match=r"must be in \[1e-06, 1\]") as e:
        read_scene(path)
    assert (e.value.file, e.value.field) == (path, "resolution")


def test_a_huge_start_quaternion_is_the_rotation_it_stands_for(ws):
    """Found by fuzzing: its squares overflowed, it was normalised to zero and the start reported 'in collision'."""
    path = scene_with(
        ws,
        "start = [-6.0, -5.0, 0.5, 0.0, 0.0, 0.0, 1.0]",
        "start = [-6.0, -5.0, 0.5, 0.0, 0.0, 0.0, 1e200]",
    )
    np.testing.assert_array_equal(
        read_scene(path).problem().start, [-6.0, -5.0, 0.5, 0.0, 0.0, 0.0, 1.0]
    )


@pytest.mark.parametrize(("old", "new"), [("size = [0.2, 0.2, 0.2]", "size = [1e60, 0.2, 0.2]"),
                                          ("size = [0.2, 0.2, 0.2]", "size = [1e-60, 0.2, 0.2]"),
                                          ('scale = [0.1, 0.1, 0.1]', "scale = 1e55")])  # fmt: skip
def test_parts_outside_the_collision_range_are_refused_naming_the_part(ws, old, new):
    path = scene_with(ws, old, new)
    with pytest.raises(InputError, match=r"coordinates must be within ±1e\+50") as e:
        read_scene(path)
    assert e.value.file == path and e.value.field == (
        "obstacles[3]" if "scale" in new else "robot[0]"
    )
