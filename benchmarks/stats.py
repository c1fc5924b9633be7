"""Summaries shared by the benchmark scripts: success counts and medians.

Two medians: over solved runs (what the peer prints in its `# SUMMARY`), and
the *censored* median, where an unsolved run counts as the time limit — the
one that stays fair when the two planners solve different numbers of runs
(a planner that solves the hard seeds is not penalised for their times). It
is undefined (None) when half or more of the runs are unsolved.
"""

from __future__ import annotations

import statistics


def median_solved(times: list[float | None]) -> float | None:
    """Median of the solved runs' times (`None` marks an unsolved run)."""
    t = [x for x in times if x is not None]
    return statistics.median(t) if t else None


def median_censored(times: list[float | None], limit: float) -> float | None:
    """Median with unsolved runs counted as `limit`; None unless most runs are solved."""
    if not times or 2 * solved_count(times) <= len(times):
        return None
    return statistics.median(limit if x is None else x for x in times)


def solved_count(times: list[float | None]) -> int:
    return sum(x is not None for x in times)


def ratio(a: float | None, b: float | None) -> str:
    return f"{a / b:.2f}" if a is not None and b else "-"


def fmt(x: float | None) -> str:
    return "-" if x is None else f"{x:.3f}"
