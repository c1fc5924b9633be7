//! Oriented bounding boxes: fitting and the overlap test.
//!
//! Fitting follows RAPID / FCL: box axes from the eigenvectors of a
//! covariance (largest variance first), extents from the vertices'
//! projections on them (Gottschalk, Lin, Manocha, "OBBTree: a hierarchical
//! structure for rapid interference detection", SIGGRAPH 1996); which
//! covariance is the tree builder's choice (`fit.rs`).
//!
//! The overlap test is RAPID's 15-axis separating-axis test (the three face
//! normals of each box and the nine cross products of their edges), made
//! conservative by adding 1e-6 to the absolute rotation entries, as RAPID and
//! FCL (`obbDisjoint`) do, so that nearly parallel edges never produce a false
//! separation through rounding.

use nalgebra::{Matrix3, Vector3};

/// An oriented box: `center + axes * s` with `|s_i| <= half[i]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Obb {
    /// Columns are the unit axes, right-handed.
    pub axes: Matrix3<f64>,
    pub center: Vector3<f64>,
    pub half: Vector3<f64>,
}

/// RAPID's / FCL's slack on the absolute rotation entries.
const ROTATION_EPS: f64 = 1e-6;

impl Obb {
    /// The smallest box with the given axes (orthonormal, right-handed
    /// columns) around `points`.
    pub fn with_axes<I>(axes: Matrix3<f64>, points: impl Fn() -> I) -> Obb
    where
        I: Iterator<Item = Vector3<f64>>,
    {
        let mut lo = Vector3::repeat(f64::INFINITY);
        let mut hi = Vector3::repeat(f64::NEG_INFINITY);
        for p in points() {
            let s = axes.tr_mul(&p);
            lo = lo.inf(&s);
            hi = hi.sup(&s);
        }
        if lo[0] > hi[0] {
            return Obb { axes, center: Vector3::zeros(), half: Vector3::zeros() };
        }
        let mid = (lo + hi) * 0.5;
        // Pad by a few ulps of the coordinates' magnitude so that rounding in
        // the projections and in `axes * mid` never leaves a vertex outside.
        let scale = lo.abs().sup(&hi.abs()).max();
        let half = (hi - lo) * 0.5 + Vector3::repeat(1e-12 * scale);
        Obb { axes, center: axes * mid, half }
    }

    /// Volume, with flat boxes ranked by area: what the tree builder
    /// minimises among candidate orientations, and what the query compares
    /// to choose the node to split (FCL compares `|half|^2`; the volume
    /// measured fewer box tests).
    #[inline]
    pub fn cost(&self) -> f64 {
        let h = &self.half;
        let pad = 1e-3 * h.max();
        (h[0] + pad) * (h[1] + pad) * (h[2] + pad)
    }

    /// Whether this box contains `p`, up to `tol`.
    #[cfg(test)]
    pub fn contains(&self, p: &Vector3<f64>, tol: f64) -> bool {
        let s = self.axes.tr_mul(&(p - self.center));
        (0..3).all(|i| s[i].abs() <= self.half[i] + tol)
    }
}

/// The eigenvectors of the covariance of `points` (FCL's `getCovariance` +
/// `eigen_old` + `axisFromEigen`); identity for an empty set.
pub(crate) fn covariance_axes<I>(points: &impl Fn() -> I) -> Matrix3<f64>
where
    I: Iterator<Item = Vector3<f64>>,
{
    covariance(points).map_or_else(Matrix3::identity, |c| principal_axes(&c))
}

/// The covariance of `points`; `None` for an empty set.
pub(crate) fn covariance<I>(points: &impl Fn() -> I) -> Option<Matrix3<f64>>
where
    I: Iterator<Item = Vector3<f64>>,
{
    let mut n = 0usize;
    let mut sum = Vector3::zeros();
    for p in points() {
        sum += p;
        n += 1;
    }
    if n == 0 {
        return None;
    }
    let mean = sum / n as f64;
    // Two-pass covariance: the one-pass form FCL uses loses the spread of
    // meshes far from the origin to cancellation.
    let mut cov = Matrix3::zeros();
    for p in points() {
        let d = p - mean;
        cov += d * d.transpose();
    }
    Some(cov / n as f64)
}

