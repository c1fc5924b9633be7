"""``irrt bench``: planners × problems × runs, as OMPL's Benchmark runs them, into OMPL's log format.

Planner specs are ``rrt``, ``rrtconnect``, ``irrt`` or ``irrt-connect`` with options after a
colon: ``irrt:sampler=mag,sigma=0.5,speed=0.001,path=user``. Since specs
are themselves comma-separated, an item with ``=`` and no ``:`` continues
the previous spec's options. irrt's options: ``sampler``, ``sigma``,
``sigma_rotation``, ``alpha``, ``p``, ``k``, ``collision_cost``, ``adaptive``
(0 or 1), ``range``, ``goal_bias``, and its simulated user's ``speed``,
``path``, ``jitter``, ``leash``. ``rrt`` and ``rrtconnect`` take ``range``
and ``extend`` (``to-obstacle`` or ``ompl``), ``rrt`` also ``goal_bias``, ``rrtconnect`` also
``balance`` (``balanced`` or ``alternate``).
``irrt-connect`` takes irrt's and ``authority`` and ``threads`` (runs repeat
exactly with ``threads=1``, its default here). Run ``r`` of every planner uses seed
``base seed + r`` (OMPL reseeds per run too), so ``irrt plan --seed``
reproduces any run. Runs go one at a time by default, as in OMPL's
Benchmark: timings of concurrent runs on a shared machine are not
comparable; ``--workers`` trades that for throughput.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

from irrt.errors import InputError

BASE_PLANNERS = {
    "rrt": "RRT",
    "rrtconnect": "RRTConnect",
    "kpiece": "KPIECE1",
    "ddrrt": "DDRRT",
    "irrt": "IRRT",
    "irrt-connect": "IRRTConnect",
}
#: The interactive kinds (an irrt.IRRT config and, optionally, a simulated user).
INTERACTIVE = ("irrt", "irrt-connect")
#: Options each planner accepts, with their parser.
OPTIONS: dict[str, dict[str, type]] = {
    "rrt": {"range": float, "goal_bias": float, "extend": str},
    "rrtconnect": {"range": float, "extend": str, "balance": str},
    "kpiece": {"range": float, "goal_bias": float},
    "ddrrt": {"range": float, "goal_bias": float, "extend": str},
    "irrt": {"sampler": str, "sigma": float, "alpha": float, "p": int, "range": float, "goal_bias": float,
             "sigma_rotation": float, "k": int, "collision_cost": float, "adaptive": int,
             "speed": float, "path": str, "jitter": float, "leash": float},
}  # fmt: skip
OPTIONS["irrt-connect"] = {**OPTIONS["irrt"], "authority": float, "threads": int}


@dataclass(frozen=True)
class PlannerSpec:
    """One planner configuration of the benchmark."""

    kind: str
    options: tuple[tuple[str, Any], ...] = ()

    @property
    def opts(self) -> dict[str, Any]:
        return dict(self.options)

    @property
    def label(self) -> str:
        return self.kind + (
            ":" + ",".join(f"{k}={v}" for k, v in self.options) if self.options else ""
        )

    @property
    def ompl_name(self) -> str:
        """``geometric_<Planner>`` as OMPL names it; options in brackets tell configurations apart."""
        base = f"geometric_{BASE_PLANNERS[self.kind]}"
        return base + (f"[{','.join(f'{k}={v}' for k, v in self.options)}]" if self.options else "")


def _parse_option(kind: str, item: str) -> tuple[str, Any]:
    key, sep, value = item.partition("=")
    key, value = key.strip(), value.strip()
    if not sep or not key or not value:
        raise InputError(f"bad planner option {item!r} (expected KEY=VALUE)", field="--planners")
    allowed = OPTIONS[kind]
    if key not in allowed:
        raise InputError(
            f"unknown option {key!r} for {kind} (known: {', '.join(allowed)})", field="--planners"
        )
    try:
        parsed = allowed[key](value)
    except ValueError:
        raise InputError(
            f"{kind} option {key}: not a number: {value!r}", field="--planners"
        ) from None
    if isinstance(parsed, float) and (not math.isfinite(parsed) or parsed < 0):
        raise InputError(
            f"{kind} option {key}: must be a finite non-negative number, got {value}",
            field="--planners",
        )
    if key == "sampler":
        from irrt.interactive import SAMPLERS

        if parsed not in SAMPLERS:
            raise InputError(
                f"unknown sampler {parsed!r} (known: {', '.join(SAMPLERS)})", field="--planners"
            )
    return key, parsed


def parse_planners(texts: list[str] | str) -> list[PlannerSpec]:
    """``"rrt,irrt:sampler=mag,sigma=0.5"`` → two specs (see the module docstring)."""
    items = [
        t.strip()
        for text in ([texts] if isinstance(texts, str) else texts)
        for t in text.split(",")
    ]
    items = [t for t in items if t]
    if not items:
        raise InputError("no planner given", field="--planners")
    specs: list[tuple[str, list[tuple[str, Any]]]] = []
    for item in items:
        if "=" in item and ":" not in item:
            if not specs:
                raise InputError(f"option {item!r} before any planner", field="--planners")
            specs[-1][1].append(_parse_option(specs[-1][0], item))
            continue
        kind, _, first = item.partition(":")
        kind = kind.strip().lower()
        if kind not in BASE_PLANNERS:
            raise InputError(
                f"unknown planner {kind!r} (known: {', '.join(BASE_PLANNERS)})", field="--planners"
            )
        specs.append((kind, [_parse_option(kind, first)] if first.strip() else []))
    out = []
    for kind, options in specs:
        keys = [k for k, _ in options]
        if len(set(keys)) != len(keys):
            raise InputError(f"repeated option in {kind}:{','.join(keys)}", field="--planners")
        out.append(PlannerSpec(kind, tuple(options)))
    if len({s.label for s in out}) != len(out):
        raise InputError("the same planner configuration is given twice", field="--planners")
    return out


@dataclass(frozen=True)
class BenchTask:
    """One run: everything a worker needs (it is pickled)."""

    problem: str
    planner: PlannerSpec
    run: int
    seed: int
    time_limit: float | None
    max_iterations: int | None
    user_path: str | None = None
    user_speed: float | None = None


def user_of(
    planner: PlannerSpec, default_path: str | None, default_speed: float | None
) -> tuple[str | None, float | None]:
    """The user path and speed an I-RRT spec runs with (its own options first); none for RRT."""
    if planner.kind not in INTERACTIVE:
        return None, None
    o = planner.opts
    path = o.get("path", default_path)
    speed = o.get("speed", default_speed)
    if path is None:
        return None, None
    if speed is None or speed <= 0:
        raise InputError(
            f"{planner.label}: a user path needs a positive speed (speed= or --user-speed)",
            field="--user-speed",
        )
    return path, float(speed)


def build(problem: Any, task: BenchTask) -> tuple[Any, Any, dict[str, Any]]:
    """The planner object, the simulated user (or None) and plan()'s keyword options for ``task``."""
    from irrt import interrupt
    from irrt.interactive import IRRT, SimulatedUser
    from irrt.resolve import user_path

    o = task.planner.opts
    kwargs: dict[str, Any] = {
        k: o[k] for k in ("range", "goal_bias", "extend", "balance") if k in o
    }
    kwargs["stop"] = (
        interrupt.STOP
    )  # Ctrl-C stops an in-process run at once (its row is then dropped)
    if task.planner.kind not in INTERACTIVE:
        return task.planner.kind, None, kwargs
    given = ("sampler", "sigma", "alpha", "p", "sigma_rotation", "k", "collision_cost", "authority")
    config = IRRT(
        **{k: o[k] for k in given if k in o}, adaptive=bool(o.get("adaptive", IRRT().adaptive)),
        connect=task.planner.kind == "irrt-connect",
    )  # fmt: skip
    if task.planner.kind == "irrt-connect":
        kwargs["threads"] = int(o.get("threads", 1))
    user = None
    if task.user_path is not None:
        user = SimulatedUser(user_path(problem, task.user_path), speed=float(task.user_speed or 0), clock="iterations",
                             jitter=float(o.get("jitter", 0.0)), leash=o.get("leash"))  # fmt: skip
    return config, user, kwargs


