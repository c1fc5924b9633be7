//! RRT and RRT-Connect on a constructed problem: valid paths, determinism,
//! termination conditions, node storage cost.

use std::sync::atomic::AtomicBool;
use std::sync::Arc;

use super::{solve, PlannerChoice, Rrt, RrtConfig, RrtConnect, RrtConnectConfig, Status, Termination, Tree};
use crate::path::validate_path;
use crate::problem::Problem;
use crate::space::{Space, StateSpace};
use crate::validity::{SpaceInformation, StateValidityChecker};

/// A wall `x ∈ [-1, 1]` with a gap `|y| < 1`.
struct Wall;

impl StateValidityChecker for Wall {
    fn is_collision_free(&self, s: &[f64]) -> bool {
        !(s[0].abs() <= 1.0 && s[1].abs() >= 1.0)
    }
}

fn problem() -> Problem {
    let space = Space::se2([-10.0, -10.0], [10.0, 10.0]).unwrap();
    let si = Arc::new(SpaceInformation::new(space, Arc::new(Wall), 0.01));
    Problem::new(si, vec![-8.0, 5.0, 0.0], vec![8.0, -5.0, 1.0], 1e-6).unwrap()
}

fn budget() -> Termination {
    Termination::new().with_max_iterations(200_000)
}

#[test]
fn both_planners_find_valid_paths_from_start_to_goal() {
    for choice in [
        PlannerChoice::Rrt(RrtConfig { seed: 1, ..RrtConfig::default() }),
        PlannerChoice::RrtConnect(RrtConnectConfig { seed: 1, ..RrtConnectConfig::default() }),
    ] {
        let p = problem();
        let r = solve(&p, &choice, &budget(), false).unwrap();
        assert_eq!(r.status, Status::ExactSolution, "{}", choice.name());
        assert_eq!(&r.path[..3], &p.start[..]);
        assert!(p.si.space.distance(&r.path[r.path.len() - 3..], &p.goal) <= 1e-6);
        assert!(validate_path(&p.si, &r.path).is_ok(), "{}", choice.name());
        let simplified = solve(&p, &choice, &budget(), true).unwrap();
        assert!(validate_path(&p.si, &simplified.path).is_ok());
        assert!(crate::path::path_length(&p.si, &simplified.path) <= crate::path::path_length(&p.si, &r.path) + 1e-9);
    }
}

#[test]
fn same_seed_same_result() {
    let run = |seed| Rrt::new(problem(), RrtConfig { seed, ..RrtConfig::default() }).solve(&budget()).unwrap();
    let (a, b, c) = (run(3), run(3), run(4));
    assert_eq!((a.iterations, &a.path), (b.iterations, &b.path));
    assert_ne!((a.iterations, &a.path), (c.iterations, &c.path));
    let runc = |seed| {
        RrtConnect::new(problem(), RrtConnectConfig { seed, ..RrtConnectConfig::default() }).solve(&budget()).unwrap()
    };
    assert_eq!(runc(3).path, runc(3).path);
}

#[test]
fn termination_conditions_stop_the_planners() {
    let r = Rrt::new(problem(), RrtConfig::default()).solve(&Termination::new().with_max_iterations(7)).unwrap();
    assert_eq!((r.status, r.iterations), (Status::IterationLimit, 7));
    let r = Rrt::new(problem(), RrtConfig::default()).solve(&Termination::new().with_max_nodes(5)).unwrap();
    assert_eq!(r.status, Status::NodeLimit);
    assert!(r.nodes <= 5);
    let flag = Arc::new(AtomicBool::new(true));
    let r = RrtConnect::new(problem(), RrtConnectConfig::default())
        .solve(&Termination::new().with_stop_flag(flag))
        .unwrap();
    assert_eq!((r.status, r.iterations), (Status::Stopped, 0));
}

#[test]
fn rrt_edges_respect_the_range() {
    let mut rrt = Rrt::new(problem(), RrtConfig { range: Some(0.5), seed: 2, ..RrtConfig::default() });
    rrt.solve(&Termination::new().with_max_iterations(2000)).unwrap();
    let (t, space) = (rrt.tree(), &problem().si.space);
    for i in 1..t.len() as u32 {
        assert!(space.distance(t.state(i), t.state(t.parent(i))) <= 0.5 + 1e-9);
    }
}

