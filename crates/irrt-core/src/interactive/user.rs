//! The user's state as the planner sees it (§V-A): `q_user` and `Fu`.
//!
//! The interaction loop writes it from any thread at its own rate; the
//! planner reads it at every iteration. The slot is a tiny critical section
//! (a mutex held only to copy two short vectors) plus a version counter, so
//! the planner takes the lock only when something new was written.
//!
//! Latency is measured exactly: at every iteration the planner publishes the
//! iteration count at which it checks the slot (`check`), and a write stamps
//! itself with the latest such count *after* bumping the version, both
//! sequentially consistent. If a check misses a write, that check precedes
//! the write's stamp in the single order of SeqCst operations, so the stamp
//! is at least that check's count and the next check (one iteration later)
//! reports a latency of at most 1; a check that sees the write reports 0 or 1.

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Mutex;

/// One reading of the user's device, in the planner's units: `q` a state,
/// `fu` a metric tangent vector (scene distance units, see `metric`).
#[derive(Clone, Debug, PartialEq)]
pub struct UserInput {
    pub q: Vec<f64>,
    pub fu: Vec<f64>,
}

/// The latest user input, shared between the two loops.
#[derive(Debug, Default)]
pub struct UserSlot {
    /// The input and the planner's latest check count when it was written.
    latest: Mutex<Option<(UserInput, u64)>>,
    version: AtomicU64,
    /// Completed iterations at the planner's latest `check`.
    checked: AtomicU64,
}

impl UserSlot {
    pub fn new() -> Self {
        Self::default()
    }

    /// Called by the interaction loop (any thread).
    pub fn write(&self, input: UserInput) {
        // A poisoned lock only means a writer panicked mid-copy; the value
        // is replaced whole, so keep going.
        let mut g = self.latest.lock().unwrap_or_else(|e| e.into_inner());
        self.version.fetch_add(1, Ordering::SeqCst);
        // Stamped after the version bump (see the module doc); the planner
        // reads input and stamp under this lock, so it sees both.
        let stamp = self.checked.load(Ordering::SeqCst);
        *g = Some((input, stamp));
    }

    /// The planner's check at the start of an iteration, `iterations`
    /// completed: records the count for writers' stamps, returns the version.
    #[inline]
    pub fn check(&self, iterations: u64) -> u64 {
        self.checked.store(iterations, Ordering::SeqCst);
        self.version.load(Ordering::SeqCst)
    }

    /// Removes the user (the planner falls back to uniform sampling).
    pub fn clear(&self) {
        let mut g = self.latest.lock().unwrap_or_else(|e| e.into_inner());
        *g = None;
        self.version.fetch_add(1, Ordering::Release);
    }

    #[inline]
    pub fn version(&self) -> u64 {
        self.version.load(Ordering::Acquire)
    }

    /// Copies the latest input into `out` if it is newer than `seen`;
    /// returns the version read and the input's stamp.
    pub fn read_if_newer(&self, seen: u64, out: &mut Option<UserInput>) -> (u64, u64) {
        let v = self.version();
        if v == seen {
            return (seen, 0);
        }
        let g = self.latest.lock().unwrap_or_else(|e| e.into_inner());
        let stamp = g.as_ref().map_or(0, |x| x.1);
        match (g.as_ref().map(|x| &x.0), out.as_mut()) {
            (Some(src), Some(dst)) => {
                dst.q.clone_from(&src.q);
                dst.fu.clone_from(&src.fu);
            }
            (Some(src), None) => *out = Some(src.clone()),
            (None, _) => *out = None,
        }
        (v, stamp)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_only_newer_inputs() {
        let slot = UserSlot::new();
        let mut seen = 0;
        let mut view = None;
        seen = slot.read_if_newer(seen, &mut view).0;
        assert!(view.is_none());
        assert_eq!(slot.check(17), seen);
        slot.write(UserInput { q: vec![1.0, 2.0, 3.0], fu: vec![0.0; 3] });
        let (v1, stamp) = slot.read_if_newer(seen, &mut view);
        assert!(v1 > seen);
        assert_eq!(stamp, 17);
        assert_eq!(view.as_ref().map(|u| u.q.clone()), Some(vec![1.0, 2.0, 3.0]));
        // No new write: nothing copied, same version.
        if let Some(u) = view.as_mut() {
            u.q[0] = 9.0;
        }
        assert_eq!(slot.read_if_newer(v1, &mut view).0, v1);
        assert_eq!(view.as_ref().map(|u| u.q[0]), Some(9.0));
        slot.clear();
        slot.read_if_newer(v1, &mut view);
        assert!(view.is_none());
    }
}
