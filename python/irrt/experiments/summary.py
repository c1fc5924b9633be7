"""``summary.md``: the table behind Fig. 9, with the grid and how it was run.

Two views of the same cells: a compact one (mean and median time per
sampler and speed, one block per σ, laid out like the figure's panels) to
read the trends, and the full one (runs, solved, time-limit hits,
quartiles, iterations, collision share) to check them.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

from irrt.experiments.figure import LABELS
from irrt.experiments.grid import Grid
from irrt.experiments.stats import Cell, by_point


def _t(x: float) -> str:
    """Seconds with three significant digits (times span 1 ms to 900 s)."""
    return f"{x:.3g}"


def _speed(v: float) -> str:
    return f"{v:g}"


def compact_table(cells: Sequence[Cell], grid: Grid) -> list[str]:
    table = by_point(cells)
    lines: list[str] = []
    for sigma in sorted(grid.sigmas):
        lines += [
            f"**σ = {sigma:g}**: mean / median computing time (s); `*` = some runs hit the time limit",
            "",
        ]
        speeds = sorted(grid.speeds)
        lines.append("| sampler | " + " | ".join(f"speed {_speed(v)}" for v in speeds) + " |")
        lines.append("|---|" + "---|" * len(speeds))
        for sampler in grid.samplers:
            row = []
            for v in speeds:
                c = table.get((sampler, sigma, v))
                row.append(
                    "–"
                    if c is None
                    else f"{_t(c.mean_time)} / {_t(c.median_time)}{' *' if c.hit_limit else ''}"
                )
            lines.append(f"| {LABELS.get(sampler, sampler)} | " + " | ".join(row) + " |")
        lines.append("")
    return lines


def full_table(cells: Sequence[Cell]) -> list[str]:
    lines = [
        "| σ | sampler | speed | runs | solved | hit limit | mean time (s) | median [q1, q3] (s) | mean iterations | median iterations | collision share |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for c in cells:
        lines.append(
            f"| {c.sigma:g} | {LABELS.get(c.sampler, c.sampler)} | {_speed(c.speed)} | {c.runs} | {c.solved} | {c.hit_limit} "
            f"| {_t(c.mean_time)} | {_t(c.median_time)} [{_t(c.q1_time)}, {_t(c.q3_time)}] "
            f"| {c.mean_iterations:.0f} | {c.median_iterations:.0f} | {c.collision_share:.2f} |"
        )
    return lines


def write_summary(
    path: str | Path,
    grid: Grid,
    cells: Sequence[Cell],
    *,
    done: int,
    sessions: Sequence[dict[str, Any]],
) -> Path:
    """Writes the Markdown summary; ``sessions`` are the sweep's (possibly resumed) executions."""
    wall = sum(s.get("wall_s", 0.0) for s in sessions)
    runs_run = sum(s.get("runs", 0) for s in sessions)
    lines = [
        f"# I-RRT §VII analysis on `{grid.scene}`",
        "",
        (
            f"- grid: samplers {', '.join(grid.samplers)}; σ {', '.join(f'{s:g}' for s in grid.sigmas)}; "
            f"user speeds {', '.join(_speed(v) for v in grid.speeds)} (C-space distance per iteration, "
            f"user path `{grid.user_path}`); {grid.runs} runs per point"
        ),
        f"- time limit {grid.time_limit:g} s"
        + (f", iteration budget {grid.max_iterations}" if grid.max_iterations else "")
        + f"; α = {grid.alpha:g}, p = {grid.p}; base seed {grid.seed}; scene fingerprint `{grid.scene_hash}`",
        f"- rows: {done} of {grid.size}"
        + ("" if done == grid.size else " (incomplete: resume with the same command)"),
    ]
    if sessions:
        rate = 60.0 * runs_run / wall if wall > 0 else float("nan")
        hosts = sorted({f"{s.get('executor', '?')} on {s.get('host', '?')}" for s in sessions})
        lines.append(
            f"- computed in {len(sessions)} session(s), {wall:.0f} s wall for {runs_run} runs "
            f"({rate:.1f} runs/min; {'; '.join(hosts)})"
        )
    lines += [
        "",
        "Computing time is the planner's wall time; a run stopped by the limit counts with the time it used.",
        "",
    ]
    lines += compact_table(cells, grid)
    lines += ["## All points", ""] + full_table(cells) + [""]
    path = Path(path)
    path.write_text("\n".join(lines))
    return path
