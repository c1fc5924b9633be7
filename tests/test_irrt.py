"""I-RRT through the Python API: simulated users, determinism, and the live Session."""

from __future__ import annotations

import threading

import numpy as np
import pytest

import irrt
from fcl_reference import FclChecker

USER_PATH = np.array(
    [[-6.0, -5.0, np.pi / 2], [-3.0, 0.0, 0.0], [3.0, 0.0, 0.0], [6.0, 5.0, np.pi / 2]]
)


def test_simulated_user_guides_irrt_to_a_valid_path(slot):
    user = irrt.SimulatedUser(USER_PATH, speed=0.01, jitter=0.05)
    r = irrt.plan(
        slot, irrt.IRRT(sampler="mag", sigma=0.5), user=user, seed=4, max_iterations=200_000
    )
    assert r.solved, r.status
    assert FclChecker(slot).path_is_valid(slot, r.path)
    assert sum(r.extensions.values()) == r.iterations
    np.testing.assert_allclose(r.path[0], slot.start)
    np.testing.assert_allclose(r.path[-1], slot.goal)


@pytest.mark.parametrize("sampler", ["irrt", "mag", "path", "mag+cs", "path+cs", "uniform"])
def test_every_sampler_solves_with_the_user_and_is_deterministic(slot, sampler):
    # Slow enough for the tree to keep up: a fast user can leave MAG stuck
    # behind the slot (the paper's speed effect), which is not what this tests.
    user = irrt.SimulatedUser(USER_PATH, speed=0.002, jitter=0.05)
    a = irrt.plan(
        slot, irrt.IRRT(sampler=sampler, sigma=0.5), user=user, seed=9, max_iterations=300_000
    )
    b = irrt.plan(
        slot, irrt.IRRT(sampler=sampler, sigma=0.5), user=user, seed=9, max_iterations=300_000
    )
    assert a.solved, (sampler, a.status)
    assert a.iterations == b.iterations and np.array_equal(a.path, b.path)
    assert FclChecker(slot).path_is_valid(slot, a.path)


def test_user_makes_irrt_faster_than_no_user(slot):
    user = irrt.SimulatedUser(USER_PATH, speed=0.005, jitter=0.05)
    guided = [
        irrt.plan(
            slot, irrt.IRRT(sampler="mag", sigma=0.5), user=user, seed=s, max_iterations=400_000
        )
        for s in range(3)
    ]
    alone = [irrt.plan(slot, irrt.IRRT(), seed=s, max_iterations=400_000) for s in range(3)]
    assert all(g.solved for g in guided)
    assert np.median([g.iterations for g in guided]) * 5 < np.median([a.iterations for a in alone])


def test_a_leashed_user_leads_the_tree_where_a_fast_user_leaves_it_behind(slot):
    # Walking at 0.1 per iteration, the user outruns MAG's tree at the slot;
    # feeling Fa (pulled back while |Fa| > 0.5) they lead it through instead.
    def solved(leash):
        user = irrt.SimulatedUser(USER_PATH, speed=0.1, jitter=0.05, leash=leash)
        runs = [
            irrt.plan(
                slot, irrt.IRRT(sampler="mag", sigma=0.5), user=user, seed=s, max_iterations=50_000
            )
            for s in range(5)
        ]
        return [r for r in runs if r.solved]

    assert len(solved(None)) <= 2
    led = solved(0.5)
    assert len(led) == 5
    assert all(FclChecker(slot).path_is_valid(slot, r.path) for r in led)
    again = irrt.plan(slot, irrt.IRRT(sampler="mag", sigma=0.5), user=irrt.SimulatedUser(USER_PATH, speed=0.1, jitter=0.05, leash=0.5),
                      seed=2, max_iterations=50_000)  # fmt: skip
    assert again.iterations == led[2].iterations and np.array_equal(again.path, led[2].path)


def _weights(collision: np.ndarray, goal_distance: np.ndarray) -> np.ndarray:
    # labels.rs: the distance to the goal counts relative among the p nodes.
    span = goal_distance.max() - goal_distance.min()
    rel = (goal_distance - goal_distance.min()) / span if span > 0 else np.zeros_like(goal_distance)
    return (1.0 - collision) * (1.0 - 0.9 * rel) + 1e-3


