//! Closest points of two segments (possibly degenerate, possibly parallel).
//!
//! The clamped parametric solution (Lumelsky 1985; Ericson, "Real-Time
//! Collision Detection" §5.1.9): minimise over the line parameters, clamp
//! one, re-solve the other and clamp it, which is exact for segments and
//! needs no special case for parallel ones (any clamped choice is optimal).

use nalgebra::Vector3;

/// Parameters `(s, t)` in [0, 1] of the closest points `p0 + s·d1` and
/// `q0 + t·d2` of the segments `p0 + [0,1]·d1` and `q0 + [0,1]·d2`.
#[inline(always)]
pub(crate) fn closest_parameters(
    p0: &Vector3<f64>,
    d1: &Vector3<f64>,
    q0: &Vector3<f64>,
    d2: &Vector3<f64>,
) -> (f64, f64) {
    let r = p0 - q0;
    let a = d1.dot(d1);
    let e = d2.dot(d2);
    let f = d2.dot(&r);
    if a == 0.0 && e == 0.0 {
        return (0.0, 0.0);
    }
    if a == 0.0 {
        return (0.0, (f / e).clamp(0.0, 1.0));
    }
    let c = d1.dot(&r);
    if e == 0.0 {
        return ((-c / a).clamp(0.0, 1.0), 0.0);
    }
    let b = d1.dot(d2);
    let denom = a * e - b * b;
    // Parallel (denom 0, or rounded below it): any s is optimal on the lines; take 0.
    let mut s = if denom > 0.0 { ((b * f - c * e) / denom).clamp(0.0, 1.0) } else { 0.0 };
    let mut t = (b * s + f) / e;
    if t < 0.0 {
        t = 0.0;
        s = (-c / a).clamp(0.0, 1.0);
    } else if t > 1.0 {
        t = 1.0;
        s = ((b - c) / a).clamp(0.0, 1.0);
    }
    (s, t)
}

/// Squared distance and closest points of two segments given by their ends.
#[inline(always)]
pub(crate) fn closest_points(
    p0: &Vector3<f64>,
    p1: &Vector3<f64>,
    q0: &Vector3<f64>,
    q1: &Vector3<f64>,
) -> (f64, Vector3<f64>, Vector3<f64>) {
    let (d1, d2) = (p1 - p0, q1 - q0);
    let (s, t) = closest_parameters(p0, &d1, q0, &d2);
    let (p, q) = (p0 + d1 * s, q0 + d2 * t);
    ((p - q).norm_squared(), p, q)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::Rng;

    fn v(x: f64, y: f64, z: f64) -> Vector3<f64> {
        Vector3::new(x, y, z)
    }

    #[test]
    fn textbook_cases() {
        // Crossing at a distance 1 in z.
        let (d, p, q) = closest_points(&v(-1.0, 0.0, 0.0), &v(1.0, 0.0, 0.0), &v(0.0, -1.0, 1.0), &v(0.0, 1.0, 1.0));
        assert!((d - 1.0).abs() < 1e-15 && p.norm() < 1e-15 && (q - v(0.0, 0.0, 1.0)).norm() < 1e-15);
        // Parallel, overlapping: distance 2.
        let (d, ..) = closest_points(&v(0.0, 0.0, 0.0), &v(4.0, 0.0, 0.0), &v(1.0, 2.0, 0.0), &v(6.0, 2.0, 0.0));
        assert!((d - 4.0).abs() < 1e-15);
        // Collinear apart: end to end.
        let (d, ..) = closest_points(&v(0.0, 0.0, 0.0), &v(1.0, 0.0, 0.0), &v(3.0, 0.0, 0.0), &v(5.0, 0.0, 0.0));
        assert!((d - 4.0).abs() < 1e-15);
        // Points.
        let (d, ..) = closest_points(&v(1.0, 1.0, 1.0), &v(1.0, 1.0, 1.0), &v(0.0, 0.0, 0.0), &v(2.0, 0.0, 0.0));
        assert!((d - 2.0).abs() < 1e-15);
    }

    /// Against a dense sampling of both segments: never above it, and close.
    #[test]
    fn matches_sampling() {
        let mut rng = Rng::seed_from_u64(3);
        let mut r = || v(rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0));
        for _ in 0..300 {
            let (p0, p1, q0, q1) = (r(), r(), r(), r());
            let (d, p, q) = closest_points(&p0, &p1, &q0, &q1);
            assert!(((p - q).norm_squared() - d).abs() < 1e-15);
            let mut best = f64::INFINITY;
            for i in 0..=200 {
                let a = p0 + (p1 - p0) * (i as f64 / 200.0);
                for j in 0..=200 {
                    best = best.min((a - (q0 + (q1 - q0) * (j as f64 / 200.0))).norm_squared());
                }
            }
            assert!(d <= best + 1e-12 && best.sqrt() - d.sqrt() < 0.02, "{d} {best}");
        }
    }
}
