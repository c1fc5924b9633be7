//! Behaviour of the I-RRT iteration on constructed problems (seeded, iteration budgets).

use std::sync::Arc;

use super::config::{IrrtConfig, SamplerKind};
use super::extend::{Extender, ExtensionClass};
use super::metric::metric_scale;
use super::planner::{IrrtPlanner, UserSource};
use super::sampler::{offset, uniform_period, SampleInput, Sampler, Shot, SHIFT, STRETCH};
use super::simulated_user::{SimulatedUser, UserClock};
use super::user::UserInput;
use crate::planner::Termination;
use crate::problem::Problem;
use crate::rng::Rng;
use crate::space::{Space, StateSpace};
use crate::validity::{SpaceInformation, StateValidityChecker};

/// A wall `x ∈ [4, 5]` across the plane, with a gap `|y| < gap` (no gap when 0).
struct Wall {
    gap: f64,
}

impl StateValidityChecker for Wall {
    fn is_collision_free(&self, s: &[f64]) -> bool {
        !((4.0..=5.0).contains(&s[0]) && s[1].abs() >= self.gap)
    }
}

fn problem(gap: f64) -> Problem {
    let space = Space::se2([-10.0, -10.0], [10.0, 10.0]).unwrap();
    let si = Arc::new(SpaceInformation::new(space, Arc::new(Wall { gap }), 0.01));
    Problem::new(si, vec![-8.0, 0.0, 0.0], vec![8.0, 0.0, 0.0], 1e-6).unwrap()
}

#[test]
fn extension_classes_on_a_wall() {
    let p = problem(0.0);
    let si = &p.si;
    let mut ext = Extender::new(si);
    let mut out = vec![0.0; 3];
    let r = ext.extend(si, &[0.0, 0.0, 0.0], &[3.0, 1.0, 0.5], 100.0, &mut out);
    assert_eq!(r.class, ExtensionClass::Reached);
    assert_eq!(out, vec![3.0, 1.0, 0.5]);
    let r = ext.extend(si, &[0.0, 0.0, 0.0], &[8.0, 0.0, 0.0], 100.0, &mut out);
    assert_eq!(r.class, ExtensionClass::Obstacle);
    assert!(out[0] < 4.0 && out[0] > 4.0 - 2.0 * si.longest_valid_segment(), "stops at the last free step: {out:?}");
    assert!((r.covered - out[0] / 8.0).abs() < 1e-9);
    let r = ext.extend(si, &[3.99, 0.0, 0.0], &[8.0, 0.0, 0.0], 100.0, &mut out);
    assert_eq!(r.class, ExtensionClass::Collision);
    assert_eq!(r.covered, 0.0);
    // Range-limited and free: Reached at the range.
    let r = ext.extend(si, &[0.0, 0.0, 0.0], &[-8.0, 0.0, 0.0], 2.0, &mut out);
    assert_eq!(r.class, ExtensionClass::Reached);
    assert!((p.si.space.distance(&[0.0, 0.0, 0.0], &out) - 2.0).abs() < 1e-12);
}

#[test]
fn uniform_period_grows_with_the_normalised_user_force_and_is_clamped() {
    assert_eq!(uniform_period(0.0, 2, 20), 2);
    assert_eq!(uniform_period(0.5, 2, 20), 11);
    assert_eq!(uniform_period(1.0, 2, 20), 20);
    assert_eq!(uniform_period(7.0, 2, 20), 20);
    assert!(uniform_period(0.6, 2, 20) > uniform_period(0.3, 2, 20));
}