def test_session_nodes_follow_the_user_moved_from_a_thread(slot):
    session = irrt.Session(
        slot, irrt.IRRT(sampler="mag", sigma=0.4), seed=2, max_iterations=50_000_000
    ).start()
    a, b = np.array([-6.0, -5.0, np.pi / 2]), np.array([-6.0, 5.0, np.pi / 2])

    def grow_until(min_nodes: int) -> None:
        for _ in range(4000):  # a safety net for slow machines, not a timing assertion
            if session.feedback()["nodes"] >= min_nodes:
                return
            session.wait(0.005)

    session.set_user(a)
    grow_until(300)
    session.pause()
    session.wait(0.1)
    k = len(session.nodes()["parents"])  # paused: nothing is added meanwhile
    mover = threading.Thread(target=session.set_user, args=(b,))  # the interaction loop's thread
    mover.start()
    mover.join()
    session.resume()
    grow_until(k + 400)
    session.pause()
    session.wait(0.2)
    fb = session.feedback()
    assert fb["paused"]
    nodes = session.nodes()
    labels = session.labels()  # the same labels, without copying the states
    for key in ("collision_labels", "distance_labels"):
        np.testing.assert_array_equal(labels[key], nodes[key])
    new = nodes["states"][k:]
    assert len(new) >= 400
    near_b = np.hypot(new[:, 0] - b[0], new[:, 1] - b[1]) < 2.0
    assert near_b.mean() > 0.7, f"{near_b.mean():.2f} of the new nodes are near the user"

    # Paused, feedback and nodes are one snapshot: Fa is the label-weighted
    # centre of the p = 10 nodes nearest to q_user, minus q_user.
    np.testing.assert_allclose(fb["q_user"], b)
    d = np.array([slot.native.distance(b, q) for q in nodes["states"]])
    nearest = np.argsort(d, kind="stable")[:10]
    goal_d = np.array([slot.native.distance(q, slot.goal) for q in nodes["states"][nearest]])
    w = _weights(nodes["collision_labels"][nearest], goal_d)
    offsets = nodes["states"][nearest] - b
    offsets[:, 2] = (offsets[:, 2] + np.pi) % (2 * np.pi) - np.pi
    offsets[:, 2] *= (
        slot.robot_radius
    )  # metric coordinates: a rotation moves the robot's points by angle x radius
    expected = (w[:, None] * offsets).sum(0) / w.sum()
    np.testing.assert_allclose(fb["fa"], expected, atol=1e-5)

    # Moved far away from the tree, the user is pulled back towards it.
    session.set_user(np.array([8.0, -8.0, 0.0]))
    session.resume()
    for _ in range(1000):
        fb = session.feedback()
        if fb["q_user"] is not None and fb["q_user"][0] == 8.0:
            break
        session.wait(0.001)
    session.pause()
    session.wait(0.1)
    fb = session.feedback()
    tree = session.nodes()["states"]
    to_tree = tree[:, :2].mean(0) - np.array([8.0, -8.0])
    assert np.dot(fb["fa"][:2], to_tree) > 0, (fb["fa"], to_tree)
    session.stop()
    assert session.wait(10)
    assert session.result() is not None


def test_pause_stops_growth_and_resume_continues(slot):
    # MAG around a still user, no goal bias: the tree stays near the start and
    # the session cannot end by solving while the test watches it.
    cfg = irrt.IRRT(sampler="mag", sigma=0.3, goal_bias=0.0)
    with irrt.Session(slot, cfg, seed=1, max_iterations=50_000_000) as s:
        s.set_user(slot.start)
        s.wait(0.05)
        s.pause()
        s.wait(0.1)
        n = s.feedback()["iteration"]
        s.wait(0.1)
        assert s.feedback()["iteration"] == n
        s.resume()
        for _ in range(1000):
            if s.feedback()["iteration"] > n:
                break
            s.wait(0.005)
        assert s.feedback()["iteration"] > n


def test_session_with_deterministic_user_matches_plan(slot):
    user = irrt.SimulatedUser(USER_PATH, speed=0.005, jitter=0.05)
    cfg = irrt.IRRT(sampler="mag", sigma=0.5)
    direct = irrt.plan(slot, cfg, user=user, seed=3, max_iterations=200_000)
    s = irrt.Session(slot, cfg, user=user, seed=3, max_iterations=200_000).start()
    assert s.wait(60)
    threaded = s.result()
    assert threaded.solved and direct.solved
    assert threaded.iterations == direct.iterations
    np.testing.assert_array_equal(threaded.path, direct.path)


def test_planner_thread_panic_is_a_python_exception_and_session_restarts(slot):
    s = irrt.Session(
        slot, irrt.IRRT(), seed=1, max_iterations=100_000, _panic_at_iteration=10
    ).start()
    assert s.wait(10)
    with pytest.raises(irrt.PlannerError, match="injected fault"):
        s.result()
    with pytest.raises(irrt.PlannerError):
        s.feedback()
    s._fault = None
    s.start()  # a finished (failed) session can be started again
    assert s.wait(60)
    assert s.result().iterations > 0


def test_bad_irrt_parameters_are_input_errors(slot):
    with pytest.raises(irrt.InputError, match="sampler"):
        irrt.plan(slot, irrt.IRRT(sampler="magic"), max_iterations=10)
    with pytest.raises(irrt.InputError, match="alpha"):
        irrt.plan(slot, irrt.IRRT(alpha=2.0), max_iterations=10)
    with pytest.raises(irrt.InputError, match="user_path"):
        irrt.plan(
            slot, "irrt", user=irrt.SimulatedUser(np.zeros((3, 7)), speed=0.1), max_iterations=10
        )
    with pytest.raises(irrt.InputError, match="user_speed"):
        irrt.plan(slot, "irrt", user=irrt.SimulatedUser(USER_PATH, speed=-1), max_iterations=10)


def test_a_replayed_trace_is_deterministic_and_solves(slot):
    # A "recording": the user's positions at planner iterations 0, 2000, 4000, 6000.
    trace = irrt.UserTrace(
        times=np.array([0.0, 2000.0, 4000.0, 6000.0]), states=USER_PATH, clock="iterations"
    )
    cfg = irrt.IRRT(sampler="mag", sigma=0.5)
    a = irrt.plan(slot, cfg, user=trace, seed=2, max_iterations=200_000)
    b = irrt.plan(slot, cfg, user=trace, seed=2, max_iterations=200_000)
    assert a.solved and a.iterations == b.iterations and np.array_equal(a.path, b.path)
    assert FclChecker(slot).path_is_valid(slot, a.path)
    with pytest.raises(irrt.InputError, match="time stamps"):
        irrt.plan(
            slot,
            cfg,
            user=irrt.UserTrace(np.array([1.0, 0.0, 2.0, 3.0]), USER_PATH),
            max_iterations=10,
        )
