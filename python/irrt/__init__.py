"""irrt — interactive motion planning (I-RRT) for assembly and disassembly in CAD scenes.

The native engine (``irrt._core``, Rust) holds the spaces, the collision
checker, the nearest-neighbour structures and the planners; this package
loads problems, runs planners and prints results. This module is the public
façade: it re-exports the library's layers (ARCHITECTURE.md) and nothing below
it imports it.

Quick start::

    import irrt
    problem = irrt.load("slot")                    # a built-in scene, a .toml scene file or a .cfg path
    result = irrt.plan(problem, planner="rrtconnect", seed=1, time_limit=10)
    assert problem.validate_path(result.path).valid
    shorter = irrt.simplify(problem, result.path, seed=1)   # shortcut any valid path
"""

from __future__ import annotations

from irrt._core import StopFlag, __version__
from irrt.errors import (
    InputError,
    InvalidStateError,
    IrrtError,
    MeshError,
    PlannerError,
    SessionFileError,
)
from irrt.interactive import IRRT, IRRTConnect, Session, SimulatedUser, UserTrace
from irrt.planning import PLANNERS, Result, RrtConfig, RrtConnectConfig, plan, simplify
from irrt.problem import PathCheck, Problem
from irrt.resolve import load, load_scene, load_session
from irrt.scene import Scene
from irrt.tree import Tree

__all__ = [
    "__version__",
    "IRRT",
    "IRRTConnect",
    "InputError",
    "InvalidStateError",
    "IrrtError",
    "MeshError",
    "PlannerError",
    "PLANNERS",
    "PathCheck",
    "Problem",
    "Result",
    "RrtConfig",
    "RrtConnectConfig",
    "Scene",
    "Session",
    "SessionFileError",
    "SimulatedUser",
    "StopFlag",
    "Tree",
    "UserTrace",
    "load",
    "load_scene",
    "load_session",
    "plan",
    "simplify",
]
