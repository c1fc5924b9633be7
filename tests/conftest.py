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
