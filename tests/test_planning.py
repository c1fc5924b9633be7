"""RRT and RRT-Connect: solved paths are valid under an independent FCL query."""

from __future__ import annotations

import numpy as np
import pytest

import irrt
from conftest import omplapp_cfg
from fcl_reference import FclChecker

BUDGET = 200_000  # iterations: the planners stop on counts in tests, never on time


@pytest.mark.parametrize("planner", ["rrt", "rrtconnect"])
def test_planner_solves_slot_and_path_is_valid_under_fcl(slot, planner):
    result = irrt.plan(slot, planner, seed=3, max_iterations=BUDGET)
    assert result.solved, result.status
    assert result.status == "exact_solution"
    np.testing.assert_allclose(result.path[0], slot.start)
    assert slot.native.distance(result.path[-1], slot.goal) <= 1e-6
    assert FclChecker(slot).path_is_valid(slot, result.path)
    assert result.path_length == pytest.approx(slot.path_length(result.path))
    assert result.checks > 0 and result.nodes >= len(result.path)


def test_rrtconnect_solves_generated_se3_keyhole(keyhole):
    result = irrt.plan(keyhole, "rrtconnect", seed=2, max_iterations=BUDGET)
    assert result.solved, result.status
    assert FclChecker(keyhole).path_is_valid(keyhole, result.path)
    q = result.path[:, 3:7]
    np.testing.assert_allclose(np.linalg.norm(q, axis=1), 1.0, atol=1e-9)


@pytest.mark.parametrize("planner", ["rrt", "rrtconnect"])
def test_same_seed_same_path_other_seed_other_path(slot, planner):
    a = irrt.plan(slot, planner, seed=7, max_iterations=BUDGET)
    b = irrt.plan(slot, planner, seed=7, max_iterations=BUDGET)
    c = irrt.plan(slot, planner, seed=8, max_iterations=BUDGET)
    assert a.iterations == b.iterations and np.array_equal(a.path, b.path)
    assert a.iterations != c.iterations or not np.array_equal(a.path, c.path)


@pytest.mark.parametrize("where", ["keyhole", "2D/UniqueSolutionMaze.cfg"])
def test_kpiece_solves_and_its_path_is_valid_under_fcl(keyhole, where):
    """KPIECE on an SE(3) scene and the SE(2) maze where the peer's KPIECE is its best planner:
    the path checked by FCL, one run per seed, and no extension mode to choose."""
    problem = keyhole if where == "keyhole" else irrt.Problem.from_cfg(omplapp_cfg(where))
    a = irrt.plan(problem, "kpiece", seed=4, max_iterations=BUDGET)
    assert a.solved, a.status
    assert a.planner == "kpiece"
    np.testing.assert_allclose(a.path[0], problem.start)
    assert problem.native.distance(a.path[-1], problem.goal) <= 1e-6
    assert FclChecker(problem).path_is_valid(problem, a.path)
    b = irrt.plan(problem, "kpiece", seed=4, max_iterations=BUDGET)
    assert a.iterations == b.iterations and np.array_equal(a.path, b.path)
    with pytest.raises(irrt.InputError) as e:
        irrt.plan(problem, "kpiece", seed=4, max_iterations=10, extend="ompl")
    assert e.value.field == "extend"


