//! The planner thread of a `Session`. Between two iterations it takes the
//! next command — iterate, save, pause or stop — as OMPL's planners check
//! their termination condition between two iterations:
//!
//! ```text
//! loop:
//!     Stop    → end the run (Stopped)
//!     Save    → copy the whole state into the mailbox (`mailbox`), go on
//!     Pause   → publish everything, sleep until woken
//!     Iterate → read the user, one I-RRT iteration (or end: solved, a limit),
//!               publish what changed with try_lock, keep to the rate cap
//! ```
//!
//! Then it publishes the final tree, parks the planner for later saves and
//! reports the result. A panic is caught and reported as the session's
//! failure, never an abort.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicBool, AtomicU64, AtomicU8, Ordering};
use std::sync::{Arc, Condvar, Mutex, RwLock};
use std::time::{Duration, Instant};

use super::mailbox::Mailbox;
use super::pace::Pace;
use super::planner::parallel::{computer_thread, Worker};
use super::planner::{IrrtPlanner, UserSource};
use super::progress::{Progress, ThreadState};
use super::publish::{Feedback, Published};
use super::user::UserSlot;
use crate::planner::{PlannerResult, Status, Termination};
use crate::sync::{lock, write};

/// What the interaction loop asks of the planner thread (`Shared::control`).
pub(super) const RUN: u8 = 0;
pub(super) const PAUSE: u8 = 1;
pub(super) const STOP: u8 = 2;

/// A paused planner looks for new commands at least this often.
const PAUSED_POLL: Duration = Duration::from_millis(50);

/// What a finished session returns.
#[derive(Clone, Debug)]
pub struct SessionResult {
    pub result: PlannerResult,
    /// Extension counts: Collision, Obstacle, Reached.
    pub counts: [u64; 3],
}

/// What the session's handle and its planner thread share.
pub(super) struct Shared {
    pub user: Arc<UserSlot>,
    /// RUN, PAUSE or STOP.
    pub control: AtomicU8,
    /// Wakes a paused planner (resume, stop, a save request).
    pub wake: (Mutex<()>, Condvar),
    pub published: Mutex<Published>,
    pub feedback: Mutex<Feedback>,
    pub outcome: Mutex<Option<std::result::Result<SessionResult, String>>>,
    pub stop_flag: Arc<AtomicBool>,
    /// Iterations done and the thread's state, to wait on.
    pub progress: Progress,
    /// Last position given without a force, to derive `Fu` from velocity.
    pub last_position: Mutex<Option<(Vec<f64>, Instant)>>,
    pub mailbox: Mailbox,
    /// Iterations per second at most (`f64` bits; 0: as fast as it goes).
    pub max_rate: AtomicU64,
    /// A new authority for the planner (`f64` bits, checked by
    /// `Session::set_authority`; `NO_AUTHORITY`: none pending).
    pub authority: AtomicU64,
}

/// `Shared::authority` when no change is pending (a NaN: never a valid authority).
pub(super) const NO_AUTHORITY: u64 = u64::MAX;

/// The commands the planner thread's loop handles, between two iterations.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Command {
    /// Run one I-RRT iteration, then publish what changed without waiting.
    Iterate,
    /// Copy the whole state for a caller's `save`, then go on.
    Save,
    /// Publish everything and sleep until resumed, stopped or asked to save.
    Pause,
    /// End the run, `Stopped`.
    Stop,
}

/// The next command: a stop first, then a pending save, then pause or run.
#[inline]
fn next_command(shared: &Shared) -> Command {
    match shared.control.load(Ordering::Acquire) {
        STOP => Command::Stop,
        _ if shared.mailbox.is_wanted() => Command::Save,
        PAUSE => Command::Pause,
        _ => Command::Iterate,
    }
}

/// Faults injected into the planner thread, for the tests of failure
/// handling: only in this crate's tests and with the `fault-injection`
/// feature, so a library user cannot set one.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Faults {
    #[cfg(any(test, feature = "fault-injection"))]
    pub panic_at_iteration: Option<u64>,
}

impl Faults {
    #[inline]
    fn after_iteration(&self, iterations: u64) {
        #[cfg(any(test, feature = "fault-injection"))]
        if self.panic_at_iteration == Some(iterations) {
            panic!("injected fault at iteration {iterations}");
        }
        #[cfg(not(any(test, feature = "fault-injection")))]
        let _ = iterations;
    }
}

