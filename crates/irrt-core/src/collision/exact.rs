//! An exact reference for the tests: do two closed triangles with integer
//! corners intersect? Degenerate ones (segments, points) included.
//!
//! Independent of the separating-axis test it checks: it uses the classic
//! lemma that two triangles meet iff an edge of one meets the other (a
//! degenerate triangle is the union of its edges), and decides each
//! edge-against-triangle or edge-against-edge case with exact orientation
//! predicates in `i128` (corners up to 2^40 in magnitude). Coplanar cases
//! go to 2D: a proper triangle's plane is projected along its normal's
//! largest component (one-to-one there); a set of coplanar segments meets
//! iff it meets in all three coordinate projections (one of them is
//! one-to-one on their common plane, and none can lose an intersection).

pub type P = [i64; 3];

fn d(a: &P, b: &P) -> [i128; 3] {
    [(b[0] - a[0]) as i128, (b[1] - a[1]) as i128, (b[2] - a[2]) as i128]
}

fn cross(u: &[i128; 3], v: &[i128; 3]) -> [i128; 3] {
    [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]
}

fn dot(u: &[i128; 3], v: &[i128; 3]) -> i128 {
    u[0] * v[0] + u[1] * v[1] + u[2] * v[2]
}

/// Sign of the volume of (a, b, c, p): which side of plane abc p is on.
fn orient3d(a: &P, b: &P, c: &P, p: &P) -> i128 {
    dot(&cross(&d(a, b), &d(a, c)), &d(a, p)).signum()
}

/// A point dropped to 2D by leaving out coordinate `drop`.
type Q = [i128; 2];

fn project(p: &P, drop: usize) -> Q {
    let (i, j) = [(1, 2), (2, 0), (0, 1)][drop];
    [p[i] as i128, p[j] as i128]
}

fn orient2d(a: &Q, b: &Q, c: &Q) -> i128 {
    ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])).signum()
}

/// `p`, collinear with segment `ab`, lies within it.
fn within(a: &Q, b: &Q, p: &Q) -> bool {
    (0..2).all(|k| a[k].min(b[k]) <= p[k] && p[k] <= a[k].max(b[k]))
}

/// Closed 2D segments (possibly points) meet.
fn segments_meet_2d(p0: &Q, p1: &Q, q0: &Q, q1: &Q) -> bool {
    let (d1, d2) = (orient2d(q0, q1, p0), orient2d(q0, q1, p1));
    let (d3, d4) = (orient2d(p0, p1, q0), orient2d(p0, p1, q1));
    if d1 * d2 < 0 && d3 * d4 < 0 {
        return true;
    }
    (d1 == 0 && within(q0, q1, p0))
        || (d2 == 0 && within(q0, q1, p1))
        || (d3 == 0 && within(p0, p1, q0))
        || (d4 == 0 && within(p0, p1, q1))
}

/// Closed 3D segments (possibly points) meet.
fn segments_meet(p0: &P, p1: &P, q0: &P, q1: &P) -> bool {
    orient3d(p0, p1, q0, q1) == 0
        && (0..3).all(|k| segments_meet_2d(&project(p0, k), &project(p1, k), &project(q0, k), &project(q1, k)))
}

fn normal(t: &[P; 3]) -> [i128; 3] {
    cross(&d(&t[0], &t[1]), &d(&t[0], &t[2]))
}

/// The coordinate to leave out so that the plane of `n` projects one to one.
fn drop_axis(n: &[i128; 3]) -> usize {
    (0..3).max_by_key(|&k| n[k].abs()).unwrap_or(2)
}

/// `p` in the closed proper triangle `t`, all in one plane.
fn in_triangle_coplanar(t: &[P; 3], p: &P) -> bool {
    let k = drop_axis(&normal(t));
    let (a, b, c, q) = (project(&t[0], k), project(&t[1], k), project(&t[2], k), project(p, k));
    let s = [orient2d(&a, &b, &q), orient2d(&b, &c, &q), orient2d(&c, &a, &q)];
    !(s.iter().any(|&x| x > 0) && s.iter().any(|&x| x < 0))
}

