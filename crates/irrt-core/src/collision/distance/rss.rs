//! Rectangle swept spheres (RSS; Larsen, Gottschalk, Lin, Manocha, "Fast
//! proximity queries with swept sphere volumes", ICRA 2000): the points
//! within `radius` of a rectangle. Thin, and rounded where boxes have
//! corners, they bound distance much more tightly than boxes.
//!
//! Fit: the rectangle lies in the plane of the two longest axes of a frame
//! (the node's OBB axes, as FCL's OBBRSS shares them), the radius is half
//! the thickness along the third, and the rectangle is shrunk as far as
//! the rounded rim still covers every point: a point at height z may lie
//! up to `sqrt(r² − z²)` outside the rectangle (each side first set from
//! its own axis, then grown where a point beyond a corner is out of reach).
//!
//! Distance: a lower bound on the distance between two RSS: the largest
//! gap between the two volumes' projections on a few directions (any
//! direction gives a lower bound; the distance is the largest such gap).
//! The directions: both face normals, and the line between the
//! rectangles' near points after three rounds of alternating projection.
//! In a search limited to a band (the contact force's), a bound still
//! below the limit whose near points are not (so the pair might yet be
//! pruned) is refined by GJK on the two rectangles (`rect_gjk`), which
//! reaches their exact distance, as PQP's `RectDist` computes it, in a few
//! steps.

use nalgebra::{Matrix3, Vector3};

use super::rect_gjk::rect_gap;

/// `center + s·axes[0] + t·axes[1]` for `|s| ≤ half[0]`, `|t| ≤ half[1]`,
/// swept by a ball of `radius`; `axes[2]` is the rectangle's normal.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Rss {
    pub axes: [Vector3<f64>; 3],
    pub center: Vector3<f64>,
    pub half: [f64; 2],
    pub radius: f64,
}

impl Rss {
    /// The RSS around `points` in the frame `axes` (orthonormal columns,
    /// in any order: the thinnest becomes the normal).
    pub fn fit(axes: &Matrix3<f64>, points: &[Vector3<f64>]) -> Rss {
        let cols = [axes.column(0).into_owned(), axes.column(1).into_owned(), axes.column(2).into_owned()];
        let local: Vec<Vector3<f64>> = points.iter().map(|p| axes.tr_mul(p)).collect();
        let (mut lo, mut hi) = (Vector3::repeat(f64::INFINITY), Vector3::repeat(f64::NEG_INFINITY));
        for s in &local {
            lo = lo.inf(s);
            hi = hi.sup(s);
        }
        if local.is_empty() {
            return Rss {
                axes: [Vector3::x(), Vector3::y(), Vector3::z()],
                center: Vector3::zeros(),
                half: [0.0; 2],
                radius: 0.0,
            };
        }
        let extent = hi - lo;
        // The normal along the thinnest extent, the others in order.
        let k = (0..3).min_by(|&i, &j| extent[i].total_cmp(&extent[j])).unwrap_or(2);
        let (i, j) = ((k + 1) % 3, (k + 2) % 3);
        let radius = 0.5 * extent[k];
        let zc = 0.5 * (lo[k] + hi[k]);
        let slack: Vec<f64> = local.iter().map(|s| (radius * radius - (s[k] - zc).powi(2)).max(0.0).sqrt()).collect();
        // Each axis alone: the rectangle's side may stop `slack` short of a point.
        let range = |axis: usize| {
            let hi = local.iter().zip(&slack).map(|(s, r)| s[axis] - r).fold(f64::NEG_INFINITY, f64::max);
            let lo = local.iter().zip(&slack).map(|(s, r)| s[axis] + r).fold(f64::INFINITY, f64::min);
            // An empty range means any value in it serves: a zero-width side.
            if lo <= hi {
                [lo, hi]
            } else {
                [0.5 * (lo + hi); 2]
            }
        };
        let (mut xr, mut yr) = (range(i), range(j));
        // A point beyond a corner may still be out of reach: grow the side
        // that needs less (growing never uncovers a point covered before).
        for (s, r) in local.iter().zip(&slack) {
            let out = |v: f64, [lo, hi]: [f64; 2]| (lo - v).max(v - hi).max(0.0);
            let (dx, dy) = (out(s[i], xr), out(s[j], yr));
            if dx * dx + dy * dy <= r * r {
                continue;
            }
            let gx = dx - (r * r - dy * dy).max(0.0).sqrt();
            let gy = dy - (r * r - dx * dx).max(0.0).sqrt();
            let grow = |v: f64, range: &mut [f64; 2], g: f64| {
                if v > range[1] {
                    range[1] += g;
                } else {
                    range[0] -= g;
                }
            };
            if gx <= gy {
                grow(s[i], &mut xr, gx);
            } else {
                grow(s[j], &mut yr, gy);
            }
        }
        let ([xa, xb], [ya, yb]) = (xr, yr);
        let mut mid = Vector3::zeros();
        mid[i] = 0.5 * (xa + xb);
        mid[j] = 0.5 * (ya + yb);
        mid[k] = zc;
        // A few ulps of the coordinates' magnitude against rounding in the
        // projections and in the frame change.
        let pad = 1e-12 * lo.abs().sup(&hi.abs()).max();
        let n = cols[i].cross(&cols[j]);
        Rss {
            axes: [cols[i], cols[j], n],
            center: axes * mid,
            half: [0.5 * (xb - xa), 0.5 * (yb - ya)],
            radius: radius + pad,
        }
    }

