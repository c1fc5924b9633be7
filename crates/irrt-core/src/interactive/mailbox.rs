//! How a running session is saved without stopping it: any thread posts a
//! request; the planner thread, between two iterations (or while paused),
//! copies its state into the mailbox and goes on — the planner stops only
//! for that copy (a few memcpy's of the node arrays), and the caller encodes
//! and writes the file in its own thread. A finished planner is parked
//! here, so a session can be saved after it stopped too.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Condvar, Mutex};
use std::time::Duration;

use super::planner::{IrrtPlanner, UserSource};
use super::snapshot::SessionSnapshot;
use crate::sync::lock;

#[derive(Default)]
pub(super) struct Mailbox {
    wanted: AtomicBool,
    answer: Mutex<Option<SessionSnapshot>>,
    ready: Condvar,
    /// One request at a time.
    callers: Mutex<()>,
    /// The planner and its user after the planner thread finished.
    parked: Mutex<Option<(IrrtPlanner, UserSource)>>,
}

impl Mailbox {
    /// Whether a caller waits for a snapshot.
    #[inline]
    pub fn is_wanted(&self) -> bool {
        self.wanted.load(Ordering::Relaxed)
    }

    /// Planner thread, between iterations: answers a pending request.
    #[inline]
    pub fn serve(&self, planner: &IrrtPlanner, source: &UserSource) {
        if self.wanted.load(Ordering::Relaxed) && self.wanted.swap(false, Ordering::AcqRel) {
            let snapshot = SessionSnapshot::of(planner, source);
            *lock(&self.answer) = Some(snapshot);
            self.ready.notify_all();
        }
    }

    /// Planner thread, when it is done: keeps the final state for later saves.
    pub fn park(&self, planner: IrrtPlanner, source: UserSource) {
        *lock(&self.parked) = Some((planner, source));
        self.ready.notify_all();
    }

    /// Any thread: the planner's state now. `wake` rouses a paused planner;
    /// `gone` says the planner thread ended without parking (it failed):
    /// then `None`.
    pub fn request(&self, wake: impl Fn(), gone: impl Fn() -> bool) -> Option<SessionSnapshot> {
        let _one = lock(&self.callers);
        let mut answer = lock(&self.answer);
        *answer = None;
        self.wanted.store(true, Ordering::Release);
        wake();
        loop {
            if let Some(s) = answer.take() {
                return Some(s);
            }
            // `gone` first: the planner parks before it is marked finished,
            // so a finished planner that did not park never will.
            let done = gone();
            if let Some((planner, source)) = lock(&self.parked).as_ref() {
                self.wanted.store(false, Ordering::Release);
                return Some(SessionSnapshot::of(planner, source));
            }
            if done {
                self.wanted.store(false, Ordering::Release);
                return None;
            }
            answer = self.ready.wait_timeout(answer, Duration::from_millis(10)).unwrap_or_else(|e| e.into_inner()).0;
        }
    }
}
