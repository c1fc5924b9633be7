//! The two loops at once (§III, Fig. 1; DESIGN.md §1): the I-RRT planner
//! runs in its own native thread and never waits for the interaction loop;
//! the user state is written from any thread into a slot the planner reads
//! at every iteration; the planner publishes nodes, labels and feedback
//! with `try_lock` only. A panic in the planner thread is caught and
//! reported as an error, never an abort.
//!
//! `save` writes the session to a file while it runs: the planner copies
//! its state between two iterations (`mailbox`) and goes on, and the file
//! is encoded and written in the caller's thread; `start_from` starts a
//! session from such a file's state, which then continues exactly.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::Path;
use std::sync::atomic::{AtomicBool, AtomicU64, AtomicU8, Ordering};
use std::sync::{Arc, Condvar, Mutex, MutexGuard, OnceLock};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use super::config::IrrtConfig;
use super::mailbox::Mailbox;
use super::metric::{metric_log, problem_metric_scale};
use super::planner::{IrrtPlanner, UserSource};
use super::publish::{Feedback, NodeBatch, Published};
use super::session_file;
use super::snapshot::SessionSnapshot;
use super::user::{UserInput, UserSlot};
use super::UserModel;
use crate::error::{IrrtError, Result};
use crate::planner::{PlannerResult, Termination};
use crate::problem::Problem;
use crate::space::StateSpace;

const RUN: u8 = 0;
const PAUSE: u8 = 1;
const STOP: u8 = 2;

/// `Fu` from positions only: the displacement over this horizon at the
/// user's current velocity (seconds).
pub const FU_HORIZON_SECONDS: f64 = 0.5;

/// What a finished session returns.
#[derive(Clone, Debug)]
pub struct SessionResult {
    pub result: PlannerResult,
    /// Extension counts: Collision, Obstacle, Reached.
    pub counts: [u64; 3],
}

struct Shared {
    user: Arc<UserSlot>,
    control: AtomicU8,
    wake: (Mutex<()>, Condvar),
    published: Mutex<Published>,
    feedback: Mutex<Feedback>,
    outcome: Mutex<Option<std::result::Result<SessionResult, String>>>,
    finished: AtomicBool,
    stop_flag: Arc<AtomicBool>,
    /// Completed planner iterations, stored after each one.
    iterations: AtomicU64,
    /// Last position given without a force, to derive `Fu` from velocity.
    last_position: Mutex<Option<(Vec<f64>, Instant)>>,
    mailbox: Mailbox,
    /// Iterations per second at most (`f64` bits; 0: as fast as it goes).
    max_rate: AtomicU64,
}

fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    // Every value behind these locks is replaced or appended whole, so a
    // poisoned lock (a panic elsewhere) leaves it consistent: keep going.
    m.lock().unwrap_or_else(|e| e.into_inner())
}

pub struct Session {
    shared: Arc<Shared>,
    handle: Option<JoinHandle<()>>,
    problem: Problem,
    scale: Vec<f64>,
    fingerprint: OnceLock<u64>,
}

/// What `Session::save` wrote.
#[derive(Clone, Copy, Debug)]
pub struct SaveInfo {
    pub bytes: u64,
    pub nodes: usize,
    pub iterations: u64,
}

impl Session {
    /// Builds the planner (errors surface here) and starts its thread.
    pub fn start(
        problem: Problem,
        config: IrrtConfig,
        user: Option<Box<dyn UserModel>>,
        ptc: Termination,
    ) -> Result<Self> {
        Self::start_with_fault(problem, config, user, ptc, None)
    }

    /// As `start`; with `panic_at_iteration`, the planner thread panics at
    /// that iteration (fault injection, for the tests of panic handling).
    pub fn start_with_fault(
        problem: Problem,
        config: IrrtConfig,
        user: Option<Box<dyn UserModel>>,
        ptc: Termination,
        panic_at_iteration: Option<u64>,
    ) -> Result<Self> {
        let planner = IrrtPlanner::new(problem.clone(), config)?;
        Self::launch(problem, planner, user, ptc, panic_at_iteration)
    }

