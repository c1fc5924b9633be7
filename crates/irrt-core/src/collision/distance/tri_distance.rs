//! Exact distance between two triangles, with the closest points.
//!
//! Two disjoint closed triangles have their closest points either on two
//! edges, or at a vertex of one and the interior of the other's face
//! (Gilbert & Foo's case analysis, used by PQP and FCL's `TriangleDistance`).
//! So the distance is the least of the nine edge–edge distances and of the
//! six vertex–face distances whose projection falls inside the face — unless
//! the triangles intersect, which the collision module's separating-axis
//! test decides (the same verdict as `collide`). A zero-area triangle is the
//! union of its edges: its face candidates are skipped, its edges suffice.
//!
//! An edge pair is accepted at once when the slab between its closest
//! points separates the triangles (the test of PQP / FCL), which settles
//! most pairs after a few edge pairs; otherwise every candidate is taken.

use nalgebra::Vector3;

use super::super::triangle;
use super::segment;

type Tri = [Vector3<f64>; 3];

/// Closest pair found so far: squared distance, point on `a`, point on `b`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Closest {
    pub dd: f64,
    pub p: Vector3<f64>,
    pub q: Vector3<f64>,
}

/// If `p` projects into the proper triangle `t` (unit normal `n`), the
/// squared distance to its face and the foot of the perpendicular.
#[inline(always)]
fn vertex_face(t: &Tri, n: &Vector3<f64>, p: &Vector3<f64>) -> Option<(f64, Vector3<f64>)> {
    let h = n.dot(&(p - t[0]));
    let foot = p - n * h;
    for k in 0..3 {
        let (a, b) = (&t[k], &t[(k + 1) % 3]);
        // Inside (or on) every edge's inward half-plane.
        if (b - a).cross(&(foot - a)).dot(n) < 0.0 {
            return None;
        }
    }
    Some((h * h, foot))
}

/// Unit normal of a triangle with a nonzero area.
#[inline(always)]
fn unit_normal(t: &Tri) -> Option<Vector3<f64>> {
    (t[1] - t[0]).cross(&(t[2] - t[0])).try_normalize(0.0)
}

/// Signed heights of `b`'s corners over `a`'s plane (unit normal `n`).
#[inline(always)]
fn heights(a: &Tri, n: &Vector3<f64>, b: &Tri) -> [f64; 3] {
    [n.dot(&(b[0] - a[0])), n.dot(&(b[1] - a[0])), n.dot(&(b[2] - a[0]))]
}

fn strictly_one_side(h: &[f64; 3]) -> bool {
    (h[0] > 0.0 && h[1] > 0.0 && h[2] > 0.0) || (h[0] < 0.0 && h[1] < 0.0 && h[2] < 0.0)
}

