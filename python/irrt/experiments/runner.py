"""One run of the sweep, in whatever process executes it: a :class:`RunSpec` in, a row out.

Workers (local processes or Ray tasks) only compute; they return plain
dicts and never touch the results database, which only the parent writes.
The problem and the user path are loaded once per worker process and kept,
since loading costs more than many of the runs themselves.
"""

from __future__ import annotations

import os
import socket
from functools import lru_cache
from typing import Any

from irrt.experiments.grid import RunSpec

#: The columns a worker fills, in the store's order (besides the RunSpec's own).
RESULT_FIELDS = (
    "solved",
    "status",
    "time_s",
    "iterations",
    "nodes",
    "checks",
    "path_length",
    "ext_collision",
    "ext_obstacle",
    "ext_reached",
    "worker",
)


@lru_cache(maxsize=4)
def load_problem(scene: str) -> Any:
    """``irrt.load(scene)``, once per process."""
    from irrt.resolve import load

    return load(scene)


@lru_cache(maxsize=8)
def _user_path(scene: str, name: str) -> Any:
    from irrt.resolve import user_path

    return user_path(load_problem(scene), name)


def load_scene(scene: str, user_path: str) -> tuple[Any, Any]:
    """The problem and its user path (cached in this process)."""
    return load_problem(scene), _user_path(scene, user_path)


def execute(spec: RunSpec) -> dict[str, Any]:
    """Runs I-RRT with a simulated user on the iteration clock and returns the row for ``spec``."""
    from irrt import interrupt
    from irrt.interactive import IRRT, SimulatedUser
    from irrt.planning import plan

    problem, path = load_scene(spec.scene, spec.user_path)
    result = plan(
        problem,
        IRRT(
            sampler=spec.sampler,
            sigma=spec.sigma,
            alpha=spec.alpha,
            p=spec.p,
            connect=spec.planner == "irrt-connect",
        ),
        seed=spec.seed,
        threads=1 if spec.planner == "irrt-connect" else None,
        time_limit=spec.time_limit,
        max_iterations=spec.max_iterations,
        user=SimulatedUser(path, speed=spec.speed, clock="iterations"),
        stop=interrupt.STOP,  # Ctrl-C stops an in-process run at once (the pool then drops its row)
    )
    ext = result.extensions or {}
    return {
        "key": spec.key,
        "solved": bool(result.solved),
        "status": result.status,
        "time_s": float(result.time_s),
        "iterations": int(result.iterations),
        "nodes": int(result.nodes),
        "checks": int(result.checks),
        "path_length": result.path_length,
        "ext_collision": int(ext.get("collision", 0)),
        "ext_obstacle": int(ext.get("obstacle", 0)),
        "ext_reached": int(ext.get("reached", 0)),
        "worker": f"{socket.gethostname()}:{os.getpid()}",
    }
