//! Locks for the planner's shared state (a session's handle and its thread,
//! the threads of a two-core planner).

use std::sync::{Mutex, MutexGuard, RwLock, RwLockReadGuard, RwLockWriteGuard};

/// The guard of `m`, poisoned or not: every value behind these locks is
/// replaced or appended whole, so a panic elsewhere leaves it consistent
/// (the panic itself is reported by whoever ran the thread).
pub(crate) fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}

/// A read guard of `m`, poisoned or not (as [`lock`]).
pub(crate) fn read<T>(m: &RwLock<T>) -> RwLockReadGuard<'_, T> {
    m.read().unwrap_or_else(|e| e.into_inner())
}

/// The write guard of `m`, poisoned or not (as [`lock`]).
pub(crate) fn write<T>(m: &RwLock<T>) -> RwLockWriteGuard<'_, T> {
    m.write().unwrap_or_else(|e| e.into_inner())
}
