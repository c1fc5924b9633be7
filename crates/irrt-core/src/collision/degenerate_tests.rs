//! Property tests of the whole checker (tree + triangle test) on degenerate
//! input: zero-area triangles (points, segments, repeated and collinear
//! corners), duplicate triangles, touching contacts, coordinates from 1e-60
//! to 1e60, against the exact integer reference of `exact.rs`.
//!
//! Corners are small integers (scaled by powers of two), for which every
//! product the separating-axis test forms is exact in f64, so the checker's
//! verdict must equal the reference's — in particular it never says "free"
//! for triangles that touch. Coordinates that are not finite, or outside
//! the range in which that arithmetic neither overflows nor underflows
//! (`TriMesh::validate`), are refused when the tree is built.

use nalgebra::{Matrix3, Vector3};
use proptest::prelude::*;

use super::exact::{triangles_meet, P};
use super::*;
use crate::error::IrrtError;

/// Corners on an even grid in [-8, 8]^3, so midpoints are grid points too.
fn corner() -> impl Strategy<Value = P> {
    proptest::array::uniform3(-4i64..=4).prop_map(|c| c.map(|x| 2 * x))
}

fn midpoint(a: &P, b: &P) -> P {
    [(a[0] + b[0]) / 2, (a[1] + b[1]) / 2, (a[2] + b[2]) / 2]
}

/// A triangle: proper, a point, a segment (repeated corner or midpoint), collinear.
fn triangle() -> impl Strategy<Value = [P; 3]> {
    prop_oneof![
        3 => proptest::array::uniform3(corner()),
        1 => corner().prop_map(|a| [a; 3]),
        1 => (corner(), corner()).prop_map(|(a, b)| [a, b, b]),
        1 => (corner(), corner()).prop_map(|(a, b)| [midpoint(&a, &b), a, b]),
        1 => (corner(), proptest::array::uniform3(-1i64..=1)).prop_map(|(a, s)| {
            let step = s.map(|x| 2 * x);
            [a, [a[0] + step[0], a[1] + step[1], a[2] + step[2]], [a[0] + 2 * step[0], a[1] + 2 * step[1], a[2] + 2 * step[2]]]
        }),
    ]
}

/// A second triangle, often sharing a corner, an edge or an edge midpoint with `a` (touching contacts).
fn partner(a: [P; 3]) -> impl Strategy<Value = [P; 3]> {
    (triangle(), 0usize..3, 0usize..4).prop_map(move |(b, i, how)| match how {
        0 => [a[i], b[1], b[2]],
        1 => [a[i], a[(i + 1) % 3], b[2]],
        2 => [midpoint(&a[i], &a[(i + 1) % 3]), b[1], b[2]],
        _ => b,
    })
}

fn pair() -> impl Strategy<Value = ([P; 3], [P; 3])> {
    triangle().prop_flat_map(|a| (Just(a), partner(a)))
}

fn mesh(tris: &[[P; 3]], scale: f64) -> TriMesh {
    let vertices = tris.iter().flatten().map(|p| p.map(|c| c as f64 * scale)).collect();
    TriMesh::new(vertices, (0..tris.len() as u32).map(|k| [3 * k, 3 * k + 1, 3 * k + 2]).collect())
}

fn built(m: &TriMesh) -> Bvh {
    Bvh::build(m, "test").unwrap_or_else(|e| panic!("{e}"))
}

fn collides(robot: &[[P; 3]], env: &[[P; 3]], scale: f64) -> bool {
    collide(&built(&mesh(robot, scale)), &Matrix3::identity(), &Vector3::zeros(), &built(&mesh(env, scale)))
}

fn expected(robot: &[[P; 3]], env: &[[P; 3]]) -> bool {
    robot.iter().any(|a| env.iter().any(|b| triangles_meet(a, b)))
}