/// Samples of `kind` around the user at (1, 2, 0.3) with σ = 0.5, dimensionless `fr` and `fu_n`.
fn sample_stats(kind: SamplerKind, fr: &[f64], fu: &[f64], n: usize) -> (Vec<f64>, Vec<Vec<f64>>, usize) {
    let space = Space::se2([-100.0, -100.0], [100.0, 100.0]).unwrap();
    let scale = metric_scale(&space, None);
    let config = IrrtConfig { goal_bias: 0.0, ..IrrtConfig::default() };
    let mut sampler = Sampler::new(kind, &space);
    sampler.set_predefined_path(&space, &[1.0, 2.0, 0.3, 11.0, 2.0, 0.3]);
    let mut rng = Rng::seed_from_u64(9);
    let user = [1.0, 2.0, 0.3];
    let mut out = vec![0.0; 3];
    let mut offs = Vec::new();
    let mut uniform = 0;
    let stds = [0.5; 3];
    for _ in 0..n {
        let input =
            SampleInput { user: Some((&user, fu)), fr, goal: &[0.0; 3], sigma: 0.5, stds: &stds, period: (2, 20) };
        match sampler.sample(&mut rng, &space, &scale, &config, &input, &mut out) {
            Shot::Uniform => uniform += 1,
            _ => offs.push(offset(&space, &scale, &user, &out)),
        }
    }
    let mean = (0..3).map(|k| offs.iter().map(|o| o[k]).sum::<f64>() / offs.len() as f64).collect();
    (mean, offs, uniform)
}

#[test]
fn elliptic_sampler_is_centred_ahead_along_fr_and_stretched_along_it() {
    // Fr along (1, 1, 0) at full strength: centre SHIFT σ ahead, sd (1 + STRETCH) σ along, σ across.
    let sigma = 0.5;
    let k = 1.0 / 2f64.sqrt();
    let (mean, offs, uniform) = sample_stats(SamplerKind::Irrt, &[k, k, 0.0], &[0.0; 3], 40_000);
    let u = [k, k, 0.0];
    let w = [-k, k, 0.0];
    let proj = |o: &Vec<f64>, a: &[f64; 3]| o[0] * a[0] + o[1] * a[1] + o[2] * a[2];
    let ahead = proj(&mean, &u);
    assert!((ahead - SHIFT * sigma).abs() < 0.03, "mean {mean:?}");
    assert!(proj(&mean, &w).abs() < 0.02 && mean[2].abs() < 0.02);
    let sd =
        |a: &[f64; 3], m: f64| (offs.iter().map(|o| (proj(o, a) - m).powi(2)).sum::<f64>() / offs.len() as f64).sqrt();
    assert!((sd(&u, ahead) - (1.0 + STRETCH) * sigma).abs() < 0.05, "along {}", sd(&u, ahead));
    assert!((sd(&w, 0.0) - sigma).abs() < 0.02, "across {}", sd(&w, 0.0));
    // −Fr mirrors the distribution.
    let (back, _, _) = sample_stats(SamplerKind::Irrt, &[-k, -k, 0.0], &[0.0; 3], 40_000);
    assert!((proj(&back, &u) + ahead).abs() < 0.04, "mirrored: {back:?} vs {mean:?}");
    // Half strength: half the shift.
    let (half, _, _) = sample_stats(SamplerKind::Irrt, &[0.5 * k, 0.5 * k, 0.0], &[0.0; 3], 40_000);
    assert!((proj(&half, &u) - 0.5 * SHIFT * sigma).abs() < 0.03);
    // Still user: a uniform shot every x_min = 2 shots.
    assert!((uniform as f64 / 40_000.0 - 0.5).abs() < 0.01, "uniform share {uniform}");
}

