//! SE(3) = R^3 x SO(3), state `x y z qx qy qz qw`, mirroring OMPL's
//! `SE3StateSpace` (a compound of `RealVectorStateSpace(3)` and
//! `SO3StateSpace`, both weight 1 by default):
//! - distance `|Δxyz| + w · arc(q1, q2)` with OMPL's `arcLength`:
//!   `acos(|q1 · q2|)`, which is 0 when `|q1 · q2| > 1 - 1e-9`. This is half
//!   the angle of the relative rotation, so at most π/2;
//! - maximum extent `diagonal(xyz) + w π/2`;
//! - interpolation linear in translation, slerp on the shorter arc (flip
//!   when `q1 · q2 < 0`), bit for bit OMPL's formula above the cutoff;
//! - uniform sampling: translation in the box, then Shoemake's quaternion;
//! - `satisfies_bounds`: translation inclusive and `|‖q‖ - 1| < 1e-9`
//!   (OMPL's `MAX_QUATERNION_NORM_ERROR`, with its `norm()` that reads 1
//!   when `|‖q‖² - 1| <= f64::EPSILON`); `enforce_bounds` clamps translation
//!   and renormalises q, a (near-)zero q becoming the identity.
//!
//! Deviations, both confined to rotations below ~4.5e-5 rad or broken input:
//! below OMPL's cutoff `interpolate` uses normalised lerp (it agrees with
//! slerp to ~1e-14 there) where OMPL copies `from`, so `interpolate(a, b, 1)`
//! is `b`; and `enforce_bounds` maps a NaN quaternion to the identity.
//!
//! Tangent vectors `(Δx, Δy, Δz, ω)`: ω is the rotation vector of
//! `qa⁻¹ qb` (body frame of `a`, taken with `w >= 0` so `|ω| <= π`); note
//! `arc = |ω| / 2`. `retract(a, v) = (t_a + v_t, q_a exp(ω))`. The
//! translation part is a plain difference, not the SE(3) group logarithm,
//! because paths interpolate translation linearly. `sample_gaussian` draws
//! ω per axis with the given sigma; OMPL's `SO3StateSampler::sampleGaussian`
//! with distance deviation `s` corresponds to `sigma = 2 s / √3` per axis.
//!
//! Embedding `(x, y, z, w · sign · c(q̂))`: `q̂ = q / ‖q‖` and `c` flips it
//! to `q̂_w >= 0`. Proof of the `embed` contract: the translation group
//! difference is exactly `|Δxyz|`. For unit quaternions with
//! `φ = acos(|q1 · q2|)` and the sign `s` with `s q1 · q2 >= 0`,
//! `|s q1 - q2|² = 2 - 2 cos φ = 4 sin²(φ/2)`, so the chord is
//! `2 sin(φ/2) <= φ`; `c` only changes which sign is the minimising one.
//! Slack: states within bounds have `‖q1‖ ‖q2‖ ∈ (1 - 2e-9, 1 + 2e-9)`, so
//! `1 - cos φ >= 1 - cos ψ - 2e-9` (ψ the angle of the normalised pair) and
//! the chord `2 sin(ψ/2) <= 2 sin(φ/2) + 2 √1e-9 <= φ + 6.4e-5`; when OMPL's
//! cutoff reports 0, `cos ψ > 1 - 3e-9` and the chord is below
//! `2 √1.5e-9 < 7.8e-5`. Hence slack `w · 1e-4`.

use std::f64::consts::FRAC_PI_2;

use super::{check_rotation_weight, Bounds, StateSpace};
use crate::error::Result;
use crate::rng::Rng;

/// OMPL's `SE3StateSpace` weight of its SO(3) component.
pub const DEFAULT_ROTATION_WEIGHT: f64 = 1.0;
/// OMPL's `MAX_QUATERNION_NORM_ERROR` (SO3StateSpace.cpp).
pub const MAX_QUATERNION_NORM_ERROR: f64 = 1e-9;
/// Rotation part of `embedding_slack` per unit weight (see the module doc).
const EMBED_ROT_SLACK: f64 = 1e-4;