/// Orthonormal right-handed eigenvector frame of a symmetric matrix, largest
/// eigenvalue first (FCL's `axisFromEigen` order, which makes column 0 the
/// split axis).
pub(crate) fn principal_axes(cov: &Matrix3<f64>) -> Matrix3<f64> {
    let (values, vectors) = jacobi_eigen(cov);
    let mut order = [0usize, 1, 2];
    order.sort_by(|&i, &j| values[j].total_cmp(&values[i]));
    let a0 = vectors.column(order[0]).into_owned();
    let a1 = vectors.column(order[1]).into_owned();
    // Re-orthonormalise: the box test assumes an exact rotation.
    let a0 = a0.try_normalize(0.0);
    let a1 = a0.and_then(|a0| (a1 - a0 * a0.dot(&a1)).try_normalize(0.0));
    match (a0, a1) {
        (Some(a0), Some(a1)) => {
            let a2 = a0.cross(&a1);
            Matrix3::from_columns(&[a0, a1, a2])
        }
        // Only reachable for a matrix with non-finite entries: any frame bounds.
        _ => Matrix3::identity(),
    }
}

/// Eigenvalues and eigenvectors (columns) of a symmetric 3x3 matrix by
/// cyclic Jacobi rotations, as FCL's `eigen_old` (from RAPID). Many times
/// faster than a general solver for this size, and the tree builder needs a
/// dozen per node.
pub(crate) fn jacobi_eigen(m: &Matrix3<f64>) -> (Vector3<f64>, Matrix3<f64>) {
    let mut a = *m;
    let mut v = Matrix3::identity();
    for _sweep in 0..50 {
        let off = a[(0, 1)].powi(2) + a[(0, 2)].powi(2) + a[(1, 2)].powi(2);
        let diag = a[(0, 0)].powi(2) + a[(1, 1)].powi(2) + a[(2, 2)].powi(2);
        // Off-diagonal below 1e-14 of the diagonal: axes far more accurate
        // than a bounding box needs (a zero or non-finite matrix stops too).
        if off.partial_cmp(&(1e-28 * diag)) != Some(std::cmp::Ordering::Greater) {
            break;
        }
        for (p, q, r) in [(0, 1, 2), (0, 2, 1), (1, 2, 0)] {
            let apq = a[(p, q)];
            if apq == 0.0 {
                continue;
            }
            // The rotation in the (p, q) plane that zeroes a[p][q], applied
            // in place (Numerical Recipes' `jacobi`).
            let theta = (a[(q, q)] - a[(p, p)]) / (2.0 * apq);
            let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
            let c = 1.0 / (t * t + 1.0).sqrt();
            let s = t * c;
            a[(p, p)] -= t * apq;
            a[(q, q)] += t * apq;
            a[(p, q)] = 0.0;
            a[(q, p)] = 0.0;
            let (arp, arq) = (a[(r, p)], a[(r, q)]);
            a[(r, p)] = c * arp - s * arq;
            a[(p, r)] = a[(r, p)];
            a[(r, q)] = s * arp + c * arq;
            a[(q, r)] = a[(r, q)];
            for k in 0..3 {
                let (vp, vq) = (v[(k, p)], v[(k, q)]);
                v[(k, p)] = c * vp - s * vq;
                v[(k, q)] = s * vp + c * vq;
            }
        }
    }
    (a.diagonal(), v)
}

