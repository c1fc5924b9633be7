"""The §VII grid: samplers × σ × user speeds × runs, its runs, their seeds and its identity.

A :class:`Grid` is everything that decides a run's outcome. :meth:`Grid.runs`
expands it into :class:`RunSpec` s in a fixed order; each run's seed is a
hash of the grid point and the run index (not of its position in the list),
so a run keeps its seed whatever the executor, the worker count, the order
of completion or how many times the sweep was resumed.
:meth:`Grid.identity` is what a results database is checked against, so
that rows of two different experiments never end up mixed in one table.
"""

from __future__ import annotations

import hashlib
import json
import math
from dataclasses import asdict, dataclass, field, replace
from typing import Any

from irrt.errors import InputError

#: The paper's four sampling methods, plus I-RRT's own (§V-B) for reference.
PAPER_SAMPLERS = ("mag", "path", "mag+cs", "path+cs")
DEFAULT_SAMPLERS = (*PAPER_SAMPLERS, "irrt")
#: Fig. 9's standard deviations (scene units; the `analysis` scene is scaled for them).
DEFAULT_SIGMAS = (0.1, 0.5, 1.0, 5.0)
#: C-space distance per planner iteration (the paper's step ε). On the
#: `analysis` scene (user path 30.1 long) the users reach the goal after
#: 1.2M, 301k, 60k and 12k iterations. The slowest needs 2.5-4x what a 10 s
#: run makes on this 2-core machine (290k-475k at light load), so those
#: runs hit a 10 s limit; at 900 s MAG still gets there (~250 s). The
#: fastest is still followed at σ = 0.1 (every sampler solves, ~10k).
DEFAULT_SPEEDS = (2.5e-5, 1e-4, 5e-4, 2.5e-3)
DEFAULT_RUNS = 50
DEFAULT_TIME_LIMIT = 900.0

#: ``--quick``: the whole default axis set, 5 runs, 2 s: at most
#: 400 runs × 2 s / 2 cores = 400 s even if every run hit the limit.
QUICK_RUNS = 5
QUICK_TIME_LIMIT = 2.0


@dataclass(frozen=True)
class RunSpec:
    """One run of the sweep: a grid point, a run index and its derived seed.

    Everything a worker needs is in here (it is pickled to worker processes
    and Ray tasks), so a worker never depends on the parent's state.
    """

    scene: str
    user_path: str
    sampler: str
    sigma: float
    speed: float
    run: int
    seed: int
    time_limit: float
    max_iterations: int | None
    alpha: float
    p: int
    #: ``irrt`` or ``irrt-connect`` (one thread: the run repeats exactly).
    planner: str = "irrt"

    @property
    def key(self) -> str:
        """The row's identity in the store: ``repr`` of floats round-trips, so it is exact."""
        return run_key(self.sampler, self.sigma, self.speed, self.run)


def run_key(sampler: str, sigma: float, speed: float, run: int) -> str:
    return f"{sampler}|{float(sigma)!r}|{float(speed)!r}|{int(run)}"


def derive_seed(
    base_seed: int, scene: str, sampler: str, sigma: float, speed: float, run: int
) -> int:
    """A stable 63-bit seed from the grid point and the run index (SHA-256, not Python's salted hash)."""
    text = f"{int(base_seed)}|{scene}|{run_key(sampler, sigma, speed, run)}"
    return int.from_bytes(hashlib.sha256(text.encode()).digest()[:8], "little") & (2**63 - 1)


