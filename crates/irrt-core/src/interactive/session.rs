//! The two loops at once (§III, Fig. 1; DESIGN.md §1): the I-RRT planner
//! runs in its own native thread (`session_thread`) and never waits for the
//! interaction loop; the user state is written from any thread into a slot
//! the planner reads at every iteration; the planner publishes nodes,
//! labels and feedback with `try_lock` only. This is the handle the
//! interaction loop holds: every method returns at once, except the waits.
//!
//! `save` writes the session to a file while it runs: the planner copies
//! its state between two iterations (`mailbox`) and goes on, and the file
//! is encoded and written in the caller's thread; `start_from` starts a
//! session from such a file's state, which then continues exactly.

use std::path::Path;
use std::sync::atomic::{AtomicBool, AtomicU64, AtomicU8, Ordering};
use std::sync::{Arc, Condvar, Mutex, OnceLock};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use super::config::{check_live_authority, IrrtConfig};
use super::mailbox::Mailbox;
use super::metric::{metric_log, problem_metric_scale};
use super::planner::{IrrtPlanner, UserSource};
use super::progress::{Progress, ThreadState};
use super::publish::{Feedback, NodeBatch, Published};
use super::session_file;
use super::session_thread::{run_planner, Faults, Shared, NO_AUTHORITY, PAUSE, RUN, STOP};
use super::snapshot::SessionSnapshot;
use super::user::{UserInput, UserSlot};
use super::UserModel;
use crate::error::{IrrtError, Result};
use crate::planner::Termination;
use crate::problem::Problem;
use crate::space::StateSpace;
use crate::sync::lock;

pub use super::session_thread::SessionResult;

/// `Fu` from positions only: the displacement over this horizon at the
/// user's current velocity (seconds).
pub const FU_HORIZON_SECONDS: f64 = 0.5;

