//! I-RRT-Connect's rules, by construction (`planner/connect.rs`): the
//! computer's share is RRT-Connect's, a still user costs nothing, the
//! authority's extremes, the user leading either tree, joins, and resume.

use std::sync::Arc;
use std::time::Duration;

use super::config::IrrtConfig;
use super::planner::{IrrtPlanner, UserSource};
use super::sampler::Shot;
use super::session::Session;
use super::simulated_user::{SimulatedUser, UserClock};
use super::user::UserInput;
use crate::path::validate_path;
use crate::planner::{RrtConnect, RrtConnectConfig, Termination};
use crate::problem::Problem;
use crate::space::{Space, StateSpace};
use crate::validity::{SpaceInformation, StateValidityChecker};

/// A wall `x ∈ [-0.5, 0.5]` with a gap `|y| < 0.3`, and a box around the
/// goal `(7, 0)` (`x ∈ [5, 9]`, `|y| ≤ 2`) whose only exit is a slot
/// `|y| < 0.2` in its west wall `x ∈ [5, 5.2]`.
struct GapAndTrap;

impl StateValidityChecker for GapAndTrap {
    fn is_collision_free(&self, s: &[f64]) -> bool {
        let (x, y) = (s[0], s[1]);
        let wall = x.abs() <= 0.5 && y.abs() >= 0.3;
        let west = (5.0..=5.2).contains(&x) && y.abs() >= 0.2 && y.abs() <= 2.2;
        let sides = (5.0..=9.2).contains(&x) && (2.0..=2.2).contains(&y.abs());
        let east = (9.0..=9.2).contains(&x) && y.abs() <= 2.2;
        !(wall || west || sides || east)
    }
}

fn problem() -> Problem {
    let space = Space::se2([-10.0, -10.0], [10.0, 10.0]).unwrap();
    let si = Arc::new(SpaceInformation::new(space, Arc::new(GapAndTrap), 0.01));
    Problem::new(si, vec![-7.0, 4.0, 0.0], vec![7.0, 0.0, 0.0], 1e-6).unwrap()
}

fn connect(authority: f64, seed: u64) -> IrrtConfig {
    IrrtConfig { connect: true, authority, sigma: Some(0.3), seed, ..IrrtConfig::default() }
}

fn budget(n: u64) -> Termination {
    Termination::new().with_max_iterations(n)
}

/// A user at `q` pushing along +x at full strength (`Fu'` of length 1), or still.
fn user_at(q: [f64; 3], moving: bool) -> Option<UserInput> {
    Some(UserInput { q: q.to_vec(), fu: vec![if moving { 1.0 } else { 0.0 }, 0.0, 0.0] })
}

#[test]
fn without_a_user_or_with_a_still_one_it_takes_exactly_rrt_connects_steps() {
    for seed in 0..6 {
        let p = problem();
        let rc = RrtConnect::new(p.clone(), RrtConnectConfig { seed, ..RrtConnectConfig::default() })
            .solve(&budget(200_000))
            .unwrap();
        assert!(rc.solved(), "seed {seed}");
        for still in [None, user_at([-3.0, -3.0, 0.0], false)] {
            let mut ir = IrrtPlanner::new(p.clone(), connect(0.0, seed)).unwrap();
            ir.set_user(still.clone());
            let r = ir.solve(&budget(200_000), &mut UserSource::None);
            assert_eq!((r.iterations, &r.path), (rc.iterations, &rc.path), "seed {seed}, user {still:?}");
            assert!(validate_path(&p.si, &r.path).is_ok());
        }
    }
}

fn shots(planner: &mut IrrtPlanner, n: usize) -> Vec<Shot> {
    (0..n).map(|_| planner.step().shot).collect()
}

#[test]
fn authority_zero_gives_a_moving_user_every_iteration_and_one_only_its_moves() {
    let p = problem();
    let mut all_user = IrrtPlanner::new(p.clone(), connect(0.0, 3)).unwrap();
    all_user.set_user(user_at([-6.0, 3.0, 0.0], true));
    assert!(shots(&mut all_user, 200).iter().all(|s| *s != Shot::Computer));

    let mut computer = IrrtPlanner::new(p.clone(), connect(1.0, 3)).unwrap();
    computer.set_user(user_at([-6.0, 3.0, 0.0], true));
    let s = shots(&mut computer, 200);
    assert_ne!(s[0], Shot::Computer, "the user's first position is sampled");
    assert!(s[1..].iter().all(|s| *s == Shot::Computer), "a user who has not moved σ since gets no more");
    // Moved by 2σ: one user iteration more.
    computer.set_user(user_at([-5.4, 3.0, 0.0], true));
    let s = shots(&mut computer, 50);
    assert_ne!(s[0], Shot::Computer);
    assert!(s[1..].iter().all(|s| *s == Shot::Computer));

    let mut shared = IrrtPlanner::new(p.clone(), connect(0.75, 3)).unwrap();
    shared.set_user(user_at([-6.0, 3.0, 0.0], true));
    let users = shots(&mut shared, 400).iter().filter(|s| **s != Shot::Computer).count();
    assert_eq!(users, 1 + 99, "the first sample, then one in four of the 399 others, evenly");
}

