//! How the tree builder bounds and divides a set of triangles.
//!
//! Box: the smallest (by [`Obb::cost`]) of a few oriented boxes — FCL's
//! (eigenvectors of the vertex covariance), Gottschalk's continuous fit
//! (eigenvectors of the area-weighted second moments of the triangles, not
//! fooled by uneven tessellation) and, for a single triangle, the three
//! frames along its edges (the smallest rectangle around a triangle has a
//! side on one of its edges). Any of them bounds the triangles; smaller
//! boxes mean fewer box overlaps in a query.
//!
//! Split: FCL's mean split (centroids at or below the mean of their
//! projections go left; an empty side falls back to halving), tried along
//! each of the three covariance axes instead of the first only, keeping the
//! one whose two child boxes have the least total surface area — the
//! surface-area heuristic of ray-tracing trees (Goldsmith, Salmon 1987;
//! MacDonald, Booth 1990), here without triangle counts, which measured
//! better. On the OMPL.app problems these choices cut the box tests per
//! query by a quarter to a half against FCL's tree.
//!
//! A tree for a robot that only moves in the plane and turns about z, or
//! for its environment, can instead have every box with its last axis on z
//! (`Fit::ZAligned`), which the query then tests on 5 axes instead of 15
//! (`quad.rs`). The candidates are the same, taken in the plane: the
//! principal directions of the vertices' and of the surfaces' spread in x y,
//! and for a single triangle its edges' directions in x y (the smallest
//! rectangle around a convex polygon has a side on one of its edges).

use nalgebra::{Matrix3, Vector3};

use super::obb::{covariance, covariance_axes, principal_axes, Obb};

/// Which boxes the tree builder may fit.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Fit {
    /// Any orientation: the smallest candidate.
    Free,
    /// Only boxes whose axes are exactly `(c, s, 0)`, `(-s, c, 0)` and `+z`.
    ZAligned,
}

/// A node's box and the covariance frame its split axes come from.
pub(crate) struct Fitted {
    pub obb: Obb,
    pub covariance: Matrix3<f64>,
}

/// Fits the box of the triangles `ids` (indices into `corners`).
pub(crate) fn fit_node(ids: &[u32], corners: &[[Vector3<f64>; 3]], fit: Fit) -> Fitted {
    match fit {
        Fit::Free => fit_free(ids, corners),
        Fit::ZAligned => fit_z_aligned(ids, corners),
    }
}

fn fit_z_aligned(ids: &[u32], corners: &[[Vector3<f64>; 3]]) -> Fitted {
    let points = || ids.iter().flat_map(|&t| corners[t as usize].iter().copied());
    let covariance = z_frame(covariance(&points).and_then(|c| principal_xy(&c)).unwrap_or((1.0, 0.0)));
    let mut best = Obb::with_axes(covariance, points);
    let mut consider = |dir: Option<(f64, f64)>| {
        if let Some(dir) = dir {
            let b = Obb::with_axes(z_frame(dir), points);
            if b.cost() < best.cost() {
                best = b;
            }
        }
    };
    if let Some(moment) = area_second_moment(ids, corners) {
        consider(principal_xy(&moment));
    }
    if let [one] = ids {
        let t = &corners[*one as usize];
        for k in 0..3 {
            let e = t[(k + 1) % 3] - t[k];
            let len = e.x.hypot(e.y);
            consider((len > 0.0).then(|| (e.x / len, e.y / len)));
        }
    }
    Fitted { obb: best, covariance }
}

/// The unit direction in x y of the largest spread of a symmetric matrix's
/// x y block; `None` when it is not finite.
fn principal_xy(m: &Matrix3<f64>) -> Option<(f64, f64)> {
    let angle = 0.5 * (2.0 * m[(0, 1)]).atan2(m[(0, 0)] - m[(1, 1)]);
    angle.is_finite().then(|| (angle.cos(), angle.sin()))
}

/// The right-handed frame `(c, s, 0)`, `(-s, c, 0)`, `(0, 0, 1)` of a unit
/// direction `(c, s)`: its zeros and its one exact, which the planar box
/// test relies on.
fn z_frame((c, s): (f64, f64)) -> Matrix3<f64> {
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

fn fit_free(ids: &[u32], corners: &[[Vector3<f64>; 3]]) -> Fitted {
    let points = || ids.iter().flat_map(|&t| corners[t as usize].iter().copied());
    let covariance = covariance_axes(&points);
    let mut best = Obb::with_axes(covariance, points);
    let mut consider = |axes: Matrix3<f64>| {
        let b = Obb::with_axes(axes, points);
        if b.cost() < best.cost() {
            best = b;
        }
    };
    if let Some(moment) = area_second_moment(ids, corners) {
        consider(principal_axes(&moment));
    }
    if let [one] = ids {
        let t = &corners[*one as usize];
        if let Some(n) = (t[1] - t[0]).cross(&(t[2] - t[0])).try_normalize(0.0) {
            for k in 0..3 {
                if let Some(e) = (t[(k + 1) % 3] - t[k]).try_normalize(0.0) {
                    consider(Matrix3::from_columns(&[e, n.cross(&e), n]));
                }
            }
        }
    }
    Fitted { obb: best, covariance }
}

/// Second moments of the triangles as surfaces, about their centroid (their
/// eigenvectors are the surfaces' principal axes); `None` when they have no
/// area.
pub(crate) fn area_second_moment(ids: &[u32], corners: &[[Vector3<f64>; 3]]) -> Option<Matrix3<f64>> {
    let area_of = |t: &[Vector3<f64>; 3]| 0.5 * (t[1] - t[0]).cross(&(t[2] - t[0])).norm();
    let mut area = 0.0;
    let mut first = Vector3::zeros();
    for &i in ids {
        let t = &corners[i as usize];
        let a = area_of(t);
        area += a;
        first += (t[0] + t[1] + t[2]) * (a / 3.0);
    }
    if area.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
        return None;
    }
    let mean = first / area;
    let mut second = Matrix3::zeros();
    for &i in ids {
        let t = &corners[i as usize];
        let (p, q, r) = (t[0] - mean, t[1] - mean, t[2] - mean);
        let m = p + q + r;
        // Second moment of a triangle: A/12 (m m' + p p' + q q' + r r'), m = 3 x centroid.
        second += (m * m.transpose() + p * p.transpose() + q * q.transpose() + r * r.transpose()) * (area_of(t) / 12.0);
    }
    Some(second / area)
}

