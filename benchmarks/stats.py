"""Summaries shared by the benchmark scripts: success counts and medians over solved runs."""

from __future__ import annotations

import statistics


def median_solved(times: list[float | None]) -> float | None:
    """Median of the solved runs' times (`None` marks an unsolved run)."""
    t = [x for x in times if x is not None]
    return statistics.median(t) if t else None


def solved_count(times: list[float | None]) -> int:
    return sum(x is not None for x in times)


def fmt(x: float | None) -> str:
    return "-" if x is None else f"{x:.3f}"