#[test]
fn the_user_leads_the_tree_nearest_it() {
    let p = problem();
    for (q, side) in [([-6.5, 3.5, 0.0], 0), ([6.5, 0.5, 0.0], 1)] {
        let mut planner = IrrtPlanner::new(p.clone(), connect(0.0, 5)).unwrap();
        planner.set_user(user_at(q, true));
        let mut grown = 0;
        for _ in 0..300 {
            let o = planner.step();
            if let (Shot::Guided, Some(id)) = (o.shot, o.new_node) {
                assert_eq!(planner.tree().side(id), side, "a node the user led, near {q:?}");
                grown += 1;
            }
        }
        assert!(grown > 50, "{grown} nodes led by the user");
    }
}

#[test]
fn a_users_node_that_sees_the_other_tree_joins_it() {
    // The trap's slot lies on y = 0 and so does the goal: a node near (2, 0),
    // within a range of the goal, reaches the goal tree in a straight line.
    let p = Problem::new(problem().si.clone(), vec![-3.0, 0.0, 0.0], vec![7.0, 0.0, 0.0], 1e-6).unwrap();
    let mut planner = IrrtPlanner::new(p.clone(), IrrtConfig { goal_bias: 0.0, ..connect(0.0, 1) }).unwrap();
    planner.set_user(user_at([2.0, 0.0, 0.0], true));
    let mut iterations = 0;
    while !planner.solved() && iterations < 50 {
        planner.step();
        iterations += 1;
    }
    assert!(planner.solved(), "joined within {iterations} user iterations");
    let (a, b) = planner.bridge().unwrap();
    assert_eq!((planner.tree().side(a), planner.tree().side(b)), (0, 1));
    assert_eq!(planner.tree().state(a), planner.tree().state(b));
    let path = planner.solution_path();
    assert_eq!(&path[..3], &p.start[..]);
    assert_eq!(&path[path.len() - 3..], &p.goal[..]);
    assert!(validate_path(&p.si, &path).is_ok());
}

/// A user walking from the goal out of its trap, through the slot and the
/// wall's gap, on the planner's iteration clock.
fn goal_leader(p: &Problem) -> Box<dyn super::UserModel> {
    let path = vec![7.0, 0.0, 0.0, 4.5, 0.0, 0.0, 0.0, 0.0, 0.0, -3.0, 0.0, 0.0];
    Box::new(SimulatedUser::new(&p.si.space, path, 0.01, UserClock::Iterations, 0.0, None, 0).unwrap())
}

#[test]
fn in_a_session_a_user_leads_the_goal_tree_out_of_its_trap() {
    let p = problem();
    let s = Session::start(p.clone(), connect(0.5, 2), Some(goal_leader(&p)), budget(20_000)).unwrap();
    assert!(s.wait(Duration::from_secs(60)));
    let r = s.result().unwrap().unwrap().result;
    assert!(r.solved(), "{:?} after {} iterations", r.status, r.iterations);
    assert!(validate_path(&p.si, &r.path).is_ok());
    let nodes = s.nodes_since(0);
    let outside_the_trap = (0..nodes.parents.len()).filter(|&i| nodes.sides[i] == 1 && nodes.states[3 * i] < 5.0);
    assert!(outside_the_trap.count() > 10, "the goal tree left the trap through its slot");
    let (a, b) = s.feedback().bridge.unwrap();
    assert_eq!((nodes.sides[a as usize], nodes.sides[b as usize]), (0, 1));
}

#[test]
fn a_resumed_connect_session_continues_bit_for_bit() {
    use super::resume_tests::Resumed;
    let walker = |p: &Problem| -> Box<dyn super::UserModel> {
        let path = vec![-8.0, 0.0, 0.0, 3.0, 2.0, 1.0, 3.5, -4.0, -1.0];
        Box::new(SimulatedUser::new(&p.si.space, path, 0.01, UserClock::Iterations, 0.05, None, 4).unwrap())
    };
    for authority in [0.0, 0.5, 1.0] {
        let r = Resumed::run(
            IrrtConfig { connect: true, authority, ..super::resume_tests::config_irrt() },
            walker,
            600,
            900,
        );
        let (a, b) = r.bits();
        assert!(r.whole.0.tree().len() > 300);
        assert!(r.whole.0.tree().sides().contains(&1));
        assert!(a == b, "authority {authority}: the resumed state differs from the uninterrupted one");
    }
}

