//! R^n with axis-aligned bounds, as OMPL's `RealVectorStateSpace`:
//! Euclidean distance, maximum extent = length of the bounds' diagonal,
//! linear interpolation, uniform sampling in the box, inclusive
//! `satisfiesBounds`, clamping `enforceBounds`, and a Gaussian sampler that
//! clamps into the bounds (`RealVectorStateSampler::sampleGaussian`, with a
//! per-dimension sigma here).
//!
//! Embedding for nearest neighbours: the coordinates themselves, one
//! translation group, so `|e(a) - e(b)| = distance(a, b)` exactly.

use super::{Bounds, StateSpace};
use crate::error::Result;
use crate::rng::Rng;

#[derive(Clone, Debug, PartialEq)]
pub struct RealVectorSpace {
    bounds: Bounds,
    extent: f64,
}

impl RealVectorSpace {
    /// Bounds must have `low < high`, finite, of equal (non-zero) length.
    pub fn new(bounds: Bounds) -> Result<Self> {
        bounds.validate(None)?;
        let extent = bounds.diagonal();
        Ok(RealVectorSpace { bounds, extent })
    }
}

impl StateSpace for RealVectorSpace {
    #[inline]
    fn dimension(&self) -> usize {
        self.bounds.len()
    }
    #[inline]
    fn state_len(&self) -> usize {
        self.bounds.len()
    }
    fn maximum_extent(&self) -> f64 {
        self.extent
    }
    #[inline]
    fn distance(&self, a: &[f64], b: &[f64]) -> f64 {
        a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum::<f64>().sqrt()
    }
    #[inline]
    fn interpolate(&self, a: &[f64], b: &[f64], t: f64, out: &mut [f64]) {
        for ((o, x), y) in out.iter_mut().zip(a).zip(b) {
            *o = x + t * (y - x);
        }
    }
    fn sample_uniform(&self, rng: &mut Rng, out: &mut [f64]) {
        self.bounds.sample_uniform(rng, out);
    }
    #[inline]
    fn valid_segment_count(&self, a: &[f64], b: &[f64], fraction: f64) -> usize {
        super::segments(self.distance(a, b), self.extent, fraction)
    }
    fn sample_gaussian(&self, rng: &mut Rng, mean: &[f64], sigma: &[f64], out: &mut [f64]) {
        for ((o, m), s) in out.iter_mut().zip(mean).zip(sigma) {
            *o = m + s * rng.normal();
        }
        self.enforce_bounds(out);
    }
    fn log(&self, a: &[f64], b: &[f64], v: &mut [f64]) {
        for ((o, x), y) in v.iter_mut().zip(a).zip(b) {
            *o = y - x;
        }
    }
    fn retract(&self, a: &[f64], v: &[f64], out: &mut [f64]) {
        for ((o, x), d) in out.iter_mut().zip(a).zip(v) {
            *o = x + d;
        }
    }
    #[inline]
    fn satisfies_bounds(&self, s: &[f64]) -> bool {
        s.len() == self.bounds.len() && self.bounds.contains(s)
    }
    fn enforce_bounds(&self, s: &mut [f64]) {
        self.bounds.clamp(s);
    }
    fn bounds(&self) -> &Bounds {
        &self.bounds
    }
    #[inline]
    fn embedding_len(&self) -> usize {
        self.bounds.len()
    }
    #[inline]
    fn embed(&self, s: &[f64], _sign: f64, out: &mut [f64]) {
        out.copy_from_slice(&s[..self.bounds.len()]);
    }
    #[inline]
    fn embedding_has_sign(&self) -> bool {
        false
    }
    #[inline]
    fn embedding_split(&self) -> usize {
        self.bounds.len()
    }
    #[inline]
    fn embedding_slack(&self) -> f64 {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::IrrtError;
    use crate::space::Space;

    fn field_of(e: IrrtError) -> String {
        match e {
            IrrtError::InvalidInput { field, .. } => field,
            other => panic!("unexpected error {other:?}"),
        }
    }

    #[test]
    fn rejects_bad_bounds_naming_the_field() {
        let bad = |l: Vec<f64>, h: Vec<f64>| field_of(Space::real_vector(l, h).unwrap_err());
        assert_eq!(bad(vec![0.0, 0.0], vec![1.0]), "bounds");
        assert_eq!(bad(vec![], vec![]), "bounds.low");
        assert_eq!(bad(vec![0.0, f64::NAN], vec![1.0, 1.0]), "bounds.low[1]");
        assert_eq!(bad(vec![0.0, 0.0], vec![1.0, f64::INFINITY]), "bounds.high[1]");
        assert_eq!(bad(vec![0.0, 2.0], vec![1.0, 2.0]), "bounds.high[1]");
        assert!(Space::real_vector(vec![-1.0], vec![1.0]).is_ok());
    }

    #[test]
    fn ompl_values() {
        let s = RealVectorSpace::new(Bounds::new(vec![0.0, -1.0, 0.0], vec![3.0, 3.0, 12.0])).unwrap();
        assert_eq!(s.maximum_extent(), 13.0); // sqrt(9 + 16 + 144)
        assert_eq!(s.distance(&[0.0, 0.0, 0.0], &[3.0, 4.0, 0.0]), 5.0);
        let mut o = [0.0; 3];
        s.interpolate(&[0.0, 0.0, 0.0], &[3.0, 4.0, 8.0], 0.25, &mut o);
        assert_eq!(o, [0.75, 1.0, 2.0]);
        assert!(s.satisfies_bounds(&[3.0, -1.0, 12.0]), "bounds are inclusive");
        assert!(!s.satisfies_bounds(&[3.0 + 1e-12, 0.0, 0.0]));
        assert!(!s.satisfies_bounds(&[f64::NAN, 0.0, 0.0]));
        let mut x = [4.0, -7.0, 5.0];
        s.enforce_bounds(&mut x);
        assert_eq!(x, [3.0, -1.0, 5.0]);
    }
}
