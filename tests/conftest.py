"""Shared fixtures: the OMPL.app benchmark folder (tests skip cleanly without it, or fail with
IRRT_REQUIRE_SHARED=1, as CI sets, so a missing ../shared cannot pass as skips).

Hypothesis runs derandomized by default, so the suite that gates a merge
gives the same verdict on every run; `HYPOTHESIS_PROFILE=explore` draws new
examples (and `make fuzz` runs the coverage-guided targets) to look for bugs.
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest
from hypothesis import settings

settings.register_profile("deterministic", derandomize=True, print_blob=True)
settings.register_profile("explore", derandomize=False, print_blob=True)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "deterministic"))

OMPLAPP = Path(
    os.environ.get(
        "IRRT_OMPLAPP", Path(__file__).resolve().parents[2] / "shared" / "benchmarks" / "omplapp"
    )
)


REQUIRE_SHARED = os.environ.get("IRRT_REQUIRE_SHARED") == "1"


def omplapp_cfg(rel: str) -> Path:
    """The shared OMPL.app file `rel`; the one place that decides to skip or fail without it."""
    path = OMPLAPP / rel
    if not path.exists():
        why = f"OMPL.app benchmark file not found: {path}"
        if REQUIRE_SHARED:
            pytest.fail(f"{why} (IRRT_REQUIRE_SHARED=1)", pytrace=False)
        pytest.skip(why)
    return path


@pytest.fixture(scope="session")
def slot():
    import irrt

    return irrt.load("slot")


@pytest.fixture(scope="session")
def keyhole():
    import irrt

    return irrt.load("keyhole")


@pytest.fixture(scope="session")
def caged():
    """An SE(3) box whose goal sits inside a closed box surface (collision is between
    surfaces, so the inside is free but no motion leaves it): no planner can solve it,
    however fast, so a run ends only at its limit."""
    import irrt
    from irrt.geometry.primitives import box

    return irrt.Problem.from_arrays(
        space="se3", bounds_low=(-10, -10, -10), bounds_high=(10, 10, 10), robot=box((-0.25,) * 3, (0.25,) * 3),
        environment=box((5.5,) * 3, (8.5,) * 3), start=(-7, -7, -7, 0, 0, 0, 1), goal=(7, 7, 7, 0, 0, 0, 1),
    )  # fmt: skip
