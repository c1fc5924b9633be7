//! Exact boolean triangle-triangle test by separating axes.
//!
//! The formulation of RAPID's `tri_contact` and FCL's
//! `Intersect::intersect_Triangle` (Gottschalk, Lin, Manocha, RAPID, 1996):
//! two triangles are disjoint iff their projections on one of 17 candidate
//! axes are disjoint — the two normals, the nine cross products of an edge of
//! one with an edge of the other, and the six in-plane edge normals (edge x
//! normal) that decide the coplanar case. Touching intervals count as
//! intersecting, as in FCL.
//!
//! Why not Möller's interval test: a zero-area triangle has a zero normal, and
//! Möller's plane-side classification then reports spurious hits. Here a zero
//! axis projects everything to 0 and simply never separates, while the edge
//! cross products of a collinear triangle's edge still do. For a pair with a
//! zero-area triangle (a segment or a point) the 17 axes can miss a
//! separation (coplanar segment beside a triangle, two segments, points), so
//! after they fail the few missing axes are tried (`degenerate_separated`),
//! which makes the test exact for every input. For two proper triangles the
//! axes, their order and their arithmetic are FCL's.

use nalgebra::Vector3;

type V = Vector3<f64>;

/// Dot and cross products written out, summed in the order Eigen uses, so
/// that the axes and projections are FCL's to the last bit.
#[inline(always)]
fn dot(a: &V, b: &V) -> f64 {
    (a[0] * b[0] + a[1] * b[1]) + a[2] * b[2]
}

#[inline(always)]
fn cross(a: &V, b: &V) -> V {
    V::new(a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])
}

/// Whether the intervals of `p` and `q` projected on `axis` overlap (FCL's `project6`).
#[inline(always)]
fn overlap_on(axis: &V, p: &[V; 3], q: &[V; 3]) -> bool {
    let (p0, p1, p2) = (dot(axis, &p[0]), dot(axis, &p[1]), dot(axis, &p[2]));
    overlap_with(p0.min(p1).min(p2), p0.max(p1).max(p2), axis, q)
}

/// [`overlap_on`] with `p`'s interval `[min_p, max_p]` already projected.
#[inline(always)]
fn overlap_with(min_p: f64, max_p: f64, axis: &V, q: &[V; 3]) -> bool {
    let (q0, q1, q2) = (dot(axis, &q[0]), dot(axis, &q[1]), dot(axis, &q[2]));
    let max_q = q0.max(q1).max(q2);
    if min_p > max_q {
        return false;
    }
    let min_q = q0.min(q1).min(q2);
    min_q <= max_p
}

/// Do the closed triangles `a` and `b` intersect?
pub fn triangles_intersect(a: [V; 3], b: [V; 3]) -> bool {
    intersect(&a, &b)
}

/// The test, with both triangles already in one frame.
#[inline(always)]
pub(crate) fn intersect(a: &[V; 3], b: &[V; 3]) -> bool {
    intersect_prepared(&Prepared::new(a), b)
}

/// The first triangle's own part of the test, which does not depend on the
/// second: its corners relative to its first, its edges, its normal, and its
/// interval on the normal. A robot triangle is tested against many
/// environment triangles, so the traversal prepares each once (the same
/// arithmetic, so the same verdicts to the bit).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Prepared {
    o: V,
    p: [V; 3],
    e: [V; 3],
    n: V,
    n_min: f64,
    n_max: f64,
    /// Its corners share one z (`coplanar_in_z`).
    flat_z: bool,
}

impl Prepared {
    /// Like FCL, the coordinates are taken relative to `a[0]`, which keeps
    /// the cross products small for meshes far from the origin.
    #[inline(always)]
    pub fn new(a: &[V; 3]) -> Prepared {
        let o = a[0];
        let p = [V::zeros(), a[1] - o, a[2] - o];
        let e = [p[1] - p[0], p[2] - p[1], p[0] - p[2]];
        let n = cross(&e[0], &e[1]);
        let (p0, p1, p2) = (dot(&n, &p[0]), dot(&n, &p[1]), dot(&n, &p[2]));
        let flat_z = p[1][2] == 0.0 && p[2][2] == 0.0;
        Prepared { o, p, e, n, n_min: p0.min(p1).min(p2), n_max: p0.max(p1).max(p2), flat_z }
    }
}

