"""The OMPL + FCL peer (`shared/tools/ompl_fcl_bench`), run beside irrt in the same benchmark.

Found at ``$IRRT_PEER_BENCH``, else ``/tmp/ompl_fcl/ompl_fcl_bench`` (where its
README's build lines put it). Build it with ``scripts/build_peer.sh`` (or
``make peer``), which runs its README's lines::

    apt-get install -y libompl-dev libfcl-dev libassimp-dev libccd-dev libeigen3-dev \
        libboost-serialization-dev libboost-filesystem-dev libboost-system-dev \
        libboost-program-options-dev cmake g++
    mkdir -p /tmp/ompl_fcl && cd /tmp/ompl_fcl && \
        cmake PATH/TO/shared/tools/ompl_fcl_bench -DCMAKE_BUILD_TYPE=Release && make

Its planners (`PEER_PLANNERS`, the names `peer_benchmark` passes on as
they are): OMPL's RRT, RRT-Connect, KPIECE1, BKPIECE1, LBKPIECE1, EST, SBL
and PRM with their default parameters (and the cfg's, as OMPL.app applies them).
"""

from __future__ import annotations

import argparse
import contextlib
import os
import re
import subprocess
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

HERE = Path(__file__).resolve().parent
OMPLAPP = Path(
    os.environ.get("IRRT_OMPLAPP", HERE.parents[1] / "shared" / "benchmarks" / "omplapp")
)

#: Every shared problem, in the order of the peer's README table.
PROBLEMS = [
    "2D/Maze_planar.cfg",
    "2D/BugTrap_planar.cfg",
    "2D/RandomPolygons_planar.cfg",
    "2D/Barriers.cfg",
    "2D/UniqueSolutionMaze.cfg",
    "3D/Easy.cfg",
    "3D/cubicles.cfg",
    "3D/Abstract.cfg",
    "3D/Home.cfg",
    "3D/alpha-1.5.cfg",
    "3D/Twistycool.cfg",
    "3D/bugtrap.cfg",
    "3D/Apartment.cfg",
]

#: The planners `ompl_fcl_bench CFG PLANNER ...` accepts (its main.cpp, makePlanner).
PEER_PLANNERS = ["rrt", "rrtconnect", "kpiece", "bkpiece", "lbkpiece", "est", "sbl", "prm"]


def add_cpu_option(ap: argparse.ArgumentParser) -> None:
    """`--cpu`: the one core both tools run on (`pin_to_core`)."""
    ap.add_argument(
        "--cpu",
        type=int,
        default=max(os.sched_getaffinity(0)),
        help="core both tools are pinned to (default: the last this process may use)",
    )


def pin_to_core(cpu: int) -> None:
    """Pins this process, and the peer processes it starts after, to `cpu`. On this VM
    (firecracker, 2 vCPUs) a core's speed can drop by about a third for seconds at a
    time; tools alternating on whichever core saw such drops unequally."""
    os.sched_setaffinity(0, {cpu})


@contextlib.contextmanager
def on_all_cores() -> Iterator[None]:
    """Lifts `pin_to_core` for a run on more than one thread (threads started inside inherit
    the caller's cores), then puts the pin back."""
    before = os.sched_getaffinity(0)
    os.sched_setaffinity(0, range(os.cpu_count() or 1))
    try:
        yield
    finally:
        os.sched_setaffinity(0, before)


def peer_binary() -> Path | None:
    path = Path(os.environ.get("IRRT_PEER_BENCH", "/tmp/ompl_fcl/ompl_fcl_bench"))
    return path if path.is_file() and os.access(path, os.X_OK) else None


def require_omplapp() -> None:
    if not OMPLAPP.is_dir():
        raise SystemExit(f"OMPL.app problems not found at {OMPLAPP} (set IRRT_OMPLAPP)")


def peer_missing_message() -> str:
    return "OMPL + FCL peer not built: skipping its columns (see benchmarks/peer.py for the build lines)"


def use_peer(disabled: bool = False) -> bool:
    """Whether to run the peer: built and not disabled (says so when it is not built)."""
    if disabled:
        return False
    if peer_binary() is None:
        print(peer_missing_message())
        return False
    return True


@dataclass
class PeerStates:
    checks_per_s: float
    valid: list[bool]


def peer_states(cfg: Path, states_file: Path, out_file: Path) -> PeerStates:
    """The peer's validity verdicts (and checks/s) on the states of a .path-layout file."""
    binary = peer_binary()
    assert binary is not None
    p = subprocess.run(
        [str(binary), str(cfg), "--states", str(states_file), str(out_file)],
        capture_output=True,
        text=True,
        check=True,
    )
    m = re.search(r"checks_per_s=([0-9.]+)", p.stdout)
    if m is None:
        raise RuntimeError(f"unexpected peer output: {p.stdout!r} {p.stderr!r}")
    valid = [line.strip() == "1" for line in out_file.read_text().split()]
    return PeerStates(float(m.group(1)), valid)


@dataclass
class PeerRun:
    solved: bool
    time_s: float
    checks: int


def peer_benchmark(
    cfg: Path, planner: str, runs: int, time_limit: float, seed: int
) -> list[PeerRun]:
    """One peer run per row of its CSV output (`ompl_fcl_bench CFG PLANNER RUNS TIME SEED`)."""
    if planner not in PEER_PLANNERS:
        raise ValueError(f"the peer has no planner {planner!r} (known: {', '.join(PEER_PLANNERS)})")
    binary = peer_binary()
    assert binary is not None
    p = subprocess.run(
        [str(binary), str(cfg), planner, str(runs), str(time_limit), str(seed)],
        capture_output=True,
        text=True,
        check=True,
    )
    rows = [
        line.split(",")
        for line in p.stdout.splitlines()
        if line and not line.startswith(("#", "problem,"))
    ]
    return [PeerRun(solved=r[5] == "1", time_s=float(r[7]), checks=int(r[9])) for r in rows]