/// A quaternion `[x, y, z, w]`.
pub type Quat = [f64; 4];

pub const IDENTITY: Quat = [0.0, 0.0, 0.0, 1.0];

/// Hamilton product `a b` (OMPL's `quaternionProduct`).
#[inline]
pub fn quat_mul(a: &Quat, b: &Quat) -> Quat {
    [
        a[3] * b[0] + a[0] * b[3] + a[1] * b[2] - a[2] * b[1],
        a[3] * b[1] + a[1] * b[3] + a[2] * b[0] - a[0] * b[2],
        a[3] * b[2] + a[2] * b[3] + a[0] * b[1] - a[1] * b[0],
        a[3] * b[3] - a[0] * b[0] - a[1] * b[1] - a[2] * b[2],
    ]
}

/// Conjugate, the inverse of a unit quaternion.
#[inline]
pub fn quat_conj(q: &Quat) -> Quat {
    [-q[0], -q[1], -q[2], q[3]]
}

#[inline]
fn dot4(a: &[f64], b: &[f64]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]
}

/// Unit quaternion of rotation vector `ω` (axis · angle).
pub fn quat_exp(w: &[f64]) -> Quat {
    let theta = (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]).sqrt();
    // sin(θ/2)/θ, by its Taylor series where the division loses precision.
    let k = if theta > 1e-8 { (0.5 * theta).sin() / theta } else { 0.5 - theta * theta / 48.0 };
    [k * w[0], k * w[1], k * w[2], (0.5 * theta).cos()]
}

/// Rotation vector of `q` on the shorter side (`|ω| <= π`); `q` need not be
/// exactly unit.
pub fn quat_log(q: &Quat) -> [f64; 3] {
    let (v, w) = if q[3] < 0.0 { ([-q[0], -q[1], -q[2]], -q[3]) } else { ([q[0], q[1], q[2]], q[3]) };
    let s = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    // θ/s with θ = 2 atan2(s, w); near s = 0 it tends to 2/w.
    let k = if s > 1e-8 { 2.0 * s.atan2(w) / s } else { 2.0 / w };
    [k * v[0], k * v[1], k * v[2]]
}

/// OMPL's `SO3StateSpace::norm`: exactly 1 when the squared norm is within
/// machine epsilon of 1.
#[inline]
fn ompl_norm(q: &[f64]) -> f64 {
    let n2 = dot4(q, q);
    if (n2 - 1.0).abs() > f64::EPSILON {
        n2.sqrt()
    } else {
        1.0
    }
}