/// [`intersect`] with the first triangle prepared.
#[inline(always)]
pub(crate) fn intersect_prepared(a: &Prepared, b: &[V; 3]) -> bool {
    let (o, p, e, n) = (a.o, &a.p, &a.e, &a.n);
    let q = [b[0] - o, b[1] - o, b[2] - o];
    // Both triangles in one plane z = c (an SE(2) robot's base on its
    // floor): every corner's z is then 0 here, the normals and the nine edge
    // cross products are (±0, ±0, k), every corner projects on them to ±0,
    // and none of those 11 axes can separate; only the in-plane ones below
    // can, so the others are skipped (the same verdict to the bit).
    let coplanar_in_z = a.flat_z && q[0][2] == 0.0 && q[1][2] == 0.0 && q[2][2] == 0.0;
    if !coplanar_in_z && !overlap_with(a.n_min, a.n_max, n, &q) {
        return false;
    }
    let f = [q[1] - q[0], q[2] - q[1], q[0] - q[2]];
    let m = cross(&f[0], &f[1]);
    if !coplanar_in_z {
        if !overlap_on(&m, p, &q) {
            return false;
        }
        for ei in e {
            for fj in &f {
                if !overlap_on(&cross(ei, fj), p, &q) {
                    return false;
                }
            }
        }
    }
    // In-plane edge normals: only these can separate coplanar triangles.
    for ei in e {
        if !overlap_on(&cross(ei, n), p, &q) {
            return false;
        }
    }
    for fj in &f {
        if !overlap_on(&cross(fj, &m), p, &q) {
            return false;
        }
    }
    // The 17 axes are complete for two proper triangles. A zero-area one
    // needs the axes its lost normal would have given.
    if is_zero(n) || is_zero(&m) {
        return !degenerate_separated(p, &q, n, &m, e, &f);
    }
    true
}

#[inline(always)]
fn is_zero(v: &V) -> bool {
    v[0] == 0.0 && v[1] == 0.0 && v[2] == 0.0
}

/// The longest of three edges (the direction of a collinear triangle).
fn longest(e: &[V; 3]) -> V {
    let mut best = e[0];
    for x in &e[1..] {
        if dot(x, x) > dot(&best, &best) {
            best = *x;
        }
    }
    best
}