    /// A session continuing from `snapshot` (see `session_file::load`,
    /// which checks that it was saved for `problem`); `ptc` limits this run
    /// (its iteration budget counts from the resumed iteration).
    pub fn start_from(problem: Problem, snapshot: SessionSnapshot, ptc: Termination) -> Result<Self> {
        let planner = IrrtPlanner::restore(problem.clone(), snapshot.planner)?;
        let user = snapshot.user.map(|u| u.restore(&problem.si.space)).transpose()?;
        Self::launch(problem, planner, user, ptc, None)
    }

    fn launch(
        problem: Problem,
        planner: IrrtPlanner,
        user: Option<Box<dyn UserModel>>,
        ptc: Termination,
        panic_at_iteration: Option<u64>,
    ) -> Result<Self> {
        let stop_flag = Arc::new(AtomicBool::new(false));
        let shared = Arc::new(Shared {
            user: Arc::new(UserSlot::new()),
            control: AtomicU8::new(RUN),
            wake: (Mutex::new(()), Condvar::new()),
            published: Mutex::new(Published::default()),
            feedback: Mutex::new(Feedback::default()),
            outcome: Mutex::new(None),
            finished: AtomicBool::new(false),
            stop_flag: stop_flag.clone(),
            iterations: AtomicU64::new(planner.iterations()),
            last_position: Mutex::new(None),
            mailbox: Mailbox::default(),
            max_rate: AtomicU64::new(0),
        });
        // Readers see the whole (possibly resumed) tree at once.
        lock(&shared.published).sync(&planner, &mut Vec::new());
        lock(&shared.feedback).fill(&planner, 0.0);
        let ptc = ptc.with_stop_flag(stop_flag);
        let source = match user {
            Some(sim) => UserSource::Simulated(sim),
            None => UserSource::Slot(shared.user.clone()),
        };
        let mut planner = planner;
        planner.attach_user(&source)?;
        let thread_shared = shared.clone();
        let handle = std::thread::Builder::new()
            .name("irrt-planner".into())
            .spawn(move || run_planner(thread_shared, planner, source, ptc, panic_at_iteration))
            .map_err(|e| IrrtError::PlannerFailure(format!("cannot start the planner thread: {e}")))?;
        let scale = problem_metric_scale(&problem.si);
        Ok(Session { shared, handle: Some(handle), problem, scale, fingerprint: OnceLock::new() })
    }

    /// The user's state from the interaction loop (any thread). Without
    /// `fu`, `Fu` is the velocity since the previous position times
    /// `FU_HORIZON_SECONDS`.
    pub fn set_user(&self, q: &[f64], fu: Option<&[f64]>) -> Result<()> {
        let space = &self.problem.si.space;
        if q.len() != space.state_len() || q.iter().any(|v| !v.is_finite()) {
            return Err(IrrtError::input("q", format!("expected {} finite values", space.state_len())));
        }
        let mut q = q.to_vec();
        space.enforce_bounds(&mut q); // renormalise / wrap only; users may leave free space
        let d = space.dimension();
        let fu = match fu {
            Some(f) if f.len() == d && f.iter().all(|v| v.is_finite()) => f.to_vec(),
            Some(_) => return Err(IrrtError::input("fu", format!("expected {d} finite values"))),
            None => {
                let now = Instant::now();
                let mut last = lock(&self.shared.last_position);
                let mut v = vec![0.0; d];
                if let Some((prev, t)) = last.as_ref() {
                    let dt = now.duration_since(*t).as_secs_f64();
                    if dt > 0.0 {
                        metric_log(space, &self.scale, prev, &q, &mut v);
                        v.iter_mut().for_each(|x| *x *= FU_HORIZON_SECONDS / dt);
                    }
                }
                *last = Some((q.clone(), now));
                v
            }
        };
        self.shared.user.write(UserInput { q, fu });
        Ok(())
    }

