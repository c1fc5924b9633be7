"""OMPL's benchmark log format, as ``ompl::tools::Benchmark::saveResultsToStream`` writes it.

So that OMPL's own ``ompl_benchmark_statistics.py`` turns irrt's runs into
a Planner Arena database, the layout is reproduced line for line: the
version line, the experiment header, the setup and CPU blocks between
``<<<|`` and ``|>>>``, the ``status`` enum, then per planner its common
properties (``name = value``), its sorted run property names (``name TYPE``)
and one ``; ``-terminated line of values per run, closed by ``.``. A
property a run does not have (the solution length of an unsolved run) is
left empty, as OMPL does. One log holds one experiment (one problem): the
statistics script reads one experiment per file.
"""

from __future__ import annotations

import math
import os
import platform
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

#: ``base::PlannerStatus(i).asString()`` for i < TYPE_COUNT, as the OMPL
#: 2.0 library on PyPI prints them (it has no string for ABORT and
#: INFEASIBLE, hence the two trailing "Unknown status").
STATUS_NAMES = (
    "Unknown status",
    "Invalid start",
    "Invalid goal",
    "Unrecognized goal type",
    "Timeout",
    "Approximate solution",
    "Exact solution",
    "Crash",
    "Unknown status",
    "Unknown status",
)
TIMEOUT, EXACT_SOLUTION, ABORT = 4, 6, 8

#: irrt's status → OMPL's. OMPL ends every run through a termination
#: condition, time or iteration count alike, and reports it as TIMEOUT.
STATUS_CODES = {"exact_solution": EXACT_SOLUTION, "timeout": TIMEOUT, "iteration_limit": TIMEOUT,
                "node_limit": TIMEOUT, "memory_limit": TIMEOUT, "stopped": ABORT}  # fmt: skip

PROPERTY_TYPES = ("REAL", "INTEGER", "BOOLEAN", "ENUM", "VARCHAR(128)")


@dataclass
class PlannerRuns:
    """One planner configuration's block: OMPL name, common properties, one property map per run."""

    name: str
    common: dict[str, str] = field(default_factory=dict)
    #: Each run maps ``"name TYPE"`` (e.g. ``"time REAL"``) to its value.
    runs: list[dict[str, Any]] = field(default_factory=list)


@dataclass
class Experiment:
    name: str
    planners: list[PlannerRuns]
    time_limit: float
    run_count: int
    seed: int
    total_time: float
    setup: str = ""
    version: str = ""
    host: str = field(default_factory=platform.node)
    start_time: str = ""
    memory_limit: float = 0.0
    #: ``"name TYPE"`` → value, the experiment's own parameters (OMPL's addExperimentParameter).
    parameters: dict[str, Any] = field(default_factory=dict)
    cpu_info: str = field(default_factory=lambda: cpu_info())


def cpu_info() -> str:
    """The CPU model and core count (OMPL prints the machine's CPU description here)."""
    model = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo") as f:
            names = [line.split(":", 1)[1].strip() for line in f if line.startswith("model name")]
        if names:
            model = names[0]
    except OSError:
        pass
    return f"{model}\n{os.cpu_count()} cores\n"


def format_value(value: Any) -> str:
    """OMPL's spelling: booleans 0/1, NaN and infinity as OMPL's toString ("nan", "inf"), None empty."""
    if value is None:
        return ""
    if isinstance(value, bool):
        return "1" if value else "0"
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    return str(value)


def _check_property(name: str) -> None:
    parts = name.split()
    if len(parts) < 2 or parts[-1] not in PROPERTY_TYPES:
        raise ValueError(f"run property {name!r} must be 'name TYPE' with TYPE in {PROPERTY_TYPES}")
    if any(c in name for c in ";\n"):
        raise ValueError(f"run property {name!r} contains a separator")