    /// Moved by `x ↦ rot·x + trans`.
    #[inline(always)]
    pub fn moved(&self, rot: &Matrix3<f64>, trans: &Vector3<f64>) -> Rss {
        Rss {
            axes: [rot * self.axes[0], rot * self.axes[1], rot * self.axes[2]],
            center: rot * self.center + trans,
            half: self.half,
            radius: self.radius,
        }
    }

    /// The point of the rectangle nearest `p`.
    #[inline(always)]
    pub(super) fn nearest(&self, p: &Vector3<f64>) -> Vector3<f64> {
        let d = p - self.center;
        let s = d.dot(&self.axes[0]).clamp(-self.half[0], self.half[0]);
        let t = d.dot(&self.axes[1]).clamp(-self.half[1], self.half[1]);
        self.center + self.axes[0] * s + self.axes[1] * t
    }

    /// Half the width of the rectangle's projection on unit `w`.
    #[inline(always)]
    fn reach(&self, w: &Vector3<f64>) -> f64 {
        self.half[0] * w.dot(&self.axes[0]).abs() + self.half[1] * w.dot(&self.axes[1]).abs()
    }

    /// Size for choosing which node of a pair to split: the half diagonal
    /// plus the radius.
    #[inline(always)]
    pub fn size(&self) -> f64 {
        self.half[0] * self.half[0] + self.half[1] * self.half[1] + self.radius * self.radius
    }
}

/// GJK steps a band-limited query may spend on a bound below its limit
/// (`lower_bound`'s `refine`): nearly every pair converges within 8.
pub(crate) const REFINE_STEPS: usize = 8;

/// The gap between the projections of `a` and `b` (centres `d` apart) on
/// the line through `p` and `q`; −∞ when they coincide (no direction).
#[inline(always)]
fn gap_along(a: &Rss, b: &Rss, d: &Vector3<f64>, p: &Vector3<f64>, q: &Vector3<f64>) -> f64 {
    let w = q - p;
    let len2 = w.norm_squared();
    if len2 > 0.0 {
        let w = w * (1.0 / len2.sqrt());
        d.dot(&w).abs() - a.reach(&w) - b.reach(&w)
    } else {
        f64::NEG_INFINITY
    }
}

/// Near points of the two rectangles: three rounds of alternating
/// projection from `b`'s centre (fewer measured looser bounds and slower
/// queries near contact).
#[inline(always)]
fn near_points(a: &Rss, b: &Rss) -> (Vector3<f64>, Vector3<f64>) {
    let p = a.nearest(&b.center);
    let q = b.nearest(&p);
    let p = a.nearest(&q);
    let q = b.nearest(&p);
    (a.nearest(&q), q)
}

