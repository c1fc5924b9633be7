"""I-RRT from Python: its parameters and the live :class:`Session` (simulated users: :mod:`irrt.users`).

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
from typing import Any

import numpy as np

from irrt import _core, session_file
from irrt.errors import InputError
from irrt.problem import Problem
from irrt.users import CLOCKS, SimulatedUser, UserTrace

__all__ = [
    "CLOCKS",
    "IRRT",
    "MAX_K",
    "SAMPLERS",
    "IRRTConnect",
    "Session",
    "SimulatedUser",
    "UserTrace",
]

#: The core's sampler names and the largest ``k`` of the choice of ``q_near``.
SAMPLERS = _core.SAMPLERS
MAX_K = _core.MAX_K

#: I-RRT parameters with the core's defaults (α = 0.5, p = 10), checked when built: the native
#: ``irrt._core.IrrtConfig`` (``replace(**changes)``, ``to_dict()``); the seed belongs to the run.
IRRT = _core.IrrtConfig


def IRRTConnect(*, authority: float = _core.IrrtConfig().authority, **options: Any) -> IRRT:
    """I-RRT-Connect's parameters: an :data:`IRRT` config with ``connect=True``.

    A start tree and a goal tree, grown by the computer (RRT-Connect's
    iterations, extensions kept up to the obstacle) and by the user (the
    I-RRT iteration on the tree nearest ``q_user``); every new node tries to
    join the other tree. ``authority`` ∈ [0, 1] is the computer's share of
    the iterations while the user moves; a still user, or none, leaves every
    iteration to the computer. ``options``: any other :data:`IRRT` field.
    """
    return IRRT(connect=True, authority=authority, **options)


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
        threads: int | None = None,
        _panic_at_iteration: int | None = None,
    ) -> None:
        self.problem = problem
        #: I-RRT-Connect's threads (None: the cores this process may use, at most 2); 1 is deterministic.
        self.threads = threads
        self.planner = planner or IRRT()
        self.user = user
        self.seed = seed
        self._limits: dict[str, Any] = dict(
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
        threads: int | None = None,
    ) -> Session:
        """The session saved in ``path``, ready to ``start()`` where it was saved (the same tree, user, random
        stream and counters: it continues exactly as if never interrupted).

        ``problem`` is the one it was saved on (:func:`irrt.load_session` finds the one the file names). A file
        saved for another problem, of a newer format, truncated or damaged raises
        :class:`irrt.SessionFileError` naming the file. The limits count from the saved iteration.
        ``live_user``: drop a saved simulated user; the user then comes from ``set_user`` (a device).
        """
        return cls.from_saved(
            session_file.read(path),
            problem,
            time_limit=time_limit,
            max_iterations=max_iterations,
            max_nodes=max_nodes,
            live_user=live_user,
            threads=threads,
        )

    @classmethod
    def from_saved(
        cls,
        saved: _core.NativeSavedSession,
        problem: Problem,
        *,
        time_limit: float | None = None,
        max_iterations: int | None = None,
        max_nodes: int | None = None,
        live_user: bool = False,
        threads: int | None = None,
    ) -> Session:
        """:meth:`load` on a file already read (:func:`irrt.session_file.read`), so a caller that
        read it to find its problem does not read and check it twice."""
        saved.check_problem(problem.native)
        session = cls(
            problem,
            saved.config(),
            user=None if live_user else session_file.user_of(saved),
            seed=saved.seed,
            time_limit=time_limit,
            max_iterations=max_iterations,
            max_nodes=max_nodes,
            threads=threads,
        )
        session.saved = saved
        session._live_user = live_user
        return session

    def save(self, path: str | os.PathLike[str]) -> dict[str, int]:
        """Writes the session to ``path`` (docs/session-format.md), running, paused or finished: the planner
        stops only to copy its state (milliseconds, even for a large tree) and the file is written in this
        thread without the GIL. Returns ``bytes``, ``nodes`` and ``iterations`` saved."""
        meta = session_file.meta_text(
            self.problem, {"seed": self.seed, "planner": self.planner.to_dict()}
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
                self.problem.native, **self._limits, live_user=self._live_user, threads=self.threads
            )
            return self
        self._native = _core.NativeSession(
            self.problem.native,
            self.planner,
            seed=int(self.seed),
            user=self.user.native(self.problem) if self.user else None,
            **self._limits,
            threads=self.threads,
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

    def set_authority(self, authority: float) -> None:
        """I-RRT-Connect's authority, the computer's share of the iterations while the user moves, live:
        the planner takes it before its next iteration and keeps its trees; a saved session keeps it.

        Raises :class:`irrt.errors.InputError` (field ``authority``) outside [0, 1] or for I-RRT."""
        self.native.set_authority(float(authority))
        self.planner = self.planner.replace(authority=float(authority))

    def set_user(self, q: Any, fu: Any | None = None) -> None:
        qa = self.problem.as_states(q, "q")[0]
        fa = None if fu is None else np.ascontiguousarray(fu, dtype=np.float64)
        self.native.set_user(qa, fa)

    def clear_user(self) -> None:
        self.native.clear_user()

    def feedback(self) -> _core.Feedback:
        """What the planner published last (:class:`irrt._core.Feedback`; also indexable by field name)."""
        return self.native.feedback()

    def nodes(self, since: int = 0) -> _core.NodeBatch:
        """Nodes ``since..`` (:class:`irrt._core.NodeBatch`; also indexable by field name)."""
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

    def result(self) -> _core.Result | None:
        """The :class:`irrt.Result` once finished, else None."""
        return self.native.result()

    def __enter__(self) -> Session:
        return self.start() if self._native is None else self

    def __exit__(self, *exc: object) -> None:
        if self._native is not None:
            self._native.stop()
            self._native.wait(10.0)
