"""Fuzzing the ``.path`` reader (irrt.io.pathfile) and validation of what it reads: states or an irrt error."""

from __future__ import annotations

import numpy as np
from fuzz_inputs import FUZZ, NASTY_NUMBERS, mutated, no_hang, run, ws  # noqa: F401  (fixtures)
from hypothesis import given
from hypothesis import strategies as st

from irrt.io.pathfile import normalize_quaternions, read_path

TOKENS = st.one_of(st.sampled_from(NASTY_NUMBERS), st.floats().map(repr), st.integers(-10, 10).map(str),
                   st.text(alphabet=" \t\r\x0b\x0c\x00#,;", max_size=2))  # fmt: skip


@st.composite
def generated_path(draw: st.DrawFn) -> bytes:
    """Rows of 0 to 9 tokens, separated by any whitespace (and stray separators)."""
    rows = draw(st.lists(st.lists(TOKENS, max_size=9), max_size=12))
    sep = draw(st.sampled_from([" ", "\t", "  "]))
    end = draw(st.sampled_from(["\n", "\r\n", "\n\n"]))
    return end.join(sep.join(r) for r in rows).encode("utf-8", "surrogatepass")


@FUZZ
@given(data=mutated("pathfile"))
def test_mutated_path_files_give_states_or_an_irrt_error(ws, data):
    run("pathfile", ws, data)


@FUZZ
@given(data=generated_path())
def test_generated_path_files_give_states_or_an_irrt_error(ws, data):
    run("pathfile", ws, data)


@FUZZ
@given(
    q=st.lists(st.floats(allow_nan=False, allow_infinity=False), min_size=4, max_size=4).filter(
        lambda q: max(map(abs, q)) > 1e-3
    )
)
def test_renormalised_quaternions_are_unit_or_identity(q):
    """Every finite quaternion comes out a unit quaternion (OMPL's rule, with huge ones scaled first)."""
    out = normalize_quaternions(np.array([q]))[0]
    assert abs(np.linalg.norm(out) - 1.0) < 1e-9
    m = max(map(abs, q))
    np.testing.assert_allclose(out, np.array(q) / m / np.linalg.norm(np.array(q) / m), atol=1e-6)


def test_a_huge_quaternion_in_a_path_file_is_its_rotation(ws):
    """Found by fuzzing: |q|^2 overflowed and the state came out with a zero quaternion ('out of bounds')."""
    states = read_path(ws.write("huge.path", b"0 0 2 0 0 1e200 0\n"), "se3")
    np.testing.assert_array_equal(states[0, 3:], [0.0, 0.0, 1.0, 0.0])
    assert ws.se3.validate_path(states).valid
