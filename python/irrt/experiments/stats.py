"""Per grid point statistics: what Fig. 9 plots and ``summary.md`` tabulates.

As in the paper, a run that hit the time limit counts with the time it
used (≈ the limit) in the mean: leaving it out would make the slowest
users look fast. The median and quartiles are reported beside the mean
because planning times are heavy-tailed and a mean over 20-50 runs is
dominated by its worst few. Iterations get the same statistics: with the
iteration clock they do not depend on the machine or its load, where wall
times on a shared machine do.
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any

import numpy as np


@dataclass(frozen=True)
class Cell:
    """The runs of one (sampler, σ, speed) point."""

    sampler: str
    sigma: float
    speed: float
    runs: int
    solved: int
    #: Runs stopped by the time limit (not by an iteration budget).
    hit_limit: int
    mean_time: float
    median_time: float
    q1_time: float
    q3_time: float
    mean_iterations: float
    median_iterations: float
    q1_iterations: float
    q3_iterations: float
    mean_nodes: float
    #: Share of extensions that collided at once (the sampler's waste).
    collision_share: float


def aggregate(rows: Iterable[dict[str, Any]]) -> list[Cell]:
    """One :class:`Cell` per grid point present in ``rows``, sorted by σ, sampler, speed."""
    groups: dict[tuple[str, float, float], list[dict[str, Any]]] = defaultdict(list)
    for row in rows:
        groups[(row["sampler"], float(row["sigma"]), float(row["speed"]))].append(row)
    cells = []
    for (sampler, sigma, speed), rs in groups.items():
        t = np.array([r["time_s"] for r in rs], dtype=float)
        it = np.array([r["iterations"] for r in rs], dtype=float)
        ext = np.array(
            [[r["ext_collision"], r["ext_obstacle"], r["ext_reached"]] for r in rs], dtype=float
        ).sum(axis=0)
        q1, med, q3 = np.percentile(t, [25, 50, 75])
        iq1, imed, iq3 = np.percentile(it, [25, 50, 75])
        cells.append(
            Cell(
                sampler=sampler,
                sigma=sigma,
                speed=speed,
                runs=len(rs),
                solved=sum(1 for r in rs if r["solved"]),
                hit_limit=sum(1 for r in rs if not r["solved"] and r["status"] == "timeout"),
                mean_time=float(t.mean()),
                median_time=float(med),
                q1_time=float(q1),
                q3_time=float(q3),
                mean_iterations=float(it.mean()),
                median_iterations=float(imed),
                q1_iterations=float(iq1),
                q3_iterations=float(iq3),
                mean_nodes=float(np.mean([r["nodes"] for r in rs])),
                collision_share=float(ext[0] / ext.sum()) if ext.sum() > 0 else 0.0,
            )
        )
    return sorted(cells, key=lambda c: (c.sigma, c.sampler, c.speed))


def by_point(cells: Iterable[Cell]) -> dict[tuple[str, float, float], Cell]:
    return {(c.sampler, c.sigma, c.speed): c for c in cells}
