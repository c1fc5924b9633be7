"""``.path`` files: exact round trips, errors with line numbers, OMPL's quaternion renormalisation."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from conftest import omplapp_cfg
from irrt.errors import InputError
from irrt.io.pathfile import normalize_quaternions, read_path, write_path

finite = st.floats(allow_nan=False, allow_infinity=False, width=64)
state_arrays = st.sampled_from([3, 7]).flatmap(
    lambda k: arrays(np.float64, st.tuples(st.integers(0, 20), st.just(k)), elements=finite)
)


@settings(max_examples=60, deadline=None)
@given(state_arrays)
def test_round_trip_is_exact(tmp_path_factory, states):
    path = tmp_path_factory.mktemp("p") / "states.path"
    write_path(path, states)
    space = "se2" if states.shape[1] == 3 else "se3"
    back = read_path(path, space, renormalize=False)
    assert back.shape == states.shape and back.dtype == np.float64
    assert np.array_equal(
        back.view(np.uint64), states.view(np.uint64)
    )  # bit for bit, -0.0 included
    if space == "se3":
        renormalised = read_path(path, space)
        assert np.array_equal(renormalised[:, :3], states[:, :3])
        assert np.array_equal(renormalised[:, 3:], normalize_quaternions(states[:, 3:]))


def test_blank_lines_are_skipped_and_quaternions_renormalised(tmp_path):
    path = tmp_path / "a.path"
    path.write_text("\n1 2 3 0 0 0 2\n   \n4 5 6 0.5 0.5 0.5 0.5000000001\n\t\n7 8 9 0 0 0 0\n")
    states = read_path(path, "se3")
    assert states.shape == (3, 7)
    assert states[0].tolist() == [1, 2, 3, 0, 0, 0, 1]  # far from unit: divided by its norm
    nrmsq = 0.75 + 0.5000000001**2  # near unit: OMPL's first-order scale 2 / (1 + |q|^2)
    assert states[1, 3:].tolist() == [
        v * (2.0 / (1.0 + nrmsq)) for v in (0.5, 0.5, 0.5, 0.5000000001)
    ]
    assert states[2, 3:].tolist() == [0, 0, 0, 1]  # (almost) zero: identity
    assert np.allclose(np.linalg.norm(states[:, 3:], axis=1), 1)
    se2 = tmp_path / "b.path"
    se2.write_text("1 2 3.5\n\n-0.0 1e-300 -3.141592653589793\n")
    assert read_path(se2, "se2").tolist() == [[1, 2, 3.5], [0, 1e-300, -3.141592653589793]]


@pytest.mark.parametrize(
    "text, space, line, what",
    [
        ("1 2 3\n1 2\n", "se2", 2, "expected 3"),
        ("1 2 3 4\n", "se2", 1, "expected 3"),
        ("\n\n1 2 3 0 0 0\n", "se3", 3, "expected 7"),
        ("1 2 3\n1 2 x\n", "se2", 2, "not a number"),
        ("1 2 0x10\n", "se2", 1, "not a number"),
        ("1 2 3\n\n1 nan 3\n", "se2", 3, "not a number"),
        ("1 2 3\n1 2 1e999\n", "se2", 2, "not a finite number"),
        ("1 2 3 0 0 0 1\n1 2 3 0 0 0 inf\n", "se3", 2, "not a number"),
    ],
)
def test_bad_lines_raise_input_errors_with_line_numbers(tmp_path, text, space, line, what):
    path = tmp_path / "bad.path"
    path.write_text(text)
    with pytest.raises(InputError, match=what) as err:
        read_path(path, space)
    assert err.value.field == f"line {line}" and err.value.file == str(path)
    assert str(path) in str(err.value) and f"line {line}" in str(err.value)


def test_file_and_argument_errors(tmp_path):
    with pytest.raises(InputError, match="no such path file"):
        read_path(tmp_path / "missing.path", "se2")
    with pytest.raises(InputError, match="space"):
        read_path(tmp_path / "missing.path", "se4")
    with pytest.raises(InputError, match="shape"):
        write_path(tmp_path / "w.path", np.zeros((2, 4)))
    with pytest.raises(InputError, match="finite"):
        write_path(tmp_path / "w.path", np.array([[0.0, np.nan, 0.0]]))
    empty = tmp_path / "empty.path"
    empty.write_text("\n")
    assert read_path(empty, "se3").shape == (0, 7)


def test_write_uses_full_precision(tmp_path):
    path = tmp_path / "p.path"
    write_path(path, [[0.1, 1 / 3, -2.5e-310]])
    assert path.read_text() == "0.1 0.3333333333333333 -2.5e-310\n"


def test_normalize_quaternions_matches_ompl_enforce_bounds():
    q = np.array(
        [
            [0.0, 0.0, 0.0, 1.0],
            [1.0, 1.0, 1.0, 1.0],
            [0.0, 0.0, 0.0, 1e-4],
            [0.0, 0.0, 0.0, 1.00000001],
        ]
    )
    out = normalize_quaternions(q)
    assert out[0].tolist() == [0, 0, 0, 1] and out[1].tolist() == [0.5, 0.5, 0.5, 0.5]
    assert out[2].tolist() == [0, 0, 0, 1]  # |q|^2 < 1e-6
    assert out[3, 3] == 1.00000001 * (2.0 / (1.0 + 1.00000001**2))  # first order, not 1 / |q|


@pytest.mark.parametrize(
    "rel, space",
    [("3D/alpha-1.5.path", "se3"), ("3D/Apartment.path", "se3"), ("2D/Barriers.path", "se2"),
     ("2D/Maze_planar.path", "se2"), ("3D/cubicles.path", "se3")],
)  # fmt: skip
def test_shared_paths_load(rel, space):
    path = omplapp_cfg(rel)  # skips when the shared folder is absent
    states = read_path(path, space)
    raw = [line.split() for line in path.read_text().splitlines() if line.strip()]
    assert states.shape == (len(raw), 3 if space == "se2" else 7) and len(raw) > 1
    assert np.array_equal(states[:, :3], np.array(raw, float)[:, :3])
    if space == "se3":
        assert np.allclose(np.linalg.norm(states[:, 3:], axis=1), 1, atol=1e-12)
    if rel == "3D/alpha-1.5.path":
        assert len(states) == 103  # the peer tool's README: 103 stored states