/// Every node below its parent on the parent's side, within a range of it, over a free motion.
fn consistent(planner: &IrrtPlanner) {
    let (t, si) = (planner.tree(), &planner.problem().si);
    let mut motion = crate::motion::MotionValidator::new(si);
    for i in 2..t.len() as u32 {
        let parent = t.parent(i);
        assert!(parent < i && t.side(parent) == t.side(i), "node {i}");
        assert!(si.space.distance(t.state(parent), t.state(i)) <= planner.resolved().range + 1e-9);
        assert!(motion.check_motion(si, t.state(parent), t.state(i)), "edge {parent} → {i}");
    }
}

#[test]
fn on_two_threads_the_trees_stay_consistent_and_the_path_valid() {
    let p = problem();
    for (seed, user) in [(1, None), (2, Some(goal_leader(&p)))] {
        let planner = IrrtPlanner::new(p.clone(), connect(0.5, seed)).unwrap();
        let mut source = user.map_or(UserSource::None, UserSource::Simulated);
        let (r, planner) = planner.solve_threaded(&budget(400_000), &mut source, 2);
        assert!(r.solved(), "seed {seed}: {:?}", r.status);
        assert!(validate_path(&p.si, &r.path).is_ok());
        assert_eq!(r.nodes, planner.tree().len());
        assert!(r.checks > 0 && r.iterations > 0);
        consistent(&planner);
    }
}

#[test]
fn a_two_thread_session_solves_and_publishes_both_trees() {
    let p = problem();
    let s = Session::start_threaded(p.clone(), connect(0.5, 4), Some(goal_leader(&p)), budget(100_000), 2).unwrap();
    assert!(s.wait(Duration::from_secs(60)));
    let r = s.result().unwrap().unwrap().result;
    assert!(r.solved() && validate_path(&p.si, &r.path).is_ok(), "{:?}", r.status);
    let nodes = s.nodes_since(0);
    assert_eq!(nodes.parents.len(), r.nodes);
    assert!(nodes.sides.contains(&0) && nodes.sides.contains(&1));
}

/// A version-3 session (one random stream for the computer and the user)
/// still resumes: its tree and state are kept, its stream goes on as the
/// user's and the computer's starts from the seed. Made from a version-4 file by taking the computer's
/// stream off the end (the last field) and writing the old header.
#[test]
fn a_version_3_connect_session_resumes_with_its_tree() {
    use super::session_file::{decode, encode, HEADER_LEN};
    use super::snapshot::SessionSnapshot;
    let p = problem();
    let mut planner = IrrtPlanner::new(p.clone(), connect(1.0, 3)).unwrap();
    planner.solve(&budget(200), &mut UserSource::None);
    let mut bytes = encode(&SessionSnapshot::of(&planner, &UserSource::None), 1, "wall", "");
    let (state, _) = planner.bi.as_ref().map(|b| b.rng.state()).unwrap();
    let rng_len = 4 * 8 + 1 + 8; // four u64 and an optional f64 (a flag and its 8 bytes)
    assert_eq!(bytes[bytes.len() - rng_len..bytes.len() - rng_len + 8], state[0].to_le_bytes(), "the stream is last");
    bytes.truncate(bytes.len() - rng_len);
    let payload_len = (bytes.len() - HEADER_LEN) as u64;
    let checksum = crate::hash::xxh64(&bytes[HEADER_LEN..], 0);
    bytes[8..12].copy_from_slice(&3u32.to_le_bytes());
    bytes[24..32].copy_from_slice(&payload_len.to_le_bytes());
    bytes[32..40].copy_from_slice(&checksum.to_le_bytes());
    let saved = decode("v3", &bytes).unwrap();
    assert_eq!(saved.version, 3);
    let mut resumed = IrrtPlanner::restore(p.clone(), saved.snapshot.planner).unwrap();
    assert_eq!(resumed.tree().states(), planner.tree().states());
    assert_eq!(resumed.tree().sides(), planner.tree().sides());
    let r = resumed.solve(&budget(200_000), &mut UserSource::None);
    assert!(r.solved(), "{:?}", r.status);
    assert!(crate::path::validate_path(&p.si, &r.path).is_ok());
}