/// The planner thread's body; with `threads = 2`, it starts I-RRT-Connect's
/// computer thread beside it (`planner::parallel`) for the run.
pub(super) fn run_planner(
    shared: Arc<Shared>,
    planner: IrrtPlanner,
    source: UserSource,
    ptc: Termination,
    faults: Faults,
    threads: usize,
) {
    let inner = shared.clone();
    let outcome = catch_unwind(AssertUnwindSafe(move || session_loop(&inner, planner, source, &ptc, faults, threads)));
    let outcome = outcome.map_err(|panic| {
        let msg = panic
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| panic.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "unknown panic".into());
        format!("the planner thread panicked: {msg}")
    });
    *lock(&shared.outcome) = Some(outcome);
    shared.progress.set_state(ThreadState::Finished);
}

fn session_loop(
    shared: &Shared,
    planner: IrrtPlanner,
    mut source: UserSource,
    ptc: &Termination,
    faults: Faults,
    threads: usize,
) -> SessionResult {
    let t0 = Instant::now();
    let mut dirty = Vec::new();
    let mut pace = Pace::default();
    let mut paused = false;
    let mut run = planner.begin(ptc);
    let si = planner.problem().si.clone();
    let si_checks0 = si.checks();
    let two = threads > 1 && planner.config().connect;
    let (mut mine, theirs) = (Worker::new(&planner, 1), Worker::new(&planner, 2));
    let iterations0 = planner.iterations();
    let m = RwLock::new(planner);
    let (stop, computer_paused) = (AtomicBool::new(false), AtomicBool::new(false));
    let status = std::thread::scope(|scope| {
        if two {
            scope.spawn(|| computer_thread(&m, theirs, ptc, iterations0, &stop, &computer_paused));
        }
        let status = loop {
            match next_command(shared) {
                Command::Stop => break Status::Stopped,
                Command::Save => shared.mailbox.serve(&write(&m), &source),
                Command::Pause => {
                    computer_paused.store(true, Ordering::Release);
                    // Every time, so that the feedback's clock goes on while paused.
                    publish(shared, &mut write(&m), &mut dirty, t0, Wait::Yes);
                    if !paused {
                        paused = true;
                        shared.progress.set_state(ThreadState::Paused);
                    }
                    let g = lock(&shared.wake.0);
                    // Wakers notify under this lock: a command posted before it was taken is seen here.
                    if next_command(shared) == Command::Pause {
                        let _ = shared.wake.1.wait_timeout(g, PAUSED_POLL);
                    }
                }
                Command::Iterate => {
                    if paused {
                        paused = false;
                        computer_paused.store(false, Ordering::Release);
                        shared.progress.set_state(ThreadState::Running);
                    }
                    // A load, not a swap, each iteration: no write to a line the other threads read.
                    if shared.authority.load(Ordering::Relaxed) != NO_AUTHORITY {
                        let bits = shared.authority.swap(NO_AUTHORITY, Ordering::Relaxed);
                        // Checked by `Session::set_authority`: a refusal cannot happen here (it would keep the share).
                        let _ = write(&m).set_authority(f64::from_bits(bits));
                    }
                    let ended = if two {
                        run.iterate_shared(&m, &mut source, &mut mine)
                    } else {
                        run.iterate(&mut write(&m), &mut source)
                    };
                    if let Some(status) = ended {
                        break status;
                    }
                    let mut p = write(&m);
                    faults.after_iteration(p.iterations());
                    publish(shared, &mut p, &mut dirty, t0, Wait::No);
                    shared.progress.set_iterations(p.iterations());
                    drop(p);
                    pace.wait(f64::from_bits(shared.max_rate.load(Ordering::Relaxed)));
                }
            }
        };
        stop.store(true, Ordering::Release);
        status
    });
    let mut planner = m.into_inner().unwrap_or_else(|e| e.into_inner());
    if two {
        planner.add_checks(si.checks() - si_checks0);
    }
    let status = if planner.solved() { Status::ExactSolution } else { status };
    let result = run.finish(&planner, status);
    publish(shared, &mut planner, &mut dirty, t0, Wait::Yes);
    let counts = planner.counts();
    shared.mailbox.park(planner, source);
    SessionResult { result, counts }
}

/// Whether publishing may wait for a reader's lock.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Wait {
    /// Between iterations: skip what a reader holds, retry next iteration.
    No,
    /// Pausing or finishing: readers must then see everything.
    Yes,
}

/// Publishes the new nodes, changed labels and feedback.
fn publish(shared: &Shared, planner: &mut IrrtPlanner, dirty: &mut Vec<u32>, t0: Instant, wait: Wait) {
    planner.take_dirty(dirty);
    let elapsed = t0.elapsed().as_secs_f64();
    let published = if wait == Wait::Yes { Some(lock(&shared.published)) } else { shared.published.try_lock().ok() };
    if let Some(mut p) = published {
        p.sync(planner, dirty);
    }
    let feedback = if wait == Wait::Yes { Some(lock(&shared.feedback)) } else { shared.feedback.try_lock().ok() };
    if let Some(mut f) = feedback {
        f.fill(planner, elapsed);
    }
}
