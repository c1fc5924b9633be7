"""``irrt bench --user-trace``: a recorded user (docs/trace.md) as the simulated user of I-RRT runs.

A :class:`TraceTask` is a :class:`irrt.experiments.bench.BenchTask` whose
I-RRT run is guided by a trace file replayed by ``user_clock``, exactly as
``irrt plan --planner irrt --user-trace FILE --user-clock CLOCK`` replays
it; :func:`execute` runs either kind of task (in a worker process too, so
both are module-level and picklable). The trace is read once per process.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from typing import Any

from irrt.experiments.bench import BenchTask


@dataclass(frozen=True)
class TraceTask(BenchTask):
    """One I-RRT run guided by the trace at ``user_trace``, replayed by ``user_clock``."""

    user_trace: str = ""
    user_clock: str = "iterations"


@lru_cache(maxsize=8)
def trace_user(problem: str, path: str, clock: str) -> Any:
    """The :class:`irrt.UserTrace` of ``path`` for the problem named ``problem`` (cached in this process)."""
    from irrt.experiments.runner import load_problem
    from irrt.trace import load_user

    return load_user(load_problem(problem), path, clock)


def execute(task: BenchTask) -> dict[str, Any]:
    """The OMPL run properties of ``task``; a :class:`TraceTask` runs with its recorded user."""
    from irrt.experiments import bench
    from irrt.experiments.omplog import run_properties
    from irrt.experiments.runner import load_problem
    from irrt.planning import plan

    if not isinstance(task, TraceTask):
        return bench.execute(task)
    problem = load_problem(task.problem)
    planner, _, kwargs = bench.build(problem, task)
    user = trace_user(task.problem, task.user_trace, task.user_clock)
    result = plan(problem, planner, seed=task.seed, time_limit=task.time_limit, max_iterations=task.max_iterations,
                  user=user, **kwargs)  # fmt: skip
    correct = problem.validate_path(result.path).valid if result.solved else None
    return run_properties(result, correct=correct)


def trace_properties(common: dict[str, str], path: str, clock: str) -> dict[str, str]:
    """A planner block's settings with the recorded user in place of a user path."""
    return {
        **common,
        "user_path": "none",
        "user_speed": "none",
        "user_trace": path,
        "user_clock": clock,
    }
