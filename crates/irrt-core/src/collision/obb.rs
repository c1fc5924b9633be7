//! Oriented bounding boxes: fitting and the overlap test.
//!
//! Fitting follows RAPID / FCL: the box axes are the eigenvectors of the
//! covariance of the vertices it bounds (largest variance first), the extents
//! the vertices' projections on them (Gottschalk, Lin, Manocha, "OBBTree: a
//! hierarchical structure for rapid interference detection", SIGGRAPH 1996).
//!
//! The overlap test is RAPID's 15-axis separating-axis test (the three face
//! normals of each box and the nine cross products of their edges), made
//! conservative by adding 1e-6 to the absolute rotation entries, as RAPID and
//! FCL (`obbDisjoint`) do, so that nearly parallel edges never produce a false
//! separation through rounding.

use nalgebra::{Matrix3, SymmetricEigen, Vector3};

/// An oriented box: `center + axes * s` with `|s_i| <= half[i]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Obb {
    /// Columns are the unit axes, right-handed; column 0 has the largest spread.
    pub axes: Matrix3<f64>,
    pub center: Vector3<f64>,
    pub half: Vector3<f64>,
}

/// RAPID's / FCL's slack on the absolute rotation entries.
const ROTATION_EPS: f64 = 1e-6;
const COST_SURFACE: bool = false;

impl Obb {
    /// The box size FCL compares to decide which box to split (`OBB::size`).
    #[inline]
    pub fn size(&self) -> f64 {
        self.half.norm_squared()
    }