/// OMPL's `arcLength`: half the relative rotation angle, 0 below the cutoff.
#[inline]
pub fn arc_length(a: &[f64], b: &[f64]) -> f64 {
    let dq = dot4(a, b).abs();
    if dq > 1.0 - MAX_QUATERNION_NORM_ERROR {
        0.0
    } else {
        dq.acos()
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Se3Space {
    bounds: Bounds,
    w: f64,
    extent: f64,
}

impl Se3Space {
    /// `bounds` of x, y, z; `rotation_weight` finite and >= 0 (OMPL: 1.0).
    pub fn new(bounds: Bounds, rotation_weight: f64) -> Result<Self> {
        bounds.validate(Some(3))?;
        check_rotation_weight(rotation_weight)?;
        let extent = bounds.diagonal() + rotation_weight * FRAC_PI_2;
        Ok(Se3Space { bounds, w: rotation_weight, extent })
    }

    pub fn rotation_weight(&self) -> f64 {
        self.w
    }
}

#[inline]
fn quat_of(s: &[f64]) -> Quat {
    [s[3], s[4], s[5], s[6]]
}

impl StateSpace for Se3Space {
    #[inline]
    fn dimension(&self) -> usize {
        6
    }
    #[inline]
    fn state_len(&self) -> usize {
        7
    }
    fn maximum_extent(&self) -> f64 {
        self.extent
    }
    #[inline]
    fn distance(&self, a: &[f64], b: &[f64]) -> f64 {
        let (dx, dy, dz) = (a[0] - b[0], a[1] - b[1], a[2] - b[2]);
        (dx * dx + dy * dy + dz * dz).sqrt() + self.w * arc_length(&a[3..7], &b[3..7])
    }
    #[inline]
    fn valid_segment_count(&self, a: &[f64], b: &[f64], fraction: f64) -> usize {
        let (dx, dy, dz) = (a[0] - b[0], a[1] - b[1], a[2] - b[2]);
        let t = super::segments((dx * dx + dy * dy + dz * dz).sqrt(), self.bounds.diagonal(), fraction);
        t.max(super::segments(arc_length(&a[3..7], &b[3..7]), FRAC_PI_2, fraction))
    }
    fn interpolate(&self, a: &[f64], b: &[f64], t: f64, out: &mut [f64]) {
        for i in 0..3 {
            out[i] = a[i] + t * (b[i] - a[i]);
        }
        let dq = dot4(&a[3..7], &b[3..7]);
        if dq.abs() > 1.0 - MAX_QUATERNION_NORM_ERROR {
            // Below OMPL's cutoff: lerp towards the nearer of ±b, renormalised.
            let sb = if dq < 0.0 { -t } else { t };
            let mut q = [0.0; 4];
            for (i, qi) in q.iter_mut().enumerate() {
                *qi = (1.0 - t) * a[3 + i] + sb * b[3 + i];
            }
            let n = dot4(&q, &q).sqrt();
            for (i, qi) in q.iter().enumerate() {
                out[3 + i] = qi / n;
            }
            return;
        }
        // OMPL's SO3StateSpace::interpolate.
        let theta = dq.abs().acos();
        let d = 1.0 / theta.sin();
        let s0 = ((1.0 - t) * theta).sin();
        let mut s1 = (t * theta).sin();
        if dq < 0.0 {
            s1 = -s1;
        }
        for i in 3..7 {
            out[i] = (a[i] * s0 + b[i] * s1) * d;
        }
    }
    fn sample_uniform(&self, rng: &mut Rng, out: &mut [f64]) {
        self.bounds.sample_uniform(rng, &mut out[..3]);
        out[3..7].copy_from_slice(&rng.unit_quaternion());
    }
    fn sample_gaussian(&self, rng: &mut Rng, mean: &[f64], sigma: &[f64], out: &mut [f64]) {
        let mut v = [0.0; 6];
        for (vi, si) in v.iter_mut().zip(sigma) {
            *vi = si * rng.normal();
        }
        self.retract(mean, &v, out);
        self.enforce_bounds(out);
    }
    fn log(&self, a: &[f64], b: &[f64], v: &mut [f64]) {
        for i in 0..3 {
            v[i] = b[i] - a[i];
        }
        let rel = quat_mul(&quat_conj(&quat_of(a)), &quat_of(b));
        v[3..6].copy_from_slice(&quat_log(&rel));
    }
    fn retract(&self, a: &[f64], v: &[f64], out: &mut [f64]) {
        for i in 0..3 {
            out[i] = a[i] + v[i];
        }
        let q = quat_mul(&quat_of(a), &quat_exp(&v[3..6]));
        out[3..7].copy_from_slice(&q);
    }
    #[inline]
    fn satisfies_bounds(&self, s: &[f64]) -> bool {
        s.len() == 7 && self.bounds.contains(&s[..3]) && (ompl_norm(&s[3..7]) - 1.0).abs() < MAX_QUATERNION_NORM_ERROR
    }
    fn enforce_bounds(&self, s: &mut [f64]) {
        self.bounds.clamp(&mut s[..3]);
        let n = ompl_norm(&s[3..7]);
        // Non-finite q is caught too; OMPL would leave NaN in place.
        if !n.is_finite() || n < MAX_QUATERNION_NORM_ERROR {
            s[3..7].copy_from_slice(&IDENTITY);
        } else if (n - 1.0).abs() > MAX_QUATERNION_NORM_ERROR {
            for c in &mut s[3..7] {
                *c /= n;
            }
        }
    }
    fn bounds(&self) -> &Bounds {
        &self.bounds
    }
    #[inline]
    fn embedding_len(&self) -> usize {
        7
    }
    #[inline]
    fn embed(&self, s: &[f64], sign: f64, out: &mut [f64]) {
        out[..3].copy_from_slice(&s[..3]);
        let n = dot4(&s[3..7], &s[3..7]).sqrt();
        // Canonical hemisphere keeps stored points compact in the tree; the
        // query is embedded with both signs, so the choice is not a correctness matter.
        let mut k = if n > 0.0 { self.w * sign / n } else { 0.0 };
        if s[6] < 0.0 {
            k = -k;
        }
        for i in 3..7 {
            out[i] = k * s[i];
        }
    }
    #[inline]
    fn embedding_has_sign(&self) -> bool {
        true
    }
    #[inline]
    fn embedding_split(&self) -> usize {
        3
    }
    #[inline]
    fn embedding_slack(&self) -> f64 {
        self.w * EMBED_ROT_SLACK
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::Rng;
    use crate::space::Space;
    use nalgebra::{Quaternion, UnitQuaternion, Vector3};
    use proptest::prelude::*;
    use std::f64::consts::PI;

    fn space() -> Se3Space {
        Se3Space::new(Bounds::new(vec![-1.0, -2.0, 0.0], vec![1.0, 2.0, 4.0]), 1.0).unwrap()
    }

    fn unit(q: [f64; 4]) -> Quat {
        let n = dot4(&q, &q).sqrt();
        [q[0] / n, q[1] / n, q[2] / n, q[3] / n]
    }

    fn quat() -> impl Strategy<Value = Quat> {
        prop::array::uniform4(-1.0f64..1.0).prop_filter("non-degenerate", |q| dot4(q, q) > 1e-3).prop_map(unit)
    }

    fn near(a: &[f64], b: &[f64], tol: f64) -> bool {
        a.iter().zip(b).all(|(x, y)| (x - y).abs() <= tol)
    }

    proptest! {
        #[test]
        fn product_with_inverse_is_identity(q in quat()) {
            prop_assert!(near(&quat_mul(&q, &quat_conj(&q)), &IDENTITY, 1e-15));
            prop_assert!(near(&quat_mul(&quat_conj(&q), &q), &IDENTITY, 1e-15));
        }

        #[test]
        fn product_matches_nalgebra(a in quat(), b in quat()) {
            let na = |q: &Quat| Quaternion::new(q[3], q[0], q[1], q[2]);
            let p = na(&a) * na(&b);
            prop_assert!(near(&quat_mul(&a, &b), &[p.i, p.j, p.k, p.w], 1e-15));
        }

        #[test]
        fn exp_and_log_match_nalgebra(w in prop::array::uniform3(-1.7f64..1.7)) {
            let q = quat_exp(&w);
            let r = UnitQuaternion::from_scaled_axis(Vector3::new(w[0], w[1], w[2]));
            let rq = r.quaternion();
            let s = if rq.w * q[3] < 0.0 { -1.0 } else { 1.0 };
            prop_assert!(near(&q, &[s * rq.i, s * rq.j, s * rq.k, s * rq.w], 1e-14));
            prop_assert!(near(&quat_log(&q), &w, 1e-12));
            // The rotation vector's angle is twice OMPL's arc length.
            let n = (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]).sqrt();
            if n > 1e-3 {
                prop_assert!((arc_length(&IDENTITY, &q) - 0.5 * n).abs() < 1e-12);
            }
        }

        #[test]
        fn log_is_the_shorter_rotation(q in quat()) {
            let w = quat_log(&q);
            let n = (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]).sqrt();
            prop_assert!(n <= PI + 1e-12);
            let back = quat_exp(&w);
            prop_assert!(dot4(&back, &q).abs() > 1.0 - 1e-12);
        }
    }

    #[test]
    fn ompl_values() {
        let s = space();
        // Diagonal of 2 x 4 x 4 is 6; plus π/2.
        assert!((s.maximum_extent() - (6.0 + FRAC_PI_2)).abs() < 1e-15);
        let a = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0];
        // 90° about z: half-angle 45°.
        let h = (0.5f64).sqrt();
        let b = [0.0, 0.0, 1.0, 0.0, 0.0, h, h];
        assert!((s.distance(&a, &b) - (1.0 + PI / 4.0)).abs() < 1e-12);
        // -q is the same rotation.
        let b2 = [0.0, 0.0, 1.0, 0.0, 0.0, -h, -h];
        assert!((s.distance(&a, &b2) - s.distance(&a, &b)).abs() < 1e-15);
        // Below the cutoff OMPL reports 0.
        let tiny = quat_exp(&[0.0, 0.0, 4e-5]);
        assert_eq!(arc_length(&IDENTITY, &tiny), 0.0);
        let mut o = [0.0; 7];
        s.interpolate(&a, &b2, 0.5, &mut o);
        let mid = quat_exp(&[0.0, 0.0, PI / 4.0]);
        assert!(near(&o[3..7], &mid, 1e-12), "{o:?}: the short way round, not through -q");
    }

    #[test]
    fn bounds_and_enforce() {
        let s = space();
        assert!(s.satisfies_bounds(&[1.0, 2.0, 4.0, 0.0, 0.0, 0.0, 1.0]));
        assert!(s.satisfies_bounds(&[0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0 + 5e-10]));
        assert!(!s.satisfies_bounds(&[0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0 + 2e-9]));
        assert!(!s.satisfies_bounds(&[0.0, 0.0, -0.1, 0.0, 0.0, 0.0, 1.0]));
        let mut x = [3.0, 0.0, 0.0, 0.0, 2.0, 0.0, 0.0];
        s.enforce_bounds(&mut x);
        assert_eq!(x, [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0]);
        let mut z = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        s.enforce_bounds(&mut z);
        assert_eq!(&z[3..], &IDENTITY);
        let mut nan = [0.0, 0.0, 0.0, f64::NAN, 0.0, 0.0, 1.0];
        s.enforce_bounds(&mut nan);
        assert!(s.satisfies_bounds(&nan));
    }

    #[test]
    fn constructors_validate() {
        assert!(Space::se3([0.0; 3], [1.0; 3]).is_ok());
        assert!(Space::se3_weighted([0.0; 3], [1.0; 3], -1.0).is_err());
        assert!(Space::se3_weighted([0.0; 3], [1.0; 3], f64::INFINITY).is_err());
        assert!(Space::se3([0.0, 0.0, 1.0], [1.0; 3]).is_err());
        match Space::se3([0.0; 3], [1.0; 3]).unwrap() {
            Space::Se3(s) => assert_eq!(s.rotation_weight(), 1.0),
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn uniform_quaternions_are_uniform_on_the_sphere() {
        let s = space();
        let mut rng = Rng::seed_from_u64(11);
        let n = 100_000;
        let e = unit([0.3, -0.5, 0.1, 0.8]);
        let (mut abs_dot, mut angle, mut sq) = (0.0, 0.0, [0.0; 4]);
        let mut mean = [0.0; 4];
        let mut o = [0.0; 7];
        for _ in 0..n {
            s.sample_uniform(&mut rng, &mut o);
            assert!(s.satisfies_bounds(&o));
            abs_dot += dot4(&o[3..7], &e).abs();
            angle += arc_length(&IDENTITY, &o[3..7]);
            for i in 0..4 {
                mean[i] += o[3 + i];
                sq[i] += o[3 + i] * o[3 + i];
            }
        }
        let n = n as f64;
        // On S³, |q·e| has density ∝ sqrt(1 - t²): mean 4/(3π).
        assert!((abs_dot / n - 4.0 / (3.0 * PI)).abs() < 0.005, "{}", abs_dot / n);
        // OMPL's angle to a fixed rotation has density ∝ sin² φ on [0, π/2]: mean π/4 + 1/π.
        assert!((angle / n - (PI / 4.0 + 1.0 / PI)).abs() < 0.005, "{}", angle / n);
        for i in 0..4 {
            assert!((mean[i] / n).abs() < 0.01, "{mean:?}");
            assert!((sq[i] / n - 0.25).abs() < 0.005, "{sq:?}");
        }
    }
}