#[test]
fn fast_users_get_fewer_uniform_shots_mag_none_and_cs_the_force_rule() {
    let (_, _, u_fast) = sample_stats(SamplerKind::Irrt, &[0.0; 3], &[1.0, 0.0, 0.0], 20_000);
    assert!((u_fast as f64 / 20_000.0 - 0.05).abs() < 0.01, "x = 20: {u_fast}");
    let (mean, offs, u_mag) = sample_stats(SamplerKind::Mag, &[1.0, 0.0, 0.0], &[0.0; 3], 20_000);
    assert_eq!(u_mag, 0);
    assert!(mean.iter().all(|m| m.abs() < 0.02));
    let sd_x = (offs.iter().map(|o| o[0] * o[0]).sum::<f64>() / offs.len() as f64).sqrt();
    assert!((sd_x - 0.5).abs() < 0.02, "MAG ignores Fr: {sd_x}");
    let (_, _, u_cs) = sample_stats(SamplerKind::MagCs, &[0.0; 3], &[0.0; 3], 20_000);
    assert!((u_cs as f64 / 20_000.0 - 0.5).abs() < 0.02, "still: every 2nd");
    let (_, _, u_cs_fast) = sample_stats(SamplerKind::PathCs, &[0.0; 3], &[1.0, 0.0, 0.0], 20_000);
    assert!((u_cs_fast as f64 / 20_000.0 - 0.05).abs() < 0.01, "full force: every 20th");
}

#[test]
fn path_samples_along_the_whole_predefined_path_and_path_live_around_the_walked_one() {
    // The predefined path runs 10 along x from the user; its samples spread over all of it.
    let (mean, offs, _) = sample_stats(SamplerKind::Path, &[0.0; 3], &[0.0; 3], 20_000);
    assert!((mean[0] - 5.0).abs() < 0.1, "mean {mean:?}");
    assert!(offs.iter().any(|o| o[0] > 9.0) && offs.iter().any(|o| o[0] < 1.0));
    // No walked path yet: path-live falls back to the user's position.
    let (live, _, _) = sample_stats(SamplerKind::PathLive, &[0.0; 3], &[0.0; 3], 20_000);
    assert!(live.iter().all(|m| m.abs() < 0.02), "{live:?}");
}

#[test]
fn path_sampling_without_a_predefined_path_is_an_input_error() {
    let cfg = IrrtConfig { sampler: SamplerKind::Path, ..IrrtConfig::default() };
    let mut planner = IrrtPlanner::new(problem(1.0), cfg).unwrap();
    let err = planner.attach_user(&UserSource::None).unwrap_err();
    assert!(err.to_string().contains("sampler"), "{err}");
    let mut live =
        IrrtPlanner::new(problem(1.0), IrrtConfig { sampler: SamplerKind::PathLive, ..IrrtConfig::default() }).unwrap();
    assert!(live.attach_user(&UserSource::None).is_ok());
}

#[test]
fn without_a_user_every_sample_is_uniform_or_the_goal_as_in_rrt() {
    // No gap: unsolvable, so all iterations run.
    let mut planner =
        IrrtPlanner::new(problem(0.0), IrrtConfig { alpha: 0.0, seed: 4, ..IrrtConfig::default() }).unwrap();
    let (mut goal, n) = (0, 20_000);
    for _ in 0..n {
        let o = planner.step();
        assert!(matches!(o.shot, Shot::Uniform | Shot::Goal));
        goal += usize::from(o.shot == Shot::Goal);
        if planner.solved() {
            break;
        }
    }
    let iters = planner.iterations() as f64;
    assert_eq!(iters, n as f64);
    assert!((goal as f64 / iters - 0.05).abs() < 0.005, "goal share {}", goal as f64 / iters);
    assert!(planner.forces().fa.iter().all(|v| *v == 0.0), "no user, no Fa");
}

#[test]
fn labels_record_each_extension_of_q_near() {
    let mut planner = IrrtPlanner::new(problem(0.0), IrrtConfig { seed: 1, ..IrrtConfig::default() }).unwrap();
    for _ in 0..300 {
        let before = planner.stats()[0];
        let o = planner.step();
        let after = planner.stats()[o.near as usize];
        if o.near == 0 {
            assert_eq!(after.extensions, before.extensions + 1);
            assert_eq!(after.collisions, before.collisions + u32::from(o.class != ExtensionClass::Reached));
        }
        if let Some(id) = o.new_node {
            let expect = if o.class == ExtensionClass::Obstacle { 0.5 } else { 0.0 };
            assert_eq!(planner.collision_label(id), expect);
        }
    }
    let c = planner.counts();
    assert!(c[0] + c[1] > 0 && c[2] > 0, "the wall makes failures, free space makes successes: {c:?}");
}