@pytest.mark.parametrize("extend", ["to-obstacle", "ompl"])
def test_ddrrt_solves_the_bug_trap_and_its_path_is_valid_under_fcl(extend):
    """The dynamic-domain RRT on the bug trap it was made for, in both extension modes: the path
    checked by FCL, one run per seed, the config's fields as the core's defaults."""
    problem = irrt.Problem.from_cfg(omplapp_cfg("2D/BugTrap_planar.cfg"))
    a = irrt.plan(problem, "ddrrt", seed=2, max_iterations=BUDGET, extend=extend)
    assert a.solved, a.status
    assert a.planner == "ddrrt"
    np.testing.assert_allclose(a.path[0], problem.start)
    assert problem.native.distance(a.path[-1], problem.goal) <= 1e-6
    assert FclChecker(problem).path_is_valid(problem, a.path)
    b = irrt.plan(problem, "ddrrt", seed=2, max_iterations=BUDGET, extend=extend)
    assert a.iterations == b.iterations and np.array_equal(a.path, b.path)
    # The same planner as a config; fixed radii (alpha 0) extend other samples (the samples
    # themselves are the same, one draw an iteration whether rejected or not).
    config = irrt.RrtConfig(dynamic_domain=True, extend=extend)
    assert (config.name, config.domain_radius, config.domain_alpha) == ("ddrrt", None, 0.1)
    c = irrt.plan(problem, config, seed=2, max_iterations=BUDGET)
    assert c.planner == "ddrrt"
    assert c.iterations == a.iterations and np.array_equal(c.path, a.path)
    fixed = irrt.plan(problem, config.replace(domain_alpha=0.0), seed=2, max_iterations=BUDGET)
    assert fixed.solved and (fixed.nodes, fixed.checks) != (a.nodes, a.checks)
    assert irrt.RrtConfig().name == "rrt"


@pytest.mark.parametrize(
    ("change", "field"),
    [({"domain_radius": -1.0}, "domain_radius"), ({"domain_alpha": 1.0}, "domain_alpha")],
)
def test_ddrrt_refuses_bad_domains_naming_the_field(change, field):
    with pytest.raises(irrt.InputError) as e:
        irrt.RrtConfig(dynamic_domain=True, **change)
    assert e.value.field == field


def test_a_config_s_range_holds_unless_a_keyword_overrides_it(tmp_path):
    """`irrt.plan` with a config: the problem file's planner range applies only where the config
    leaves the range unset, and a keyword overrides both (the path's edges show the range)."""
    shared = omplapp_cfg("2D/RandomPolygons_planar.cfg")
    d = 0.2 * irrt.Problem.from_cfg(shared).maximum_extent  # OMPL's default range
    cfg = tmp_path / "RandomPolygons_range.cfg"
    cfg.write_text(shared.read_text().replace("rrt=", f"rrt.range={d / 4}"))
    for mesh in shared.parent.glob("*.dae"):
        (tmp_path / mesh.name).symlink_to(mesh)
    problem = irrt.Problem.from_cfg(cfg)

    def longest_edge(planner, **kw) -> float:
        r = irrt.plan(problem, planner, seed=1, max_iterations=BUDGET, **kw)
        assert r.solved, r.status
        return max(problem.native.distance(a, b) for a, b in zip(r.path, r.path[1:]))

    eps = 1e-9 * d
    assert longest_edge("ddrrt") <= d / 4 + eps
    assert longest_edge(irrt.RrtConfig(dynamic_domain=True)) <= d / 4 + eps
    assert 1.5 * d / 4 < longest_edge(irrt.RrtConfig(range=d / 2)) <= d / 2 + eps
    assert longest_edge(irrt.RrtConfig(range=d / 2), range=d / 8) <= d / 8 + eps


def test_ddrrt_by_name_refuses_rrt_connect_options(slot):
    with pytest.raises(irrt.InputError) as e:
        irrt.plan(slot, "ddrrt", seed=1, max_iterations=10, balance="alternate")
    assert e.value.field == "balance"


def test_simplified_path_is_no_longer_and_valid(slot):
    raw = irrt.plan(slot, "rrt", seed=5, max_iterations=BUDGET)
    short = irrt.plan(slot, "rrt", seed=5, max_iterations=BUDGET, simplify=True)
    assert raw.solved and short.solved
    assert short.path_length <= raw.path_length
    assert len(short.path) <= len(raw.path)
    np.testing.assert_allclose(short.path[0], slot.start)
    np.testing.assert_allclose(short.path[-1], raw.path[-1])
    assert FclChecker(slot).path_is_valid(slot, short.path)