/// RAPID's separating-axis test: do boxes A and B overlap? They are given
/// in a common frame by A's axes `x`, B's axes `y` and B's centre minus A's
/// centre `d`; half extents `a`, `b`.
///
/// Written out axis by axis, and lazily: the rotation entries
/// `c_ij = x_i . y_j` and offsets `t_i = x_i . d` are formed row by row as
/// the face tests of A need them, since most rejections happen there.
#[inline(always)]
pub(crate) fn overlap(
    x: &[Vector3<f64>; 3],
    y: &[Vector3<f64>; 3],
    d: &Vector3<f64>,
    a: &Vector3<f64>,
    b: &Vector3<f64>,
) -> bool {
    let (a0, a1, a2) = (a[0], a[1], a[2]);
    let (b0, b1, b2) = (b[0], b[1], b[2]);
    let row = |xi: &Vector3<f64>| (xi.dot(&y[0]), xi.dot(&y[1]), xi.dot(&y[2]));
    let eps = |c: f64| c.abs() + ROTATION_EPS;

    // A's face normals, the last first: boxes are fitted with their
    // thinnest extent on the last axis, the likeliest to separate.
    let t2 = x[2].dot(d);
    let (c20, c21, c22) = row(&x[2]);
    let (f20, f21, f22) = (eps(c20), eps(c21), eps(c22));
    if t2.abs() > a2 + b0 * f20 + b1 * f21 + b2 * f22 {
        return false;
    }
    let t1 = x[1].dot(d);
    let (c10, c11, c12) = row(&x[1]);
    let (f10, f11, f12) = (eps(c10), eps(c11), eps(c12));
    if t1.abs() > a1 + b0 * f10 + b1 * f11 + b2 * f12 {
        return false;
    }
    let t0 = x[0].dot(d);
    let (c00, c01, c02) = row(&x[0]);
    let (f00, f01, f02) = (eps(c00), eps(c01), eps(c02));
    if t0.abs() > a0 + b0 * f00 + b1 * f01 + b2 * f02 {
        return false;
    }
    // B's face normals.
    !((t0 * c00 + t1 * c10 + t2 * c20).abs() > b0 + a0 * f00 + a1 * f10 + a2 * f20
        || (t0 * c01 + t1 * c11 + t2 * c21).abs() > b1 + a0 * f01 + a1 * f11 + a2 * f21
        || (t0 * c02 + t1 * c12 + t2 * c22).abs() > b2 + a0 * f02 + a1 * f12 + a2 * f22
        // A_i x B_j: the axis in A's frame is e_i x C_j.
        || (t2 * c10 - t1 * c20).abs() > a1 * f20 + a2 * f10 + b1 * f02 + b2 * f01
        || (t2 * c11 - t1 * c21).abs() > a1 * f21 + a2 * f11 + b0 * f02 + b2 * f00
        || (t2 * c12 - t1 * c22).abs() > a1 * f22 + a2 * f12 + b0 * f01 + b1 * f00
        || (t0 * c20 - t2 * c00).abs() > a0 * f20 + a2 * f00 + b1 * f12 + b2 * f11
        || (t0 * c21 - t2 * c01).abs() > a0 * f21 + a2 * f01 + b0 * f12 + b2 * f10
        || (t0 * c22 - t2 * c02).abs() > a0 * f22 + a2 * f02 + b0 * f11 + b1 * f10
        || (t1 * c00 - t0 * c10).abs() > a0 * f10 + a1 * f00 + b1 * f22 + b2 * f21
        || (t1 * c01 - t0 * c11).abs() > a0 * f11 + a1 * f01 + b0 * f22 + b2 * f20
        || (t1 * c02 - t0 * c12).abs() > a0 * f12 + a1 * f02 + b0 * f21 + b1 * f20)
}