pub struct Session {
    shared: Arc<Shared>,
    handle: Option<JoinHandle<()>>,
    problem: Problem,
    scale: Vec<f64>,
    fingerprint: OnceLock<u64>,
    /// An I-RRT-Connect session (`set_authority`).
    connect: bool,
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
        Self::start_threaded(problem, config, user, ptc, 1)
    }

    /// As `start`, on `threads` threads (I-RRT-Connect: at most
    /// `parallel::MAX_THREADS`; runs are deterministic only with 1).
    pub fn start_threaded(
        problem: Problem,
        config: IrrtConfig,
        user: Option<Box<dyn UserModel>>,
        ptc: Termination,
        threads: usize,
    ) -> Result<Self> {
        let planner = IrrtPlanner::new(problem.clone(), config)?;
        Self::launch(problem, planner, user, ptc, Faults::default(), threads)
    }

    /// As `start`; with `panic_at_iteration`, the planner thread panics
    /// after that iteration (fault injection, for the tests of panic
    /// handling: the `fault-injection` feature, off by default).
    #[cfg(any(test, feature = "fault-injection"))]
    pub fn start_with_fault(
        problem: Problem,
        config: IrrtConfig,
        user: Option<Box<dyn UserModel>>,
        ptc: Termination,
        panic_at_iteration: Option<u64>,
        threads: usize,
    ) -> Result<Self> {
        let planner = IrrtPlanner::new(problem.clone(), config)?;
        Self::launch(problem, planner, user, ptc, Faults { panic_at_iteration }, threads)
    }

    /// A session continuing from `snapshot` (see `session_file::load`,
    /// which checks that it was saved for `problem`); `ptc` limits this run
    /// (its iteration budget counts from the resumed iteration).
    pub fn start_from(problem: Problem, snapshot: SessionSnapshot, ptc: Termination) -> Result<Self> {
        Self::start_from_threaded(problem, snapshot, ptc, 1)
    }

    /// As `start_from`, on `threads` threads.
    pub fn start_from_threaded(
        problem: Problem,
        snapshot: SessionSnapshot,
        ptc: Termination,
        threads: usize,
    ) -> Result<Self> {
        let planner = IrrtPlanner::restore(problem.clone(), snapshot.planner)?;
        let user = snapshot.user.map(|u| u.restore(&problem.si.space)).transpose()?;
        Self::launch(problem, planner, user, ptc, Faults::default(), threads)
    }

    fn launch(
        problem: Problem,
        planner: IrrtPlanner,
        user: Option<Box<dyn UserModel>>,
        ptc: Termination,
        faults: Faults,
        threads: usize,
    ) -> Result<Self> {
        let stop_flag = Arc::new(AtomicBool::new(false));
        let shared = Arc::new(Shared {
            user: Arc::new(UserSlot::new()),
            control: AtomicU8::new(RUN),
            wake: (Mutex::new(()), Condvar::new()),
            published: Mutex::new(Published::default()),
            feedback: Mutex::new(Feedback::default()),
            outcome: Mutex::new(None),
            stop_flag: stop_flag.clone(),
            progress: Progress::new(planner.iterations()),
            last_position: Mutex::new(None),
            mailbox: Mailbox::default(),
            max_rate: AtomicU64::new(0),
            authority: AtomicU64::new(NO_AUTHORITY),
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
        let connect = planner.config().connect;
        let thread_shared = shared.clone();
        let handle = std::thread::Builder::new()
            .name("irrt-planner".into())
            .spawn(move || run_planner(thread_shared, planner, source, ptc, faults, threads))
            .map_err(|e| IrrtError::PlannerFailure(format!("cannot start the planner thread: {e}")))?;
        let scale = problem_metric_scale(&problem.si);
        Ok(Session { shared, handle: Some(handle), problem, scale, fingerprint: OnceLock::new(), connect })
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

    /// I-RRT-Connect's authority (the computer's share of the iterations
    /// while the user moves), from any thread: the planner takes it before
    /// its next iteration (a paused one when resumed), keeping its trees;
    /// a saved session keeps the new value.
    pub fn set_authority(&self, authority: f64) -> Result<()> {
        check_live_authority(self.connect, authority)?;
        self.shared.authority.store(authority.to_bits(), Ordering::Relaxed);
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
            self.wake();
        }
    }

    pub fn stop(&self) {
        self.shared.control.store(STOP, Ordering::Release);
        self.shared.stop_flag.store(true, Ordering::Release);
        self.wake();
    }

    /// Rouses a paused planner thread to read its next command.
    fn wake(&self) {
        // Under the lock the planner rechecks its command with: no wake-up is lost.
        let _g = lock(&self.shared.wake.0);
        self.shared.wake.1.notify_all();
    }

    pub fn is_finished(&self) -> bool {
        self.shared.progress.state() == ThreadState::Finished
    }

    /// Iterations the planner has completed (published after each one,
    /// with its nodes and feedback).
    pub fn iterations(&self) -> u64 {
        self.shared.progress.iterations()
    }

    /// The planner thread's state: running, paused (after `pause`, once it
    /// has published everything) or finished.
    pub fn state(&self) -> ThreadState {
        self.shared.progress.state()
    }

    /// Waits up to `timeout` for the planner to finish; true when it has.
    pub fn wait(&self, timeout: Duration) -> bool {
        self.shared.progress.wait_until(timeout, |p| p.state() == ThreadState::Finished)
    }

    /// Waits up to `timeout` until the planner has completed `iterations`
    /// iterations in all (or finished); true when it has completed them.
    pub fn wait_for_iteration(&self, iterations: u64, timeout: Duration) -> bool {
        let p = &self.shared.progress;
        p.wait_until(timeout, |p| p.iterations() >= iterations || p.state() == ThreadState::Finished);
        p.iterations() >= iterations
    }

    /// Waits up to `timeout` until the planner thread is paused (or
    /// finished); true when it is paused.
    pub fn wait_paused(&self, timeout: Duration) -> bool {
        self.shared.progress.wait_until(timeout, |p| p.state() != ThreadState::Running);
        self.state() == ThreadState::Paused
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
        self.shared
            .mailbox
            .request(|| self.wake(), || self.is_finished())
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