/// Reorders `ids` (at least two) into a left and a right part; returns the
/// size of the left one (between 1 and `ids.len() - 1`) and both parts' fits.
pub(crate) fn split(
    ids: &mut [u32],
    centroids: &[Vector3<f64>],
    corners: &[[Vector3<f64>; 3]],
    covariance: &Matrix3<f64>,
    fit: Fit,
) -> (usize, Fitted, Fitted) {
    let surface = |f: &Fitted| {
        let h = f.obb.half;
        h[0] * h[1] + h[1] * h[2] + h[2] * h[0]
    };
    let mut trial = ids.to_vec();
    let mut best: Option<(f64, usize, usize, Fitted, Fitted)> = None; // (cost, axis, left size, fits)
    for k in 0..3 {
        trial.copy_from_slice(ids);
        let left = split_at_mean(&mut trial, centroids, &covariance.column(k).into_owned());
        let (l, r) = (fit_node(&trial[..left], corners, fit), fit_node(&trial[left..], corners, fit));
        let cost = surface(&l) + surface(&r);
        if best.as_ref().is_none_or(|b| cost < b.0) {
            best = Some((cost, k, left, l, r));
        }
    }
    match best {
        Some((_, k, _, l, r)) => {
            // The partition depends only on the input order: redoing the
            // winner on `ids` gives the evaluated split.
            let left = split_at_mean(ids, centroids, &covariance.column(k).into_owned());
            (left, l, r)
        }
        None => unreachable_split(ids, corners, fit),
    }
}

/// `split` always evaluates three candidates; this keeps the function total.
fn unreachable_split(ids: &mut [u32], corners: &[[Vector3<f64>; 3]], fit: Fit) -> (usize, Fitted, Fitted) {
    let left = ids.len() / 2;
    (left, fit_node(&ids[..left], corners, fit), fit_node(&ids[left..], corners, fit))
}

/// FCL's mean split: triangles whose centroid projects on `axis` at or
/// below the mean projection first; returns how many (never 0 nor all:
/// then half, as FCL does).
fn split_at_mean(ids: &mut [u32], centroids: &[Vector3<f64>], axis: &Vector3<f64>) -> usize {
    let mean = ids.iter().map(|&t| axis.dot(&centroids[t as usize])).sum::<f64>() / ids.len() as f64;
    let mut left = 0;
    for i in 0..ids.len() {
        if axis.dot(&centroids[ids[i] as usize]) <= mean {
            ids.swap(i, left);
            left += 1;
        }
    }
    if left == 0 || left == ids.len() {
        ids.len() / 2
    } else {
        left
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tri(a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> [Vector3<f64>; 3] {
        [Vector3::from(a), Vector3::from(b), Vector3::from(c)]
    }

    #[test]
    fn single_triangle_box_is_flat_and_tight() {
        // A right triangle: its smallest rectangle is along the legs, area 1 x 1.
        let corners = [tri([0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0])];
        let b = fit_node(&[0], &corners, Fit::Free).obb;
        let mut h = [b.half[0], b.half[1], b.half[2]];
        h.sort_by(f64::total_cmp);
        assert!(h[0] < 1e-9 && (h[1] - 0.5).abs() < 1e-9 && (h[2] - 0.5).abs() < 1e-9, "{h:?}");
    }

    #[test]
    fn split_separates_two_clusters_and_never_empties_a_side() {
        let mut corners = Vec::new();
        for i in 0..10 {
            let x = if i < 5 { 0.0 } else { 100.0 } + i as f64 * 0.01;
            corners.push(tri([x, 0.0, 0.0], [x + 1.0, 0.0, 0.0], [x, 1.0, 0.0]));
        }
        let centroids: Vec<_> = corners.iter().map(|t| (t[0] + t[1] + t[2]) / 3.0).collect();
        let mut ids: Vec<u32> = (0..10).collect();
        let cov = fit_node(&ids, &corners, Fit::Free).covariance;
        let (left, l, r) = split(&mut ids, &centroids, &corners, &cov, Fit::Free);
        assert_eq!(left, 5);
        // The fits returned are those of the two parts.
        assert_eq!(l.obb, fit_node(&ids[..5], &corners, Fit::Free).obb);
        assert_eq!(r.obb, fit_node(&ids[5..], &corners, Fit::Free).obb);
        let mut l: Vec<u32> = ids[..5].to_vec();
        l.sort();
        assert!(l == vec![0, 1, 2, 3, 4] || l == vec![5, 6, 7, 8, 9], "{ids:?}");
        // Identical triangles: the mean split cannot separate them; halves.
        let same = vec![corners[0]; 6];
        let c: Vec<_> = same.iter().map(|t| (t[0] + t[1] + t[2]) / 3.0).collect();
        let mut ids: Vec<u32> = (0..6).collect();
        let cov = fit_node(&ids, &same, Fit::Free).covariance;
        assert_eq!(split(&mut ids, &c, &same, &cov, Fit::Free).0, 3);
    }
}
