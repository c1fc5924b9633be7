"""PNG pictures of a scene: a top view for SE(2), a 3D view for SE(3) (matplotlib, Agg).

Drawn: the obstacles, the bounds, the robot at its start (green) and goal
(red), each user path (its reference point's trace, plus a few ghost poses
of the robot along it). Meant to check a scene by eye and to illustrate
docs, not to be a viewer: no interaction, fixed colours.
"""

from __future__ import annotations

import os
from typing import Any

import numpy as np

from irrt.geometry.primitives import TriangleMesh
from irrt.scene.model import Scene, state_pose

PATH_COLOURS = ("#1f77b4", "#e6550d", "#9467bd", "#8c564b", "#e377c2", "#17becf")
START_COLOUR, GOAL_COLOUR, OBSTACLE_COLOUR = "#2ca02c", "#d62728", "#7f7f7f"
PART_COLOURS = (
    "#8c8c8c",
    "#b5a27a",
    "#7a8fb5",
    "#a07ab5",
    "#7ab5a0",
    "#b57a7a",
    "#c2c27a",
    "#7ab0c2",
    "#9e9e6e",
)


def posed(mesh: TriangleMesh, state: np.ndarray, space: str) -> np.ndarray:
    """The robot's triangles at ``state``, as an (m, 3, 3) array of corners."""
    r, t = state_pose(state, space)
    v, tris = mesh
    return (np.asarray(v) @ r.T + t)[np.asarray(tris)]


def render_scene(scene: Scene, out: str | os.PathLike[str], *, paths: list[str] | None = None,
                 ghosts: int | None = None, dpi: int = 130, elev: float = 22.0, azim: float = -62.0) -> None:  # fmt: skip
    """Write a PNG of ``scene`` to ``out``; ``paths`` picks user paths (default: all)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = list(scene.user_paths) if paths is None else paths
    for n in names:
        if n not in scene.user_paths:
            from irrt.errors import InputError

            raise InputError(
                f"no such user path (has: {', '.join(scene.user_paths) or 'none'})", field="paths"
            )
    if scene.space == "se2":
        fig = _top_view(plt, scene, names, 6 if ghosts is None else ghosts)
    else:
        fig = _view_3d(plt, scene, names, 3 if ghosts is None else ghosts, elev, azim)
    fig.savefig(os.fspath(out), dpi=dpi)
    plt.close(fig)


def _ghost_indices(n: int, ghosts: int) -> np.ndarray:
    return (
        np.unique(np.linspace(0, n - 1, ghosts + 2).round().astype(int))[1:-1]
        if ghosts > 0 and n > 2
        else np.array([], int)
    )


def draw_top_obstacles(ax: Any, scene: Scene) -> None:
    """Draws an SE(2) scene's obstacles in top view (filled, grey) and its bounds (dashed) on the axes ``ax``."""
    from matplotlib.collections import PolyCollection
    from matplotlib.patches import Rectangle

    lo, hi = np.asarray(scene.bounds_low), np.asarray(scene.bounds_high)
    ev, et = scene.environment_mesh()
    if len(et):
        tri = np.asarray(ev)[np.asarray(et)][:, :, :2]
        ax.add_collection(
            PolyCollection(
                tri, facecolors=OBSTACLE_COLOUR, edgecolors=OBSTACLE_COLOUR, linewidths=0.3
            )
        )
    ax.add_patch(Rectangle(tuple(lo[:2]), *(hi - lo)[:2], fill=False, ls="--", lw=0.8, ec="black"))


