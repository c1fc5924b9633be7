"""Shared fixtures: the OMPL.app benchmark folder (tests skip cleanly without it)."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

OMPLAPP = Path(os.environ.get("IRRT_OMPLAPP", Path(__file__).resolve().parents[2] / "shared" / "benchmarks" / "omplapp"))


def omplapp_cfg(rel: str) -> Path:
    path = OMPLAPP / rel
    if not path.exists():
        pytest.skip(f"OMPL.app benchmark problems not found at {OMPLAPP}")
    return path


@pytest.fixture(scope="session")
def slot():
    import irrt

    return irrt.Problem.load("slot")


@pytest.fixture(scope="session")
def keyhole():
    import irrt

    return irrt.Problem.load("keyhole")
