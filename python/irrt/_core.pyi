"""Type stubs of the native module ``irrt._core`` (crates/irrt-py)."""

from typing import Any

import numpy as np
import numpy.typing as npt

__version__: str

class NativeProblem:
    def __init__(
        self,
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
    ) -> None: ...
    @property
    def space(self) -> str: ...
    @property
    def state_len(self) -> int: ...
    @property
    def dimension(self) -> int: ...
    @property
    def maximum_extent(self) -> float: ...
    @property
    def longest_valid_segment(self) -> float: ...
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
    def robot_triangles(self) -> int: ...
    @property
    def env_triangles(self) -> int: ...
    @property
    def checks(self) -> int: ...
    def is_valid(self, states: npt.NDArray[np.float64], threads: int | None = None) -> npt.NDArray[np.bool_]: ...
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
) -> dict[str, Any]: ...