/// Grown node by node from a small capacity, an SE(3) tree and its
/// nearest-neighbour index never hold more than `memory` budgets for them
/// (a node at its peak: doubling vectors, index merges), which is what
/// makes a memory limit a safe node budget.
#[test]
fn an_se3_tree_with_its_index_stays_within_its_memory_budget_as_it_grows() {
    use super::memory::{node_bytes, Storage, PEAK_FACTOR};
    use crate::rng::Rng;
    let space = Space::se3([-1.0; 3], [1.0; 3]).unwrap();
    let initial = 16;
    let mut tree = Tree::new(&space, initial);
    // What the empty tree holds: room for `initial` nodes and the index's insertion buffer.
    let fixed = tree.node_bytes() + tree.index_bytes();
    assert!(fixed >= initial * (8 * space.state_len() + 4));
    let per_node = PEAK_FACTOR * node_bytes(&space, Storage::Rrt);
    let mut rng = Rng::seed_from_u64(1);
    let mut s = vec![0.0; space.state_len()];
    let mut worst = 0.0f64;
    for n in 1..=(1usize << 16) {
        space.sample_uniform(&mut rng, &mut s);
        tree.add(&s, 0, &space);
        let held = tree.node_bytes() + tree.index_bytes();
        assert!(held <= fixed + n * per_node, "{held} bytes for {n} nodes");
        worst = worst.max(held.saturating_sub(fixed) as f64 / n as f64);
    }
    // The bound is not loose by more than the peak factor's slack.
    assert!(worst > node_bytes(&space, Storage::Rrt) as f64, "at worst {worst:.1} bytes a node");
}

/// A wall `x ∈ [-0.1, 0.1]` with a narrow gap `|y| < 0.3`.
struct NarrowGap;

impl StateValidityChecker for NarrowGap {
    fn is_collision_free(&self, s: &[f64]) -> bool {
        !(s[0].abs() <= 0.1 && s[1].abs() >= 0.3)
    }
}

fn narrow_problem() -> Problem {
    let space = Space::se2([-10.0, -10.0], [10.0, 10.0]).unwrap();
    let si = Arc::new(SpaceInformation::new(space, Arc::new(NarrowGap), 0.01));
    Problem::new(si, vec![-6.0, 4.0, 0.0], vec![6.0, -4.0, 1.0], 1e-6).unwrap()
}

#[test]
fn both_extension_modes_solve_a_narrow_passage_deterministically() {
    use super::ExtendMode;
    for extend in [ExtendMode::Ompl, ExtendMode::ToObstacle] {
        for choice in [
            PlannerChoice::Rrt(RrtConfig { seed: 5, extend, ..RrtConfig::default() }),
            PlannerChoice::RrtConnect(RrtConnectConfig { seed: 5, extend, ..RrtConnectConfig::default() }),
        ] {
            let p = narrow_problem();
            let a = solve(&p, &choice, &budget(), false).unwrap();
            assert_eq!(a.status, Status::ExactSolution, "{} {extend:?}", choice.name());
            assert!(validate_path(&p.si, &a.path).is_ok(), "{} {extend:?}", choice.name());
            let b = solve(&p, &choice, &budget(), false).unwrap();
            assert_eq!((a.iterations, &a.path), (b.iterations, &b.path), "same seed, same run");
        }
    }
}

/// `to-obstacle` keeps the free part of a blocked motion: some edges stop
/// short of the range at a wall (nodes within a step of it), which `ompl`
/// never adds; with `min_valid_fraction = 1` it adds whole motions only.
#[test]
fn to_obstacle_keeps_the_free_part_and_min_valid_fraction_bounds_it() {
    use super::ExtendMode;
    let near_wall = |extend, min_valid_fraction| {
        let config = RrtConfig { seed: 2, goal_bias: 0.0, extend, min_valid_fraction, ..RrtConfig::default() };
        let mut rrt = Rrt::new(narrow_problem(), config);
        rrt.solve(&Termination::new().with_max_iterations(3000)).unwrap();
        let t = rrt.tree();
        (1..t.len() as u32).filter(|&i| (t.state(i)[0].abs() - 0.1).abs() < 0.03 && t.state(i)[1].abs() >= 0.3).count()
    };
    assert!(near_wall(ExtendMode::ToObstacle, 0.0) > 20);
    assert_eq!(near_wall(ExtendMode::ToObstacle, 1.0), near_wall(ExtendMode::Ompl, 0.0));
}

#[test]
fn rrt_connect_on_two_threads_keeps_both_trees_consistent() {
    use super::ExtendMode;
    for extend in [ExtendMode::Ompl, ExtendMode::ToObstacle] {
        let p = narrow_problem();
        let mut rc =
            RrtConnect::new(p.clone(), RrtConnectConfig { seed: 3, threads: 2, extend, ..RrtConnectConfig::default() });
        let r = rc.solve(&budget()).unwrap();
        assert_eq!(r.status, Status::ExactSolution, "{extend:?}");
        assert!(validate_path(&p.si, &r.path).is_ok());
        let t = rc.tree();
        assert_eq!(r.nodes, t.len());
        let mut motion = crate::motion::MotionValidator::new(&p.si);
        for i in 2..t.len() as u32 {
            let parent = t.parent(i);
            assert!(parent < i && t.side(parent) == t.side(i));
            assert!(motion.check_motion(&p.si, t.state(parent), t.state(i)), "edge {parent} → {i}");
        }
    }
    let bad = RrtConnect::new(narrow_problem(), RrtConnectConfig { threads: 3, ..RrtConnectConfig::default() })
        .solve(&budget());
    assert!(bad.is_err());
}

