//! Save and resume: a resumed session continues bit for bit; bad files are
//! refused with errors naming them (seeded, iteration budgets only).

use std::path::PathBuf;
use std::sync::Arc;
use std::time::Duration;

use super::config::{IrrtConfig, SamplerKind};
use super::planner::{IrrtPlanner, UserSource};
use super::session::Session;
use super::session_file::{self, decode, encode, FORMAT_VERSION, HEADER_LEN};
use super::simulated_user::{SimulatedUser, UserClock};
use super::snapshot::{SessionSnapshot, UserModelState};
use super::trace_user::TraceUser;
use super::UserModel;
use crate::error::{IrrtError, SessionFileIssue};
use crate::hash::Fingerprint;
use crate::planner::Termination;
use crate::problem::Problem;
use crate::space::Space;
use crate::validity::{SpaceInformation, StateValidityChecker};

/// A failure guard only: the waits end on the planner's own progress (its
/// published iteration or state), long before this.
const GUARD: Duration = Duration::from_secs(30);

/// A wall `x ∈ [4, 5]` with a gap `|y| < gap`; it describes itself, so
/// walls with different gaps are different problems.
struct Wall {
    gap: f64,
}

impl StateValidityChecker for Wall {
    fn is_collision_free(&self, s: &[f64]) -> bool {
        !((4.0..=5.0).contains(&s[0]) && s[1].abs() >= self.gap)
    }
    fn describe(&self, f: &mut Fingerprint) {
        f.str("wall");
        f.f64(self.gap);
    }
}

fn problem_with(gap: f64, goal: [f64; 3]) -> Problem {
    let space = Space::se2([-10.0, -10.0], [10.0, 10.0]).unwrap();
    let si = Arc::new(SpaceInformation::new(space, Arc::new(Wall { gap }), 0.01));
    Problem::new(si, vec![-8.0, 0.0, 0.0], goal.to_vec(), 1e-6).unwrap()
}

fn problem() -> Problem {
    problem_with(0.0, [8.0, 0.0, 0.0])
}

/// The I-RRT config of these tests, with the `irrt` sampler.
pub(super) fn config_irrt() -> IrrtConfig {
    config(SamplerKind::Irrt)
}

fn config(sampler: SamplerKind) -> IrrtConfig {
    IrrtConfig { sampler, sigma: Some(0.5), seed: 11, ..IrrtConfig::default() }
}

/// A jittery user walking at the sealed wall (iteration clock: deterministic).
fn walker(p: &Problem) -> Box<dyn UserModel> {
    let path = vec![-8.0, 0.0, 0.0, 3.0, 2.0, 1.0, 3.5, -4.0, -1.0];
    Box::new(SimulatedUser::new(&p.si.space, path, 0.004, UserClock::Iterations, 0.05, None, 11).unwrap())
}