/// The closed segment `s0 s1` meets the closed proper triangle `t`.
fn segment_meets_triangle(s0: &P, s1: &P, t: &[P; 3]) -> bool {
    let (o0, o1) = (orient3d(&t[0], &t[1], &t[2], s0), orient3d(&t[0], &t[1], &t[2], s1));
    if o0 * o1 > 0 {
        return false;
    }
    if o0 == 0 && o1 == 0 {
        let k = drop_axis(&normal(t));
        let (a, b) = (project(s0, k), project(s1, k));
        return in_triangle_coplanar(t, s0)
            || in_triangle_coplanar(t, s1)
            || (0..3).any(|e| segments_meet_2d(&a, &b, &project(&t[e], k), &project(&t[(e + 1) % 3], k)));
    }
    if o0 == 0 {
        return in_triangle_coplanar(t, s0);
    }
    if o1 == 0 {
        return in_triangle_coplanar(t, s1);
    }
    // The segment crosses the plane at one interior point: inside iff the
    // line passes every edge on the same side.
    let v = [orient3d(s0, s1, &t[0], &t[1]), orient3d(s0, s1, &t[1], &t[2]), orient3d(s0, s1, &t[2], &t[0])];
    !(v.iter().any(|&x| x > 0) && v.iter().any(|&x| x < 0))
}

/// The closed segment meets the closed triangle `t` (which may be degenerate).
fn segment_meets(s0: &P, s1: &P, t: &[P; 3]) -> bool {
    if normal(t) != [0, 0, 0] {
        return segment_meets_triangle(s0, s1, t);
    }
    (0..3).any(|e| segments_meet(s0, s1, &t[e], &t[(e + 1) % 3]))
}

/// Do the closed triangles `a` and `b` (either may be degenerate) intersect?
pub fn triangles_meet(a: &[P; 3], b: &[P; 3]) -> bool {
    (0..3).any(|e| segment_meets(&a[e], &a[(e + 1) % 3], b)) || (0..3).any(|e| segment_meets(&b[e], &b[(e + 1) % 3], a))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_reference_decides_textbook_cases() {
        let t = [[0, 0, 0], [4, 0, 0], [0, 4, 0]];
        assert!(triangles_meet(&t, &[[1, 1, -1], [1, 1, 1], [2, 1, 1]]), "piercing");
        assert!(!triangles_meet(&t, &[[3, 3, -1], [3, 3, 1], [4, 3, 1]]), "beyond the hypotenuse");
        assert!(triangles_meet(&t, &[[4, 0, 0], [5, 0, 1], [5, 1, 1]]), "vertex on vertex");
        assert!(triangles_meet(&t, &[[2, 2, 0]; 3]), "a point on the hypotenuse");
        assert!(!triangles_meet(&t, &[[3, 3, 0]; 3]), "a point beside it, in its plane");
        assert!(triangles_meet(&t, &[[-1, 1, 0], [5, 1, 0], [2, 1, 0]]), "a coplanar segment across it");
        assert!(triangles_meet(&t, &[[-1, 5, 0], [5, -1, 0], [2, 2, 0]]), "a coplanar segment through the hypotenuse");
        assert!(!triangles_meet(&t, &[[-1, 6, 0], [6, -1, 0], [6, -1, 0]]), "a coplanar segment past the hypotenuse");
        let s = [[-2, 0, 0], [2, 0, 0], [2, 0, 0]];
        assert!(triangles_meet(&s, &[[0, -2, 0], [0, 2, 0], [0, 2, 0]]), "crossing segments");
        assert!(!triangles_meet(&s, &[[0, -2, 1], [0, 2, 1], [0, 2, 1]]), "skew segments");
        assert!(!triangles_meet(&s, &[[3, 0, 0], [5, 0, 0], [4, 0, 0]]), "collinear, apart");
        assert!(triangles_meet(&s, &[[2, 0, 0], [5, 0, 0], [4, 0, 0]]), "collinear, touching");
        assert!(triangles_meet(&[[1, 2, 3]; 3], &[[1, 2, 3]; 3]) && !triangles_meet(&[[1, 2, 3]; 3], &[[1, 2, 4]; 3]));
    }
}