/// The start closed in a small box: its extensions mostly stop at the walls.
struct Boxed;

impl StateValidityChecker for Boxed {
    fn is_collision_free(&self, s: &[f64]) -> bool {
        let (dx, dy) = ((s[0] + 6.0).abs(), s[1].abs());
        !(dx.max(dy) >= 0.5 && dx.max(dy) <= 1.5)
    }
}

/// `balanced` extends the tree that is stuck until it has half the other's
/// nodes; `alternate` (OMPL's turns) lets the free tree outgrow it.
#[test]
fn balanced_trees_extend_the_stuck_tree_and_alternate_ones_do_not() {
    use super::Balance;
    let sizes = |balance| {
        let space = Space::se2([-10.0, -10.0], [10.0, 10.0]).unwrap();
        let si = Arc::new(SpaceInformation::new(space, Arc::new(Boxed), 0.01));
        let p = Problem::new(si, vec![-6.0, 0.0, 0.0], vec![6.0, 0.0, 0.0], 1e-6).unwrap();
        let mut rc = RrtConnect::new(p, RrtConnectConfig { seed: 4, balance, ..RrtConnectConfig::default() });
        let r = rc.solve(&Termination::new().with_max_iterations(2000)).unwrap();
        assert_eq!(r.status, Status::IterationLimit, "the box is closed");
        rc.tree().sizes()
    };
    let [start, goal] = sizes(Balance::Balanced);
    assert!(goal <= super::grow::BALANCE_RATIO * start + 50, "balanced: {start} and {goal} nodes");
    let [start, goal] = sizes(Balance::Alternate);
    assert!(goal > super::grow::BALANCE_RATIO * start + 50, "alternate: {start} and {goal} nodes");
}

/// KPIECE on the wall and on the narrow passage: valid paths from start to
/// goal, every tree edge a valid motion, the same run for a seed and another
/// for another seed; without goal samples (whose motions run to the goal from
/// anywhere), every edge within the near sampler's box.
#[test]
fn kpiece_solves_both_problems_with_valid_edges_deterministically() {
    use super::{Kpiece, KpieceConfig};
    for p in [problem(), narrow_problem()] {
        let run = |seed, goal_bias, ptc: &Termination| {
            let mut k = Kpiece::new(p.clone(), KpieceConfig { seed, goal_bias, ..KpieceConfig::default() });
            let r = k.solve(ptc).unwrap();
            (r, k.tree().clone())
        };
        let mut mv = crate::motion::MotionValidator::new(&p.si);
        let (a, tree) = run(5, 0.05, &budget());
        assert_eq!(a.status, Status::ExactSolution);
        assert_eq!(&a.path[..3], &p.start[..]);
        assert!(p.si.space.distance(&a.path[a.path.len() - 3..], &p.goal) <= 1e-6);
        assert!(validate_path(&p.si, &a.path).is_ok());
        for i in 1..tree.len() as u32 {
            assert!(mv.check_motion(&p.si, tree.state(tree.parent(i)), tree.state(i)), "edge {i} crosses the wall");
        }
        let (b, _) = run(5, 0.05, &budget());
        assert_eq!((a.iterations, &a.path), (b.iterations, &b.path), "same seed, same run");
        assert_ne!(a.path, run(6, 0.05, &budget()).0.path);

        let range = 0.2 * p.si.space.maximum_extent();
        let w = match &p.si.space {
            Space::Se2(s) => s.rotation_weight(),
            _ => unreachable!("an SE(2) problem"),
        };
        let (r, tree) = run(5, 0.0, &Termination::new().with_max_iterations(3000));
        assert_eq!(r.status, Status::IterationLimit);
        assert!(tree.len() > 100, "{}", tree.len());
        for i in 1..tree.len() as u32 {
            let (from, to) = (tree.state(tree.parent(i)), tree.state(i));
            assert!(mv.check_motion(&p.si, from, to), "edge {i} crosses the wall");
            for k in 0..2 {
                assert!((to[k] - from[k]).abs() <= range / (1.0 + w) + 1e-9, "edge {i}");
            }
        }
    }
}

