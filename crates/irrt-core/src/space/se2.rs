//! SE(2) = R^2 x SO(2), state `x y theta`, mirroring OMPL's `SE2StateSpace`
//! (a compound of `RealVectorStateSpace(2)` with weight 1 and
//! `SO2StateSpace` with weight 0.5):
//! - distance `|Δxy| + w |Δθ|`, `Δθ` the shortest angle difference;
//! - maximum extent `diagonal(xy) + w π` (compound extent: Σ weight · extent,
//!   SO(2)'s extent being π);
//! - interpolation linear in xy, along the shorter arc in θ;
//! - uniform sampling: xy in the box, θ in [-π, π) (x, y, then θ, as OMPL's
//!   compound sampler draws them);
//! - `enforce_bounds` clamps xy and wraps θ into [-π, π) the way OMPL's
//!   `SO2StateSpace::enforceBounds` does (fmod, then one correction).
//!
//! `satisfies_bounds` is half-open in θ, -π ≤ θ < π, as OMPL's
//! `SO2StateSpace::satisfiesBounds` (1.5, the peer's version: it rejects the
//! last state of OMPL.app's Barriers.path, θ = π). Problems wrap start and
//! goal angles into [-π, π) when they are built, so a start written as π is
//! not refused; every other function treats π and -π as the same angle.
//!
//! Tangent vectors are `(Δx, Δy, Δθ)`; `retract` adds them and wraps θ.
//!
//! Embedding: `(x, y, w cos θ, w sin θ)` with translation group `(x, y)` and
//! rotation group `(w cos θ, w sin θ)`. Proof of the `embed` contract: the
//! translation group difference is exactly `|Δxy|`; the rotation group
//! difference is the chord `w · 2 |sin(Δθ / 2)| <= w |Δθ|` (chord ≤ arc),
//! so `distance(a, b) >= |Δ_T| + |Δ_R|` with no slack.

use std::f64::consts::{PI, TAU};

use super::{check_rotation_weight, Bounds, StateSpace};
use crate::error::Result;
use crate::rng::Rng;

/// OMPL's `SE2StateSpace` weight of its SO(2) component.
pub const DEFAULT_ROTATION_WEIGHT: f64 = 0.5;

/// Wraps an angle into [-π, π), as OMPL's `SO2StateSpace::enforceBounds`.
#[inline]
pub fn wrap_angle(x: f64) -> f64 {
    if (-PI..PI).contains(&x) {
        return x;
    }
    let mut v = x % TAU;
    if v < -PI {
        v += TAU;
    } else if v >= PI {
        v -= TAU;
    }
    // `v + TAU` can round up to exactly π.
    if v >= PI {
        v -= TAU;
    }
    v
}

