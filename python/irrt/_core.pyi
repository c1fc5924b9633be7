"""Type stubs of the native module ``irrt._core`` (crates/irrt-py)."""

from typing import Any, final

import numpy as np
import numpy.typing as npt

__all__ = [
    "__version__",
    "NativeProblem",
    "NativeIrrtConfig",
    "NativeUserPath",
    "NativeUserTrace",
    "NativeSession",
    "NativeSavedSession",
    "StopFlag",
    "plan",
    "plan_irrt",
    "memory_node_budget",
    "simplify",
]

__version__: str

@final
class NativeProblem:
    def __new__(
        cls,
        space: str,
        bounds_low: list[float],
        bounds_high: list[float],
        robot_vertices: npt.NDArray[np.float64],
        robot_triangles: npt.NDArray[np.int64],
        env_vertices: npt.NDArray[np.float64],
        env_triangles: npt.NDArray[np.int64],
        start: list[float],
        goal: list[float],
        *,
        rotation_weight: float | None = None,
        resolution: float = 0.01,
        goal_threshold: float = 1e-6,
    ) -> NativeProblem: ...
    @property
    def space(self) -> str: ...
    @property
    def state_len(self) -> int: ...
    @property
    def dimension(self) -> int: ...
    @property
    def maximum_extent(self) -> float: ...
    @property
    def robot_radius(self) -> float | None: ...
    @property
    def longest_valid_segment(self) -> float: ...
    @property
    def resolution(self) -> float: ...
    def segment_count(self, a: npt.NDArray[np.float64], b: npt.NDArray[np.float64]) -> int: ...
    @property
    def bounds_low(self) -> list[float]: ...
    @property
    def bounds_high(self) -> list[float]: ...
    @property
    def start(self) -> npt.NDArray[np.float64]: ...
    @property
    def goal(self) -> npt.NDArray[np.float64]: ...
    @property
    def goal_threshold(self) -> float: ...
    @property
    def fingerprint(self) -> str: ...
    @property
    def robot_triangles(self) -> int: ...
    @property
    def env_triangles(self) -> int: ...
    @property
    def checks(self) -> int: ...
    def is_valid(
        self, states: npt.NDArray[np.float64], threads: int | None = None
    ) -> npt.NDArray[np.bool_]: ...
    def is_collision_free(
        self, states: npt.NDArray[np.float64], threads: int | None = None
    ) -> npt.NDArray[np.bool_]: ...
    def check_motion(self, a: npt.NDArray[np.float64], b: npt.NDArray[np.float64]) -> bool: ...
    def validate_path(self, path: npt.NDArray[np.float64]) -> tuple[int | None, str | None]: ...
    def path_length(self, path: npt.NDArray[np.float64]) -> float: ...
    def distance(self, a: npt.NDArray[np.float64], b: npt.NDArray[np.float64]) -> float: ...
    def interpolate(
        self, a: npt.NDArray[np.float64], b: npt.NDArray[np.float64], t: float
    ) -> npt.NDArray[np.float64]: ...
    def sample_uniform(self, count: int, seed: int) -> npt.NDArray[np.float64]: ...

def plan(
    problem: NativeProblem,
    planner: str = "rrtconnect",
    *,
    seed: int = 0,
    time_limit: float | None = None,
    max_iterations: int | None = None,
    max_nodes: int | None = None,
    range: float | None = None,
    goal_bias: float | None = None,
    simplify: bool = False,
    stop: StopFlag | None = None,
    max_memory_mb: float | None = None,
) -> dict[str, Any]: ...
def memory_node_budget(
    problem: NativeProblem, planner: str, max_memory_mb: float
) -> tuple[int, int]: ...
@final
class StopFlag:
    def __new__(cls) -> StopFlag: ...
    def set(self) -> None: ...
    def clear(self) -> None: ...
    @property
    def is_set(self) -> bool: ...

