//! GJK (Gilbert, Johnson, Keerthi 1988) between the two rectangles of a
//! pair of RSSs, as a sequence of lower bounds on their distance: the
//! closest point `v` of a simplex in the Minkowski difference A − B to the
//! origin gives a direction, and the gap between the rectangles'
//! projections on it bounds their distance from below (any direction
//! does). Each iteration adds the support point of A − B towards the
//! origin, so the directions approach the optimal one in a few steps,
//! where alternating projections between near-parallel rectangles creep
//! (by a factor cos²θ per round). Termination is finite for polytopes; the
//! bound is valid after any number of steps, so rounding can only cost
//! tightness, never correctness.

use nalgebra::Vector3;

use super::rss::Rss;

/// The vertex of `r`'s rectangle farthest along `u`.
#[inline(always)]
fn support(r: &Rss, u: &Vector3<f64>) -> Vector3<f64> {
    let s = if u.dot(&r.axes[0]) >= 0.0 { r.half[0] } else { -r.half[0] };
    let t = if u.dot(&r.axes[1]) >= 0.0 { r.half[1] } else { -r.half[1] };
    r.center + r.axes[0] * s + r.axes[1] * t
}

/// The point of segment `ab` nearest the origin, and whether `a` and `b`
/// are needed to express it.
#[inline(always)]
fn on_segment(a: &Vector3<f64>, b: &Vector3<f64>) -> (Vector3<f64>, [bool; 2]) {
    let ab = b - a;
    let t = -a.dot(&ab);
    if t <= 0.0 {
        return (*a, [true, false]);
    }
    let len2 = ab.norm_squared();
    if t >= len2 {
        return (*b, [false, true]);
    }
    (a + ab * (t / len2), [true, true])
}

/// The point of triangle `abc` nearest the origin (Ericson, "Real-Time
/// Collision Detection", 5.1.5), and the vertices it needs.
#[inline(always)]
fn on_triangle(a: &Vector3<f64>, b: &Vector3<f64>, c: &Vector3<f64>) -> (Vector3<f64>, [bool; 3]) {
    let (ab, ac) = (b - a, c - a);
    let (d1, d2) = (-ab.dot(a), -ac.dot(a));
    if d1 <= 0.0 && d2 <= 0.0 {
        return (*a, [true, false, false]);
    }
    let (d3, d4) = (-ab.dot(b), -ac.dot(b));
    if d3 >= 0.0 && d4 <= d3 {
        return (*b, [false, true, false]);
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return (a + ab * (d1 / (d1 - d3)), [true, true, false]);
    }
    let (d5, d6) = (-ab.dot(c), -ac.dot(c));
    if d6 >= 0.0 && d5 <= d6 {
        return (*c, [false, false, true]);
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return (a + ac * (d2 / (d2 - d6)), [true, false, true]);
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0 {
        return (b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6))), [false, true, true]);
    }
    let denom = va + vb + vc;
    if denom.abs() < f64::MIN_POSITIVE {
        // Degenerate (collinear): the best of its edges.
        let (p, m) = on_segment(a, b);
        let (q, n) = on_segment(a, c);
        return if p.norm_squared() <= q.norm_squared() { (p, [m[0], m[1], false]) } else { (q, [n[0], false, n[1]]) };
    }
    (a + ab * (vb / denom) + ac * (vc / denom), [true, true, true])
}

/// A simplex of up to four points of A − B.
struct Simplex {
    pts: [Vector3<f64>; 4],
    n: usize,
}

impl Simplex {
    /// Keep the points `keep` marks, in order.
    fn reduce(&mut self, keep: &[bool]) {
        let mut k = 0;
        for (i, &kept) in keep.iter().enumerate() {
            if kept {
                self.pts[k] = self.pts[i];
                k += 1;
            }
        }
        self.n = k;
    }

