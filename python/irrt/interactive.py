"""I-RRT from Python: its parameters, simulated users, and the live :class:`Session`.

The paper's interactive planner (Taïx, Flavigné, Ferré, §V, Algorithm 2)
runs natively; ``Session`` starts it in its own thread and every method
here returns at once (none waits for the planner, none holds the GIL while
touching shared state). Pseudo-forces (``fa``, ``fr``, ``fu``) are vectors
in the space's metric tangent coordinates at ``q_user``: translation, then
rotation scaled by the robot's radius ``r`` so lengths are displacements of
the robot's points (SE(2): ``r·dθ``; SE(3): ``r·ω``) — see
``crates/irrt-core/src/interactive/metric.rs`` and docs/irrt.md.
"""

from __future__ import annotations

import math
import os
from dataclasses import asdict, dataclass
from typing import Any, TypedDict

import numpy as np

from irrt import _core
from irrt.errors import InputError
from irrt.problem import Problem

SAMPLERS = ("irrt", "mag", "path", "path-live", "mag+cs", "path+cs", "uniform")
CLOCKS = ("iterations", "seconds")
#: The largest ``k`` of the choice of ``q_near`` (the core's ``MAX_K``).
MAX_K = 64


@dataclass(frozen=True)
class IRRT:
    """I-RRT parameters, with the paper's defaults (α = 0.5, p = 10).

    ``sigma`` is a displacement of the robot (a rotation counts as angle ×
    :attr:`Problem.robot_radius`); by default the least of 2 % of the space's
    maximum extent and 5 % of the robot's radius, one rule for every
    problem. ``sigma_rotation`` (radians) overrides it for the rotation
    coordinates. ``alpha`` is the user's share of ``Fr`` with both forces
    in one unit (``Fu / fu_unit``, default σ; ``Fa / fa_saturation``,
    default the range). ``q_near`` is the least ``d · (1 + collision_cost ·
    Lc)`` among the ``k`` nearest nodes (``k = 1``: plain nearest).
    ``adaptive`` sets σ, the uniform-shot period and α online from the
    measured user (``crates/irrt-core/src/interactive/adaptive.rs``).
    ``sampler="path"`` samples around the simulated user's predefined
    path; ``"path-live"`` around the path walked so far. ``range`` (longest
    extension) defaults to 20 % of the extent, as RRT's.
    """

    sampler: str = "irrt"
    alpha: float = 0.5
    p: int = 10
    sigma: float | None = None
    sigma_rotation: float | None = None
    k: int = 1
    collision_cost: float = 1.0
    adaptive: bool = False
    range: float | None = None
    goal_bias: float = 0.05
    uniform_period_min: int = 2
    uniform_period_max: int = 20
    fa_gain: float = 1.0
    fa_saturation: float | None = None
    fu_unit: float | None = None

    def native(self, seed: int) -> _core.NativeIrrtConfig:
        if self.sampler not in SAMPLERS:
            raise InputError(
                f"unknown sampler {self.sampler!r} (known: {', '.join(SAMPLERS)})", field="sampler"
            )
        return _core.NativeIrrtConfig(**asdict(self), seed=int(seed))