def _top_view(plt: Any, scene: Scene, names: list[str], ghosts: int) -> Any:
    from matplotlib.collections import PolyCollection
    from matplotlib.patches import Patch

    lo, hi = np.asarray(scene.bounds_low), np.asarray(scene.bounds_high)
    span = hi - lo
    fig, ax = plt.subplots(figsize=(7.5, 7.5 * span[1] / span[0] + 0.6))
    draw_top_obstacles(ax, scene)
    robot = scene.robot_mesh()
    handles = []
    for k, name in enumerate(names):
        path = scene.user_paths[name]
        colour = PATH_COLOURS[k % len(PATH_COLOURS)]
        style = ("-", "--", ":", "-.")[k % 4]  # shared stretches of two paths stay visible
        ax.plot(path[:, 0], path[:, 1], color=colour, lw=2.4 - 0.5 * (k % 3), ls=style, zorder=3)
        ax.plot(path[-1, 0], path[-1, 1], marker="o", ms=4, color=colour, zorder=5)
        for i in _ghost_indices(len(path), ghosts):
            ax.add_collection(PolyCollection(list(posed(robot, path[i], "se2")[:, :, :2]), facecolors=colour, alpha=0.25,
                                             edgecolors="none", zorder=2))  # fmt: skip
        handles.append(Patch(color=colour, label=f"user path '{name}' ({len(path)} states)"))
    for state, colour, label in (
        (scene.start, START_COLOUR, "start"),
        (scene.goal, GOAL_COLOUR, "goal"),
    ):
        ax.add_collection(PolyCollection(list(posed(robot, state, "se2")[:, :, :2]), facecolors=colour,
                                         edgecolors=colour, linewidths=0.3, zorder=4))  # fmt: skip
        handles.append(Patch(color=colour, label=label))
    pad = 0.03 * span.max()
    ax.set_xlim(lo[0] - pad, hi[0] + pad)
    ax.set_ylim(lo[1] - pad, hi[1] + pad)
    ax.set_aspect("equal")
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.set_title(f"{scene.name} (SE(2), top view)")
    ax.legend(
        handles=handles,
        loc="upper center",
        bbox_to_anchor=(0.5, -0.08),
        ncol=2,
        fontsize=8,
        frameon=False,
    )
    fig.tight_layout()
    return fig


def _view_3d(
    plt: Any, scene: Scene, names: list[str], ghosts: int, elev: float, azim: float
) -> Any:
    from matplotlib.patches import Patch
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    fig = plt.figure(figsize=(8.5, 7.5))
    ax = fig.add_subplot(projection="3d")
    handles, points = [], []
    groups: dict[str, list[np.ndarray]] = {}
    for part in scene.obstacles:  # one colour per part name, so a CAD-like scene reads part by part
        v, t = part.mesh()
        groups.setdefault(part.name or part.kind, []).append(np.asarray(v)[np.asarray(t)])
    for k, (label, tris) in enumerate(groups.items()):
        tri = np.concatenate(tris)
        colour = PART_COLOURS[k % len(PART_COLOURS)]
        ax.add_collection3d(
            Poly3DCollection(tri, facecolors=_shade(tri, colour), edgecolors="none", alpha=0.35)
        )
        points.append(tri.reshape(-1, 3))
        handles.append(Patch(color=colour, alpha=0.6, label=label))
    robot = scene.robot_mesh()
    for k, name in enumerate(names):
        path = scene.user_paths[name]
        colour = PATH_COLOURS[k % len(PATH_COLOURS)]
        ax.plot(path[:, 0], path[:, 1], path[:, 2], color=colour, lw=1.8)
        for i in _ghost_indices(len(path), ghosts):
            tri = posed(robot, path[i], "se3")
            ax.add_collection3d(
                Poly3DCollection(tri, facecolors=colour, edgecolors="none", alpha=0.18)
            )
        handles.append(Patch(color=colour, label=f"user path '{name}' ({len(path)} states)"))
    for state, colour, label in (
        (scene.start, START_COLOUR, "start"),
        (scene.goal, GOAL_COLOUR, "goal"),
    ):
        tri = posed(robot, state, "se3")
        ax.add_collection3d(
            Poly3DCollection(tri, facecolors=_shade(tri, colour), edgecolors="none", alpha=0.9)
        )
        points.append(tri.reshape(-1, 3))
        handles.append(Patch(color=colour, label=label))
    allp = np.vstack(points)
    lo, hi = allp.min(axis=0), allp.max(axis=0)
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_zlim(lo[2], hi[2])
    ax.set_box_aspect(tuple(np.maximum(hi - lo, 1e-9)))
    ax.view_init(elev=elev, azim=azim)
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.set_zlabel("z")
    ax.set_title(f"{scene.name} (SE(3))")
    ax.legend(
        handles=handles,
        loc="upper left",
        bbox_to_anchor=(0.0, 1.0),
        ncol=1,
        fontsize=7,
        frameon=False,
    )
    fig.tight_layout()
    return fig


def _shade(tri: np.ndarray, colour: str) -> np.ndarray:
    """Per-triangle RGBA of ``colour`` lit from above-front, so 3D shapes read without edges."""
    from matplotlib.colors import to_rgba

    n = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    n /= np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-300)
    light = np.array([0.3, -0.5, 0.8]) / np.linalg.norm([0.3, -0.5, 0.8])
    k = 0.55 + 0.45 * np.abs(n @ light)
    rgba = np.tile(to_rgba(colour), (len(tri), 1))
    rgba[:, :3] *= k[:, None]
    return rgba