def test_iteration_budget_is_respected(slot):
    result = irrt.plan(slot, "rrt", seed=1, max_iterations=5)
    assert result.iterations <= 5
    assert not result.solved and result.status == "iteration_limit"
    assert result.path.shape == (0, 3)


def test_node_budget_is_a_clear_status(slot):
    result = irrt.plan(slot, "rrtconnect", seed=1, max_nodes=10, max_iterations=BUDGET)
    assert result.status in ("node_limit", "exact_solution")
    if result.status == "node_limit":
        assert result.nodes <= 10


def test_rrt_range_limits_edge_length(slot):
    result = irrt.plan(slot, "rrt", seed=4, max_iterations=BUDGET, range=1.0)
    assert result.solved
    steps = [slot.native.distance(a, b) for a, b in zip(result.path[:-1], result.path[1:])]
    assert max(steps) <= 1.0 + 1e-9


def test_start_in_collision_is_refused():
    base = irrt.load("slot")
    v, t = base.env_mesh
    with pytest.raises(irrt.InvalidStateError, match="start"):
        bad = irrt.Problem.from_arrays(
            space="se2",
            bounds_low=(-10, -10),
            bounds_high=(10, 10),
            robot=base.robot_mesh,
            environment=(v, t),
            start=(0.0, 5.0, 0.0),
            goal=(6.0, 5.0, 0.0),
        )
        irrt.plan(bad, "rrt", max_iterations=10)


def test_bad_arguments_raise_input_errors(slot):
    with pytest.raises(irrt.InputError, match="planner"):
        irrt.plan(slot, "prm", max_iterations=10)
    with pytest.raises(irrt.InputError, match="time_limit"):
        irrt.plan(slot, "rrt", time_limit=-1.0)
    with pytest.raises(irrt.InputError, match="range"):
        irrt.plan(slot, "rrt", max_iterations=10, range=float("nan"))
    with pytest.raises(irrt.InputError, match="states"):
        slot.is_valid(np.zeros((2, 7)))


def test_cfg_planner_options_are_applied():
    problem = irrt.Problem.from_cfg(omplapp_cfg("3D/alpha-1.5.cfg"))
    assert problem.planner_options["rrt"]["range"] == "10"
    from_cfg = irrt.plan(problem, "rrt", seed=1, max_iterations=2000)
    explicit = irrt.plan(problem, "rrt", seed=1, max_iterations=2000, range=10.0)
    default = irrt.plan(
        problem, "rrt", seed=1, max_iterations=2000, range=0.2 * problem.maximum_extent
    )
    assert (from_cfg.nodes, from_cfg.checks) == (explicit.nodes, explicit.checks)
    assert (from_cfg.nodes, from_cfg.checks) != (default.nodes, default.checks)


@pytest.mark.parametrize(
    "rel",
    [
        "2D/Barriers.cfg",
        "2D/BugTrap_planar.cfg",
        "2D/Maze_planar.cfg",
        "2D/RandomPolygons_planar.cfg",
        "2D/UniqueSolutionMaze.cfg",
        "3D/Apartment.cfg",
        "3D/Easy.cfg",
        "3D/Twistycool.cfg",
        "3D/alpha-1.5.cfg",
        "3D/cubicles.cfg",
    ],
)
def test_every_stored_omplapp_path_is_collision_free(rel):
    from irrt.io.pathfile import read_path

    cfg = omplapp_cfg(rel)
    problem = irrt.Problem.from_cfg(cfg)
    path = read_path(cfg.with_suffix(".path"), problem.space)
    check = problem.validate_path(path)
    if not check.valid and rel == "2D/Barriers.cfg":
        # Its last angle is +pi written with more digits than pi: the peer
        # tool's README notes it is just outside [-pi, pi]. Every motion and
        # every other state must still be valid.
        assert check.kind == "out_of_bounds" and check.index == len(path) - 1
        assert problem.is_collision_free(path).all()
        return
    assert check.valid, check.describe()