    /// Caps the planner at `rate` iterations per second (`None`: no cap),
    /// from any thread, at once. For demonstrations and teaching: a planner
    /// that solves the labyrinth alone in half a second leaves a person
    /// walking at their own pace nothing to lead; capped, the tree grows at
    /// the pace of the hand (DESIGN.md §1 still holds: the cap sleeps the
    /// planner thread, never the interaction loop).
    pub fn set_max_rate(&self, rate: Option<f64>) -> Result<()> {
        let bits = match rate {
            None => 0,
            Some(r) if r.is_finite() && r > 0.0 => r.to_bits(),
            Some(_) => return Err(IrrtError::input("max_rate", "must be a positive number of iterations per second")),
        };
        self.shared.max_rate.store(bits, Ordering::Relaxed);
        Ok(())
    }

    pub fn clear_user(&self) {
        self.shared.user.clear();
        *lock(&self.shared.last_position) = None;
    }

    pub fn feedback(&self) -> Feedback {
        let mut f = lock(&self.shared.feedback).clone();
        f.paused = self.shared.control.load(Ordering::Relaxed) == PAUSE;
        f.finished = self.is_finished();
        f
    }

    pub fn nodes_since(&self, start: usize) -> NodeBatch {
        lock(&self.shared.published).since(start)
    }

    /// Current labels of every published node (collision, distance).
    pub fn labels(&self) -> (Vec<f32>, Vec<f32>) {
        let p = lock(&self.shared.published);
        (p.collision_labels.clone(), p.distance_labels.clone())
    }

    pub fn pause(&self) {
        let _ = self.shared.control.compare_exchange(RUN, PAUSE, Ordering::AcqRel, Ordering::Relaxed);
    }

    pub fn resume(&self) {
        if self.shared.control.compare_exchange(PAUSE, RUN, Ordering::AcqRel, Ordering::Relaxed).is_ok() {
            self.shared.wake.1.notify_all();
        }
    }

    pub fn stop(&self) {
        self.shared.control.store(STOP, Ordering::Release);
        self.shared.stop_flag.store(true, Ordering::Release);
        self.shared.wake.1.notify_all();
    }

    pub fn is_finished(&self) -> bool {
        self.shared.finished.load(Ordering::Acquire)
    }

    /// Waits up to `timeout` for the planner to finish; true when it has.
    pub fn wait(&self, timeout: Duration) -> bool {
        let deadline = Instant::now() + timeout;
        while !self.is_finished() {
            let now = Instant::now();
            if now >= deadline {
                return false;
            }
            std::thread::sleep((deadline - now).min(Duration::from_millis(2)));
        }
        true
    }

    /// `None` while running; the result, or the planner thread's failure.
    pub fn result(&self) -> Option<Result<SessionResult>> {
        lock(&self.shared.outcome).clone().map(|r| r.map_err(IrrtError::PlannerFailure))
    }

    pub fn problem(&self) -> &Problem {
        &self.problem
    }

    /// `Problem::fingerprint`, computed once.
    pub fn fingerprint(&self) -> u64 {
        *self.fingerprint.get_or_init(|| self.problem.fingerprint())
    }

    /// The whole state now, running, paused or finished: the planner copies
    /// it between two iterations and goes on.
    pub fn snapshot(&self) -> Result<SessionSnapshot> {
        let wake = || self.shared.wake.1.notify_all();
        self.shared
            .mailbox
            .request(wake, || self.is_finished())
            .ok_or_else(|| IrrtError::PlannerFailure("cannot save the session: the planner thread failed".into()))
    }