def execute(task: BenchTask) -> dict[str, Any]:
    """Runs ``task`` and returns its OMPL run properties (the solution is re-validated for ``correct solution``)."""
    from irrt.experiments.omplog import run_properties
    from irrt.experiments.runner import load_problem
    from irrt.planning import plan

    problem = load_problem(task.problem)
    planner, user, kwargs = build(problem, task)
    result = plan(problem, planner, seed=task.seed, time_limit=task.time_limit, max_iterations=task.max_iterations,
                  user=user, **kwargs)  # fmt: skip
    correct = problem.validate_path(result.path).valid if result.solved else None
    return run_properties(result, correct=correct, user_speed=task.user_speed)


def progress_line(done: int, total: int, task: BenchTask, props: dict[str, Any]) -> str:
    """One finished run, for the terminal or a log: ``[3/20] slot rrt run 2: solved in 0.0123 s``."""
    verdict = "solved" if props["solved BOOLEAN"] else "unsolved"
    return f"[{done}/{total}] {task.problem} {task.planner.label} run {task.run}: {verdict} in {props['time REAL']:.4g} s"


def common_properties(
    problem: Any, planner: PlannerSpec, user_path: str | None, user_speed: float | None
) -> dict[str, str]:
    """The block's ``name = value`` lines: the settings the planner actually ran with."""
    from irrt import _core
    from irrt.planning import _option

    o = planner.opts
    # plan() reads the problem file's range (RRT's for ddrrt); I-RRT has its own default.
    file_kind = "rrt" if planner.kind == "ddrrt" else planner.kind
    from_file = _option(problem, file_kind, "range") if planner.kind not in INTERACTIVE else None
    rng = o.get("range") or from_file or 0.2 * problem.maximum_extent
    common = {"range": f"{rng:g}"}
    if planner.kind in ("rrt", "rrtconnect", "ddrrt"):
        common["extend"] = str(o.get("extend", _core.RrtConnectConfig().extend))
    if planner.kind == "rrtconnect":
        common["balance"] = str(o.get("balance", _core.RrtConnectConfig().balance))
    if planner.kind in ("rrt", "kpiece", "ddrrt", *INTERACTIVE):
        common["goal_bias"] = f"{o.get('goal_bias', 0.05):g}"
    if planner.kind == "ddrrt":
        domain = _core.RrtConfig(dynamic_domain=True)
        common["domain_radius"] = f"{domain.domain_radius or rng:g}"
        common["domain_alpha"] = f"{domain.domain_alpha:g}"
    if planner.kind == "irrt-connect":
        common["authority"] = f"{o.get('authority', _core.IrrtConfig().authority):g}"
        common["threads"] = str(o.get("threads", 1))
    if planner.kind in INTERACTIVE:
        sigma = o.get("sigma") or 0.02 * problem.maximum_extent
        common |= {"sampler": str(o.get("sampler", "irrt")), "sigma": f"{sigma:g}", "alpha": f"{o.get('alpha', 0.5):g}",
                   "p": str(o.get("p", 10)), "user_path": user_path or "none",
                   "user_speed": "none" if user_speed is None else f"{user_speed:g}", "user_clock": "iterations"}  # fmt: skip
    return common


@dataclass
class Block:
    """The results of one planner on one problem, in run order."""

    planner: PlannerSpec
    common: dict[str, str]
    runs: dict[int, dict[str, Any]] = field(default_factory=dict)

    def ordered(self) -> list[dict[str, Any]]:
        return [self.runs[k] for k in sorted(self.runs)]


def summarize(runs: list[dict[str, Any]]) -> dict[str, Any]:
    """The terminal table's row: solved share, mean and median time, medians of iterations, states, length."""
    import numpy as np

    def med(key: str, rows: list[dict[str, Any]]) -> float | None:
        vals = [r[key] for r in rows if r.get(key) is not None]
        return float(np.median(vals)) if vals else None

    solved = [r for r in runs if r["solved BOOLEAN"]]
    times = [r["time REAL"] for r in runs]
    return {
        "runs": len(runs),
        "solved": len(solved),
        "mean_time": float(np.mean(times)) if times else None,
        "median_time": med("time REAL", runs),
        "median_iterations": med("iterations INTEGER", runs),
        "median_states": med("graph states INTEGER", runs),
        "median_length": med("solution length REAL", solved),
        "correct": sum(1 for r in solved if r.get("correct solution BOOLEAN")),
    }