#[test]
fn fa_pulls_the_user_back_towards_the_tree() {
    let mut planner = IrrtPlanner::new(problem(1.0), IrrtConfig { seed: 2, ..IrrtConfig::default() }).unwrap();
    for _ in 0..200 {
        planner.step();
    }
    // The tree sits around the start (-8, 0); put the user far above it.
    planner.set_user(Some(UserInput { q: vec![-8.0, 8.0, 0.0], fu: vec![0.0; 3] }));
    planner.step();
    let fa = planner.forces().fa.clone();
    let com = planner.forces().com.clone();
    assert!(fa[1] < 0.0, "Fa points down towards the tree: {fa:?}");
    assert!(com[1] < 8.0);
    assert_eq!(planner.near_user().len(), 10);
    // L_near is exactly the 10 nearest nodes.
    let space = &planner.problem().si.space;
    let mut all: Vec<f64> =
        (0..planner.tree().len() as u32).map(|i| space.distance(&[-8.0, 8.0, 0.0], planner.tree().state(i))).collect();
    all.sort_by(f64::total_cmp);
    let got: Vec<f64> = planner.near_user().iter().map(|x| x.1).collect();
    assert_eq!(got, all[..10].to_vec());
}

#[test]
fn a_simulated_user_through_the_gap_solves_and_same_seed_same_tree() {
    let run = |seed: u64| {
        let p = problem(0.6);
        let path = vec![-8.0, 0.0, 0.0, 0.0, 0.0, 0.0, 8.0, 0.0, 0.0];
        let sim = SimulatedUser::new(&p.si.space, path, 0.01, UserClock::Iterations, 0.05, None, seed).unwrap();
        let cfg = IrrtConfig { sampler: SamplerKind::Mag, sigma: Some(0.5), seed, ..IrrtConfig::default() };
        let mut planner = IrrtPlanner::new(p, cfg).unwrap();
        let r =
            planner.solve(&Termination::new().with_max_iterations(20_000), &mut UserSource::Simulated(Box::new(sim)));
        (r, planner.tree().states().to_vec())
    };
    let (a, ta) = run(5);
    let (b, tb) = run(5);
    assert!(a.solved(), "{:?}", a.status);
    assert_eq!(ta, tb, "bit for bit");
    assert_eq!(a.path, b.path);
    let (_, tc) = run(6);
    assert_ne!(ta, tc);
    // The path is valid (the wall has a 1.2-wide gap).
    let p = problem(0.6);
    assert!(crate::path::validate_path(&p.si, &a.path).is_ok());
}

#[test]
fn a_seconds_clock_user_reports_at_a_device_rate_not_every_iteration() {
    let p = problem(0.6);
    let path = vec![-8.0, 0.0, 0.0, 8.0, 0.0, 0.0];
    let sim = SimulatedUser::new(&p.si.space, path, 1.0, UserClock::Seconds, 0.5, None, 3).unwrap();
    let mut planner = IrrtPlanner::new(p, IrrtConfig::default()).unwrap();
    let mut source = UserSource::Simulated(Box::new(sim));
    let (mut seen, t0) = (0, std::time::Instant::now());
    let mut poses: Vec<Vec<f64>> = Vec::new();
    // 200 reads take well under a device period (1/60 s): every pose is jittered
    // afresh, so each new report is a distinct pose, and at most a tick or two pass.
    for _ in 0..200 {
        planner.read_user(&mut source, &mut seen, t0);
        let q = planner.user.as_ref().map(|u| u.q.clone()).unwrap_or_default();
        if poses.last() != Some(&q) {
            poses.push(q);
        }
    }
    assert!((1..=3).contains(&poses.len()), "{} poses in 200 reads", poses.len());
}