    /// Fits a box to `points` in FCL's way: axes from the covariance of the
    /// points (see [`covariance_axes`]). `points` must yield the same points
    /// on every call; an empty set gives a zero box at the origin.
    pub fn fit<I>(points: impl Fn() -> I) -> Obb
    where
        I: Iterator<Item = Vector3<f64>>,
    {
        Obb::with_axes(covariance_axes(&points), points)
    }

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
    /// minimises when it has several candidate orientations.
    pub fn cost(&self) -> f64 {
        let h = &self.half;
        if COST_SURFACE {
            h[0] * h[1] + h[1] * h[2] + h[2] * h[0]
        } else {
            let pad = 1e-3 * h.max();
            (h[0] + pad) * (h[1] + pad) * (h[2] + pad)
        }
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
    let mut n = 0usize;
    let mut sum = Vector3::zeros();
    for p in points() {
        sum += p;
        n += 1;
    }
    if n == 0 {
        return Matrix3::identity();
    }
    let mean = sum / n as f64;
    // Two-pass covariance: the one-pass form FCL uses loses the spread of
    // meshes far from the origin to cancellation.
    let mut cov = Matrix3::zeros();
    for p in points() {
        let d = p - mean;
        cov += d * d.transpose();
    }
    principal_axes(&(cov / n as f64))
}

/// Orthonormal right-handed eigenvector frame of a symmetric matrix, largest
/// eigenvalue first (FCL's `axisFromEigen` order, which makes column 0 the
/// split axis).
pub(crate) fn principal_axes(cov: &Matrix3<f64>) -> Matrix3<f64> {
    let eig = SymmetricEigen::new(*cov);
    let mut order = [0usize, 1, 2];
    order.sort_by(|&i, &j| eig.eigenvalues[j].total_cmp(&eig.eigenvalues[i]));
    let a0 = eig.eigenvectors.column(order[0]).into_owned();
    let a1 = eig.eigenvectors.column(order[1]).into_owned();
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

/// RAPID's separating-axis test of boxes A and B, given in a common frame
/// through A's axes `x` (as vectors), B's axes `y`, and a point `p` and
/// offset `off` such that B's centre relative to A's, in A's frame, is
/// `t_i = x_i . p + off_i`. Half extents `a`, `b`. `None` when separated,
/// else `|t|^2`, the squared distance of the centres.
///
/// Written out axis by axis, and lazily: the rotation entries
/// `c_ij = x_i . y_j` are formed row by row as the face tests of A need
/// them, since most rejections happen there.
#[inline(always)]
pub(crate) fn overlap(x: &[Vector3<f64>; 3], y: &[Vector3<f64>; 3], p: &Vector3<f64>, off: &Vector3<f64>, a: &Vector3<f64>, b: &Vector3<f64>) -> Option<f64> {
    let (a0, a1, a2) = (a[0], a[1], a[2]);
    let (b0, b1, b2) = (b[0], b[1], b[2]);
    let row = |xi: &Vector3<f64>| (xi.dot(&y[0]), xi.dot(&y[1]), xi.dot(&y[2]));
    let eps = |c: f64| c.abs() + ROTATION_EPS;

    // A's face normals.
    let t0 = x[0].dot(p) + off[0];
    let (c00, c01, c02) = row(&x[0]);
    let (f00, f01, f02) = (eps(c00), eps(c01), eps(c02));
    if t0.abs() > a0 + b0 * f00 + b1 * f01 + b2 * f02 {
        return None;
    }
    let t1 = x[1].dot(p) + off[1];
    let (c10, c11, c12) = row(&x[1]);
    let (f10, f11, f12) = (eps(c10), eps(c11), eps(c12));
    if t1.abs() > a1 + b0 * f10 + b1 * f11 + b2 * f12 {
        return None;
    }
    let t2 = x[2].dot(p) + off[2];
    let (c20, c21, c22) = row(&x[2]);
    let (f20, f21, f22) = (eps(c20), eps(c21), eps(c22));
    if t2.abs() > a2 + b0 * f20 + b1 * f21 + b2 * f22 {
        return None;
    }
    // B's face normals.
    if (t0 * c00 + t1 * c10 + t2 * c20).abs() > b0 + a0 * f00 + a1 * f10 + a2 * f20
        || (t0 * c01 + t1 * c11 + t2 * c21).abs() > b1 + a0 * f01 + a1 * f11 + a2 * f21
        || (t0 * c02 + t1 * c12 + t2 * c22).abs() > b2 + a0 * f02 + a1 * f12 + a2 * f22
    {
        return None;
    }
    // A_i x B_j: the axis in A's frame is e_i x C_j.
    if (t2 * c10 - t1 * c20).abs() > a1 * f20 + a2 * f10 + b1 * f02 + b2 * f01
        || (t2 * c11 - t1 * c21).abs() > a1 * f21 + a2 * f11 + b0 * f02 + b2 * f00
        || (t2 * c12 - t1 * c22).abs() > a1 * f22 + a2 * f12 + b0 * f01 + b1 * f00
        || (t0 * c20 - t2 * c00).abs() > a0 * f20 + a2 * f00 + b1 * f12 + b2 * f11
        || (t0 * c21 - t2 * c01).abs() > a0 * f21 + a2 * f01 + b0 * f12 + b2 * f10
        || (t0 * c22 - t2 * c02).abs() > a0 * f22 + a2 * f02 + b0 * f11 + b1 * f10
        || (t1 * c00 - t0 * c10).abs() > a0 * f10 + a1 * f00 + b1 * f22 + b2 * f21
        || (t1 * c01 - t0 * c11).abs() > a0 * f11 + a1 * f01 + b0 * f22 + b2 * f20
        || (t1 * c02 - t0 * c12).abs() > a0 * f12 + a1 * f02 + b0 * f21 + b1 * f20
    {
        return None;
    }
    Some(t0 * t0 + t1 * t1 + t2 * t2)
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
        overlap(&columns(&a.axes), &columns(&b.axes), &(b.center - a.center), &Vector3::zeros(), &a.half, &b.half).is_none()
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
        let b = Obb::fit(|| pts.iter().copied());
        assert!(pts.iter().all(|p| b.contains(p, 0.0)));
        // The longest axis first, the box right-handed and orthonormal.
        assert!(b.axes.column(0).dot(&r.column(0)).abs() > 0.99, "{:?}", b.axes);
        assert!(b.half[0] > b.half[1] && b.half[1] > b.half[2]);
        assert!((b.axes.determinant() - 1.0).abs() < 1e-12);
        assert!((b.axes.transpose() * b.axes - Matrix3::identity()).norm() < 1e-12);
    }

    #[test]
    fn fit_of_degenerate_sets() {
        let p = Vector3::new(1.0, 2.0, 3.0);
        let b = Obb::fit(|| std::iter::repeat_n(p, 3));
        assert!(b.contains(&p, 0.0));
        assert!(b.half.max() < 1e-9);
        let seg = [p, p + Vector3::new(1.0, 1.0, 0.0), p + Vector3::new(0.5, 0.5, 0.0)];
        let b = Obb::fit(|| seg.iter().copied());
        assert!(seg.iter().all(|q| b.contains(q, 0.0)));
        assert!((b.half[0] - 0.5 * 2f64.sqrt()).abs() < 1e-9 && b.half[1] < 1e-9);
    }
}