/// The 24 rotations that map the integer grid onto itself (signed permutation matrices, det +1).
fn grid_rotation() -> impl Strategy<Value = [[i64; 3]; 3]> {
    (0usize..6, 0usize..8)
        .prop_map(|(perm, signs)| {
            let p = [[0, 1, 2], [0, 2, 1], [1, 0, 2], [1, 2, 0], [2, 0, 1], [2, 1, 0]][perm];
            let mut r = [[0i64; 3]; 3];
            for (row, &col) in p.iter().enumerate() {
                r[row][col] = if signs >> row & 1 == 1 { -1 } else { 1 };
            }
            r
        })
        .prop_filter("proper rotation", |r| {
            let det = r[0][0] * (r[1][1] * r[2][2] - r[1][2] * r[2][1])
                - r[0][1] * (r[1][0] * r[2][2] - r[1][2] * r[2][0])
                + r[0][2] * (r[1][0] * r[2][1] - r[1][1] * r[2][0]);
            det == 1
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 4000, failure_persistence: None, ..ProptestConfig::default() })]

    /// One triangle each, either role: the verdict is the exact one.
    #[test]
    fn degenerate_and_touching_pairs_get_the_exact_verdict((a, b) in pair()) {
        let exact = triangles_meet(&a, &b);
        prop_assert_eq!(collides(&[a], &[b], 1.0), exact, "robot {:?} env {:?}", a, b);
        prop_assert_eq!(collides(&[b], &[a], 1.0), exact, "robot {:?} env {:?}", b, a);
    }

    /// Small meshes with duplicate and zero-area triangles: the tree finds every contact.
    #[test]
    fn meshes_with_duplicates_get_the_exact_verdict(robot in proptest::collection::vec(triangle(), 1..5),
                                                    env in proptest::collection::vec(triangle(), 1..5), dup in any::<bool>()) {
        let (mut robot, mut env) = (robot, env);
        if dup {
            robot.push(robot[0]);
            robot.push([robot[0][2], robot[0][1], robot[0][0]]);
            env.extend_from_within(..);
        }
        prop_assert_eq!(collides(&robot, &env, 1.0), expected(&robot, &env), "robot {:?} env {:?}", robot, env);
    }

    /// Scaled by 2^k, every nonzero coordinate within [1e-50, 1e50] (the
    /// range meshes may use): scaling by a power of two is exact, so the
    /// verdict cannot change. (Beyond the range, products over- or
    /// underflow: at 2^341 and 2^-359 the test reported touching pairs
    /// free, which is why such meshes are refused.)
    #[test]
    fn huge_and_tiny_coordinates_keep_the_exact_verdict((a, b) in pair(), k in -166i32..=162) {
        let scale = 2f64.powi(k);
        prop_assert_eq!(collides(&[a], &[b], scale), triangles_meet(&a, &b), "scale 2^{} robot {:?} env {:?}", k, a, b);
    }

    /// A robot placed by a grid rotation and an integer translation: the pose
    /// arithmetic is exact too, and the reference sees the moved triangle.
    #[test]
    fn posed_robots_get_the_exact_verdict((a, b) in pair(), r in grid_rotation(), t in corner()) {
        let moved = a.map(|p| {
            let mut q = [0i64; 3];
            for (i, qi) in q.iter_mut().enumerate() {
                *qi = r[i][0] * p[0] + r[i][1] * p[1] + r[i][2] * p[2] + t[i];
            }
            q
        });
        let rot = Matrix3::from_fn(|i, j| r[i][j] as f64);
        let trans = Vector3::new(t[0] as f64, t[1] as f64, t[2] as f64);
        let hit = collide(&built(&mesh(&[a], 1.0)), &rot, &trans, &built(&mesh(&[b], 1.0)));
        prop_assert_eq!(hit, triangles_meet(&moved, &b), "robot {:?} at R {:?} t {:?}, env {:?}", a, r, t, b);
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 4000, failure_persistence: None, ..ProptestConfig::default() })]

    /// Both triangles in one plane z = c, where the triangle test skips the
    /// 11 axes that cannot separate them (an SE(2) robot's base on its
    /// floor); and z-aligned trees at a quarter turn about z, where the box
    /// test uses 5 axes: the exact verdict.
    #[test]
    fn pairs_coplanar_in_z_get_the_exact_verdict((a, b) in pair(), c in -4i64..=4, turn in 0usize..4) {
        let flat = |t: [P; 3]| t.map(|p| [p[0], p[1], 2 * c]);
        let (a, b) = (flat(a), flat(b));
        prop_assert_eq!(collides(&[a], &[b], 1.0), triangles_meet(&a, &b), "robot {:?} env {:?}", a, b);
        let (cs, sn) = [(1, 0), (0, 1), (-1, 0), (0, -1)][turn];
        let moved = a.map(|p| [cs * p[0] - sn * p[1], sn * p[0] + cs * p[1], p[2]]);
        let rot = Matrix3::new(cs as f64, -sn as f64, 0.0, sn as f64, cs as f64, 0.0, 0.0, 0.0, 1.0);
        let z_tree = |t: [P; 3]| Bvh::build_z_aligned(&mesh(&[t], 1.0), "test").unwrap_or_else(|e| panic!("{e}"));
        let hit = collide(&z_tree(a), &rot, &Vector3::zeros(), &z_tree(b));
        prop_assert_eq!(hit, triangles_meet(&moved, &b), "robot {:?} turned {}, env {:?}", a, turn, b);
    }
}

