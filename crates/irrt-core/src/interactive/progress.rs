//! What the planner thread has done, for callers to wait on: the iterations
//! it completed and the state it is in (running, paused, finished). The
//! planner publishes after each iteration with two atomic operations and
//! takes the lock only when someone waits (DESIGN.md §1: it never waits
//! for a reader); a waiter sleeps until the condition holds or its timeout.

use std::sync::atomic::{AtomicU64, AtomicU8, AtomicUsize, Ordering};
use std::sync::{Condvar, Mutex};
use std::time::{Duration, Instant};

/// The planner thread's state, as it last published it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ThreadState {
    Running = 0,
    /// Stopped iterating, everything published; it still serves saves.
    Paused = 1,
    /// The loop ended (solved, a termination condition, stopped or failed).
    Finished = 2,
}

pub(super) struct Progress {
    iterations: AtomicU64,
    state: AtomicU8,
    waiters: AtomicUsize,
    lock: Mutex<()>,
    changed: Condvar,
}

impl Progress {
    pub fn new(iterations: u64) -> Self {
        Progress {
            iterations: AtomicU64::new(iterations),
            state: AtomicU8::new(ThreadState::Running as u8),
            waiters: AtomicUsize::new(0),
            lock: Mutex::new(()),
            changed: Condvar::new(),
        }
    }

    pub fn iterations(&self) -> u64 {
        self.iterations.load(Ordering::SeqCst)
    }

    pub fn state(&self) -> ThreadState {
        match self.state.load(Ordering::SeqCst) {
            0 => ThreadState::Running,
            1 => ThreadState::Paused,
            _ => ThreadState::Finished,
        }
    }

    /// Planner thread: `iterations` are done.
    #[inline]
    pub fn set_iterations(&self, iterations: u64) {
        self.iterations.store(iterations, Ordering::SeqCst);
        self.notify();
    }

    /// Planner thread: it is now in `state`.
    pub fn set_state(&self, state: ThreadState) {
        self.state.store(state as u8, Ordering::SeqCst);
        self.notify();
    }

    #[inline]
    fn notify(&self) {
        // SeqCst on both sides: either this load sees the waiter, or the
        // waiter's check (after its increment) sees the new value.
        if self.waiters.load(Ordering::SeqCst) > 0 {
            let _g = self.lock.lock().unwrap_or_else(|e| e.into_inner());
            self.changed.notify_all();
        }
    }

    /// Waits until `done(self)` holds, at most `timeout`; whether it holds.
    pub fn wait_until(&self, timeout: Duration, done: impl Fn(&Self) -> bool) -> bool {
        let deadline = Instant::now() + timeout;
        self.waiters.fetch_add(1, Ordering::SeqCst);
        let mut g = self.lock.lock().unwrap_or_else(|e| e.into_inner());
        let held = loop {
            if done(self) {
                break true;
            }
            let now = Instant::now();
            if now >= deadline {
                break done(self);
            }
            g = self.changed.wait_timeout(g, deadline - now).unwrap_or_else(|e| e.into_inner()).0;
        };
        drop(g);
        self.waiters.fetch_sub(1, Ordering::SeqCst);
        held
    }
}