@dataclass(frozen=True)
class Grid:
    """The experiment: axes, runs per point and the fixed parameters."""

    scene: str = "analysis"
    user_path: str = "user"
    samplers: tuple[str, ...] = DEFAULT_SAMPLERS
    sigmas: tuple[float, ...] = DEFAULT_SIGMAS
    speeds: tuple[float, ...] = DEFAULT_SPEEDS
    runs: int = DEFAULT_RUNS
    time_limit: float = DEFAULT_TIME_LIMIT
    max_iterations: int | None = None
    alpha: float = 0.5
    p: int = 10
    seed: int = 0
    #: ``irrt`` (the paper's) or ``irrt-connect`` (the same user and samplers on two trees).
    planner: str = "irrt"
    #: Fingerprint of the scene and its user path (see :func:`scene_fingerprint`);
    #: part of the identity so results of an edited scene are not resumed.
    scene_hash: str = field(default="")

    def __post_init__(self) -> None:
        self.check()

    def check(self) -> None:
        """Rejects an empty or malformed grid with one clear message."""
        from irrt.interactive import SAMPLERS

        for name, axis in (
            ("--samplers", self.samplers),
            ("--sigmas", self.sigmas),
            ("--speeds", self.speeds),
        ):
            if len(axis) == 0:
                raise InputError("empty grid: no values given", field=name)
            if len(set(axis)) != len(axis):
                raise InputError(f"repeated value in {list(axis)}", field=name)
        unknown = [s for s in self.samplers if s not in SAMPLERS]
        if unknown:
            raise InputError(
                f"unknown sampler {unknown[0]!r} (known: {', '.join(SAMPLERS)})", field="--samplers"
            )
        for name, axis in (("--sigmas", self.sigmas), ("--speeds", self.speeds)):
            for v in axis:
                if not (isinstance(v, float) and math.isfinite(v) and v > 0):
                    raise InputError(f"must be positive numbers, got {v!r}", field=name)
        if self.runs <= 0:
            raise InputError("empty grid: needs at least one run", field="--runs")
        if not (math.isfinite(self.time_limit) and self.time_limit > 0):
            raise InputError(f"must be positive, got {self.time_limit}", field="--time-limit")
        if self.max_iterations is not None and self.max_iterations <= 0:
            raise InputError("must be positive", field="--max-iterations")
        if not 0.0 <= self.alpha <= 1.0:
            raise InputError(f"must be in [0, 1], got {self.alpha}", field="--alpha")
        if self.planner not in ("irrt", "irrt-connect"):
            raise InputError(
                f"unknown planner {self.planner!r} (known: irrt, irrt-connect)", field="--planner"
            )
        if self.p <= 0 or self.seed < 0:
            raise InputError("must be positive", field="--p" if self.p <= 0 else "--seed")

    @property
    def size(self) -> int:
        return len(self.samplers) * len(self.sigmas) * len(self.speeds) * self.runs

    def points(self) -> list[tuple[str, float, float]]:
        """(sampler, σ, speed) in figure order."""
        return [(s, g, v) for g in self.sigmas for s in self.samplers for v in self.speeds]

    def runs_list(self) -> list[RunSpec]:
        """Every run, run index outermost: an interrupted sweep has covered all points evenly."""
        return [
            RunSpec(
                scene=self.scene,
                user_path=self.user_path,
                sampler=s,
                sigma=g,
                speed=v,
                run=r,
                seed=derive_seed(self.seed, self.scene, s, g, v, r),
                time_limit=self.time_limit,
                max_iterations=self.max_iterations,
                alpha=self.alpha,
                p=self.p,
                planner=self.planner,
            )
            for r in range(self.runs)
            for (s, g, v) in self.points()
        ]

    def identity(self) -> dict[str, Any]:
        """What must match for two sweeps to share a results database (axes as sorted sets)."""
        d = asdict(self)
        d["samplers"] = sorted(self.samplers)
        d["sigmas"] = sorted(self.sigmas)
        d["speeds"] = sorted(self.speeds)
        d["clock"] = "iterations"
        if self.planner == "irrt":
            del d[
                "planner"
            ]  # the paper's, as stores written before the field existed say by saying nothing
        return d

    def to_json(self) -> str:
        return json.dumps(asdict(self), sort_keys=True)

    @classmethod
    def from_json(cls, text: str) -> Grid:
        d = json.loads(text)
        for k in ("samplers", "sigmas", "speeds"):
            d[k] = tuple(d[k])
        return cls(**d)  # a store written before `planner` existed: the default, irrt

    def with_scene_hash(self, value: str) -> Grid:
        return replace(self, scene_hash=value)


def differences(stored: dict[str, Any], wanted: dict[str, Any]) -> list[str]:
    """Human-readable ``field: stored ≠ wanted`` for every field that differs."""
    keys = sorted(set(stored) | set(wanted))
    return [
        f"{k} {stored.get(k)!r} ≠ {wanted.get(k)!r}" for k in keys if stored.get(k) != wanted.get(k)
    ]


def scene_fingerprint(problem: Any, user_path: Any) -> str:
    """A short hash of what the scene makes a run depend on: geometry summary, start, goal, user path."""
    import numpy as np

    h = hashlib.sha256()
    h.update(json.dumps(problem.describe() | {"source": ""}, sort_keys=True, default=str).encode())
    for arr in (problem.start, problem.goal, user_path):
        h.update(np.ascontiguousarray(arr, dtype=np.float64).tobytes())
    return h.hexdigest()[:16]


def parse_list(text: str, kind: type, field: str) -> tuple[Any, ...]:
    """``"a,b,c"`` as a tuple of ``kind``; an empty list or a bad item is an InputError."""
    items = [t.strip() for t in text.split(",") if t.strip()]
    if not items:
        raise InputError("empty grid: no values given", field=field)
    try:
        return tuple(kind(t) for t in items)
    except ValueError:
        raise InputError(f"not a list of numbers: {text!r}", field=field) from None
