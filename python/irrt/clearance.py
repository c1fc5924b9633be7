"""A path's clearance: its minimum distance to the environment, state by state and along its
motions (issue 14). ``irrt validate --clearance D`` and ``irrt plan --min-clearance D`` report it.

Motions are sampled as they are validated: each at the problem's segment count (OMPL's
``validSegmentCount``), so the profile's minimum is the least distance over every state the
motion check visits; between those samples it is not bounded below.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from irrt.problem import Problem


@dataclass(frozen=True)
class ClearanceProfile:
    #: Distance at each path state (0 when touching or intersecting).
    states: np.ndarray
    #: Least distance over each motion's samples, end states included (len(states) - 1).
    motions: np.ndarray

    @property
    def minimum(self) -> float:
        both = np.concatenate([self.states, self.motions])
        return float(both.min()) if both.size else float("inf")

    def first_state_closer(self, d: float) -> int | None:
        """Index of the first state closer than ``d`` (or touching), else None."""
        hit = np.flatnonzero(self.states < d)
        return int(hit[0]) if hit.size else None

    def first_motion_closer(self, d: float) -> int | None:
        """Index ``i`` of the first motion i -> i+1 that comes closer than ``d``, else None."""
        hit = np.flatnonzero(self.motions < d)
        return int(hit[0]) if hit.size else None

    def to_json(self, d: float | None = None) -> dict[str, Any]:
        out: dict[str, Any] = {
            "minimum": self.minimum,
            "states": [float(v) for v in self.states],
            "motions": [float(v) for v in self.motions],
        }
        if d is not None:
            out["required"] = d
            out["first_state_closer"] = self.first_state_closer(d)
            out["first_motion_closer"] = self.first_motion_closer(d)
        return out


def path_clearance(problem: Problem, path: Any) -> ClearanceProfile:
    """The clearance of every state of ``path`` and the least along each of its motions."""
    states = problem.as_states(path, "path")
    d_states = problem.distance(states)[0]
    samples, owner = [], []
    for i, (a, b) in enumerate(zip(states[:-1], states[1:])):
        n = problem.native.segment_count(a, b)
        for k in range(1, n):
            samples.append(problem.native.interpolate(a, b, k / n))
            owner.append(i)
    motions = np.minimum(d_states[:-1], d_states[1:]) if len(states) > 1 else np.zeros(0)
    if samples:
        d = problem.distance(np.asarray(samples))[0]
        np.minimum.at(motions, np.asarray(owner), d)
    return ClearanceProfile(states=d_states, motions=motions)