def render(exp: Experiment) -> str:
    """The log text (see the module docstring)."""
    from datetime import datetime

    from irrt import __version__

    out: list[str] = [
        f"irrt version {exp.version or __version__}",
        f"Experiment {exp.name or 'NO_NAME'}",
        f"{len(exp.parameters)} experiment properties",
        *(f"{k} = {format_value(v)}" for k, v in sorted(exp.parameters.items())),
        f"Running on {exp.host or 'UNKNOWN'}",
        f"Starting at {exp.start_time or datetime.now().strftime('%Y-%b-%d %H:%M:%S.%f')}",
        "<<<|",
        exp.setup.rstrip("\n"),
        "|>>>",
        "<<<|",
        exp.cpu_info.rstrip("\n"),
        "|>>>",
        f"{exp.seed} is the random seed",
        f"{exp.time_limit:g} seconds per run",
        f"{exp.memory_limit:g} MB per run",
        f"{exp.run_count} runs per planner",
        f"{exp.total_time!r} seconds spent to collect the data",
        "1 enum type",
        "status|" + "|".join(STATUS_NAMES),
        f"{len(exp.planners)} planners",
    ]
    for planner in exp.planners:
        out.append(planner.name)
        out.append(f"{len(planner.common)} common properties")
        out += [f"{k} = {v}" for k, v in sorted(planner.common.items())]
        names = sorted({k for run in planner.runs for k in run})
        for name in names:
            _check_property(name)
        out.append(f"{len(names)} properties for each run")
        out += names
        out.append(f"{len(planner.runs)} runs")
        for run in planner.runs:
            out.append("".join(f"{format_value(run.get(name))}; " for name in names))
        out.append(".")
    return "\n".join(out) + "\n"


def write_log(path: str | os.PathLike[str], exp: Experiment) -> Path:
    """Writes the log (atomically: a half-written log would be parsed into a truncated database)."""
    path = Path(path)
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(render(exp))
    os.replace(tmp, path)
    return path


def run_properties(
    result: Any, *, correct: bool | None, user_speed: float | None = None
) -> dict[str, Any]:
    """OMPL's per-run properties for an :class:`irrt.Result` (the ones irrt can measure honestly).

    OMPL's ``memory REAL`` is not written: irrt does not measure a run's
    memory, and a made-up number would be worse than none.
    """
    props: dict[str, Any] = {
        "time REAL": float(result.time_s),
        "status ENUM": STATUS_CODES.get(result.status, 0),
        "solved BOOLEAN": bool(result.solved),
        "iterations INTEGER": int(result.iterations),
        "graph states INTEGER": int(result.nodes),
        "collision checks INTEGER": int(result.checks),
        "seed INTEGER": int(result.seed),
    }
    if result.solved:
        props |= {
            "approximate solution BOOLEAN": False,
            "solution difference REAL": 0.0,
            "solution length REAL": float(result.path_length),
            "solution segments INTEGER": max(0, len(result.path) - 1),
        }
        if correct is not None:
            props["correct solution BOOLEAN"] = bool(correct)
    if result.extensions is not None:
        for k in ("collision", "obstacle", "reached"):
            props[f"extensions {k} INTEGER"] = int(result.extensions.get(k, 0))
    if user_speed is not None:
        props["user speed REAL"] = float(user_speed)
    return props


def experiment_for(
    name: str, blocks: Sequence[PlannerRuns], *, time_limit: float, runs: int, seed: int, total_time: float,
    setup: str, parameters: Mapping[str, Any] | None = None,
) -> Experiment:  # fmt: skip
    """An :class:`Experiment` stamped with this machine and the current time."""
    from datetime import datetime

    return Experiment(
        name=name,
        planners=list(blocks),
        time_limit=time_limit,
        run_count=runs,
        seed=seed,
        total_time=total_time,
        setup=setup,
        start_time=datetime.now().strftime("%Y-%b-%d %H:%M:%S.%f"),
        parameters=dict(parameters or {}),
    )
