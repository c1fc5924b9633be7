"""Fig. 9 of the paper: computing time vs the user's speed, one panel per σ, one curve per sampler.

Each curve is the median over the runs with its quartile band (what a
reader can trust with heavy-tailed times) and the mean as a dashed line
(what the paper plots); the time limit is drawn so that points pinned to
it read as "did not finish". Both axes are logarithmic: the speeds are a
geometric series and the times span several decades.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path

from irrt.experiments.stats import Cell, by_point

#: The paper's colours where it names them (PATH+CS magenta, MAG+CS green).
COLOURS = {
    "mag": "tab:blue",
    "path": "tab:red",
    "mag+cs": "tab:green",
    "path+cs": "tab:purple",
    "irrt": "black",
    "uniform": "tab:gray",
}
LABELS = {
    "mag": "MAG",
    "path": "PATH",
    "mag+cs": "MAG+CS",
    "path+cs": "PATH+CS",
    "irrt": "I-RRT",
    "uniform": "uniform",
}


#: What a figure can plot: (Cell attribute prefix, y label).
METRICS = {
    "time": ("computing time (s)", "time"),
    "iterations": ("planner iterations", "iterations"),
}


def plot_fig9(
    cells: Sequence[Cell],
    *,
    samplers: Sequence[str],
    sigmas: Sequence[float],
    speeds: Sequence[float],
    limit: float | None,
    out: str | Path,
    title: str | None = None,
    metric: str = "time",
) -> Path:
    """Writes the figure to ``out`` (PNG) and returns its path; missing points are simply not drawn.

    ``metric`` is ``"time"`` (the paper's figure; ``limit`` is the time
    limit) or ``"iterations"`` (the same runs measured in planner
    iterations, which do not depend on the machine's load; ``limit`` is
    the iteration budget, if any).
    """
    ylabel, key = METRICS[metric]

    def stat(c: Cell, which: str) -> float:
        return float(getattr(c, f"{which}_{key}"))

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    table = by_point(cells)
    sigmas = sorted(sigmas)
    speeds = sorted(speeds)
    ncols = 1 if len(sigmas) == 1 else 2
    nrows = math.ceil(len(sigmas) / ncols)
    fig, axes = plt.subplots(
        nrows, ncols, figsize=(5.5 * ncols, 4.0 * nrows), squeeze=False, sharex=True, sharey=True
    )
    for index, sigma in enumerate(sigmas):
        ax = axes[index // ncols][index % ncols]
        for sampler in samplers:
            pts = [(v, table[(sampler, sigma, v)]) for v in speeds if (sampler, sigma, v) in table]
            if not pts:
                continue
            x = [v for v, _ in pts]
            colour = COLOURS.get(sampler, None)
            q1, q3 = [stat(c, "q1") for _, c in pts], [stat(c, "q3") for _, c in pts]
            ax.fill_between(x, q1, q3, color=colour, alpha=0.15, lw=0)
            median = [stat(c, "median") for _, c in pts]
            ax.plot(x, median, "o-", color=colour, lw=1.8, ms=4, label=LABELS.get(sampler, sampler))
            ax.plot(
                x, [stat(c, "mean") for _, c in pts], "x--", color=colour, lw=1.0, ms=5, alpha=0.8
            )
        if limit:
            ax.axhline(limit, color="0.3", ls=":", lw=1.2)
            what = " time limit" if metric == "time" else " iteration budget"
            ax.text(speeds[0], limit, what, va="bottom", ha="left", fontsize=8, color="0.3")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_title(f"{chr(ord('a') + index)} - Standard deviation {sigma:g}", fontsize=10)
        ax.grid(True, which="major", alpha=0.3)
        if index % ncols == 0:
            ax.set_ylabel(ylabel)
        if index // ncols == nrows - 1:
            ax.set_xlabel("user speed (C-space distance per iteration)")
    for index in range(len(sigmas), nrows * ncols):
        axes[index // ncols][index % ncols].set_visible(False)
    handles, labels = axes[0][0].get_legend_handles_labels()
    from matplotlib.lines import Line2D

    handles += [
        Line2D([], [], color="0.3", ls="-", marker="o", ms=4),
        Line2D([], [], color="0.3", ls="--", marker="x"),
    ]
    labels += ["median (band: quartiles)", "mean"]
    fig.legend(
        handles, labels, loc="lower center", ncol=min(len(labels), 7), fontsize=8, frameon=False
    )
    if title:
        fig.suptitle(title, fontsize=11)
    fig.tight_layout(rect=(0, 0.06, 1, 0.96 if title else 1))
    out = Path(out)
    fig.savefig(out, dpi=120)
    plt.close(fig)
    return out
