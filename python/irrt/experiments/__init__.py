"""Experiments: the paper's §VII analysis sweep (Fig. 9) and OMPL-compatible benchmarks.

- :mod:`~irrt.experiments.grid`: the grid, its runs and their seeds
- :mod:`~irrt.experiments.runner`: one run, in a worker
- :mod:`~irrt.experiments.store`: the resumable SQLite/CSV results
- :mod:`~irrt.experiments.pool`, :mod:`~irrt.experiments.ray_cluster`: executors
- :mod:`~irrt.experiments.sweep`: the sweep itself
- :mod:`~irrt.experiments.stats`, :mod:`~irrt.experiments.figure`,
  :mod:`~irrt.experiments.summary`: Fig. 9 and the table behind it
- :mod:`~irrt.experiments.bench`, :mod:`~irrt.experiments.bench_user`,
  :mod:`~irrt.experiments.omplog`: ``irrt bench`` (also with a recorded user)
  and OMPL's benchmark log format

Nothing here imports Ray or matplotlib until it is used.
"""

from __future__ import annotations

from irrt.experiments.grid import Grid, RunSpec, derive_seed
from irrt.experiments.pool import LocalPool
from irrt.experiments.stats import Cell, aggregate
from irrt.experiments.store import Store
from irrt.experiments.sweep import SweepReport, prepare, run_sweep

__all__ = [
    "Cell",
    "Grid",
    "LocalPool",
    "RunSpec",
    "Store",
    "SweepReport",
    "aggregate",
    "derive_seed",
    "prepare",
    "run_sweep",
]