/// A second `solve` goes on from the first's tree and grid.
#[test]
fn kpiece_resumes_its_tree_on_a_second_solve() {
    use super::{Kpiece, KpieceConfig};
    let mut k = Kpiece::new(narrow_problem(), KpieceConfig { seed: 2, ..KpieceConfig::default() });
    let first = k.solve(&Termination::new().with_max_iterations(3)).unwrap();
    assert_eq!(first.status, Status::IterationLimit);
    let grown = k.tree().len();
    assert!(grown > 1);
    let second = k.solve(&budget()).unwrap();
    assert_eq!(second.status, Status::ExactSolution);
    assert!(k.tree().len() > grown && validate_path(&narrow_problem().si, &second.path).is_ok());
    // KPIECE's tree has no nearest-neighbour index: it holds what an empty one does.
    let space = &narrow_problem().si.space;
    assert_eq!(k.tree().index_bytes(), Tree::new(space, 1).index_bytes());
    assert_eq!(k.tree().sizes(), [k.tree().len(), 0]);
}

/// KPIECE's options by name: OMPL's defaults, and no extension mode, balance or threads.
#[test]
fn kpiece_by_name_refuses_options_it_has_no_use_for() {
    use super::{ExtendMode, KpieceConfig, PlannerOptions};
    let named = |o: PlannerOptions| PlannerChoice::from_name("kpiece", &o);
    match named(PlannerOptions { seed: 3, goal_bias: Some(0.1), ..PlannerOptions::default() }) {
        Ok(PlannerChoice::Kpiece(c)) => {
            let d = KpieceConfig::default();
            assert_eq!((c.seed, c.goal_bias, c.border_fraction, c.min_valid_fraction), (3, 0.1, 0.9, 0.2));
            assert_eq!(c.failed_expansion_factor, d.failed_expansion_factor);
        }
        other => panic!("{other:?}"),
    }
    let field = |o: PlannerOptions| match named(o) {
        Err(crate::error::IrrtError::InvalidInput { field, .. }) => field,
        other => panic!("{other:?}"),
    };
    assert_eq!(field(PlannerOptions { extend: Some(ExtendMode::Ompl), ..PlannerOptions::default() }), "extend");
    assert_eq!(field(PlannerOptions { threads: Some(2), ..PlannerOptions::default() }), "threads");
    assert_eq!(field(PlannerOptions { goal_bias: Some(1.5), ..PlannerOptions::default() }), "goal_bias");
}

/// The start in a bug trap: a square cell around the origin with its mouth
/// at `x = 1.5`, `|y| < 0.2`; the goal far on the other side.
struct BugTrap;

impl StateValidityChecker for BugTrap {
    fn is_collision_free(&self, s: &[f64]) -> bool {
        let (x, y) = (s[0], s[1]);
        let wall = x.abs().max(y.abs());
        !((1.5..=1.7).contains(&wall) && !(x > 0.0 && y.abs() < 0.2))
    }
}

fn bug_trap() -> Problem {
    let space = Space::se2([-10.0, -10.0], [10.0, 10.0]).unwrap();
    let si = Arc::new(SpaceInformation::new(space, Arc::new(BugTrap), 0.005));
    Problem::new(si, vec![0.0, 0.0, 0.0], vec![-8.0, 0.0, 0.0], 1e-6).unwrap()
}

/// The dynamic-domain RRT solves the bug trap in both extension modes with
/// valid paths, the same run for a seed; rejecting the samples that its
/// trapped nodes would waste, it makes fewer checks an iteration than RRT
/// (0.47× all or nothing, 0.80× to the obstacle, where a failed extension
/// costs one check).
#[test]
fn ddrrt_solves_a_bug_trap_deterministically_with_fewer_checks_an_iteration() {
    use super::{DynamicDomain, ExtendMode};
    for extend in [ExtendMode::Ompl, ExtendMode::ToObstacle] {
        let config = |seed, dynamic_domain| RrtConfig { seed, extend, dynamic_domain, ..RrtConfig::default() };
        let p = bug_trap();
        let dd = |seed| solve(&p, &PlannerChoice::Rrt(config(seed, Some(DynamicDomain::default()))), &budget(), false);
        let a = dd(7).unwrap();
        assert_eq!(a.status, Status::ExactSolution, "{extend:?}");
        assert!(validate_path(&p.si, &a.path).is_ok(), "{extend:?}");
        let b = dd(7).unwrap();
        assert_eq!((a.iterations, &a.path), (b.iterations, &b.path), "same seed, same run");
        let per_iteration = |domain: Option<DynamicDomain>| {
            let (mut checks, mut iterations) = (0, 0);
            for seed in 1..=5 {
                let mut rrt = Rrt::new(bug_trap(), config(seed, domain));
                let r = rrt.solve(&Termination::new().with_max_iterations(2000)).unwrap();
                (checks, iterations) = (checks + r.checks, iterations + r.iterations);
            }
            checks as f64 / iterations as f64
        };
        let (with, without) = (per_iteration(Some(DynamicDomain::default())), per_iteration(None));
        assert!(with < 0.9 * without, "{extend:?}: {with:.1} against RRT's {without:.1} checks an iteration");
    }
}