/// A lower bound on the distance between `a` and `b` (same frame), 0 when
/// they may touch. Once the cheap directions (the normals) show it is at
/// least `limit`, that is returned without the others; while it is below
/// and the near points found are not, up to `refine` GJK steps tighten it.
#[inline(always)]
pub(crate) fn lower_bound(a: &Rss, b: &Rss, limit: f64, refine: usize) -> f64 {
    let d = b.center - a.center;
    let radii = a.radius + b.radius;
    // Along a's normal (a's rectangle projects to a point).
    let g_a = d.dot(&a.axes[2]).abs() - b.reach(&a.axes[2]);
    let g_b = d.dot(&b.axes[2]).abs() - a.reach(&b.axes[2]);
    let mut gap = g_a.max(g_b);
    if gap - radii >= limit {
        return gap - radii;
    }
    // Along the line between near points.
    let (p, q) = near_points(a, b);
    gap = gap.max(gap_along(a, b, &d, &p, &q));
    if refine > 0 && gap - radii < limit && (p - q).norm() - radii >= limit {
        // The pair might be pruned (its near points are at least `limit`
        // apart), and a loose bound would keep it and its subtrees in the
        // search. Near-parallel rectangles make alternating projections
        // creep; GJK from the same points converges in a few steps.
        gap = rect_gap(a, b, &p, &q, gap, limit + radii, refine);
    }
    (gap - radii).max(0.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::Rng;
    use nalgebra::{Quaternion, UnitQuaternion};

    fn rotation(rng: &mut Rng) -> Matrix3<f64> {
        let [x, y, z, w] = rng.unit_quaternion();
        UnitQuaternion::from_quaternion(Quaternion::new(w, x, y, z)).to_rotation_matrix().into_inner()
    }

    fn contains(r: &Rss, p: &Vector3<f64>) -> bool {
        (r.nearest(p) - p).norm() <= r.radius * (1.0 + 1e-12) + 1e-12
    }

    fn cloud(rng: &mut Rng, n: usize) -> Vec<Vector3<f64>> {
        let rot = rotation(rng);
        let c = Vector3::new(rng.uniform(-3.0, 3.0), rng.uniform(-3.0, 3.0), rng.uniform(-3.0, 3.0));
        let s = Vector3::new(rng.uniform(0.0, 2.0), rng.uniform(0.0, 1.0), rng.uniform(0.0, 0.3));
        (0..n)
            .map(|_| {
                c + rot * Vector3::new(rng.uniform(-s[0], s[0]), rng.uniform(-s[1], s[1]), rng.uniform(-s[2], s[2]))
            })
            .collect()
    }

    #[test]
    fn fit_contains_its_points() {
        let mut rng = Rng::seed_from_u64(31);
        for _ in 0..500 {
            let n = 1 + (rng.uniform(0.0, 30.0) as usize);
            let pts = cloud(&mut rng, n);
            let r = Rss::fit(&rotation(&mut rng), &pts);
            assert!(pts.iter().all(|p| contains(&r, p)), "{r:?}");
            assert!((r.axes[0].cross(&r.axes[1]) - r.axes[2]).norm() < 1e-12);
        }
    }

    /// The bound never exceeds the distance between the point sets.
    #[test]
    fn bound_is_conservative_and_tight_far_away() {
        let mut rng = Rng::seed_from_u64(32);
        let (mut positive, mut tightened) = (0, 0);
        for _ in 0..2000 {
            let (pa, pb) = (cloud(&mut rng, 20), cloud(&mut rng, 20));
            let (ra, rb) = (Rss::fit(&rotation(&mut rng), &pa), Rss::fit(&rotation(&mut rng), &pb));
            let lb = lower_bound(&ra, &rb, f64::INFINITY, 0);
            assert!(lower_bound(&ra, &rb, 0.0, 0) <= lb);
            let exact = pa.iter().flat_map(|p| pb.iter().map(move |q| (p - q).norm())).fold(f64::INFINITY, f64::min);
            // GJK steps only tighten it, and it stays a lower bound (it runs
            // when the bound is below the limit and the near points of the
            // projections are not: limits between the two).
            let (p, q) = near_points(&ra, &rb);
            let upper = (p - q).norm() - ra.radius - rb.radius;
            for limit in [0.5 * (lb + upper), upper, exact] {
                let (plain, refined) = (lower_bound(&ra, &rb, limit, 0), lower_bound(&ra, &rb, limit, REFINE_STEPS));
                assert!(plain <= refined, "{plain} > {refined}");
                assert!(refined <= exact + 1e-12, "{refined} > {exact}");
                tightened += (refined > plain) as usize;
            }
            positive += (lb > 0.0) as usize;
            // Symmetric enough in use; far apart it is close to the truth.
            let far = Vector3::new(50.0, 0.0, 0.0);
            let rb2 = rb.moved(&Matrix3::identity(), &far);
            let exact2 =
                pa.iter().flat_map(|p| pb.iter().map(move |q| (p - (q + far)).norm())).fold(f64::INFINITY, f64::min);
            let lb2 = lower_bound(&ra, &rb2, f64::INFINITY, 0);
            assert!(lb2 <= exact2 + 1e-12 && lb2 > 0.8 * exact2, "{lb2} vs {exact2}");
        }
        assert!(positive > 200 && tightened > 100, "{positive} {tightened}");
    }
}