    /// The point of the simplex nearest the origin; the simplex reduced to
    /// the points it needs. `None` when the origin is inside (a
    /// tetrahedron containing it: the rectangles intersect).
    fn closest(&mut self) -> Option<Vector3<f64>> {
        let p = self.pts;
        match self.n {
            1 => Some(p[0]),
            2 => {
                let (v, keep) = on_segment(&p[0], &p[1]);
                self.reduce(&keep);
                Some(v)
            }
            3 => {
                let (v, keep) = on_triangle(&p[0], &p[1], &p[2]);
                self.reduce(&keep);
                Some(v)
            }
            _ => {
                // The faces whose plane separates the origin from the
                // opposite vertex (all four when the tetrahedron is flat).
                const FACES: [[usize; 4]; 4] = [[0, 1, 2, 3], [0, 1, 3, 2], [0, 2, 3, 1], [1, 2, 3, 0]];
                let mut best: Option<(f64, Vector3<f64>, [bool; 4])> = None;
                for [i, j, k, o] in FACES {
                    let n = (p[j] - p[i]).cross(&(p[k] - p[i]));
                    let (po, side_origin) = (p[o] - p[i], -n.dot(&p[i]));
                    let side_o = n.dot(&po);
                    let flat = side_o * side_o <= 1e-24 * n.norm_squared() * po.norm_squared();
                    if !flat && side_o * side_origin >= 0.0 {
                        continue;
                    }
                    let (v, m) = on_triangle(&p[i], &p[j], &p[k]);
                    let vv = v.norm_squared();
                    if best.is_none_or(|(b, _, _)| vv < b) {
                        let mut keep = [false; 4];
                        keep[i] = m[0];
                        keep[j] = m[1];
                        keep[k] = m[2];
                        best = Some((vv, v, keep));
                    }
                }
                let (_, v, keep) = best?;
                self.reduce(&keep);
                Some(v)
            }
        }
    }
}

/// A lower bound on the distance between the rectangles of `a` and `b`
/// (radii not subtracted), at least `gap`: GJK from the point `p − q`
/// (`p` on a's rectangle, `q` on b's), at most `steps` support points,
/// stopping once the bound reaches `limit`, the simplex is closer than
/// `limit` (the distance is below it: no bound could prune the pair), or
/// the bound is within a relative 1e-9 of the simplex's distance
/// (converged).
pub(crate) fn rect_gap(
    a: &Rss,
    b: &Rss,
    p: &Vector3<f64>,
    q: &Vector3<f64>,
    mut gap: f64,
    limit: f64,
    steps: usize,
) -> f64 {
    let mut s = Simplex { pts: [p - q; 4], n: 1 };
    let mut v = p - q;
    for _ in 0..steps {
        let vv = v.norm_squared();
        if vv <= 0.0 {
            break;
        }
        // The support point of A − B towards the origin: a's vertex along
        // −v minus b's along v; its projection on v̂ is the gap on v̂.
        let w = support(a, &-v) - support(b, &v);
        let wv = w.dot(&v);
        gap = gap.max(wv / vv.sqrt());
        if gap >= limit || vv - wv <= 1e-9 * vv {
            break;
        }
        s.pts[s.n] = w;
        s.n += 1;
        match s.closest() {
            // Closer than `limit` (an upper bound on the distance): the pair
            // cannot be pruned, and a tighter bound would only order it.
            Some(next) if next.norm_squared() >= limit * limit => v = next,
            _ => break,
        }
    }
    gap
}

#[cfg(test)]
mod tests {
    use super::super::segment::closest_points;
    use super::*;
    use crate::rng::Rng;
    use nalgebra::{Matrix3, Quaternion, UnitQuaternion};

    fn rotation(rng: &mut Rng) -> Matrix3<f64> {
        let [x, y, z, w] = rng.unit_quaternion();
        UnitQuaternion::from_quaternion(Quaternion::new(w, x, y, z)).to_rotation_matrix().into_inner()
    }

    fn rect(r: &Matrix3<f64>, center: Vector3<f64>, half: [f64; 2]) -> Rss {
        Rss {
            axes: [r.column(0).into_owned(), r.column(1).into_owned(), r.column(2).into_owned()],
            center,
            half,
            radius: 0.0,
        }
    }

