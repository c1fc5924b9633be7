"""A memory limit ends a run with status memory_limit at the node budget the limit allows, never an OOM kill."""

from __future__ import annotations

import json
import subprocess
import sys

import irrt
import pytest
from irrt.planning import memory_node_budget


@pytest.fixture(scope="module")
def labyrinth():
    return irrt.load(
        "labyrinth"
    )  # hard enough that no planner here solves it within a few thousand nodes


def test_the_budget_is_the_limit_over_the_peak_bytes_of_a_node(labyrinth):
    budget, per_node = memory_node_budget(labyrinth, "rrt", 1.0)
    fixed = 4096 * (3 * 8 + 4)  # a tree's initial room for 4096 states and parents
    assert per_node == 2 * (
        3 * 8 + 4 + 2 * (4 * 4 + 4)
    )  # SE(2): state and parent, index entry (twice: half-full leaves); twice, for the peak
    assert budget == ((1 << 20) - fixed) // per_node
    # RRT-Connect's two trees share one two-sided tree: a side byte more per node.
    assert memory_node_budget(labyrinth, "rrtconnect", 1.0) == (
        ((1 << 20) - fixed - 4096) // (per_node + 2),
        per_node + 2,
    )
    irrt_budget, irrt_node = memory_node_budget(labyrinth, "irrt", 1.0)
    session_budget, session_node = memory_node_budget(labyrinth, "session", 1.0)
    assert per_node < irrt_node < session_node and budget > irrt_budget > session_budget
    keyhole = irrt.load("keyhole")
    assert memory_node_budget(keyhole, "rrtconnect", 1.0)[1] == 2 * (
        60 + 1 + 64
    )  # SE(3): 60 bytes a node, its side, 32 its index entry (f32) in half-full leaves
    with pytest.raises(irrt.InputError, match="unknown planner"):
        memory_node_budget(labyrinth, "prm", 1.0)


@pytest.mark.parametrize("planner", ["rrt", "rrtconnect", "irrt"])
def test_a_tiny_limit_stops_each_planner_at_its_budget(labyrinth, planner):
    budget, _ = memory_node_budget(labyrinth, planner, 0.25)
    r = irrt.plan(labyrinth, planner, seed=1, max_memory_mb=0.25, max_iterations=10_000_000)
    assert r.status == "memory_limit" and not r.solved
    if (
        planner == "rrtconnect"
    ):  # its CONNECT step may add a few nodes in the iteration that crosses the budget
        assert budget <= r.nodes <= budget + 10
    else:
        assert r.nodes == budget
    assert (
        0 < r.tree_bytes <= 0.25 * (1 << 20)
    )  # the trees' own byte count (with spare capacity) is under the limit


def test_two_threads_count_both_copies_of_the_trees(caged):
    # Each thread grows its own copy of both trees: half the nodes fit, and the
    # result's tree_bytes counts both copies. Two threads are not deterministic, so
    # the problem is one no run can solve: on the labyrinth some runs solved before
    # reaching the limit (11 of 40 inside 2 MB, seeds 1-5; 6 of 200 inside 1 MB, seed 1).
    one, _ = memory_node_budget(caged, "rrtconnect", 2.0)
    r = irrt.plan(
        caged, "rrtconnect", seed=1, max_memory_mb=2.0, max_iterations=10_000_000, threads=2
    )
    assert r.status == "memory_limit" and not r.solved
    assert 0.35 * one <= r.nodes <= 0.5 * one and 0 < r.tree_bytes <= 2.0 * (1 << 20)
    alone = irrt.plan(caged, "rrtconnect", seed=1, max_nodes=r.nodes)
    assert alone.status == "node_limit" and r.tree_bytes >= 1.8 * alone.tree_bytes


def test_the_cli_option_and_bad_values(labyrinth):
    budget, _ = memory_node_budget(labyrinth, "rrt", 0.25)
    p = subprocess.run([sys.executable, "-m", "irrt", "plan", "labyrinth", "--planner", "rrt", "--max-memory", "0.25",
                        "--json"], capture_output=True, text=True, timeout=300)  # fmt: skip
    assert p.returncode == 0, p.stderr
    doc = json.loads(p.stdout)
    assert (
        doc["status"] == "memory_limit"
        and doc["nodes"] == budget
        and doc["tree_bytes"] <= 0.25 * (1 << 20)
    )
    bad = subprocess.run([sys.executable, "-m", "irrt", "plan", "labyrinth", "--max-memory", "-1"], capture_output=True,
                         text=True, timeout=300)  # fmt: skip
    assert (
        bad.returncode == 2
        and "--max-memory" in bad.stderr
        and len(bad.stderr.strip().splitlines()) == 1
    )
    with pytest.raises(irrt.InputError, match="positive"):
        irrt.plan(labyrinth, "rrt", max_memory_mb=0.0)
