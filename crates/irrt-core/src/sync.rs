//! Locks for the planner's shared state (a session's handle and its thread,
//! the threads of a two-core planner).

use std::sync::{Mutex, MutexGuard};

/// The guard of `m`, poisoned or not: every value behind these locks is
/// replaced or appended whole, so a panic elsewhere leaves it consistent
/// (the panic itself is reported by whoever ran the thread).
pub(crate) fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}
