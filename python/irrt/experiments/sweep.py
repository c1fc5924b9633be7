"""The sweep: check everything, run what is missing, store each row as it lands, then plot and tabulate.

Every check that can fail on bad input (the scene, its user path, the grid,
the Ray address, a database of another grid in ``--out``) runs before the
first write, so a refused sweep leaves existing results exactly as they
were. Each session (one invocation, possibly a resume) is recorded in the
database's ``meta`` table with its wall time and run count, which is where
the runs-per-minute figures come from.
"""

from __future__ import annotations

import json
import socket
import time
from collections.abc import Callable, Generator
from contextlib import closing
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Protocol

from irrt.experiments.figure import plot_fig9
from irrt.experiments.grid import Grid, RunSpec, scene_fingerprint
from irrt.experiments.runner import execute, load_scene
from irrt.experiments.stats import Cell, aggregate
from irrt.experiments.store import Store, check_compatible
from irrt.experiments.summary import write_summary

FIGURE_NAME = "fig9.png"
#: The same runs in iterations: independent of the machine's load, unlike wall time.
ITERATIONS_FIGURE_NAME = "fig9_iterations.png"
SUMMARY_NAME = "summary.md"


class Executor(Protocol):
    name: str

    def run(
        self, fn: Callable[[Any], Any], items: list[Any]
    ) -> Generator[tuple[Any, Any], None, None]: ...

    def describe(self) -> str: ...

    def close(self) -> None: ...


@dataclass
class SweepReport:
    out_dir: Path
    grid: Grid
    #: Runs computed by this session / already stored before it / now stored in all.
    ran: int
    skipped: int
    total: int
    wall_s: float
    cells: list[Cell]
    figure: Path
    summary: Path
    csv: Path

    @property
    def runs_per_minute(self) -> float:
        return 60.0 * self.ran / self.wall_s if self.wall_s > 0 else float("nan")


def prepare(grid: Grid) -> Grid:
    """Loads the scene and its user path (an InputError if either is bad) and stamps the grid with their hash."""
    problem, path = load_scene(grid.scene, grid.user_path)
    return grid.with_scene_hash(scene_fingerprint(problem, path))


def check_out_dir(out_dir: Path, grid: Grid) -> None:
    """Refuses (read-only) a database of another grid in ``out_dir``, before anything else is started."""
    check_compatible(out_dir, grid)


def _progress(enabled: bool) -> Any:
    from rich.console import Console
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TextColumn,
        TimeElapsedColumn,
        TimeRemainingColumn,
    )

    return Progress(
        TextColumn("[bold]analysis[/bold]"),
        BarColumn(),
        MofNCompleteColumn(),
        TextColumn("runs"),
        TimeElapsedColumn(),
        TextColumn("ETA"),
        TimeRemainingColumn(),
        console=Console(stderr=True),
        disable=not enabled,
        transient=False,
    )


def run_sweep(
    grid: Grid,
    out_dir: str | Path,
    executor: Executor,
    *,
    progress: bool = True,
    on_row: Callable[[RunSpec, dict[str, Any]], None] | None = None,
) -> SweepReport:
    """Runs the missing runs of ``grid`` on ``executor`` into ``out_dir``; writes CSV, figure and summary.

    ``grid`` must come from :func:`prepare` (it carries the scene hash).
    """
    out = Path(out_dir)
    check_out_dir(out, grid)
    with Store.open(out, grid) as store:
        store.export_csv()  # catches up rows a killed session committed but did not append
        todo = store.missing(grid.runs_list())
        skipped = grid.size - len(todo)
        sessions = json.loads(store.meta().get("sessions", "[]"))
        session: dict[str, Any] = {
            "started": time.strftime("%Y-%m-%dT%H:%M:%S"),
            "host": socket.gethostname(),
            "executor": executor.describe(),
            "runs": 0,
            "wall_s": 0.0,
        }
        if todo:
            sessions.append(session)  # a resume with nothing left to run is not a session
        start = last_save = time.monotonic()
        # closing(): an error or Ctrl-C here stops the executor's workers now, not when the generator is collected.
        with _progress(progress) as bar, closing(executor.run(execute, todo)) as results:
            task = bar.add_task("runs", total=grid.size, completed=skipped)
            for spec, row in results:
                if store.add(spec, row):
                    session["runs"] += 1
                if on_row is not None:
                    on_row(spec, row)
                bar.advance(task)
                if time.monotonic() - last_save > 5.0:
                    session["wall_s"] = time.monotonic() - start
                    store.set_meta("sessions", sessions)
                    last_save = time.monotonic()
        wall = time.monotonic() - start
        session["wall_s"] = wall
        store.set_meta("sessions", sessions)
        csv_path = store.export_csv()
        rows = store.rows()
    cells = aggregate(rows)
    figure = plot_fig9(
        cells,
        samplers=grid.samplers,
        sigmas=grid.sigmas,
        speeds=grid.speeds,
        limit=grid.time_limit,
        out=out / FIGURE_NAME,
        title=f"I-RRT on '{grid.scene}': computing time vs user speed ({grid.runs} runs per point)",
    )
    plot_fig9(
        cells,
        samplers=grid.samplers,
        sigmas=grid.sigmas,
        speeds=grid.speeds,
        limit=grid.max_iterations,
        out=out / ITERATIONS_FIGURE_NAME,
        metric="iterations",
        title=f"I-RRT on '{grid.scene}': planner iterations vs user speed ({grid.runs} runs per point)",
    )
    summary = write_summary(out / SUMMARY_NAME, grid, cells, done=len(rows), sessions=sessions)
    return SweepReport(
        out_dir=out,
        grid=grid,
        ran=int(session["runs"]),
        skipped=skipped,
        total=len(rows),
        wall_s=wall,
        cells=cells,
        figure=figure,
        summary=summary,
        csv=csv_path,
    )