#[test]
fn a_new_authority_changes_the_share_from_the_next_iteration_and_keeps_the_trees() {
    let p = problem();
    let mut planner = IrrtPlanner::new(p.clone(), connect(1.0, 3)).unwrap();
    planner.set_user(user_at([-6.0, 3.0, 0.0], true));
    let s = shots(&mut planner, 200);
    assert!(s[1..].iter().all(|s| *s == Shot::Computer), "authority 1: only the user's moves");
    let nodes = planner.tree().len();
    planner.set_authority(0.0).unwrap();
    assert_eq!(planner.tree().len(), nodes, "the trees are kept");
    assert!(shots(&mut planner, 50).iter().all(|s| *s != Shot::Computer), "authority 0: every iteration the user's");
    planner.set_authority(0.5).unwrap();
    let users = shots(&mut planner, 100).iter().filter(|s| **s != Shot::Computer).count();
    assert_eq!(users, 50, "one in two, evenly");
    for bad in [-0.1, 1.5, f64::NAN] {
        assert!(planner.set_authority(bad).is_err(), "{bad}");
    }
    assert_eq!(planner.config().authority, 0.5, "a refused value changes nothing");
    let mut one_tree = IrrtPlanner::new(p, IrrtConfig { seed: 3, ..IrrtConfig::default() }).unwrap();
    assert!(one_tree.set_authority(0.5).is_err(), "I-RRT has no authority to share");
}

/// The goal `(7, 0)` inside a closed box with walls 1 thick (five motion-check steps): no run ends by solving.
struct ClosedTrap;

impl StateValidityChecker for ClosedTrap {
    fn is_collision_free(&self, s: &[f64]) -> bool {
        let (x, y) = (s[0], s[1]);
        let outer = (4.0..=10.0).contains(&x) && y.abs() <= 3.0;
        let inner = x > 5.0 && x < 9.0 && y.abs() < 2.0;
        !outer || inner
    }
}

#[test]
fn a_session_takes_a_new_authority_live_and_saves_it() {
    let space = Space::se2([-10.0, -10.0], [10.0, 10.0]).unwrap();
    let si = Arc::new(SpaceInformation::new(space, Arc::new(ClosedTrap), 0.01));
    let p = Problem::new(si, vec![-7.0, 4.0, 0.0], vec![7.0, 0.0, 0.0], 1e-6).unwrap();
    let guard = Duration::from_secs(60);
    let s = Session::start(p.clone(), connect(1.0, 5), None, budget(10_000_000)).unwrap();
    assert!(s.wait_for_iteration(100, guard), "{:?}", s.result().map(|r| r.map(|r| r.result.status)));
    for bad in [-0.5, 2.0, f64::NAN] {
        assert!(s.set_authority(bad).is_err(), "{bad}");
    }
    s.set_authority(0.25).unwrap();
    let i0 = s.iterations();
    assert!(s.wait_for_iteration(i0 + 100, guard));
    s.pause();
    assert!(s.wait_paused(guard));
    let snap = s.snapshot().unwrap();
    assert_eq!(snap.planner.config.authority, 0.25, "taken, and what a saved session holds");
    assert!(snap.planner.iterations > i0, "the run went on: no restart");
    s.stop();
    assert!(s.wait(guard));
    let one_tree = Session::start(p, IrrtConfig { seed: 5, ..IrrtConfig::default() }, None, budget(1_000)).unwrap();
    assert!(one_tree.set_authority(0.5).is_err(), "an I-RRT session has no authority to share");
    one_tree.stop();
}

#[test]
fn a_user_moving_where_the_trees_already_are_earns_no_iteration() {
    let p = problem();
    let mut planner = IrrtPlanner::new(p, connect(1.0, 4)).unwrap();
    let users = |planner: &mut IrrtPlanner, q: [f64; 3]| {
        planner.set_user(user_at(q, true));
        shots(planner, 20).iter().filter(|s| **s != Shot::Computer).count()
    };
    // Ahead of the young trees (σ = 0.3), each move of 1 is sampled.
    let ahead: usize = (0..5).map(|k| users(&mut planner, [-6.0, 3.0 - f64::from(k), 0.0])).sum();
    assert_eq!(ahead, 5);
    shots(&mut planner, 2_000);
    // Then the user steps onto nodes of the trees, each at least 1 from the last: moves, behind the trees.
    let mut stops: Vec<[f64; 3]> = Vec::new();
    for id in 0..planner.tree().len() as u32 {
        let s = planner.tree().state(id);
        let q = [s[0], s[1], s[2]];
        if stops.last().is_none_or(|l| (l[0] - q[0]).hypot(l[1] - q[1]) >= 1.0) {
            stops.push(q);
        }
    }
    assert!(stops.len() >= 10, "{} stops", stops.len());
    let behind: usize = stops[..10].iter().map(|&q| users(&mut planner, q)).sum();
    assert_eq!(behind, 0, "on the trees' nodes, moving earns nothing");
    planner.set_authority(0.5).unwrap();
    let shared: usize = stops[..10].iter().map(|&q| users(&mut planner, q)).sum();
    assert_eq!(shared, 100, "the authority's share still goes to a moving user");
}
