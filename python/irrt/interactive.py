"""I-RRT from Python: its parameters, simulated users, and the live :class:`Session`.

The paper's interactive planner (Taïx, Flavigné, Ferré, §V, Algorithm 2)
runs natively; ``Session`` starts it in its own thread and every method
here returns at once (none waits for the planner, none holds the GIL while
touching shared state). Pseudo-forces (``fa``, ``fr``, ``fu``) are vectors
in the space's metric tangent coordinates at ``q_user``: translation, then
rotation scaled so lengths are C-space distances (SE(2): ``w·dθ``; SE(3):
``w/2·ω``) — see ``crates/irrt-core/src/interactive/metric.rs``.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from irrt import _core
from irrt.errors import InputError
from irrt.problem import Problem

SAMPLERS = ("irrt", "mag", "path", "mag+cs", "path+cs", "uniform")
CLOCKS = ("iterations", "seconds")


@dataclass(frozen=True)
class IRRT:
    """I-RRT parameters, with the paper's defaults (α = 0.5, p = 10).

    ``sigma`` (scene distance units) defaults to 2 % of the space's maximum
    extent; ``range`` (longest extension) to 20 % of it, as RRT's.
    """

    sampler: str = "irrt"
    alpha: float = 0.5
    p: int = 10
    sigma: float | None = None
    range: float | None = None
    goal_bias: float = 0.05
    uniform_period_min: int = 2
    uniform_period_max: int = 20
    cs_fraction: float = 0.5
    fa_gain: float = 1.0
    fa_saturation: float | None = None

    def native(self, seed: int) -> _core.NativeIrrtConfig:
        if self.sampler not in SAMPLERS:
            raise InputError(f"unknown sampler {self.sampler!r} (known: {', '.join(SAMPLERS)})", field="sampler")
        return _core.NativeIrrtConfig(**asdict(self), seed=int(seed))


@dataclass(frozen=True)
class SimulatedUser:
    """A user following ``path`` at ``speed`` C-space distance per iteration
    (``clock="iterations"``, deterministic) or per second (``"seconds"``),
    with Gaussian ``jitter`` (metric units); the user stops at the end."""

    path: np.ndarray
    speed: float
    clock: str = "iterations"
    jitter: float = 0.0
    fu_horizon: float | None = None

    def native(self, problem: Problem) -> _core.NativeUserPath:
        if self.clock not in CLOCKS:
            raise InputError(f"unknown clock {self.clock!r} (known: {', '.join(CLOCKS)})", field="user_clock")
        path = problem.as_states(self.path, "user_path")
        return _core.NativeUserPath(
            path, speed=float(self.speed), clock=self.clock, jitter=float(self.jitter), fu_horizon=self.fu_horizon
        )


@dataclass(frozen=True)
class UserTrace:
    """A recorded user replayed: ``times`` (seconds, or planner iterations
    with ``clock="iterations"``), ``states`` (n, state_len) and optionally
    ``fu`` (n, dimension); interpolated between samples, still after the last."""

    times: np.ndarray
    states: np.ndarray
    fu: np.ndarray | None = None
    clock: str = "seconds"

    def native(self, problem: Problem) -> _core.NativeUserTrace:
        if self.clock not in CLOCKS:
            raise InputError(f"unknown clock {self.clock!r} (known: {', '.join(CLOCKS)})", field="user_clock")
        states = problem.as_states(self.states, "user_trace")
        times = np.ascontiguousarray(self.times, dtype=np.float64).reshape(-1)
        fu = None if self.fu is None else np.ascontiguousarray(self.fu, dtype=np.float64)
        return _core.NativeUserTrace(times, states, fu, clock=self.clock)


class Session:
    """The two loops at once: ``start()`` runs I-RRT in a native thread.

    ``set_user(q, fu=None)`` from any thread; ``feedback()``,
    ``nodes(since=k)`` and ``labels()`` read what the planner published; ``pause()``,
    ``resume()``, ``stop()``; ``result()`` once finished. A failure of the
    planner thread raises :class:`irrt.PlannerError` from these calls.
    """

    def __init__(
        self,
        problem: Problem,
        planner: IRRT | None = None,
        *,
        user: SimulatedUser | UserTrace | None = None,
        seed: int = 0,
        time_limit: float | None = None,
        max_iterations: int | None = None,
        max_nodes: int | None = None,
        _panic_at_iteration: int | None = None,
    ) -> None:
        self.problem = problem
        self.planner = planner or IRRT()
        self.user = user
        self.seed = seed
        self._limits = dict(time_limit=time_limit, max_iterations=max_iterations, max_nodes=max_nodes)
        if all(v is None for v in self._limits.values()):
            self._limits["time_limit"] = 3600.0 * 24  # an interactive session runs until stopped
        self._native: _core.NativeSession | None = None
        self._fault = _panic_at_iteration  # fault injection for the tests

    @property
    def native(self) -> _core.NativeSession:
        if self._native is None:
            raise InputError("the session is not started (call start())", field="session")
        return self._native

    def start(self) -> Session:
        if self._native is not None and not self._native.finished:
            raise InputError("the session is already running", field="session")
        self._native = _core.NativeSession(
            self.problem.native,
            self.planner.native(self.seed),
            user=self.user.native(self.problem) if self.user else None,
            **self._limits,
            _panic_at_iteration=self._fault,
        )
        return self

    def set_user(self, q: Any, fu: Any | None = None) -> None:
        qa = self.problem.as_states(q, "q")[0]
        fa = None if fu is None else np.ascontiguousarray(fu, dtype=np.float64)
        self.native.set_user(qa, fa)

    def clear_user(self) -> None:
        self.native.clear_user()

    def feedback(self) -> dict[str, Any]:
        return self.native.feedback()

    def nodes(self, since: int = 0) -> dict[str, Any]:
        return self.native.nodes(since)

    def labels(self) -> dict[str, Any]:
        """``collision_labels`` and ``distance_labels`` of every node now (no states: cheaper than ``nodes()``)."""
        return self.native.labels()

    def pause(self) -> None:
        self.native.pause()

    def resume(self) -> None:
        self.native.resume()

    def stop(self) -> None:
        self.native.stop()

    def wait(self, timeout: float) -> bool:
        return self.native.wait(timeout)

    @property
    def finished(self) -> bool:
        return self.native.finished

    def result(self):
        """The :class:`irrt.Result` once finished, else None."""
        from irrt.planning import Result

        raw = self.native.result()
        return None if raw is None else Result.from_raw(raw, self.problem, self.seed)

    def __enter__(self) -> Session:
        return self.start() if self._native is None else self

    def __exit__(self, *exc: object) -> None:
        if self._native is not None:
            self._native.stop()
            self._native.wait(10.0)