    /// Saves the session to `path` (docs/session-format.md) without
    /// stopping it; `label` names the problem in messages, `meta` is free text.
    pub fn save(&self, path: &Path, label: &str, meta: &str) -> Result<SaveInfo> {
        let snapshot = self.snapshot()?;
        let bytes = session_file::write(path, &snapshot, self.fingerprint(), label, meta)?;
        Ok(SaveInfo { bytes, nodes: snapshot.nodes(), iterations: snapshot.planner.iterations })
    }
}

impl Drop for Session {
    fn drop(&mut self) {
        self.stop();
        if let Some(h) = self.handle.take() {
            let _ = h.join();
        }
    }
}

fn run_planner(
    shared: Arc<Shared>,
    mut planner: IrrtPlanner,
    mut source: UserSource,
    ptc: Termination,
    panic_at_iteration: Option<u64>,
) {
    let t0 = Instant::now();
    let inner = shared.clone();
    let outcome = catch_unwind(AssertUnwindSafe(move || {
        let shared = inner;
        let mut dirty = Vec::new();
        let mut pace = Pace::default();
        let result = planner.solve_with(&ptc, &mut source, |p, src, _| {
            if panic_at_iteration == Some(p.iterations()) {
                panic!("injected fault at iteration {}", p.iterations());
            }
            shared.iterations.store(p.iterations(), Ordering::Release);
            p.take_dirty(&mut dirty);
            publish(&shared, p, &mut dirty, t0, false);
            shared.mailbox.serve(p, src);
            pace.wait(f64::from_bits(shared.max_rate.load(Ordering::Relaxed)));
            loop {
                match shared.control.load(Ordering::Acquire) {
                    RUN => return true,
                    STOP => return false,
                    _ => {
                        publish(&shared, p, &mut dirty, t0, true);
                        shared.mailbox.serve(p, src);
                        let g = lock(&shared.wake.0);
                        let _ = shared.wake.1.wait_timeout(g, Duration::from_millis(50));
                    }
                }
            }
        });
        planner.take_dirty(&mut dirty);
        publish(&shared, &planner, &mut dirty, t0, true);
        let counts = planner.counts();
        shared.mailbox.park(planner, source);
        SessionResult { result, counts }
    }));
    let outcome = outcome.map_err(|panic| {
        let msg = panic
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| panic.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "unknown panic".into());
        format!("the planner thread panicked: {msg}")
    });
    *lock(&shared.outcome) = Some(outcome);
    shared.finished.store(true, Ordering::Release);
}

/// The iteration-rate cap: each iteration is due `1 / rate` after the
/// previous one; the thread sleeps once it is 2 ms ahead, and a cap set or
/// changed (or a pause) restarts the schedule instead of catching up.
#[derive(Default)]
struct Pace {
    due: Option<Instant>,
    rate: f64,
}

impl Pace {
    fn wait(&mut self, rate: f64) {
        if rate.is_nan() || rate <= 0.0 {
            self.due = None;
            return;
        }
        let now = Instant::now();
        let due = match self.due {
            Some(d) if rate == self.rate && d + Duration::from_millis(100) > now => d,
            _ => now,
        };
        self.rate = rate;
        let next = due + Duration::from_secs_f64(1.0 / rate);
        if next > now + Duration::from_millis(2) {
            std::thread::sleep(next - now);
        }
        self.due = Some(next);
    }
}

/// Publishes nodes and feedback; with `block` false it skips what is locked.
fn publish(shared: &Shared, planner: &IrrtPlanner, dirty: &mut Vec<u32>, t0: Instant, block: bool) {
    let elapsed = t0.elapsed().as_secs_f64();
    let published = if block { Some(lock(&shared.published)) } else { shared.published.try_lock().ok() };
    if let Some(mut p) = published {
        p.sync(planner, dirty);
    }
    let feedback = if block { Some(lock(&shared.feedback)) } else { shared.feedback.try_lock().ok() };
    if let Some(mut f) = feedback {
        f.fill(planner, elapsed);
    }
}