@dataclass(frozen=True)
class SimulatedUser:
    """A user following ``path`` at ``speed`` C-space distance per iteration
    (``clock="iterations"``, deterministic) or per second (``"seconds"``),
    with Gaussian ``jitter`` (metric units); the user stops at the end.

    ``leash`` (metric units): the user feels the planner's ``Fa`` and walks
    back along the path while ``|Fa|`` exceeds it, then leads on — a person
    pulled back by the haptic pseudo-force (paper §V-A) neither runs ahead
    of a stuck tree nor waits for it forever. ``None``: ignores ``Fa``."""

    path: np.ndarray
    speed: float
    clock: str = "iterations"
    jitter: float = 0.0
    fu_horizon: float | None = None
    leash: float | None = None

    def native(self, problem: Problem) -> _core.NativeUserPath:
        if self.clock not in CLOCKS:
            raise InputError(
                f"unknown clock {self.clock!r} (known: {', '.join(CLOCKS)})", field="user_clock"
            )
        path = problem.as_states(self.path, "user_path")
        return _core.NativeUserPath(
            path,
            speed=float(self.speed),
            clock=self.clock,
            jitter=float(self.jitter),
            fu_horizon=self.fu_horizon,
            leash=None if self.leash is None else float(self.leash),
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
            raise InputError(
                f"unknown clock {self.clock!r} (known: {', '.join(CLOCKS)})", field="user_clock"
            )
        states = problem.as_states(self.states, "user_trace")
        times = np.ascontiguousarray(self.times, dtype=np.float64).reshape(-1)
        fu = None if self.fu is None else np.ascontiguousarray(self.fu, dtype=np.float64)
        return _core.NativeUserTrace(times, states, fu, clock=self.clock)


class _Limits(TypedDict):
    """A session's stopping rules, passed on to the native session as keywords."""

    time_limit: float | None
    max_iterations: int | None
    max_nodes: int | None


class Session:
    """The two loops at once: ``start()`` runs I-RRT in a native thread.

    ``set_user(q, fu=None)`` from any thread; ``feedback()``,
    ``nodes(since=k)`` and ``labels()`` read what the planner published; ``pause()``,
    ``resume()``, ``stop()``; ``result()`` once finished. A failure of the
    planner thread raises :class:`irrt.PlannerError` from these calls.

    ``save(path)`` writes the whole session to a file (docs/session-format.md)
    while it runs; ``Session.load(path, problem)`` gives a session whose ``start()``
    continues exactly from there.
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
        self._limits = _Limits(
            time_limit=time_limit, max_iterations=max_iterations, max_nodes=max_nodes
        )
        if all(v is None for v in self._limits.values()):
            self._limits["time_limit"] = 3600.0 * 24  # an interactive session runs until stopped
        self._native: _core.NativeSession | None = None
        self._fault = _panic_at_iteration  # fault injection for the tests
        #: The file this session resumes (``Session.load``); ``start()`` continues from it.
        self.saved: _core.NativeSavedSession | None = None
        self._live_user = False

    @classmethod
    def load(
        cls,
        path: str | os.PathLike[str],
        problem: Problem,
        *,
        time_limit: float | None = None,
        max_iterations: int | None = None,
        max_nodes: int | None = None,
        live_user: bool = False,
    ) -> Session:
        """The session saved in ``path``, ready to ``start()`` where it was saved (the same tree, user, random
        stream and counters: it continues exactly as if never interrupted).

        ``problem`` is the one it was saved on (:func:`irrt.load_session` finds the one the file names). A file
        saved for another problem, of a newer format, truncated or damaged raises
        :class:`irrt.SessionFileError` naming the file. The limits count from the saved iteration.
        ``live_user``: drop a saved simulated user; the user then comes from ``set_user`` (a device).
        """
        from irrt import session_file

        saved = session_file.read(path)
        saved.check_problem(problem.native)
        config = saved.config()
        seed = config.pop("seed")
        session = cls(
            problem,
            IRRT(**config),
            user=None if live_user else session_file.user_of(saved),
            seed=seed,
            time_limit=time_limit,
            max_iterations=max_iterations,
            max_nodes=max_nodes,
        )
        session.saved = saved
        session._live_user = live_user
        return session

    def save(self, path: str | os.PathLike[str]) -> dict[str, int]:
        """Writes the session to ``path`` (docs/session-format.md), running, paused or finished: the planner
        stops only to copy its state (milliseconds, even for a large tree) and the file is written in this
        thread without the GIL. Returns ``bytes``, ``nodes`` and ``iterations`` saved."""
        from irrt import session_file

        meta = session_file.meta_text(
            self.problem, {"seed": self.seed, "planner": asdict(self.planner)}
        )
        return self.native.save(os.fspath(path), label=self.problem.name, meta=meta)

    @property
    def native(self) -> _core.NativeSession:
        if self._native is None:
            raise InputError("the session is not started (call start())", field="session")
        return self._native

    def start(self) -> Session:
        if self._native is not None and not self._native.finished:
            raise InputError("the session is already running", field="session")
        if self.saved is not None:
            self._native = self.saved.start(
                self.problem.native, **self._limits, live_user=self._live_user
            )
            return self
        self._native = _core.NativeSession(
            self.problem.native,
            self.planner.native(self.seed),
            user=self.user.native(self.problem) if self.user else None,
            **self._limits,
            _panic_at_iteration=self._fault,
        )
        return self

    def set_max_rate(self, rate: float | None) -> None:
        """At most ``rate`` planner iterations per second (None: no cap), from now on.

        For demonstrations: uncapped, the planner may solve a scene on its own
        before a person has moved at all; capped, the tree grows at the pace
        of the hand. The cap sleeps the planner thread only."""
        if rate is not None and not (math.isfinite(rate) and rate > 0):
            raise InputError(
                f"must be a positive number of iterations per second, got {rate}", field="max_rate"
            )
        self.native.set_max_rate(None if rate is None else float(rate))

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
