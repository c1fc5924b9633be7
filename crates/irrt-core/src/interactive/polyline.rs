//! A path of states with its arc length: the point at a given length along
//! it. The simulated user walks one (§V-A, §VII) and the `path` sampler
//! draws uniformly along the user's predefined one (§VII), so both use this.

use crate::space::{Space, StateSpace};

#[derive(Clone, Debug, Default)]
pub struct Polyline {
    /// Flat states, `state_len` values each.
    states: Vec<f64>,
    /// Arc length at each vertex (0 at the first).
    cumulative: Vec<f64>,
}

impl Polyline {
    /// `states`: flat states of `space` (any count, none included).
    pub fn new(space: &Space, states: Vec<f64>) -> Self {
        let n = space.state_len();
        let mut cumulative = Vec::with_capacity(states.len() / n.max(1));
        if !states.is_empty() {
            cumulative.push(0.0);
        }
        for (a, b) in states.chunks_exact(n).zip(states.chunks_exact(n).skip(1)) {
            let last = cumulative.last().copied().unwrap_or(0.0);
            cumulative.push(last + space.distance(a, b));
        }
        Polyline { states, cumulative }
    }

    pub fn is_empty(&self) -> bool {
        self.states.is_empty()
    }

    pub fn states(&self) -> &[f64] {
        &self.states
    }

    /// Number of segments (vertices − 1; 0 for one vertex or none).
    pub fn segments(&self) -> usize {
        self.cumulative.len().saturating_sub(1)
    }

    pub fn total_length(&self) -> f64 {
        self.cumulative.last().copied().unwrap_or(0.0)
    }

    /// The two ends of segment `seg` (< `segments()`).
    pub fn segment(&self, n: usize, seg: usize) -> (&[f64], &[f64]) {
        (&self.states[seg * n..(seg + 1) * n], &self.states[(seg + 1) * n..(seg + 2) * n])
    }

    /// The state at arc length `s` (clamped to the ends) into `out`, and its
    /// segment's index. A path of one vertex gives that vertex, segment 0.
    /// The path must not be empty.
    pub fn point_at(&self, space: &Space, s: f64, out: &mut [f64]) -> usize {
        let n = space.state_len();
        let last = self.segments();
        if last == 0 {
            out.copy_from_slice(&self.states[..n]);
            return 0;
        }
        let s = s.clamp(0.0, self.total_length());
        // First vertex whose arc length exceeds s; the segment ends there.
        let seg = self.cumulative.partition_point(|&c| c <= s).clamp(1, last) - 1;
        let (c0, c1) = (self.cumulative[seg], self.cumulative[seg + 1]);
        let t = if c1 > c0 { (s - c0) / (c1 - c0) } else { 1.0 };
        let (a, b) = self.segment(n, seg);
        space.interpolate(a, b, t.clamp(0.0, 1.0), out);
        seg
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn points_along_the_path_are_at_their_arc_length() {
        let space = Space::real_vector(vec![-10.0; 2], vec![10.0; 2]).unwrap();
        let line = Polyline::new(&space, vec![0.0, 0.0, 3.0, 0.0, 3.0, 4.0]);
        assert_eq!(line.segments(), 2);
        assert!((line.total_length() - 7.0).abs() < 1e-12);
        let mut q = [0.0; 2];
        assert_eq!(line.point_at(&space, 1.5, &mut q), 0);
        assert!((q[0] - 1.5).abs() < 1e-12 && q[1].abs() < 1e-12);
        assert_eq!(line.point_at(&space, 5.0, &mut q), 1);
        assert!((q[0] - 3.0).abs() < 1e-12 && (q[1] - 2.0).abs() < 1e-12);
        // Beyond the ends: clamped.
        line.point_at(&space, 99.0, &mut q);
        assert_eq!(q, [3.0, 4.0]);
        line.point_at(&space, -1.0, &mut q);
        assert_eq!(q, [0.0, 0.0]);
        let one = Polyline::new(&space, vec![1.0, 2.0]);
        assert_eq!((one.point_at(&space, 3.0, &mut q), q), (0, [1.0, 2.0]));
        assert!(Polyline::new(&space, Vec::new()).is_empty());
    }
}