/// On two threads a user's iterations clock counts the session loop's own
/// iterations, not the computer thread's (which would make it walk ahead of
/// the tree it leads).
#[test]
fn an_iterations_clock_user_walks_in_the_session_loops_iterations() {
    let p = problem(0.6);
    let path = vec![-8.0, 0.0, 0.0, 8.0, 0.0, 0.0];
    let sim = SimulatedUser::new(&p.si.space, path, 0.01, UserClock::Iterations, 0.0, None, 3).unwrap();
    let mut planner = IrrtPlanner::new(p, IrrtConfig { connect: true, ..IrrtConfig::default() }).unwrap();
    let mut source = UserSource::Simulated(Box::new(sim));
    (planner.iterations, planner.thread_iterations) = (500, 300);
    planner.read_user(&mut source, &mut 0, std::time::Instant::now());
    let x = planner.user.as_ref().map(|u| u.q[0]).unwrap_or(f64::NAN);
    assert!((x - (-8.0 + 0.01 * 200.0)).abs() < 1e-9, "at 200 of the session's iterations: x = {x}");
}

/// A failure guard only: every wait below ends on the planner's own
/// progress (its published iteration or state), long before this.
const GUARD: std::time::Duration = std::time::Duration::from_secs(30);

#[test]
fn session_follows_the_user_and_survives_a_panic() {
    use super::session::Session;
    let cfg = IrrtConfig { sampler: SamplerKind::Mag, sigma: Some(0.3), seed: 3, ..IrrtConfig::default() };
    let s =
        Session::start(problem(0.0), cfg.clone(), None, Termination::new().with_max_iterations(50_000_000)).unwrap();
    // Paused, nothing grows: what grows after the user is set is due to the user.
    s.pause();
    assert!(s.wait_paused(GUARD));
    let k = s.nodes_since(0).parents.len();
    s.set_user(&[-2.0, 6.0, 0.0], None).unwrap();
    s.resume();
    // Wait, a hundred iterations at a time, for the tree to grow by 400 nodes.
    while s.feedback().nodes < k + 400 {
        assert!(s.wait_for_iteration(s.iterations() + 100, GUARD), "the planner stalled");
    }
    s.pause();
    assert!(s.wait_paused(GUARD));
    let f = s.feedback();
    assert!(f.paused);
    assert!(f.nodes >= k + 400);
    let nodes = s.nodes_since(k);
    let near = nodes.states.chunks_exact(3).filter(|q| (q[0] + 2.0).hypot(q[1] - 6.0) < 1.5).count();
    assert!(near * 2 > nodes.parents.len(), "most new nodes near the user: {near} of {}", nodes.parents.len());
    // Paused means no growth: the thread answers a snapshot (it runs its
    // loop) and still has not iterated.
    let frozen = s.iterations();
    assert_eq!(s.feedback().iteration, frozen);
    let snapshot = s.snapshot().unwrap();
    assert_eq!(snapshot.planner.iterations, frozen);
    assert_eq!(s.iterations(), frozen, "paused means no growth");
    s.stop();
    assert!(s.wait(GUARD));
    assert!(s.result().is_some_and(|r| r.is_ok()));

    let s =
        Session::start_with_fault(problem(0.0), cfg, None, Termination::new().with_max_iterations(1000), Some(5), 1)
            .unwrap();
    assert!(s.wait(GUARD));
    assert_eq!(s.iterations(), 4, "it failed in the fifth iteration");
    match s.result() {
        Some(Err(e)) => assert!(e.to_string().contains("injected fault"), "{e}"),
        other => panic!("expected a reported panic, got {other:?}"),
    }
}

