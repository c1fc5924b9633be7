"""Summaries shared by the benchmark scripts: success counts and medians.

Two medians: over solved runs (what the peer prints in its `# SUMMARY`), and
the *censored* median, where an unsolved run counts as the time limit — the
one that stays fair when the two planners solve different numbers of runs
(a planner that solves the hard seeds is not penalised for their times).
When half or more of the runs are unsolved it is only a lower bound:
`median_censored` then gives None, `censored_bound` the bound, marked inexact.
"""

from __future__ import annotations

import statistics


def median_solved(times: list[float | None]) -> float | None:
    """Median of the solved runs' times (`None` marks an unsolved run)."""
    t = [x for x in times if x is not None]
    return statistics.median(t) if t else None


def median_censored(times: list[float | None], limit: float) -> float | None:
    """Median with unsolved runs counted as `limit`; None unless most runs are solved."""
    m = censored_bound(times, limit)
    return m[0] if m is not None and m[1] else None


def censored_bound(times: list[float | None], limit: float) -> tuple[float, bool] | None:
    """(median with unsolved runs counted as `limit`, exact?). When half or more
    of the runs are unsolved the value is only a lower bound on the median the
    planner would reach without a limit (exact = False)."""
    if not times:
        return None
    m = statistics.median(limit if x is None else x for x in times)
    return m, 2 * solved_count(times) > len(times)


def bound_ratio(a: tuple[float, bool] | None, b: tuple[float, bool] | None) -> str:
    """a / b for censored medians: exact, an upper bound (`<`, b a lower bound), or '-'."""
    if a is None or b is None or not a[1] or not b[0]:
        return "-"
    return f"{a[0] / b[0]:.2f}" if b[1] else f"<{a[0] / b[0]:.2f}"


def fmt_bound(m: tuple[float, bool] | None) -> str:
    return "-" if m is None else (fmt(m[0]) if m[1] else f">{m[0]:.1f}")


def solved_count(times: list[float | None]) -> int:
    return sum(x is not None for x in times)


def ratio(a: float | None, b: float | None) -> str:
    return f"{a / b:.2f}" if a is not None and b else "-"


def fmt(x: float | None) -> str:
    return "-" if x is None else f"{x:.3f}"