/// `Bvh::build` refuses `m` with InvalidMesh naming "env" and saying each of `says`.
fn refused(m: &TriMesh, says: &[&str]) {
    match Bvh::build(m, "env") {
        Err(IrrtError::InvalidMesh { name, message }) => {
            assert_eq!(name, "env");
            assert!(says.iter().all(|s| message.contains(s)), "{message}");
        }
        other => panic!("expected InvalidMesh for {m:?}, got {other:?}"),
    }
}

fn with_coordinate(c: f64) -> TriMesh {
    TriMesh::new(vec![[0.0; 3], [1.0, 0.0, 0.0], [0.0, c, 1.0]], vec![[0, 1, 2]])
}

#[test]
fn non_finite_coordinates_are_refused_when_the_tree_is_built() {
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        refused(&with_coordinate(bad), &["vertex 2", "not finite"]);
    }
}

#[test]
fn coordinates_outside_the_exact_range_are_refused_when_the_tree_is_built() {
    for ok in [MAX_COORDINATE, -MAX_COORDINATE, MIN_COORDINATE, -MIN_COORDINATE, 0.0, -0.0] {
        assert!(Bvh::build(&with_coordinate(ok), "env").is_ok(), "{ok} is in range");
    }
    for bad in [1.0000001 * MAX_COORDINATE, -1e300, 0.9999999 * MIN_COORDINATE, 1e-300, -5e-324] {
        refused(&with_coordinate(bad), &["vertex 2", "1e50"]);
    }
}

/// The pair strategy makes the property tests meaningful: touching pairs,
/// apart pairs and degenerate triangles all occur often.
#[test]
fn the_generated_pairs_mix_contacts_and_misses() {
    use proptest::strategy::ValueTree;
    use proptest::test_runner::TestRunner;
    let mut runner = TestRunner::deterministic();
    let (mut meet, mut degenerate_meet, n) = (0, 0, 2000);
    for _ in 0..n {
        let (a, b) = pair().new_tree(&mut runner).map(|t| t.current()).unwrap_or_else(|e| panic!("{e}"));
        let zero_area = |t: &[P; 3]| {
            let (u, v) = (
                [t[1][0] - t[0][0], t[1][1] - t[0][1], t[1][2] - t[0][2]],
                [t[2][0] - t[0][0], t[2][1] - t[0][1], t[2][2] - t[0][2]],
            );
            [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]] == [0, 0, 0]
        };
        if triangles_meet(&a, &b) {
            meet += 1;
            degenerate_meet += (zero_area(&a) || zero_area(&b)) as usize;
        }
    }
    assert!(meet > n / 5 && meet < 4 * n / 5, "{meet} of {n} pairs meet");
    assert!(degenerate_meet > n / 20, "{degenerate_meet} meeting pairs have a zero-area triangle");
}
