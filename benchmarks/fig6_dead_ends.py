"""The paper's Fig. 6: guided by a user, I-RRT keeps out of the labyrinth's dead-end rooms.

§VI-A: "After the narrow passage, there are two big rooms, with no possible
exit. The user can see that and avoid going into them. A classical RRT
algorithm will go inside and try to explore them, which is really time
consuming." Fig. 6 compares the two roadmaps.

On the built-in `labyrinth`, for each seed, the same I-RRT configuration runs
(a) guided by the simulated user who walks the scene's `success` path in
`--traverse` planner iterations (no jitter: the deterministic iteration clock,
so a seed gives one tree), and (b) with no user. Each runs to its solution
(`--max-iterations`, with `--time-limit` seconds as a safety; unsolved runs
are reported and their tree is the one at the limit). Printed: per seed and
as medians over the seeds, the fraction of tree nodes whose reference point
(x, y) lies in the dead-end rooms R1 or R2 (`irrt.scenes.labyrinth.ROOMS`,
the rectangles the scene's walls are built from), and the ratio of the
medians against the target: guided ≤ 1/3 of unguided.

`--png DIR` writes DIR/fig6-labyrinth.png: the two trees of one seed side by
side, like the paper's Fig. 6 (a) and (b), with the rooms shaded, the user's
path and each solution. The seed is `--png-seed`, by default the one whose
unguided fraction is the median (the lower one for an even count), so the
picture shows a typical pair; its two runs are repeated for the picture (the
iteration clock without jitter makes them the same runs, which is checked).

    nice -n 10 .venv/bin/python benchmarks/fig6_dead_ends.py [--seeds 1 2 ...] [--traverse 20000]
        [--max-iterations 2000000] [--time-limit 120] [--png docs] [--png-seed 1]
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import statistics
import sys
from dataclasses import dataclass
from typing import Any, cast

import numpy as np

import irrt
from irrt.scenes import labyrinth

TARGET = 1.0 / 3.0  #: guided fraction / unguided fraction, at most


@dataclass(frozen=True)
class Run:
    seed: int
    result: irrt.Result
    fraction: float  #: of the tree's nodes in R1 or R2


def dead_end_fraction(tree: irrt.Tree) -> float:
    return float(labyrinth.in_dead_end_rooms(tree.states).mean())


def run(problem: irrt.Problem, config: irrt.IRRT, user: irrt.SimulatedUser | None, seed: int, args,
        keep_tree: bool = False) -> Run:  # fmt: skip
    """One run and its fraction; the tree is dropped unless ``keep_tree`` (ten 2M-iteration trees add up)."""
    r = irrt.plan(problem, config, user=user, seed=seed, max_iterations=args.max_iterations, time_limit=args.time_limit,
                  tree=True)  # fmt: skip
    if r.solved and not problem.validate_path(r.path).valid:
        raise SystemExit(f"seed {seed}: the planner returned an invalid path")
    assert r.tree is not None
    fraction = dead_end_fraction(r.tree)
    return Run(seed, r if keep_tree else dataclasses.replace(r, tree=None), fraction)


def row(r: Run) -> str:
    res = r.result
    solved = "yes" if res.solved else f"NO ({res.status})"
    return f"{solved:>22} {res.iterations:>10} {res.nodes:>9} {res.time_s:>8.2f} {100 * r.fraction:>8.2f} %"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seeds", type=int, nargs="+", default=list(range(1, 11)))
    ap.add_argument(
        "--traverse", type=int, default=20_000, help="iterations the user takes to walk the path"
    )
    ap.add_argument("--max-iterations", type=int, default=2_000_000)
    ap.add_argument("--time-limit", type=float, default=120.0, help="seconds per run (a safety)")
    ap.add_argument(
        "--sigma",
        type=float,
        default=None,
        help="sampler σ as a fraction of the extent (default IRRT's)",
    )
    ap.add_argument("--png", metavar="DIR", help="write DIR/fig6-labyrinth.png")
    ap.add_argument(
        "--png-seed",
        type=int,
        default=None,
        help="the seed pictured (default: the median unguided fraction's)",
    )
    args = ap.parse_args(argv)
    if args.traverse <= 0 or args.max_iterations <= 0 or not args.time_limit > 0 or not args.seeds:
        ap.error(
            "--traverse, --max-iterations, --time-limit must be positive and --seeds non-empty"
        )
    if args.png is not None and args.png_seed is not None and args.png_seed not in args.seeds:
        ap.error(f"--png-seed {args.png_seed} is not among --seeds")
    if args.png is not None and not os.path.isdir(args.png):
        ap.error(f"--png: no such folder: {args.png}")

    scene = irrt.load_scene("labyrinth")
    problem = scene.problem()
    path = scene.user_paths["success"]
    ext = problem.maximum_extent
    config = irrt.IRRT(sampler="irrt", sigma=None if args.sigma is None else args.sigma * ext)
    user = irrt.SimulatedUser(path, speed=problem.path_length(path) / args.traverse, jitter=0.0)
    rooms = ", ".join(
        f"{n} [{r.x0:g}, {r.x1:g}] x [{r.y0:g}, {r.y1:g}]" for n, r in labyrinth.ROOMS.items()
    )
    print(f"labyrinth: dead-end rooms {rooms}; user path 'success' walked in {args.traverse} iterations (jitter 0); "
          f"I-RRT {config.sampler} sampler, σ {config.native(0).resolved(problem.native)[0]:.4g} "
          f"({'the default' if args.sigma is None else f'{args.sigma:g} x extent'}); "
          f"limits {args.max_iterations} iterations, {args.time_limit:g} s")  # fmt: skip
    head = f"{'solved':>22} {'iterations':>10} {'nodes':>9} {'time s':>8} {'in rooms':>10}"
    print(f"{'':>4} | {'(a) I-RRT guided by the user':^63} | {'(b) the same I-RRT, no user':^63}")
    print(f"{'seed':>4} | {head} | {head}")
    guided, unguided = [], []
    for seed in args.seeds:
        a, b = run(problem, config, user, seed, args), run(problem, config, None, seed, args)
        print(f"{seed:>4} | {row(a)} | {row(b)}", flush=True)
        guided.append(a)
        unguided.append(b)
    ma, mb = (statistics.median(r.fraction for r in runs) for runs in (guided, unguided))
    unsolved = [f"{name} seed {r.seed}" for name, runs in (("guided", guided), ("no user", unguided))
                for r in runs if not r.result.solved]  # fmt: skip
    print(f"median fraction of nodes in R1/R2: guided {100 * ma:.2f} %, no user {100 * mb:.2f} %")
    ratio = ma / mb if mb > 0 else float("inf")
    verdict = "met" if ratio <= TARGET else "NOT met"
    print(f"ratio of medians guided / no user: {ratio:.3f} (target <= {TARGET:.3f}: {verdict})")
    print(f"unsolved runs (tree at the limit): {', '.join(unsolved) if unsolved else 'none'}")
    if args.png is not None:
        seed = args.png_seed if args.png_seed is not None else median_seed(unguided)
        a, b = (run(problem, config, u, seed, args, keep_tree=True) for u in (user, None))
        for again, first in ((a, guided), (b, unguided)):
            before = next(r for r in first if r.seed == seed)
            if (again.result.iterations, again.result.nodes) != (
                before.result.iterations,
                before.result.nodes,
            ):
                print(
                    f"warning: seed {seed} repeated differently ({again.result.status}); the picture shows the repeat"
                )
        out = os.path.join(args.png, "fig6-labyrinth.png")
        draw(scene, path, a, b, out)
        print(f"wrote {out} (seed {seed})")
    return 0


def median_seed(runs: list[Run]) -> int:
    """The seed of the run with the median fraction (the lower middle one for an even count)."""
    ordered = sorted(runs, key=lambda r: (r.fraction, r.seed))
    return ordered[(len(ordered) - 1) // 2].seed


def draw(scene: irrt.Scene, user_path: np.ndarray, a: Run, b: Run, out: str) -> None:
    """Fig. 6 (a) and (b): the labyrinth in top view, the rooms shaded, each tree's edges, the user path on (a)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.collections import LineCollection
    from matplotlib.patches import Rectangle

    from irrt.scene.render import GOAL_COLOUR, PATH_COLOURS, START_COLOUR, draw_top_obstacles

    fig, axes = plt.subplots(1, 2, figsize=(13, 7))
    titles = ("(a) I-RRT guided by the user", "(b) the same I-RRT, no user")
    for ax, run_, title in zip(axes, (a, b), titles):
        draw_top_obstacles(ax, scene)
        for name, room in labyrinth.ROOMS.items():
            ax.add_patch(Rectangle((room.x0, room.y0), room.x1 - room.x0, room.y1 - room.y0, fc="#fdd49e", ec="none",
                                   alpha=0.6, zorder=0))  # fmt: skip
            ax.text(
                (room.x0 + room.x1) / 2,
                room.y1 - 1.2,
                name,
                ha="center",
                va="top",
                fontsize=11,
                zorder=5,
            )
        tree = run_.result.tree
        assert tree is not None
        child = np.arange(1, len(tree))
        segments = np.stack([tree.states[tree.parents[child], :2], tree.states[child, :2]], axis=1)
        ax.add_collection(LineCollection(cast(Any, segments), colors="#08519c", linewidths=0.25, alpha=0.7, zorder=2,
                                         rasterized=True))  # fmt: skip
        if run_ is a:
            ax.plot(
                user_path[:, 0],
                user_path[:, 1],
                color=PATH_COLOURS[1],
                lw=1.6,
                zorder=3,
                label="user path 'success'",
            )
            ax.legend(loc="lower right", fontsize=8)
        if run_.result.solved:
            ax.plot(
                run_.result.path[:, 0],
                run_.result.path[:, 1],
                color="#2ca02c",
                lw=1.2,
                ls="--",
                zorder=4,
            )
        for state, colour in ((scene.start, START_COLOUR), (scene.goal, GOAL_COLOUR)):
            ax.plot(state[0], state[1], "o", color=colour, ms=6, zorder=5)
        res = run_.result
        status = (
            f"solved in {res.iterations} iterations" if res.solved else f"unsolved ({res.status})"
        )
        ax.set_title(
            f"{title}\n{res.nodes} nodes, {100 * run_.fraction:.1f} % in R1/R2; {status}",
            fontsize=10,
        )
        lo, hi = scene.bounds_low, scene.bounds_high
        ax.set_xlim(lo[0] - 1, hi[0] + 1)
        ax.set_ylim(lo[1] - 1, hi[1] + 1)
        ax.set_aspect("equal")
        ax.set_xticks([])
        ax.set_yticks([])
    fig.suptitle(
        f"labyrinth, seed {a.seed}: the trees and the dead-end rooms R1, R2 (paper Fig. 6)", y=0.99
    )
    fig.tight_layout(rect=(0, 0, 1, 0.96))
    fig.savefig(out, dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    sys.exit(main())