def simplify(
    problem: NativeProblem, path: npt.NDArray[np.float64], seed: int = 0
) -> npt.NDArray[np.float64]: ...
@final
class NativeIrrtConfig:
    def __new__(
        cls,
        *,
        sampler: str = "irrt",
        alpha: float = 0.5,
        p: int = 10,
        sigma: float | None = None,
        sigma_rotation: float | None = None,
        k: int = 1,
        collision_cost: float = 1.0,
        adaptive: bool = False,
        range: float | None = None,
        goal_bias: float = 0.05,
        uniform_period_min: int = 2,
        uniform_period_max: int = 20,
        fa_gain: float = 1.0,
        fa_saturation: float | None = None,
        fu_unit: float | None = None,
        seed: int = 0,
    ) -> NativeIrrtConfig: ...
    @property
    def sampler(self) -> str: ...
    @property
    def seed(self) -> int: ...
    def resolved(self, problem: NativeProblem) -> tuple[float, float, float]: ...

@final
class NativeUserPath:
    def __new__(
        cls,
        path: npt.NDArray[np.float64],
        *,
        speed: float,
        clock: str = "iterations",
        jitter: float = 0.0,
        fu_horizon: float | None = None,
        leash: float | None = None,
    ) -> NativeUserPath: ...

@final
class NativeUserTrace:
    def __new__(
        cls,
        times: npt.NDArray[np.float64],
        states: npt.NDArray[np.float64],
        fu: npt.NDArray[np.float64] | None = None,
        *,
        clock: str = "seconds",
    ) -> NativeUserTrace: ...

def plan_irrt(
    problem: NativeProblem,
    config: NativeIrrtConfig,
    *,
    user: NativeUserPath | NativeUserTrace | None = None,
    time_limit: float | None = None,
    max_iterations: int | None = None,
    max_nodes: int | None = None,
    simplify: bool = False,
    stop: StopFlag | None = None,
    max_memory_mb: float | None = None,
    tree: bool = False,
) -> dict[str, Any]: ...
@final
class NativeSession:
    def __new__(
        cls,
        problem: NativeProblem,
        config: NativeIrrtConfig,
        *,
        user: NativeUserPath | NativeUserTrace | None = None,
        time_limit: float | None = None,
        max_iterations: int | None = None,
        max_nodes: int | None = None,
        _panic_at_iteration: int | None = None,
    ) -> NativeSession: ...
    def set_user(
        self, q: npt.NDArray[np.float64], fu: npt.NDArray[np.float64] | None = None
    ) -> None: ...
    def clear_user(self) -> None: ...
    def feedback(self) -> dict[str, Any]: ...
    def set_max_rate(self, rate: float | None = None) -> None: ...
    def nodes(self, since: int = 0) -> dict[str, Any]: ...
    def labels(self) -> dict[str, npt.NDArray[np.float32]]: ...
    def pause(self) -> None: ...
    def resume(self) -> None: ...
    def stop(self) -> None: ...
    @property
    def finished(self) -> bool: ...
    def wait(self, timeout: float) -> bool: ...
    def result(self) -> dict[str, Any] | None: ...
    def save(self, path: str, *, label: str = "", meta: str = "") -> dict[str, int]: ...

@final
class NativeSavedSession:
    @staticmethod
    def read(path: str) -> NativeSavedSession: ...
    @property
    def path(self) -> str: ...
    @property
    def version(self) -> int: ...
    @property
    def fingerprint(self) -> str: ...
    @property
    def label(self) -> str: ...
    @property
    def meta(self) -> str: ...
    @property
    def nodes(self) -> int: ...
    @property
    def iterations(self) -> int: ...
    @property
    def solved(self) -> bool: ...
    def config(self) -> dict[str, Any]: ...
    def user(self) -> dict[str, Any] | None: ...
    def check_problem(self, problem: NativeProblem) -> None: ...
    def start(
        self,
        problem: NativeProblem,
        *,
        time_limit: float | None = None,
        max_iterations: int | None = None,
        max_nodes: int | None = None,
        live_user: bool = False,
    ) -> NativeSession: ...
