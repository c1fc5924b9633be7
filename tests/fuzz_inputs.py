"""What the fuzz property tests share: the targets, seed mutations, nasty numbers, a hang watchdog.

The targets and seeds live in ``fuzz/`` (also used by the atheris runs,
fuzz/README.md); the strategies here mutate the seeds the way a corrupted
or hand-edited file differs from a good one — truncation, a flipped or
dropped byte, a duplicated or deleted stretch, a keyword of the format, a
number that breaks arithmetic (NaN, inf, 1e308, 5e-324, ...) in place of
another.
"""

from __future__ import annotations

import faulthandler
import os
import sys
from pathlib import Path

import pytest
from hypothesis import HealthCheck, settings
from hypothesis import strategies as st

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # the repository root, where `fuzz` is

from fuzz import seeds, targets  # noqa: E402

#: Settings of every fuzz property test: a moderate number of examples (the
#: long runs are atheris's, fuzz/README.md; ``IRRT_FUZZ_EXAMPLES=5000
#: HYPOTHESIS_PROFILE=explore`` makes a long hypothesis run of new examples),
#: no per-example deadline (the machine may be busy), and no complaint about
#: slow or large inputs.
FUZZ = settings(
    max_examples=int(os.environ.get("IRRT_FUZZ_EXAMPLES", "150")),
    deadline=None,
    suppress_health_check=[
        HealthCheck.too_slow,
        HealthCheck.data_too_large,
        HealthCheck.function_scoped_fixture,
    ],
)

NASTY_NUMBERS = ["nan", "NaN", "inf", "-inf", "1e308", "-1e308", "1e400", "1e-300", "5e-324", "1e30", "-1e30", "1e60",
                 "0", "-0", "-1", "1e-7", "99999999999999999999", "0x10", "1_0", "", "abc"]  # fmt: skip


def run(target: str, ws: targets.Workspace, data: bytes) -> object:
    """The property: a result or a one-line irrt error; any other exception fails the test."""
    return targets.run(target, ws, data)


@st.composite
def mutated(draw: st.DrawFn, target: str) -> bytes:
    """One of ``target``'s seeds with one to four mutations."""
    data = bytearray(draw(st.sampled_from(seeds.seeds(target))))
    words = seeds.dictionary(target) + [n.encode() for n in NASTY_NUMBERS]
    for _ in range(draw(st.integers(1, 4))):
        n = len(data)
        at = draw(st.integers(0, n))
        kind = draw(
            st.sampled_from(["truncate", "flip", "delete", "insert", "duplicate", "number"])
        )
        if kind == "truncate":
            del data[at:]
        elif kind == "flip" and n:
            data[min(at, n - 1)] ^= 1 << draw(st.integers(0, 7))
        elif kind == "delete":
            del data[at : at + draw(st.integers(1, 64))]
        elif kind == "insert":
            data[at:at] = draw(st.sampled_from(words))
        elif kind == "duplicate":
            data[at:at] = data[at : at + draw(st.integers(1, 256))]
        else:  # a number replaced: find the next digit at or after `at`
            digits = [i for i in range(at, n) if chr(data[i]).isdigit()]
            if digits:
                i = j = digits[0]
                while j < n and chr(data[j]) in "0123456789.eE+-":
                    j += 1
                data[i:j] = draw(st.sampled_from(NASTY_NUMBERS)).encode()
    return bytes(data)


@pytest.fixture(scope="module")
def ws():
    """A fuzz workspace (scratch folder with the meshes and paths the seeds name), one per test module."""
    w = targets.Workspace()
    yield w
    w.close()


@pytest.fixture(autouse=True)
def no_hang():
    """A hang (e.g. native code looping on a bad input) ends the run with every thread's traceback."""
    faulthandler.dump_traceback_later(600, exit=True)
    yield
    faulthandler.cancel_dump_traceback_later()