/// The axes that complete the set when `p` (normal `n`, edges `e`) or `q`
/// (`m`, `f`) has zero area, i.e. is a segment or a point. They are the
/// facet normals of the Minkowski difference `p - q` that the 17 axes miss:
/// a segment's normal in a common plane, two segments' in-plane normals,
/// and the perpendicular or the line itself for parallel segments and
/// points. FCL stops before these, so it reports such pairs as touching
/// whenever their boxes overlap; here they are decided exactly.
fn degenerate_separated(p: &[V; 3], q: &[V; 3], n: &V, m: &V, e: &[V; 3], f: &[V; 3]) -> bool {
    let (da, db) = (longest(e), longest(f));
    // Any vertex difference: for parallel or point-like sets its part
    // across the common direction is the same for all.
    let w = q[0] - p[0];
    let separates = |axis: V| !overlap_on(&axis, p, q);
    let across = |d: &V| cross(d, &cross(&w, d));
    match (is_zero(n), is_zero(m)) {
        (true, false) => separates(cross(&da, m)),
        (false, true) => separates(cross(&db, n)),
        _ => match (is_zero(&da), is_zero(&db)) {
            (false, false) => {
                let c = cross(&da, &db);
                if is_zero(&c) {
                    separates(across(&da)) || separates(da)
                } else {
                    separates(cross(&da, &c)) || separates(cross(&db, &c))
                }
            }
            (false, true) => separates(across(&da)) || separates(da),
            (true, false) => separates(across(&db)) || separates(db),
            (true, true) => separates(w),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn v(x: f64, y: f64, z: f64) -> V {
        V::new(x, y, z)
    }

    /// Symmetric, and invariant under vertex order, as a boolean test must be.
    fn check(a: [V; 3], b: [V; 3], expected: bool) {
        for (x, y) in [(a, b), (b, a)] {
            for r in 0..3 {
                let xr = [x[r], x[(r + 1) % 3], x[(r + 2) % 3]];
                let xf = [x[(r + 1) % 3], x[r], x[(r + 2) % 3]];
                assert_eq!(triangles_intersect(xr, y), expected, "{xr:?} vs {y:?}");
                assert_eq!(triangles_intersect(xf, y), expected, "{xf:?} vs {y:?}");
            }
        }
    }

    fn unit_xy() -> [V; 3] {
        [v(0.0, 0.0, 0.0), v(1.0, 0.0, 0.0), v(0.0, 1.0, 0.0)]
    }

    #[test]
    fn crossing_triangles() {
        check(unit_xy(), [v(0.2, 0.2, -1.0), v(0.3, 0.2, 1.0), v(0.2, 0.3, 1.0)], true);
        // Interlocked like two chain links: each passes through the other.
        check(unit_xy(), [v(0.25, -0.5, -0.5), v(0.25, 0.8, 0.5), v(0.25, -0.5, 0.5)], true);
    }

    #[test]
    fn separated_triangles() {
        check(unit_xy(), [v(0.0, 0.0, 0.1), v(1.0, 0.0, 0.2), v(0.0, 1.0, 0.3)], false);
        // Crosses the plane, but beyond the hypotenuse: only an edge axis separates.
        check(unit_xy(), [v(0.6, 0.6, -1.0), v(0.7, 0.6, 1.0), v(0.6, 0.7, 1.0)], false);
        // Planes crossing, triangles not (a plate below the hypotenuse).
        check(unit_xy(), [v(2.0, 2.0, -1.0), v(2.0, 2.0, 1.0), v(3.0, -1.0, 0.0)], false);
    }

    #[test]
    fn touching_at_a_vertex_or_an_edge() {
        // Vertex on the face.
        check(unit_xy(), [v(0.2, 0.2, 0.0), v(0.3, 0.2, 1.0), v(0.2, 0.3, 1.0)], true);
        // Vertex on vertex.
        check(unit_xy(), [v(1.0, 0.0, 0.0), v(2.0, 0.0, 1.0), v(2.0, 1.0, 1.0)], true);
        // Shared edge, different planes.
        check(unit_xy(), [v(0.0, 0.0, 0.0), v(1.0, 0.0, 0.0), v(0.5, 0.0, 1.0)], true);
        // Edge across edge.
        check(unit_xy(), [v(0.5, -0.5, 0.0), v(0.5, 0.5, 0.0), v(0.5, 0.0, 1.0)], true);
        // Just apart.
        check(unit_xy(), [v(0.2, 0.2, 1e-9), v(0.3, 0.2, 1.0), v(0.2, 0.3, 1.0)], false);
    }

    #[test]
    fn coplanar_triangles() {
        check(unit_xy(), [v(0.5, 0.5, 0.0), v(-0.5, 0.2, 0.0), v(0.2, -0.5, 0.0)], true);
        // One inside the other.
        check(unit_xy(), [v(0.1, 0.1, 0.0), v(0.3, 0.1, 0.0), v(0.1, 0.3, 0.0)], true);
        // Identical (duplicate triangles).
        check(unit_xy(), unit_xy(), true);
        // Coplanar, apart across the hypotenuse.
        check(unit_xy(), [v(0.6, 0.6, 0.0), v(1.6, 0.6, 0.0), v(0.6, 1.6, 0.0)], false);
        // Coplanar, sharing a vertex only.
        check(unit_xy(), [v(1.0, 0.0, 0.0), v(2.0, 0.0, 0.0), v(1.0, -1.0, 0.0)], true);
    }

    #[test]
    fn zero_area_triangles() {
        // A collinear "triangle" (a segment) piercing the face.
        let needle = [v(0.25, 0.25, -1.0), v(0.25, 0.25, 1.0), v(0.25, 0.25, 0.5)];
        check(unit_xy(), needle, true);
        // The same segment beside the triangle: a plain plane-side test would hit.
        let beside = [v(0.75, 0.75, -1.0), v(0.75, 0.75, 1.0), v(0.75, 0.75, 0.5)];
        check(unit_xy(), beside, false);
        // Lying in a tilted plane above the face, reaching over it.
        check(unit_xy(), [v(-1.0, 0.2, 0.3), v(2.0, 0.2, 0.1), v(0.5, 0.2, 0.2)], false);
        // A point-like triangle on the face and above it.
        check(unit_xy(), [v(0.2, 0.2, 0.0); 3], true);
        check(unit_xy(), [v(0.2, 0.2, 0.1); 3], false);
    }

    #[test]
    fn both_degenerate() {
        let s1 = [v(-1.0, 0.0, 0.0), v(1.0, 0.0, 0.0), v(0.0, 0.0, 0.0)];
        // Skew segments crossing (touching) at the origin.
        check(s1, [v(0.0, -1.0, 0.0), v(0.0, 1.0, 0.0), v(0.0, 0.5, 0.0)], true);
        // Skew segments passing each other at distance 0.1.
        check(s1, [v(0.0, -1.0, 0.1), v(0.0, 1.0, 0.1), v(0.0, 0.5, 0.1)], false);
        // Coplanar segments: crossing, apart, and an "L" just not touching.
        check(s1, [v(0.5, -1.0, 0.0), v(0.5, 1.0, 0.0), v(0.5, 0.0, 0.0)], true);
        check(s1, [v(0.5, 0.5, 0.0), v(0.5, 1.0, 0.0), v(0.5, 0.7, 0.0)], false);
        check(s1, [v(1.5, 0.0, 0.0), v(1.5, 1.0, 0.0), v(1.5, 0.7, 0.0)], false);
        // Parallel segments: side by side, collinear apart, collinear overlapping.
        check(s1, [v(-1.0, 0.5, 0.0), v(1.0, 0.5, 0.0), v(0.0, 0.5, 0.0)], false);
        check(s1, [v(1.5, 0.0, 0.0), v(3.0, 0.0, 0.0), v(2.0, 0.0, 0.0)], false);
        check(s1, [v(0.5, 0.0, 0.0), v(3.0, 0.0, 0.0), v(2.0, 0.0, 0.0)], true);
        // Points against a segment: on it, beside it, on its line beyond it.
        check(s1, [v(0.3, 0.0, 0.0); 3], true);
        check(s1, [v(0.3, 0.1, 0.0); 3], false);
        check(s1, [v(1.3, 0.0, 0.0); 3], false);
        // Two points.
        check([v(1.0, 2.0, 3.0); 3], [v(1.0, 2.0, 3.0); 3], true);
        check([v(1.0, 2.0, 3.0); 3], [v(1.0, 2.0, 3.5); 3], false);
    }

    #[test]
    fn degenerate_against_proper_coplanar() {
        // A segment in the triangle's plane, parallel to no edge, passing the
        // right-angle corner: only the segment's own in-plane normal separates.
        check(unit_xy(), [v(-0.1, -0.5, 0.0), v(-0.5, -0.1, 0.0), v(-0.3, -0.3, 0.0)], false);
        check(unit_xy(), [v(0.5, -0.3, 0.0), v(-0.3, 0.5, 0.0), v(0.1, 0.1, 0.0)], true);
        // A point-like triangle in the plane, outside and inside.
        check(unit_xy(), [v(0.9, 0.9, 0.0); 3], false);
        check(unit_xy(), [v(0.2, 0.7, 0.0); 3], true);
    }

    // ---- independent reference for generic (non-coplanar) pairs

    /// Segment `s0 s1` against the triangle: `Some(hit)` when the answer is
    /// clear, `None` when within `tol` of a boundary (a near-degenerate input).
    fn segment_hits(s0: V, s1: V, t: &[V; 3], tol: f64) -> Option<bool> {
        let n = (t[1] - t[0]).cross(&(t[2] - t[0])).normalize();
        let (d0, d1) = (n.dot(&(s0 - t[0])), n.dot(&(s1 - t[0])));
        if d0.abs() < tol || d1.abs() < tol {
            return None;
        }
        if (d0 > 0.0) == (d1 > 0.0) {
            return Some(false);
        }
        let x = s0 + (s1 - s0) * (d0 / (d0 - d1));
        // Signed distances of x to the three edge lines, inside positive.
        let mut inside = true;
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            let d = n.cross(&(b - a)).normalize().dot(&(x - a));
            if d.abs() < tol {
                return None;
            }
            inside &= d > 0.0;
        }
        Some(inside)
    }

    fn reference(a: &[V; 3], b: &[V; 3]) -> Option<bool> {
        let tol = 1e-6;
        for t in [a, b] {
            let area2 = (t[1] - t[0]).cross(&(t[2] - t[0])).norm();
            let longest = (0..3).map(|k| (t[(k + 1) % 3] - t[k]).norm()).fold(0.0, f64::max);
            if area2 < 1e-3 * longest * longest {
                return None; // sliver: skip, as the reference cannot judge it
            }
        }
        let mut hit = false;
        for (x, y) in [(a, b), (b, a)] {
            for k in 0..3 {
                hit |= segment_hits(x[k], x[(k + 1) % 3], y, tol)?;
            }
        }
        Some(hit)
    }

    fn arb_tri() -> impl Strategy<Value = [V; 3]> {
        proptest::array::uniform9(-1.0f64..1.0)
            .prop_map(|c| [v(c[0], c[1], c[2]), v(c[3], c[4], c[5]), v(c[6], c[7], c[8])])
    }

    proptest! {
        // No regression files: they would land in the source tree.
        #![proptest_config(ProptestConfig { cases: 20_000, failure_persistence: None, ..ProptestConfig::default() })]
        #[test]
        fn agrees_with_edge_against_triangle_reference(a in arb_tri(), b in arb_tri()) {
            let expected = reference(&a, &b);
            prop_assume!(expected.is_some());
            prop_assert_eq!(triangles_intersect(a, b), expected.unwrap_or(false));
        }

        /// A zero-area triangle (a segment, as a repeated or a midpoint corner)
        /// against a triangle: the segment-triangle reference decides.
        #[test]
        fn segments_agree_with_reference(s in arb_tri(), b in arb_tri(), midpoint in any::<bool>()) {
            let third = if midpoint { (s[0] + s[1]) * 0.5 } else { s[1] };
            let seg = [s[0], s[1], third];
            let area2 = (b[1] - b[0]).cross(&(b[2] - b[0])).norm();
            let longest = (0..3).map(|k| (b[(k + 1) % 3] - b[k]).norm()).fold(0.0, f64::max);
            prop_assume!(area2 > 1e-3 * longest * longest);
            let expected = segment_hits(s[0], s[1], &b, 1e-6);
            prop_assume!(expected.is_some());
            prop_assert_eq!(triangles_intersect(seg, b), expected.unwrap_or(false));
            prop_assert_eq!(triangles_intersect(b, seg), expected.unwrap_or(false));
        }

        /// Shrinking one triangle towards a point: a hit of the small one must
        /// be a hit of the large one that contains it.
        #[test]
        fn monotone_under_containment(a in arb_tri(), b in arb_tri(), s in 0.0f64..1.0) {
            let c = (b[0] + b[1] + b[2]) / 3.0;
            let small = [c + (b[0] - c) * s, c + (b[1] - c) * s, c + (b[2] - c) * s];
            if triangles_intersect(a, small) {
                prop_assert!(triangles_intersect(a, b));
            }
        }
    }
}