/// The columns of `m` as vectors.
#[inline(always)]
pub(crate) fn columns(m: &Matrix3<f64>) -> [Vector3<f64>; 3] {
    [m.column(0).into_owned(), m.column(1).into_owned(), m.column(2).into_owned()]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::Rng;
    use nalgebra::{Quaternion, UnitQuaternion};

    fn random_rotation(rng: &mut Rng) -> Matrix3<f64> {
        let [x, y, z, w] = rng.unit_quaternion();
        UnitQuaternion::from_quaternion(Quaternion::new(w, x, y, z)).to_rotation_matrix().into_inner()
    }

    fn random_box(rng: &mut Rng) -> Obb {
        Obb {
            axes: random_rotation(rng),
            center: Vector3::new(rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)),
            half: Vector3::new(rng.uniform(0.01, 1.0), rng.uniform(0.01, 1.0), rng.uniform(0.01, 1.0)),
        }
    }

    fn box_pair_separated(a: &Obb, b: &Obb) -> bool {
        !overlap(&columns(&a.axes), &columns(&b.axes), &(b.center - a.center), &a.half, &b.half)
    }

    /// The 15 axes in loop form, derived independently of the written-out test.
    fn separated_by_loops(c: &Matrix3<f64>, t: &Vector3<f64>, a: &Vector3<f64>, b: &Vector3<f64>) -> bool {
        let cf = c.abs().add_scalar(ROTATION_EPS);
        for i in 0..3 {
            if t[i].abs() > a[i] + cf[(i, 0)] * b[0] + cf[(i, 1)] * b[1] + cf[(i, 2)] * b[2] {
                return true;
            }
        }
        for j in 0..3 {
            let s = c[(0, j)] * t[0] + c[(1, j)] * t[1] + c[(2, j)] * t[2];
            if s.abs() > b[j] + cf[(0, j)] * a[0] + cf[(1, j)] * a[1] + cf[(2, j)] * a[2] {
                return true;
            }
        }
        for i in 0..3 {
            let (i1, i2) = ((i + 1) % 3, (i + 2) % 3);
            for j in 0..3 {
                let (j1, j2) = ((j + 1) % 3, (j + 2) % 3);
                // Axis e_i x C_j in A's frame; its B-frame components follow from B_j x B_k.
                let s = t[i2] * c[(i1, j)] - t[i1] * c[(i2, j)];
                let ra = a[i1] * cf[(i2, j)] + a[i2] * cf[(i1, j)];
                let rb = b[j1] * cf[(i, j2)] + b[j2] * cf[(i, j1)];
                if s.abs() > ra + rb {
                    return true;
                }
            }
        }
        false
    }

    #[test]
    fn written_out_test_equals_loop_form() {
        let mut rng = Rng::seed_from_u64(14);
        let mut differ = 0;
        let mut separate = 0;
        for _ in 0..200_000 {
            let (a, b) = (random_box(&mut rng), random_box(&mut rng));
            let c = a.axes.tr_mul(&b.axes);
            let t = a.axes.tr_mul(&(b.center - a.center));
            let s = box_pair_separated(&a, &b);
            differ += (s != separated_by_loops(&c, &t, &a.half, &b.half)) as usize;
            separate += s as usize;
        }
        assert_eq!(differ, 0);
        assert!(separate > 10_000 && separate < 190_000, "{separate}");
    }

    /// A point of `b` inside `a` proves overlap, so the test must say "not separated".
    #[test]
    fn never_separates_boxes_sharing_a_point() {
        let mut rng = Rng::seed_from_u64(11);
        let (mut overlapping, mut separate) = (0, 0);
        for _ in 0..20_000 {
            let (a, b) = (random_box(&mut rng), random_box(&mut rng));
            let s = Vector3::new(rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0));
            let p = b.center + b.axes * s.component_mul(&b.half);
            if a.contains(&p, 0.0) {
                overlapping += 1;
                assert!(!box_pair_separated(&a, &b), "{a:?} {b:?} share {p:?}");
                assert!(!box_pair_separated(&b, &a));
            } else if box_pair_separated(&a, &b) {
                separate += 1;
            }
        }
        assert!(overlapping > 1000 && separate > 1000, "{overlapping} {separate}");
    }

    /// Boxes far apart along any direction are separated.
    #[test]
    fn separates_distant_boxes() {
        let mut rng = Rng::seed_from_u64(12);
        for _ in 0..1000 {
            let a = random_box(&mut rng);
            let mut b = random_box(&mut rng);
            let d = Vector3::new(rng.normal(), rng.normal(), rng.normal()).normalize();
            b.center = a.center + d * 3.5; // beyond the sum of both half diagonals (< 1.74 each)
            assert!(box_pair_separated(&a, &b));
        }
    }

    #[test]
    fn fit_contains_points_and_follows_the_spread() {
        let mut rng = Rng::seed_from_u64(13);
        let r = random_rotation(&mut rng);
        let pts: Vec<Vector3<f64>> = (0..200)
            .map(|_| r * Vector3::new(rng.uniform(-5.0, 5.0), rng.uniform(-1.0, 1.0), rng.uniform(-0.1, 0.1)))
            .map(|p| p + Vector3::new(100.0, -50.0, 7.0))
            .collect();
        let b = Obb::with_axes(covariance_axes(&|| pts.iter().copied()), || pts.iter().copied());
        assert!(pts.iter().all(|p| b.contains(p, 0.0)));
        // The longest axis first, the box right-handed and orthonormal.
        assert!(b.axes.column(0).dot(&r.column(0)).abs() > 0.99, "{:?}", b.axes);
        assert!(b.half[0] > b.half[1] && b.half[1] > b.half[2]);
        assert!((b.axes.determinant() - 1.0).abs() < 1e-12);
        assert!((b.axes.transpose() * b.axes - Matrix3::identity()).norm() < 1e-12);
    }

    #[test]
    fn jacobi_diagonalises() {
        let mut rng = Rng::seed_from_u64(15);
        for _ in 0..1000 {
            let r = random_rotation(&mut rng);
            let d = Matrix3::from_diagonal(&Vector3::new(rng.uniform(-3.0, 3.0), rng.uniform(0.0, 1.0), 0.0));
            let m = r * d * r.transpose();
            let m = (m + m.transpose()) * 0.5;
            let (values, vectors) = jacobi_eigen(&m);
            let back = vectors * Matrix3::from_diagonal(&values) * vectors.transpose();
            assert!((back - m).norm() < 1e-12, "{m:?}: {}", (back - m).norm());
            assert!((vectors.transpose() * vectors - Matrix3::identity()).norm() < 1e-12);
            let mut got = [values[0], values[1], values[2]];
            got.sort_by(f64::total_cmp);
            let mut want = [d[(0, 0)], d[(1, 1)], 0.0];
            want.sort_by(f64::total_cmp);
            for k in 0..3 {
                assert!((got[k] - want[k]).abs() < 1e-12);
            }
        }
        // Already diagonal, and zero.
        assert_eq!(jacobi_eigen(&Matrix3::from_diagonal(&Vector3::new(1.0, 2.0, 3.0))).0, Vector3::new(1.0, 2.0, 3.0));
        assert_eq!(jacobi_eigen(&Matrix3::zeros()).1, Matrix3::identity());
    }

    #[test]
    fn fit_of_degenerate_sets() {
        let p = Vector3::new(1.0, 2.0, 3.0);
        let b = Obb::with_axes(covariance_axes(&|| std::iter::repeat_n(p, 3)), || std::iter::repeat_n(p, 3));
        assert!(b.contains(&p, 0.0));
        assert!(b.half.max() < 1e-9);
        let seg = [p, p + Vector3::new(1.0, 1.0, 0.0), p + Vector3::new(0.5, 0.5, 0.0)];
        let b = Obb::with_axes(covariance_axes(&|| seg.iter().copied()), || seg.iter().copied());
        assert!(seg.iter().all(|q| b.contains(q, 0.0)));
        assert!((b.half[0] - 0.5 * 2f64.sqrt()).abs() < 1e-9 && b.half[1] < 1e-9);
    }
}