fn temp_file(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("irrt-resume-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// Every value of the state, bit for bit: the encoded payload.
fn bits(s: &SessionSnapshot) -> Vec<u8> {
    encode(s, 0, "", "")
}

fn run(planner: &mut IrrtPlanner, source: &mut UserSource, iterations: u64) {
    planner.solve(&Termination::new().with_max_iterations(iterations), source);
}

/// An uninterrupted run of `n + m` iterations, and one saved after `n`,
/// decoded and resumed for `m` more, each with a fresh user from `user`.
pub(super) struct Resumed {
    pub saved: SessionSnapshot,
    pub whole: (IrrtPlanner, UserSource),
    pub resumed: (IrrtPlanner, UserSource),
}

impl Resumed {
    pub fn run(cfg: IrrtConfig, user: impl Fn(&Problem) -> Box<dyn UserModel>, n: u64, m: u64) -> Self {
        let p = problem();
        let mut whole = (IrrtPlanner::new(p.clone(), cfg.clone()).unwrap(), UserSource::Simulated(user(&p)));
        run(&mut whole.0, &mut whole.1, n + m);
        let mut first = IrrtPlanner::new(p.clone(), cfg).unwrap();
        let mut first_user = UserSource::Simulated(user(&p));
        run(&mut first, &mut first_user, n);
        let saved = decode("mem", &encode(&SessionSnapshot::of(&first, &first_user), 1, "wall", "")).unwrap().snapshot;
        let planner = IrrtPlanner::restore(p.clone(), saved.planner.clone()).unwrap();
        let model = saved.user.clone().map(|u| u.restore(&p.si.space).unwrap());
        let mut resumed = (planner, UserSource::Simulated(model.unwrap()));
        run(&mut resumed.0, &mut resumed.1, m);
        Resumed { saved, whole, resumed }
    }

    /// Planner and user state, byte for byte, of the whole and the resumed run.
    pub fn bits(&self) -> (Vec<u8>, Vec<u8>) {
        (
            bits(&SessionSnapshot::of(&self.whole.0, &self.whole.1)),
            bits(&SessionSnapshot::of(&self.resumed.0, &self.resumed.1)),
        )
    }
}

#[test]
fn a_resumed_planner_continues_bit_for_bit_for_every_sampler() {
    let (n, m) = (700, 900);
    for sampler in [
        SamplerKind::Irrt,
        SamplerKind::Mag,
        SamplerKind::Path,
        SamplerKind::PathCs,
        SamplerKind::Uniform,
        SamplerKind::Contact,
    ] {
        let r = Resumed::run(config(sampler), walker, n, m);
        let (whole, resumed) = (&r.whole.0, &r.resumed.0);
        assert_eq!(resumed.iterations(), n + m);
        assert!(whole.tree().len() > 300, "{sampler:?}: a real tree ({} nodes)", whole.tree().len());
        let (a, b) = r.bits();
        assert!(a == b, "{sampler:?}: the resumed state differs from the uninterrupted one");
        let states = |t: &IrrtPlanner| t.tree().states().iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        assert_eq!(states(whole), states(resumed));
        assert_eq!(whole.tree().parents(), resumed.tree().parents());
    }
}

#[test]
fn a_leashed_user_resumes_exactly_with_its_own_clock() {
    let leashed = |p: &Problem| -> Box<dyn UserModel> {
        let path = vec![-8.0, 0.0, 0.0, 8.0, 0.0, 0.0];
        let u = SimulatedUser::new(&p.si.space, path, 0.004, UserClock::Iterations, 0.05, None, 11).unwrap();
        Box::new(u.with_leash(Some(0.5)).unwrap())
    };
    let r = Resumed::run(config(SamplerKind::Irrt), leashed, 1100, 1500);
    let Some(UserModelState::Path { leash: Some(_), own, .. }) = &r.saved.user else {
        panic!("a leashed user is saved as one")
    };
    assert!(*own < 1099.0, "the sealed wall pulled the user back before the save (own clock {own})");
    let (a, b) = r.bits();
    assert!(a == b);
}

#[test]
fn a_live_user_still_since_the_save_resumes_exactly() {
    // The user was written once (a device that stopped): the planner keeps
    // L_near up to date incrementally, so L_near itself must be restored.
    use super::user::{UserInput, UserSlot};
    let live = || {
        let slot = Arc::new(UserSlot::new());
        slot.write(UserInput { q: vec![2.0, 3.0, 0.4], fu: vec![0.3, -0.2, 0.0] });
        UserSource::Slot(slot)
    };
    let p = problem();
    let mut whole = IrrtPlanner::new(p.clone(), config(SamplerKind::Irrt)).unwrap();
    let mut wu = live();
    run(&mut whole, &mut wu, 1500);
    let mut first = IrrtPlanner::new(p.clone(), config(SamplerKind::Irrt)).unwrap();
    run(&mut first, &mut live(), 600);
    let snap = decode("mem", &encode(&SessionSnapshot::of(&first, &UserSource::None), 0, "", "")).unwrap().snapshot;
    assert!(snap.user.is_none());
    let mut resumed = IrrtPlanner::restore(p, snap.planner).unwrap();
    // A resumed session's slot is new and empty: the planner keeps the saved user.
    let mut ru = UserSource::Slot(Arc::new(UserSlot::new()));
    run(&mut resumed, &mut ru, 900);
    assert!(bits(&SessionSnapshot::of(&whole, &wu)) == bits(&SessionSnapshot::of(&resumed, &ru)));
}

#[test]
fn a_replayed_trace_resumes_exactly() {
    let times = vec![0.0, 300.0, 900.0, 1500.0];
    let states = vec![-8.0, 0.0, 0.0, -2.0, 3.0, 0.5, 3.0, -1.0, 0.0, 3.5, 4.0, 1.0];
    let trace = |p: &Problem| -> Box<dyn UserModel> {
        Box::new(TraceUser::new(&p.si.space, UserClock::Iterations, times.clone(), states.clone(), vec![]).unwrap())
    };
    let (a, b) = Resumed::run(config(SamplerKind::Path), trace, 500, 700).bits();
    assert!(a == b);
}

#[test]
fn a_session_saved_to_a_file_and_resumed_equals_the_uninterrupted_session() {
    let (n, m) = (1500, 1300);
    let finish = |s: &Session| {
        assert!(s.wait(GUARD));
        s.result().unwrap().unwrap();
        s.snapshot().unwrap()
    };
    let p = problem();
    let whole = Session::start(
        p.clone(),
        config(SamplerKind::Irrt),
        Some(walker(&p)),
        Termination::new().with_max_iterations(n + m),
    )
    .unwrap();
    let whole = finish(&whole);

    let p = problem();
    let file = temp_file("session.irrts");
    let first = Session::start(
        p.clone(),
        config(SamplerKind::Irrt),
        Some(walker(&p)),
        Termination::new().with_max_iterations(n),
    )
    .unwrap();
    finish(&first);
    let info = first.save(&file, "wall", "{}").unwrap();
    assert_eq!((info.iterations, info.nodes), (n, first.feedback().nodes));
    assert_eq!(std::fs::metadata(&file).unwrap().len(), info.bytes);
    drop(first);

    let saved = session_file::load(&file, &p).unwrap();
    assert_eq!((saved.label.as_str(), saved.meta.as_str(), saved.version), ("wall", "{}", FORMAT_VERSION));
    let resumed = Session::start_from(p, saved.snapshot, Termination::new().with_max_iterations(m)).unwrap();
    assert!(resumed.nodes_since(0).parents.len() >= info.nodes, "the resumed tree is published at once");
    let resumed = finish(&resumed);
    assert_eq!(resumed.planner.iterations, n + m);
    assert!(bits(&whole) == bits(&resumed), "resumed ≠ uninterrupted");
}

#[test]
fn saving_while_running_and_paused_does_not_stop_the_planner() {
    let p = problem();
    let s =
        Session::start(p.clone(), config(SamplerKind::Mag), None, Termination::new().with_max_iterations(50_000_000))
            .unwrap();
    s.set_user(&[-3.0, 4.0, 0.0], None).unwrap();
    // The planner reads the user at the start of its next iteration (after
    // the one under way, if any), and publishes it after that iteration.
    assert!(s.wait_for_iteration(s.iterations() + 2, GUARD));
    assert!(s.feedback().q_user.is_some());
    let file = temp_file("running.irrts");
    let mut last = 0;
    for _ in 0..3 {
        let info = s.save(&file, "wall", "").unwrap();
        assert!(info.iterations >= last);
        last = info.iterations;
        let saved = session_file::load(&file, &p).unwrap();
        assert_eq!(saved.snapshot.nodes(), info.nodes);
        assert!(saved.snapshot.planner.user.is_some(), "the live user's last state is saved");
        assert!(saved.snapshot.user.is_none(), "a live user has no model to save");
    }
    // The planner goes on after a save.
    assert!(s.wait_for_iteration(last + 101, GUARD));
    s.pause();
    let paused = s.snapshot().unwrap();
    let later = s.snapshot().unwrap();
    s.stop();
    assert!(s.wait(GUARD));
    let end = s.snapshot().unwrap();
    // Nodes are only appended: every snapshot's tree is a prefix of the final one.
    let k = paused.planner.states.len();
    assert!(paused.nodes() <= later.nodes() && later.nodes() <= end.nodes());
    assert_eq!(paused.planner.states[..], end.planner.states[..k]);
}

#[test]
fn a_failed_planner_cannot_be_saved() {
    let s = Session::start_with_fault(
        problem(),
        config(SamplerKind::Irrt),
        None,
        Termination::new().with_max_iterations(1000),
        Some(5),
        1,
    )
    .unwrap();
    assert!(s.wait(GUARD));
    let e = s.save(&temp_file("failed.irrts"), "", "").unwrap_err();
    assert!(matches!(e, IrrtError::PlannerFailure(_)), "{e}");
}

fn saved_bytes() -> (Problem, Vec<u8>) {
    let p = problem();
    let mut planner = IrrtPlanner::new(p.clone(), config(SamplerKind::Irrt)).unwrap();
    let mut user = UserSource::Simulated(walker(&p));
    run(&mut planner, &mut user, 300);
    let bytes = encode(&SessionSnapshot::of(&planner, &user), p.fingerprint(), "wall", "");
    (p, bytes)
}

fn refused(bytes: &[u8], p: &Problem) -> (SessionFileIssue, String) {
    let file = temp_file("bad.irrts");
    std::fs::write(&file, bytes).unwrap();
    match session_file::load(&file, p) {
        Err(IrrtError::SessionFile { path, issue, message }) => {
            assert_eq!(path, file.display().to_string());
            let full = IrrtError::SessionFile { path, issue, message }.to_string();
            assert!(full.starts_with(&file.display().to_string()), "the error names the file: {full}");
            (issue, full)
        }
        other => panic!("expected a session-file error, got {other:?}"),
    }
}

#[test]
fn a_file_saved_for_another_problem_is_refused() {
    let (p, bytes) = saved_bytes();
    let file = temp_file("mine.irrts");
    std::fs::write(&file, &bytes).unwrap();
    assert!(session_file::load(&file, &p).is_ok());
    for other in [problem_with(0.0, [8.0, 1.0, 0.0]), problem_with(0.5, [8.0, 0.0, 0.0])] {
        let (issue, msg) = refused(&bytes, &other);
        assert_eq!(issue, SessionFileIssue::OtherProblem);
        assert!(msg.contains("another problem 'wall'") && msg.contains("differs"), "{msg}");
    }
}

#[test]
fn a_newer_format_version_is_refused_naming_it() {
    let (p, mut bytes) = saved_bytes();
    bytes[8..12].copy_from_slice(&(FORMAT_VERSION + 1).to_le_bytes());
    let (issue, msg) = refused(&bytes, &p);
    assert_eq!(issue, SessionFileIssue::Version);
    assert!(msg.contains(&format!("version {}", FORMAT_VERSION + 1)) && msg.contains("upgrade irrt"), "{msg}");
}

#[test]
fn truncated_damaged_and_foreign_files_are_clear_errors() {
    let (p, bytes) = saved_bytes();
    for cut in [bytes.len() - 1, bytes.len() / 2, HEADER_LEN + 3, HEADER_LEN - 5, 3] {
        let (issue, msg) = refused(&bytes[..cut], &p);
        assert_eq!(issue, SessionFileIssue::Corrupt, "cut at {cut}: {msg}");
        assert!(msg.contains("truncated"), "cut at {cut}: {msg}");
    }
    let mut flipped = bytes.clone();
    let mid = HEADER_LEN + (bytes.len() - HEADER_LEN) / 2;
    flipped[mid] ^= 0x10;
    let (issue, msg) = refused(&flipped, &p);
    assert_eq!(issue, SessionFileIssue::Corrupt);
    assert!(msg.contains("checksum"), "{msg}");
    let mut longer = bytes.clone();
    longer.extend_from_slice(b"junk");
    assert_eq!(refused(&longer, &p).0, SessionFileIssue::Corrupt);
    let (issue, msg) = refused(b"x y theta\n1 2 3\n", &p);
    assert_eq!(issue, SessionFileIssue::NotASession);
    assert!(msg.contains("not an irrt session file"), "{msg}");
    assert_eq!(refused(b"", &p).0, SessionFileIssue::NotASession);
    let missing = temp_file("missing.irrts");
    let _ = std::fs::remove_file(&missing);
    match session_file::load(&missing, &p) {
        Err(IrrtError::SessionFile { issue: SessionFileIssue::Io, .. }) => {}
        other => panic!("expected an io error, got {other:?}"),
    }
}

#[test]
fn a_consistent_checksum_over_inconsistent_state_is_still_refused() {
    // A file written by a buggy or hostile tool: valid checksum, broken tree.
    let (p, _) = saved_bytes();
    let mut planner = IrrtPlanner::new(p.clone(), config(SamplerKind::Irrt)).unwrap();
    run(&mut planner, &mut UserSource::None, 200);
    let mut snap = SessionSnapshot::of(&planner, &UserSource::None);
    let last = snap.planner.parents.len() - 1;
    snap.planner.parents[last] = last as u32 + 5;
    let (issue, msg) = refused(&encode(&snap, p.fingerprint(), "", ""), &p);
    assert_eq!(issue, SessionFileIssue::Corrupt);
    assert!(msg.contains("not an earlier node"), "{msg}");
    let mut snap = SessionSnapshot::of(&planner, &UserSource::None);
    snap.planner.states.pop();
    assert!(refused(&encode(&snap, p.fingerprint(), "", ""), &p).1.contains("state values"));
}

#[test]
fn a_tree_indexed_in_one_pass_answers_as_one_grown_node_by_node() {
    use crate::planner::Tree;
    use crate::rng::Rng;
    use crate::space::StateSpace;
    for space in [Space::se2([-5.0, -5.0], [5.0, 5.0]).unwrap(), Space::se3([-5.0; 3], [5.0; 3]).unwrap()] {
        let n = space.state_len();
        let mut rng = Rng::seed_from_u64(4);
        // 32 · 45 + 13 nodes: several trees and a partly full buffer; every
        // tenth node repeats an earlier state, so ties must go by id.
        let count = 32 * 45 + 13;
        let mut states = vec![0.0; count * n];
        for i in 0..count {
            if i % 10 == 9 {
                let j = rng.below(i);
                states.copy_within(j * n..(j + 1) * n, i * n);
            } else {
                space.sample_uniform(&mut rng, &mut states[i * n..(i + 1) * n]);
            }
        }
        let parents: Vec<u32> = (0..count).map(|i| if i == 0 { u32::MAX } else { rng.below(i) as u32 }).collect();
        let mut grown = Tree::new(&space, 16);
        for (q, &parent) in states.chunks_exact(n).zip(&parents) {
            grown.add(q, parent, &space);
        }
        let mut bulk = Tree::from_parts(&space, states.clone(), parents.clone());
        let (mut a, mut b) = (Vec::new(), Vec::new());
        let mut q = vec![0.0; n];
        for k in 0..3000 {
            if k % 3 == 0 {
                let i = rng.below(count); // exactly on a (possibly duplicated) node
                q.copy_from_slice(&states[i * n..(i + 1) * n]);
            } else {
                space.sample_uniform(&mut rng, &mut q);
            }
            assert_eq!(grown.nearest(&q, &space), bulk.nearest(&q, &space));
            grown.k_nearest(&q, 10, &space, &mut a);
            bulk.k_nearest(&q, 10, &space, &mut b);
            assert_eq!(a, b);
            if k % 7 == 0 {
                // Both keep growing alike after the restore.
                grown.add(&q, 0, &space);
                bulk.add(&q, 0, &space);
            }
        }
    }
}