#[test]
fn with_k_nearest_a_node_with_a_high_collision_label_is_chosen_less_often() {
    // Two nodes side by side facing the wall; the one nearer the wall has
    // failed often. Count how often each is q_near for samples near both.
    let choose = |k: usize| {
        let cfg = IrrtConfig { k, collision_cost: 4.0, goal_bias: 0.0, seed: 7, ..IrrtConfig::default() };
        let mut planner = IrrtPlanner::new(problem(0.0), cfg).unwrap();
        let blocked = planner.add_node_for_tests(&[3.9, 0.0, 0.0], 0);
        let free = planner.add_node_for_tests(&[3.7, 0.3, 0.0], 0);
        for _ in 0..50 {
            planner.stats[blocked as usize].record(ExtensionClass::Collision, 0.0);
        }
        assert!(planner.collision_label(blocked) > 0.9);
        let mut rng = Rng::seed_from_u64(1);
        let (mut nb, mut nf) = (0, 0);
        for _ in 0..2000 {
            let q = [3.8 + 0.3 * rng.uniform01(), 0.15 + 0.3 * (rng.uniform01() - 0.5), 0.0];
            planner.q_rand.copy_from_slice(&q);
            match planner.choose_near(0).0 {
                b if b == blocked => nb += 1,
                f if f == free => nf += 1,
                _ => {}
            }
        }
        (nb, nf)
    };
    let (b1, f1) = choose(1);
    let (b5, f5) = choose(5);
    assert!(b1 > f1, "plain nearest prefers the node nearer the samples: {b1} {f1}");
    assert!(b5 * 4 < b1 && f5 > f1, "the label steers the choice: k=1 {b1}/{f1}, k=5 {b5}/{f5}");
}

#[test]
fn a_sample_on_a_node_is_not_a_collision() {
    // Goal bias 1 with the goal unreachable: after the first extension, a
    // sample on a node (the start is the nearest) would repeat; none is a Collision.
    let mut planner = IrrtPlanner::new(problem(0.0), IrrtConfig { seed: 3, ..IrrtConfig::default() }).unwrap();
    planner.q_rand.copy_from_slice(&[-8.0, 0.0, 0.0]);
    let before = planner.counts();
    let (near, d) = planner.choose_near(0);
    assert_eq!((near, d), (0, 0.0));
    let mut out = vec![0.0; 3];
    let e = Extender::new(&planner.problem().si).extend(
        &planner.problem().si,
        &[-8.0, 0.0, 0.0],
        &[-8.0, 0.0, 0.0],
        1.0,
        &mut out,
    );
    assert_eq!(e.class, ExtensionClass::Reached, "a zero-length extension is no collision");
    assert_eq!(planner.counts(), before);
}

#[test]
fn a_rate_cap_bounds_the_iterations_per_second() {
    use super::session::Session;
    use std::time::Instant;
    let cfg = IrrtConfig { seed: 2, ..IrrtConfig::default() };
    let s = Session::start(problem(0.0), cfg, None, Termination::new().with_max_iterations(50_000_000)).unwrap();
    assert!(s.set_max_rate(Some(-1.0)).is_err() && s.set_max_rate(Some(f64::NAN)).is_err());
    s.set_max_rate(Some(500.0)).unwrap();
    // The cap takes effect at the next iteration: time from the one after.
    assert!(s.wait_for_iteration(s.iterations() + 1, GUARD));
    let (t0, i0) = (Instant::now(), s.iterations());
    assert!(s.wait_for_iteration(i0 + 150, GUARD));
    let (dt, di) = (t0.elapsed().as_secs_f64(), s.iterations() - i0);
    // A lower bound on the time only (a loaded machine runs slower, never faster).
    assert!(di as f64 <= 500.0 * dt + 10.0, "{di} iterations in {dt} s");
    s.set_max_rate(None).unwrap();
    let i1 = s.iterations();
    assert!(s.wait_for_iteration(i1 + 5000, GUARD), "uncapped again");
    s.stop();
}