/// Signed shortest rotation from `a` to `b`, in [-π, π].
#[inline]
pub fn angle_diff(a: f64, b: f64) -> f64 {
    let d = b - a;
    if d.abs() <= PI {
        d
    } else {
        wrap_angle(d)
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Se2Space {
    bounds: Bounds,
    w: f64,
    extent: f64,
}

impl Se2Space {
    /// `bounds` of x and y; `rotation_weight` finite and >= 0 (OMPL: 0.5).
    pub fn new(bounds: Bounds, rotation_weight: f64) -> Result<Self> {
        bounds.validate(Some(2))?;
        check_rotation_weight(rotation_weight)?;
        let extent = bounds.diagonal() + rotation_weight * PI;
        Ok(Se2Space { bounds, w: rotation_weight, extent })
    }

    pub fn rotation_weight(&self) -> f64 {
        self.w
    }
}

impl StateSpace for Se2Space {
    #[inline]
    fn dimension(&self) -> usize {
        3
    }
    #[inline]
    fn state_len(&self) -> usize {
        3
    }
    fn maximum_extent(&self) -> f64 {
        self.extent
    }
    #[inline]
    fn distance(&self, a: &[f64], b: &[f64]) -> f64 {
        let (dx, dy) = (a[0] - b[0], a[1] - b[1]);
        (dx * dx + dy * dy).sqrt() + self.w * angle_diff(a[2], b[2]).abs()
    }
    #[inline]
    fn interpolate(&self, a: &[f64], b: &[f64], t: f64, out: &mut [f64]) {
        out[0] = a[0] + t * (b[0] - a[0]);
        out[1] = a[1] + t * (b[1] - a[1]);
        out[2] = wrap_angle(a[2] + t * angle_diff(a[2], b[2]));
    }
    #[inline]
    fn valid_segment_count(&self, a: &[f64], b: &[f64], fraction: f64) -> usize {
        let (dx, dy) = (a[0] - b[0], a[1] - b[1]);
        let t = super::segments((dx * dx + dy * dy).sqrt(), self.bounds.diagonal(), fraction);
        t.max(super::segments(angle_diff(a[2], b[2]).abs(), PI, fraction))
    }
    fn sample_uniform(&self, rng: &mut Rng, out: &mut [f64]) {
        self.bounds.sample_uniform(rng, &mut out[..2]);
        out[2] = rng.uniform(-PI, PI);
    }
    fn sample_gaussian(&self, rng: &mut Rng, mean: &[f64], sigma: &[f64], out: &mut [f64]) {
        let v = [sigma[0] * rng.normal(), sigma[1] * rng.normal(), sigma[2] * rng.normal()];
        self.retract(mean, &v, out);
        self.enforce_bounds(out);
    }
    fn log(&self, a: &[f64], b: &[f64], v: &mut [f64]) {
        v[0] = b[0] - a[0];
        v[1] = b[1] - a[1];
        v[2] = angle_diff(a[2], b[2]);
    }
    fn retract(&self, a: &[f64], v: &[f64], out: &mut [f64]) {
        out[0] = a[0] + v[0];
        out[1] = a[1] + v[1];
        out[2] = wrap_angle(a[2] + v[2]);
    }
    #[inline]
    fn satisfies_bounds(&self, s: &[f64]) -> bool {
        s.len() == 3 && self.bounds.contains(&s[..2]) && (-PI..PI).contains(&s[2])
    }
    fn enforce_bounds(&self, s: &mut [f64]) {
        self.bounds.clamp(&mut s[..2]);
        // NaN stays NaN under wrapping; make it a valid angle like the clamped xy.
        s[2] = if s[2].is_finite() { wrap_angle(s[2]) } else { 0.0 };
    }
    fn bounds(&self) -> &Bounds {
        &self.bounds
    }
    #[inline]
    fn embedding_len(&self) -> usize {
        4
    }
    #[inline]
    fn embed(&self, s: &[f64], _sign: f64, out: &mut [f64]) {
        let (sin, cos) = s[2].sin_cos();
        out[0] = s[0];
        out[1] = s[1];
        out[2] = self.w * cos;
        out[3] = self.w * sin;
    }
    #[inline]
    fn embedding_has_sign(&self) -> bool {
        false
    }
    #[inline]
    fn embedding_split(&self) -> usize {
        2
    }
    #[inline]
    fn embedding_slack(&self) -> f64 {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::space::Space;

    fn space() -> Se2Space {
        Se2Space::new(Bounds::new(vec![-2.0, 0.0], vec![2.0, 3.0]), 0.5).unwrap()
    }

    #[test]
    fn wrap_angle_is_half_open_and_periodic() {
        assert_eq!(wrap_angle(PI), -PI);
        assert_eq!(wrap_angle(-PI), -PI);
        assert_eq!(wrap_angle(0.5), 0.5);
        assert!((wrap_angle(0.5 + 6.0 * TAU) - 0.5).abs() < 1e-12);
        assert!((wrap_angle(0.5 - 5.0 * TAU) - 0.5).abs() < 1e-12);
        assert!((wrap_angle(3.0 * PI / 2.0) + PI / 2.0).abs() < 1e-15);
        // The value just below -π wraps to just below π, never to π itself.
        let v = wrap_angle(-PI - 1e-16 * PI);
        assert!((-PI..PI).contains(&v), "{v}");
        for k in -40..40 {
            let v = wrap_angle(k as f64 * 0.7 * PI);
            assert!((-PI..PI).contains(&v), "{k}: {v}");
        }
    }

    #[test]
    fn ompl_values() {
        let s = space();
        // Diagonal of 4 x 3 is 5; plus 0.5 π.
        assert!((s.maximum_extent() - (5.0 + 0.5 * PI)).abs() < 1e-15);
        // Across the ±π seam the distance takes the short way round.
        let d = s.distance(&[0.0, 0.0, 3.0], &[0.0, 0.0, -3.0]);
        assert!((d - 0.5 * (TAU - 6.0)).abs() < 1e-14, "{d}");
        assert_eq!(s.distance(&[0.0, 0.0, 0.0], &[3.0, 4.0, 0.0]), 5.0);
        let mut o = [0.0; 3];
        s.interpolate(&[0.0, 0.0, 3.0], &[1.0, 2.0, -3.0], 0.5, &mut o);
        assert!((o[0] - 0.5).abs() < 1e-15 && (o[1] - 1.0).abs() < 1e-15);
        assert!((o[2] + PI).abs() < 1e-14, "halfway across the seam is ±π, got {}", o[2]);
        assert!((-PI..PI).contains(&o[2]));
    }

    #[test]
    fn bounds_and_enforce() {
        let s = space();
        assert!(s.satisfies_bounds(&[2.0, 3.0, PI - 1e-12]), "inclusive xy");
        assert!(!s.satisfies_bounds(&[0.0, 0.0, PI]), "θ = π is outside [-π, π), as in OMPL");
        assert!(s.satisfies_bounds(&[-2.0, 0.0, -PI]));
        assert!(!s.satisfies_bounds(&[0.0, 0.0, PI + 1e-9]));
        assert!(!s.satisfies_bounds(&[2.1, 0.0, 0.0]));
        assert!(!s.satisfies_bounds(&[0.0, 0.0, f64::NAN]));
        let mut x = [5.0, -1.0, 7.0];
        s.enforce_bounds(&mut x);
        assert_eq!(&x[..2], &[2.0, 0.0]);
        assert!((x[2] - (7.0 - TAU)).abs() < 1e-15);
        assert!(s.satisfies_bounds(&x));
    }

    #[test]
    fn constructors_validate() {
        assert!(Space::se2([0.0, 0.0], [1.0, 1.0]).is_ok());
        assert!(Space::se2_weighted([0.0, 0.0], [1.0, 1.0], -0.1).is_err());
        assert!(Space::se2_weighted([0.0, 0.0], [1.0, 1.0], f64::NAN).is_err());
        assert!(Space::se2([0.0, 1.0], [1.0, 1.0]).is_err());
        assert!(Se2Space::new(Bounds::new(vec![0.0; 3], vec![1.0; 3]), 0.5).is_err());
        match Space::se2([0.0, 0.0], [1.0, 1.0]).unwrap() {
            Space::Se2(s) => assert_eq!(s.rotation_weight(), 0.5),
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn uniform_theta_covers_the_circle() {
        let s = space();
        let mut rng = Rng::seed_from_u64(5);
        let mut bins = [0usize; 8];
        let mut o = [0.0; 3];
        let n = 40_000;
        for _ in 0..n {
            s.sample_uniform(&mut rng, &mut o);
            assert!(s.satisfies_bounds(&o));
            bins[(((o[2] + PI) / TAU) * 8.0) as usize] += 1;
        }
        for b in bins {
            assert!((b as f64 - n as f64 / 8.0).abs() < 0.05 * n as f64 / 8.0, "{bins:?}");
        }
    }
}
