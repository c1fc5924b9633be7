"""Every shared OMPL.app problem: irrt's meshes (assimp 6.0.5) give the peer tool's centre and verdicts.

The peer (``ompl_fcl_bench``: OMPL.app's semantics, assimp 5.2.5, FCL) prints
the robot centre it shifts the robot by and, in ``--states`` mode, a verdict
per state. irrt must agree on every state: 1,000 uniform ones and 1,000 near
the stored solution path (where a grazing contact flips if a triangle corner
or the centre is off by a bit), or 2,000 uniform where no path is stored.
Runs where the peer is built (``$IRRT_PEER_BENCH`` or
``/tmp/ompl_fcl/ompl_fcl_bench``, ``make peer``) and is skipped otherwise.
"""

from __future__ import annotations

import os
import re
import subprocess
from pathlib import Path

import numpy as np
import pytest

import irrt
from conftest import OMPLAPP, omplapp_cfg
from irrt.io.cfg import load_cfg_geometry, read_cfg
from irrt.io.mesh import load_mesh
from irrt.io.pathfile import read_path, write_path

PEER = Path(os.environ.get("IRRT_PEER_BENCH", "/tmp/ompl_fcl/ompl_fcl_bench"))
PROBLEMS = sorted(str(p.relative_to(OMPLAPP)) for p in OMPLAPP.glob("[23]D/*.cfg")) or [
    "3D/alpha-1.5.cfg"
]


def near_path(problem: irrt.Problem, path: np.ndarray, count: int, seed: int) -> np.ndarray:
    """``count`` states along ``path``, positions jittered by 1 % of the extent, orientations slightly."""
    rng = np.random.default_rng(seed)
    seg = rng.integers(0, len(path) - 1, count)
    t = rng.random(count)[:, None]
    q = (1 - t) * path[seg] + t * path[seg + 1]
    k = 2 if problem.space == "se2" else 3
    q[:, :k] += rng.normal(0, 0.01 * problem.maximum_extent, (count, k))
    if problem.space == "se2":
        q[:, 2] = (q[:, 2] + rng.normal(0, 0.01 * np.pi, count) + np.pi) % (2 * np.pi) - np.pi
    else:
        q[:, 3:] += rng.normal(0, 0.01, (count, 4))
        q[:, 3:] /= np.linalg.norm(q[:, 3:], axis=1, keepdims=True)
    return q


@pytest.mark.parametrize("rel", PROBLEMS)
def test_peer_gives_the_same_robot_centre_and_verdicts(rel, tmp_path):
    cfg = omplapp_cfg(rel)  # skips when the shared folder is absent
    if not PEER.exists():
        pytest.skip(f"peer tool not built at {PEER}")
    problem = irrt.Problem.from_cfg(cfg)
    stored = cfg.with_suffix(".path")
    if stored.exists():
        states = np.vstack([problem.sample_uniform(1000, seed=7),
                            near_path(problem, read_path(stored, problem.space), 1000, seed=7)])  # fmt: skip
    else:
        states = problem.sample_uniform(2000, seed=7)
    write_path(tmp_path / "states.path", states)
    run = subprocess.run([str(PEER), str(cfg), "--states", str(tmp_path / "states.path"), str(tmp_path / "v.txt")],
                         capture_output=True, text=True, timeout=300)  # fmt: skip
    assert run.returncode == 0, run.stderr
    peer = np.loadtxt(tmp_path / "v.txt").astype(bool)
    ours = problem.is_valid(states)
    assert 0 < peer.sum() < len(peer), "the states must mix free and colliding verdicts"
    assert np.array_equal(
        peer, ours
    ), f"{np.count_nonzero(peer != ours)} of {len(peer)} verdicts differ"
    centre = re.search(r"robot centre (\S+) (\S+) (\S+) \(mean of (\d+) vertices\)", run.stderr)
    assert centre, run.stderr
    problem_file = read_cfg(cfg)
    # %.9g round-trips a float32: the centre is bit-exact
    tool = np.array([float(c) for c in centre.groups()[:3]], np.float32)
    assert np.array_equal(load_cfg_geometry(problem_file).centre, tool)
    assert len(load_mesh(problem_file.robot_mesh_path).assimp_vertices) == int(centre.group(4))