    fn corners(r: &Rss) -> [Vector3<f64>; 4] {
        let (u, v) = (r.axes[0] * r.half[0], r.axes[1] * r.half[1]);
        [r.center - u - v, r.center + u - v, r.center + u + v, r.center - u + v]
    }

    /// Does an edge of `a` pass through `b`'s rectangle?
    fn pierces(a: &Rss, b: &Rss) -> bool {
        let c = corners(a);
        (0..4).any(|i| {
            let (e0, e1) = (c[i], c[(i + 1) % 4]);
            let (h0, h1) = ((e0 - b.center).dot(&b.axes[2]), (e1 - b.center).dot(&b.axes[2]));
            if h0 * h1 > 0.0 || h0 == h1 {
                return false;
            }
            let x = e0 + (e1 - e0) * (h0 / (h0 - h1)) - b.center;
            x.dot(&b.axes[0]).abs() <= b.half[0] && x.dot(&b.axes[1]).abs() <= b.half[1]
        })
    }

    /// The rectangles' distance by cases: 0 when one pierces the other,
    /// else the least of the 16 edge pairs and the 8 corners to the other
    /// rectangle.
    fn exact(a: &Rss, b: &Rss) -> Option<f64> {
        if pierces(a, b) || pierces(b, a) {
            return None;
        }
        let (ca, cb) = (corners(a), corners(b));
        let mut best = f64::INFINITY;
        for i in 0..4 {
            for j in 0..4 {
                best = best.min(closest_points(&ca[i], &ca[(i + 1) % 4], &cb[j], &cb[(j + 1) % 4]).0.sqrt());
            }
            best = best.min((b.nearest(&ca[i]) - ca[i]).norm()).min((a.nearest(&cb[i]) - cb[i]).norm());
        }
        Some(best)
    }

    /// A lower bound after any number of steps; the distance itself within
    /// a few steps, near-parallel pairs included.
    #[test]
    fn bounds_and_converges_to_the_rectangle_distance() {
        let mut rng = Rng::seed_from_u64(5);
        let mut steps = [0usize; 17];
        let (mut separate, mut pierced) = (0, 0);
        for i in 0..6000 {
            let ra = rotation(&mut rng);
            // A third of the pairs nearly parallel (a few degrees apart).
            let rb = if i % 3 == 0 {
                let w = Vector3::new(rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05));
                UnitQuaternion::from_scaled_axis(w).to_rotation_matrix().into_inner() * ra
            } else {
                rotation(&mut rng)
            };
            let mut center = || Vector3::new(rng.uniform(-1.5, 1.5), rng.uniform(-1.5, 1.5), rng.uniform(-1.5, 1.5));
            let (c0, c1) = (center(), center());
            let a = rect(&ra, c0, [rng.uniform(0.0, 1.0), rng.uniform(0.0, 1.0)]);
            let b = rect(&rb, c1, [rng.uniform(0.0, 1.0), rng.uniform(0.0, 1.0)]);
            let p = a.nearest(&b.center);
            let q = b.nearest(&p);
            let Some(want) = exact(&a, &b) else {
                pierced += 1;
                // Never a positive bound (it would stop at the first).
                assert!(rect_gap(&a, &b, &p, &q, f64::NEG_INFINITY, f64::MIN_POSITIVE, 16) <= 1e-12);
                continue;
            };
            separate += 1;
            // The limit just below the distance: only reaching it stops the
            // steps (the simplex is never closer).
            let limit = want * (1.0 - 1e-6) - 1e-12;
            let k = (0..=16)
                .find(|&k| {
                    let g = rect_gap(&a, &b, &p, &q, f64::NEG_INFINITY, limit, k);
                    assert!(g <= want + 1e-12, "{g} > {want} after {k} steps");
                    g >= limit
                })
                .unwrap_or_else(|| panic!("no convergence: {a:?} {b:?} {want}"));
            steps[k] += 1;
        }
        assert!(separate > 3000 && pierced > 100, "{separate} {pierced}");
        // Nearly all within 8 steps (the search's budget).
        assert!(steps[9..].iter().sum::<usize>() * 100 < separate, "{steps:?}");
    }
}
