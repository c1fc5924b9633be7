"""The sweep end to end on a tiny grid: rows, resume, executors agree, Fig. 9 and the summary are written."""

from __future__ import annotations

import sqlite3

import pytest
from irrt.experiments import Grid, LocalPool, prepare, run_sweep
from irrt.experiments.runner import execute
from irrt.experiments.store import DB_NAME

#: Columns fixed by the seed (iteration clock + iteration budget): everything but time and worker.
DETERMINISTIC = ("key", "seed", "solved", "status", "iterations", "nodes", "checks", "path_length",
                 "ext_collision", "ext_obstacle", "ext_reached")  # fmt: skip


def tiny(**kw) -> Grid:
    base = {"samplers": ("mag", "path+cs"), "sigmas": (0.1, 5.0), "speeds": (0.01, 0.05), "runs": 2,
                "time_limit": 60.0, "max_iterations": 1500}  # fmt: skip
    return prepare(Grid(**(base | kw)))


def rows(out) -> list[tuple]:
    con = sqlite3.connect(out / DB_NAME)
    try:
        return con.execute(f"SELECT {', '.join(DETERMINISTIC)} FROM runs ORDER BY key").fetchall()
    finally:
        con.close()


def test_sweep_writes_rows_figure_and_summary_and_resumes_to_nothing(tmp_path):
    grid = tiny()
    report = run_sweep(grid, tmp_path, LocalPool(1), progress=False)
    assert report.ran == report.total == grid.size == 16 and report.skipped == 0
    assert len(rows(tmp_path)) == 16
    for name in ("fig9.png", "fig9_iterations.png"):
        png = (tmp_path / name).read_bytes()
        assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 20_000
    summary = (tmp_path / "summary.md").read_text()
    assert (
        "**σ = 0.1**" in summary
        and "**σ = 5**" in summary
        and "| MAG |" in summary
        and "PATH+CS" in summary
    )
    assert "rows: 16 of 16" in summary
    assert len((tmp_path / "results.csv").read_text().splitlines()) == 17
    again = run_sweep(grid, tmp_path, LocalPool(1), progress=False)
    assert again.ran == 0 and again.skipped == 16 and again.total == 16
    assert len(rows(tmp_path)) == 16


def test_rows_are_those_of_direct_runs_whatever_the_worker_count(tmp_path):
    grid = tiny(samplers=("irrt",), sigmas=(0.5,), runs=3)
    run_sweep(grid, tmp_path / "one", LocalPool(1), progress=False)
    run_sweep(grid, tmp_path / "two", LocalPool(2), progress=False)
    assert rows(tmp_path / "one") == rows(tmp_path / "two")
    spec = grid.runs_list()[-1]
    direct = execute(spec)
    stored = {r[0]: r for r in rows(tmp_path / "two")}[spec.key]
    assert stored[4:6] == (direct["iterations"], direct["nodes"])


def test_a_partial_sweep_is_completed_with_the_same_rows(tmp_path):
    grid = tiny(samplers=("mag",), sigmas=(0.5,))
    seen = []

    class Stop(Exception):
        pass

    def stop_after_two(spec, row):
        seen.append(spec.key)
        if len(seen) == 2:
            raise Stop

    with pytest.raises(Stop):
        run_sweep(grid, tmp_path / "cut", LocalPool(1), progress=False, on_row=stop_after_two)
    assert [r[0] for r in rows(tmp_path / "cut")] == sorted(seen)
    report = run_sweep(grid, tmp_path / "cut", LocalPool(2), progress=False)
    assert report.skipped == 2 and report.ran == grid.size - 2
    run_sweep(grid, tmp_path / "full", LocalPool(1), progress=False)
    assert rows(tmp_path / "cut") == rows(tmp_path / "full")
