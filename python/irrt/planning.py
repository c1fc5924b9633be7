"""Running planners: :func:`plan` and its :class:`Result`; :func:`simplify` for any valid path."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from irrt import _core
from irrt.errors import InputError
from irrt.problem import Problem

#: Planner names: OMPL's two baselines, OMPL's KPIECE, the dynamic-domain RRT, the paper's
#: interactive planner and its bidirectional form.
PLANNERS = ("rrt", "rrtconnect", "kpiece", "ddrrt", "irrt", "irrt-connect")
#: The interactive planners (an :class:`irrt.IRRT` config; ``connect=True`` for I-RRT-Connect).
INTERACTIVE = ("irrt", "irrt-connect")

#: RRT's and the dynamic-domain RRT's parameters (``RrtConfig(dynamic_domain=True)`` is
#: ``"ddrrt"``), and RRT-Connect's, with the core's defaults: ``irrt.plan`` takes either.
RrtConfig = _core.RrtConfig
RrtConnectConfig = _core.RrtConnectConfig


#: What a planner returns (the native ``irrt._core.Result``): ``path`` is (n, state_len), start first,
#: goal last; ``extensions`` (I-RRT), ``tree_bytes`` (``plan`` only) and ``tree`` (I-RRT with
#: ``tree=True``, a :class:`irrt._core.NodeBatch`) are None otherwise. ``replace(**changes)``, ``to_json()``.
Result = _core.Result


def _positive(name: str, value: float | None) -> float | None:
    if value is None:
        return None
    v = float(value)
    if not math.isfinite(v) or v <= 0:
        raise InputError(f"must be a positive number, got {value}", field=name)
    return v


def _option(problem: Problem, planner: str, key: str) -> float | None:
    """A planner option from the problem file (e.g. ``rrt.range=10``), as OMPL.app applies it."""
    raw = problem.planner_options.get(planner, {}).get(key)
    if raw is None or raw == "":
        return None
    try:
        return float(raw)
    except ValueError:
        raise InputError(
            f"not a number: {raw!r}", file=problem.source, field=f"planner.{planner}.{key}"
        ) from None


def plan(
    problem: Problem,
    planner: str | Any = "rrtconnect",
    *,
    seed: int = 0,
    time_limit: float | None = None,
    max_iterations: int | None = None,
    max_nodes: int | None = None,
    range: float | None = None,
    goal_bias: float | None = None,
    extend: str | None = None,
    balance: str | None = None,
    simplify: bool = False,
    user: Any | None = None,
    stop: _core.StopFlag | None = None,
    max_memory_mb: float | None = None,
    tree: bool = False,
    threads: int | None = None,
) -> Result:
    """Plans from the problem's start to its goal; the GIL is released meanwhile.

    ``planner``: ``"rrt"``, ``"rrtconnect"``, ``"kpiece"`` (OMPL's KPIECE1: a grid over the
    position, exterior cells expanded first; it always keeps the free part of a blocked
    motion, so ``extend`` does not apply), ``"ddrrt"`` (RRT with dynamic domains: a sample
    farther from its nearest node than that node's radius is rejected unchecked; a node's
    radius is set when an extension from it fails, and adapts), ``"irrt"``, ``"irrt-connect"``,
    an :class:`irrt.RrtConfig` or :class:`irrt.RrtConnectConfig` (every parameter, e.g.
    ``RrtConfig(dynamic_domain=True, domain_radius=5.0)``; the keywords below override it) or an
    :class:`irrt.IRRT` / :func:`irrt.IRRTConnect` (with ``user``, an optional
    :class:`irrt.SimulatedUser`).
    ``range`` defaults to the problem file's option for this planner (RRT's for ``"ddrrt"``), else
    OMPL's 20 % of the space's maximum extent. ``extend`` (RRT, RRT-Connect):
    ``"to-obstacle"`` (the default: a blocked motion keeps its free part) or
    ``"ompl"`` (all or nothing, as OMPL). ``balance`` (RRT-Connect): which tree
    an iteration extends, ``"balanced"`` (the default: the turns alternate, but a
    tree with fewer than half the other's nodes is extended until it has not)
    or ``"alternate"`` (OMPL's turns). At least one of ``time_limit``,
    ``max_iterations``, ``max_nodes``, ``max_memory_mb`` must be given.

    ``stop``: an :class:`irrt.StopFlag`; setting it (from another thread or a
    signal handler) ends the run with status ``"stopped"``. ``max_memory_mb``:
    a budget in MiB for the planner's own storage, turned into a node budget
    (:func:`memory_node_budget`); reaching it ends the run with status
    ``"memory_limit"`` instead of exhausting the machine.

    ``threads``: I-RRT-Connect grows its computer's share on a thread of its
    own with 2 (default: the cores this process may use, at most 2);
    RRT-Connect grows its trees on 1 (the default) or 2; a seed gives the
    same run only with 1. On 2, each thread grows its own copy of the trees
    and sends the other its new nodes, so the trees take twice the memory
    (``max_memory_mb`` counts both copies).

    ``tree``: I-RRT only; the result's ``tree`` is then the final tree
    (a :class:`irrt._core.NodeBatch`: states, parents, labels, classes), copied out of the
    planner before it is dropped.
    """
    if planner in INTERACTIVE:
        planner = _core.IrrtConfig(connect=planner == "irrt-connect")
    configured = isinstance(planner, (_core.RrtConfig, _core.RrtConnectConfig))
    if not (configured or isinstance(planner, _core.IrrtConfig)) and planner not in PLANNERS:
        raise InputError(
            f"unknown planner {planner!r} (known: {', '.join(PLANNERS)})", field="planner"
        )
    time_limit = _positive("time_limit", time_limit)
    if max_iterations is not None and max_iterations <= 0:
        raise InputError("must be positive", field="max_iterations")
    if seed < 0:
        raise InputError("must be non-negative", field="seed")
    max_memory_mb = _positive("max_memory_mb", max_memory_mb)
    if isinstance(planner, _core.IrrtConfig):
        if extend is not None:
            raise InputError(
                "the interactive planners always extend to the obstacle", field="extend"
            )
        if balance is not None:
            raise InputError(
                "I-RRT-Connect's computer share keeps RRT-Connect's default balance",
                field="balance",
            )
        if range is not None or goal_bias is not None:
            planner = planner.replace(
                range=_positive("range", range) if range is not None else planner.range,
                goal_bias=float(goal_bias) if goal_bias is not None else planner.goal_bias,
            )
        return _core.plan_irrt(
            problem.native,
            planner,
            seed=int(seed),
            user=user.native(problem) if user is not None else None,
            time_limit=time_limit,
            max_iterations=max_iterations,
            max_nodes=max_nodes,
            simplify=simplify,
            stop=stop,
            max_memory_mb=max_memory_mb,
            tree=bool(tree),
            threads=threads,
        )
    if user is not None:
        raise InputError("a simulated user needs the irrt planner", field="user")
    if tree:
        raise InputError("the final tree needs the irrt planner", field="tree")
    if isinstance(planner, (_core.RrtConfig, _core.RrtConnectConfig)):
        name, config_range = planner.name, planner.range
    else:
        name, config_range = planner, None
    # The problem file's range applies where neither the keyword nor the config sets one.
    if range is None and config_range is None:
        range = _option(problem, "rrt" if name == "ddrrt" else name, "range")
    range = _positive("range", range)
    if goal_bias is not None and not (0.0 <= float(goal_bias) <= 1.0):
        raise InputError(f"must be in [0, 1], got {goal_bias}", field="goal_bias")
    return _core.plan(
        problem.native,
        planner,
        seed=int(seed),
        time_limit=time_limit,
        max_iterations=max_iterations,
        max_nodes=max_nodes,
        range=range,
        goal_bias=goal_bias,
        extend=extend,
        balance=balance,
        simplify=simplify,
        stop=stop,
        max_memory_mb=max_memory_mb,
        threads=threads,
    )


def memory_node_budget(problem: Problem, planner: str, max_memory_mb: float) -> tuple[int, int]:
    """(node budget, peak bytes per node) that ``max_memory_mb`` MiB gives ``planner`` on ``problem``.

    ``planner``: ``"rrt"``, ``"rrtconnect"``, ``"irrt"`` or ``"session"`` (an
    interactive :class:`irrt.Session`, which also keeps a copy of the tree for
    the viewer). A node costs its state, its parent and its nearest-neighbour
    index entry (I-RRT: and its labels), counted twice for the vectors'
    doubling and the index's rebuilds, after each tree's fixed room for its
    first 4096 nodes — the planner's peak, not the whole process
    (``crates/irrt-core/src/planner/memory.rs``).
    """
    return _core.memory_node_budget(problem.native, planner, float(max_memory_mb))


def simplify(problem: Problem, path: Any, seed: int = 0) -> np.ndarray:
    """A shorter valid path with the same end points: ``path`` shortcut natively (GIL released).

    The simplifier of ``plan(..., simplify=True)``: a change is kept only when
    its motions are valid, and the result is validated as a whole again; it
    is never longer than ``path`` and is ``path`` itself when nothing shorter
    is valid. ``path`` must be valid (else :class:`irrt.InputError` naming
    its first defect); deterministic for a ``seed``.
    """
    if int(seed) < 0:
        raise InputError("must be non-negative", field="seed")
    return _core.simplify(problem.native, problem.as_states(path, "path"), seed=int(seed))
