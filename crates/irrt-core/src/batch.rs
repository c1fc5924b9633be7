//! Validity over many states or motions at once (the Python layer's
//! vectorised queries, benchmarks, checking a whole scene's samples):
//! large batches are split over threads, each answer computed exactly as
//! one query would be, so a batch's verdicts never depend on the threads.
//!
//! Threads take chunks of `CHUNK` queries from a shared counter until none
//! is left (queries differ in cost — a free state near obstacles costs many
//! times a colliding one — so equal halves would leave a core idle);
//! `are_valid` adds its checks to the shared counter once, not per query,
//! and `check_motions` once per motion, not per state (its cache line
//! would bounce between the cores).

use std::sync::atomic::{AtomicUsize, Ordering};

use crate::error::{IrrtError, Result};
use crate::motion::MotionValidator;
use crate::space::StateSpace;
use crate::validity::SpaceInformation;

/// Below this many queries a batch stays on the calling thread: spawning
/// costs more than it saves.
pub const PARALLEL_MIN_QUERIES: usize = 2048;

/// At most this many threads (a batch asked for more gets this many).
pub const MAX_THREADS: usize = 64;

/// Queries a thread takes at a time.
const CHUNK: usize = 256;

impl SpaceInformation {
    /// `is_valid` for each state of `states` (flat, `state_len` values
    /// each); `threads` `None`: one per core. Counted as single queries are.
    pub fn are_valid(&self, states: &[f64], threads: Option<usize>) -> Vec<bool> {
        let n = self.space.state_len();
        let count = states.len() / n;
        let out = map_indices(count, threads, || (), |_, i| self.is_valid_uncounted(&states[i * n..(i + 1) * n]));
        self.count_checks(count as u64);
        out
    }

    /// `is_collision_free` for each state (bounds ignored, not counted).
    pub fn are_collision_free(&self, states: &[f64], threads: Option<usize>) -> Vec<bool> {
        let n = self.space.state_len();
        map_indices(states.len() / n, threads, || (), |_, i| self.is_collision_free(&states[i * n..(i + 1) * n]))
    }

    /// For each pair of states `from[i]`, `to[i]` (flat, as many of each):
    /// `from[i]` valid and the motion to `to[i]` valid at the validation
    /// resolution.
    pub fn check_motions(&self, from: &[f64], to: &[f64], threads: Option<usize>) -> Result<Vec<bool>> {
        let n = self.space.state_len();
        if from.len() != to.len() {
            return Err(IrrtError::input(
                "to",
                format!("expected as many states as `from`: {} values, got {}", from.len(), to.len()),
            ));
        }
        Ok(map_indices(
            from.len() / n,
            threads,
            || MotionValidator::new(self),
            |mv, i| {
                let (a, b) = (&from[i * n..(i + 1) * n], &to[i * n..(i + 1) * n]);
                let (valid, checks) =
                    if self.is_valid_uncounted(a) { mv.check_motion_uncounted(self, a, b) } else { (false, 0) };
                self.count_checks(checks + 1);
                valid
            },
        ))
    }
}

/// `f(scratch, i)` for `i` in `0..count`, on up to `threads` threads
/// (default: the cores) for large batches; `scratch` made once per thread.
pub(crate) fn map_indices<S, T: Clone + Default + Send>(
    count: usize,
    threads: Option<usize>,
    scratch: impl Fn() -> S + Sync,
    f: impl Fn(&mut S, usize) -> T + Sync,
) -> Vec<T> {
    let cores = std::thread::available_parallelism().map(|p| p.get()).unwrap_or(1);
    let threads = threads.unwrap_or(cores).clamp(1, MAX_THREADS).min(count.div_ceil(CHUNK));
    if count < PARALLEL_MIN_QUERIES || threads < 2 {
        let mut s = scratch();
        return (0..count).map(|i| f(&mut s, i)).collect();
    }
    let next = AtomicUsize::new(0);
    let work = || {
        let mut s = scratch();
        let mut done: Vec<(usize, Vec<T>)> = Vec::new();
        loop {
            let k = next.fetch_add(1, Ordering::Relaxed);
            let first = k * CHUNK;
            if first >= count {
                return done;
            }
            done.push((first, (first..(first + CHUNK).min(count)).map(|i| f(&mut s, i)).collect()));
        }
    };
    let mut out = vec![T::default(); count];
    std::thread::scope(|scope| {
        let helpers: Vec<_> = (1..threads).map(|_| scope.spawn(work)).collect();
        // The calling thread works too; a helper that panicked re-raises here.
        let mine = work();
        for part in helpers.into_iter().map(|h| h.join().unwrap_or_else(|e| std::panic::resume_unwind(e))).chain([mine])
        {
            for (first, verdicts) in part {
                out[first..first + verdicts.len()].clone_from_slice(&verdicts);
            }
        }
    });
    out
}

#[cfg(test)]
mod tests {
    use std::sync::Arc;

    use crate::rng::Rng;
    use crate::space::{Space, StateSpace};
    use crate::validity::{SpaceInformation, StateValidityChecker};

    /// Free outside the disc of radius 2 about the origin.
    struct Disc;
    impl StateValidityChecker for Disc {
        fn is_collision_free(&self, s: &[f64]) -> bool {
            s[0].hypot(s[1]) > 2.0
        }
    }

    fn si() -> SpaceInformation {
        SpaceInformation::new(Space::se2([-10.0; 2], [10.0; 2]).unwrap(), Arc::new(Disc), 0.01)
    }

    /// On several threads and on one, a batch answers as single queries do.
    #[test]
    fn a_batch_answers_as_single_queries_on_any_number_of_threads() {
        let si = si();
        let mut rng = Rng::seed_from_u64(3);
        let count = 3 * super::PARALLEL_MIN_QUERIES + 7;
        let mut states = vec![0.0; count * 3];
        states.chunks_exact_mut(3).for_each(|s| si.space.sample_uniform(&mut rng, s));
        states[0] = 11.0; // out of bounds: invalid, yet collision-free
        let valid: Vec<bool> = states.chunks_exact(3).map(|s| si.is_valid(s)).collect();
        let free: Vec<bool> = states.chunks_exact(3).map(|s| si.is_collision_free(s)).collect();
        assert!(!valid[0] && free[0]);
        assert!(valid.iter().any(|v| *v), "some states valid");
        assert!(valid.iter().any(|v| !*v), "some states invalid");
        for threads in [Some(1), Some(3), None] {
            assert_eq!(si.are_valid(&states, threads), valid);
            assert_eq!(si.are_collision_free(&states, threads), free);
        }
        let (from, to) = states.split_at(count / 2 * 3);
        let to = &to[..from.len()];
        let mut mv = crate::motion::MotionValidator::new(&si);
        si.reset_checks();
        let motions: Vec<bool> = from
            .chunks_exact(3)
            .zip(to.chunks_exact(3))
            .map(|(a, b)| si.is_valid(a) && mv.check_motion(&si, a, b))
            .collect();
        assert!(motions.iter().any(|v| *v), "some motions valid");
        assert!(motions.iter().any(|v| !*v), "some motions invalid");
        let single_checks = si.checks();
        for threads in [Some(1), Some(3), None] {
            si.reset_checks();
            assert_eq!(si.check_motions(from, to, threads).unwrap(), motions);
            // Counted once per motion, as many as the single queries made.
            assert_eq!(si.checks(), single_checks, "threads {threads:?}");
        }
        assert!(si.check_motions(from, &to[3..], None).is_err(), "unequal lengths are an input error");
    }
}
