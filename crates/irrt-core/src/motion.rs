//! Motion validation (OMPL's `DiscreteMotionValidator`).
//!
//! A motion a→b is valid when b is valid and every state at the validation
//! resolution between them is valid. `a` is assumed valid (it is a tree
//! node). Interior states are visited in bisection order — the midpoint
//! first, then quarter points, ... — so that a collision in the middle of a
//! long motion is found after few checks (OMPL visits them in the same
//! order with a queue; here the order is computed without allocation).

use crate::space::StateSpace;
use crate::validity::SpaceInformation;

/// Reusable scratch for motion checks (one state).
pub struct MotionValidator {
    scratch: Vec<f64>,
}

impl MotionValidator {
    pub fn new(si: &SpaceInformation) -> Self {
        MotionValidator { scratch: vec![0.0; si.space.state_len()] }
    }

    /// Is the straight motion a→b valid at the space's resolution?
    pub fn check_motion(&mut self, si: &SpaceInformation, a: &[f64], b: &[f64]) -> bool {
        let (valid, checks) = self.check_motion_uncounted(si, a, b);
        si.count_checks(checks);
        valid
    }

    /// [`Self::check_motion`] and the validity queries it made, not yet
    /// added to `si`'s count: one count per motion instead of one per state
    /// (batches on several cores share the counter).
    pub(crate) fn check_motion_uncounted(&mut self, si: &SpaceInformation, a: &[f64], b: &[f64]) -> (bool, u64) {
        if !si.is_valid_uncounted(b) {
            return (false, 1);
        }
        let n = si.segment_count(a, b);
        let nf = n as f64;
        let scratch = &mut self.scratch;
        let mut checks = 1;
        let valid = bisection_order(n, |i| {
            si.space.interpolate(a, b, i as f64 / nf, scratch);
            checks += 1;
            si.is_valid_uncounted(scratch)
        });
        (valid, checks)
    }

    /// Walks a→b in order from `a` and returns the fraction of the motion
    /// that is valid (1.0 when all of it is): used by extensions that stop
    /// at the last free state (I-RRT's Obstacle class, DESIGN.md §2 step 6).
    pub fn last_valid_fraction(&mut self, si: &SpaceInformation, a: &[f64], b: &[f64]) -> f64 {
        let n = si.segment_count(a, b);
        let nf = n as f64;
        for i in 1..=n {
            let t = i as f64 / nf;
            si.space.interpolate(a, b, t, &mut self.scratch);
            if !si.is_valid(&self.scratch) {
                return (i - 1) as f64 / nf;
            }
        }
        1.0
    }
}

/// Calls `visit(i)` for `0 < i < n` in bisection order (n/2 first, then the
/// quarter points, ...), each index exactly once; stops at the first `false`.
pub fn bisection_order(n: usize, mut visit: impl FnMut(usize) -> bool) -> bool {
    let mut step = n.next_power_of_two();
    while step > 1 {
        let half = step / 2;
        let mut i = half;
        while i < n {
            if !visit(i) {
                return false;
            }
            i += step;
        }
        step = half;
    }
    true
}

#[cfg(test)]
mod tests {
    use super::bisection_order;

    #[test]
    fn bisection_order_covers_each_index_once() {
        for n in 0..200usize {
            let mut seen = vec![0u32; n + 1];
            assert!(bisection_order(n, |i| {
                seen[i] += 1;
                true
            }));
            for (i, c) in seen.iter().enumerate() {
                assert_eq!(*c, u32::from(i > 0 && i < n), "n={n} i={i}");
            }
        }
    }

    #[test]
    fn bisection_visits_the_midpoint_first_and_stops_at_false() {
        let mut order = Vec::new();
        let ok = bisection_order(8, |i| {
            order.push(i);
            i != 6
        });
        assert!(!ok);
        assert_eq!(order, vec![4, 2, 6]);
    }
}