/// Squared distance and closest points of triangles `a` and `b`; 0 (and
/// some point pair of the two) when they touch.
pub(crate) fn triangle_distance(a: &Tri, b: &Tri) -> Closest {
    let mut best = Closest { dd: f64::INFINITY, p: a[0], q: b[0] };
    for i in 0..3 {
        for j in 0..3 {
            let (dd, p, q) = segment::closest_points(&a[i], &a[(i + 1) % 3], &b[j], &b[(j + 1) % 3]);
            if dd < best.dd {
                best = Closest { dd, p, q };
                // The slab between the planes through p and q normal to
                // q − p holds neither triangle's interior when both third
                // corners are outside it (the edges' points are, since p
                // and q are their closest points): then p, q are optimal.
                let v = q - p;
                if (a[(i + 2) % 3] - p).dot(&v) <= 0.0 && (b[(j + 2) % 3] - q).dot(&v) >= 0.0 {
                    return best;
                }
            }
        }
    }
    let (na, nb) = (unit_normal(a), unit_normal(b));
    // A plane with the other triangle strictly on one side separates them.
    let mut separated = false;
    if let Some(n) = na {
        separated |= strictly_one_side(&heights(a, &n, b));
        for q in b {
            if let Some((dd, foot)) = vertex_face(a, &n, q) {
                if dd < best.dd {
                    best = Closest { dd, p: foot, q: *q };
                }
            }
        }
    }
    if let Some(n) = nb {
        separated |= strictly_one_side(&heights(b, &n, a));
        for p in a {
            if let Some((dd, foot)) = vertex_face(b, &n, p) {
                if dd < best.dd {
                    best = Closest { dd, p: *p, q: foot };
                }
            }
        }
    }
    if best.dd > 0.0 && !separated && triangle::intersect(a, b) {
        best.dd = 0.0;
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::Rng;

    fn v(x: f64, y: f64, z: f64) -> Vector3<f64> {
        Vector3::new(x, y, z)
    }

    fn random_tri(rng: &mut Rng, c: Vector3<f64>, s: f64) -> Tri {
        let mut r = || c + v(rng.uniform(-s, s), rng.uniform(-s, s), rng.uniform(-s, s));
        [r(), r(), r()]
    }

    /// Dense sampling of both triangles (barycentric grid): an upper bound.
    fn sampled(a: &Tri, b: &Tri, n: usize) -> f64 {
        let pts = |t: &Tri| {
            let mut out = Vec::new();
            for i in 0..=n {
                for j in 0..=(n - i) {
                    let (u, w) = (i as f64 / n as f64, j as f64 / n as f64);
                    out.push(t[0] + (t[1] - t[0]) * u + (t[2] - t[0]) * w);
                }
            }
            out
        };
        let (pa, pb) = (pts(a), pts(b));
        pa.iter().flat_map(|p| pb.iter().map(move |q| (p - q).norm())).fold(f64::INFINITY, f64::min)
    }

    #[test]
    fn face_and_edge_cases() {
        let t = [v(0.0, 0.0, 0.0), v(4.0, 0.0, 0.0), v(0.0, 4.0, 0.0)];
        // A vertex above the face.
        let c = triangle_distance(&t, &[v(1.0, 1.0, 2.0), v(1.0, 2.0, 5.0), v(2.0, 1.0, 5.0)]);
        assert!((c.dd - 4.0).abs() < 1e-12 && (c.p - v(1.0, 1.0, 0.0)).norm() < 1e-12);
        // Piercing: zero.
        assert_eq!(triangle_distance(&t, &[v(1.0, 1.0, -1.0), v(1.0, 1.0, 1.0), v(2.0, 1.0, 1.0)]).dd, 0.0);
        // Coplanar, apart across the hypotenuse.
        let c = triangle_distance(&t, &[v(3.0, 3.0, 0.0), v(5.0, 3.0, 0.0), v(3.0, 5.0, 0.0)]);
        assert!((c.dd - 2.0).abs() < 1e-12, "{}", c.dd);
        // A degenerate triangle (segment) above the face.
        let c = triangle_distance(&t, &[v(1.0, 1.0, 3.0), v(2.0, 1.0, 3.0), v(2.0, 1.0, 3.0)]);
        assert!((c.dd - 9.0).abs() < 1e-12);
    }

    #[test]
    fn matches_sampling_and_witnesses_lie_on_the_triangles() {
        let mut rng = Rng::seed_from_u64(21);
        for k in 0..400 {
            let a = random_tri(&mut rng, v(0.0, 0.0, 0.0), 1.0);
            let off = v(rng.uniform(-2.0, 2.0), rng.uniform(-2.0, 2.0), rng.uniform(-2.0, 2.0));
            let b = random_tri(&mut rng, off, 1.0);
            let c = triangle_distance(&a, &b);
            let s = sampled(&a, &b, 40);
            assert!(c.dd.sqrt() <= s + 1e-12, "{k}: {} > sampled {s}", c.dd.sqrt());
            assert!(s - c.dd.sqrt() < 0.1, "{k}: {} far below sampled {s}", c.dd.sqrt());
            if c.dd > 0.0 {
                assert!(((c.p - c.q).norm_squared() - c.dd).abs() < 1e-12);
                assert!(!triangle::intersect(&a, &b));
                // The witnesses are on their triangles: distance to them ~0.
                assert!(triangle_distance(&a, &[c.p; 3]).dd < 1e-20);
                assert!(triangle_distance(&b, &[c.q; 3]).dd < 1e-20);
            } else {
                assert!(triangle::intersect(&a, &b));
            }
        }
    }
}
