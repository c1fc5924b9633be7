//! End-to-end tests: the tree query against the brute-force reference.

use super::testmesh;
use super::traversal::collide_with_inline_stack;
use super::*;
use crate::rng::Rng;
use nalgebra::{Quaternion, UnitQuaternion};

fn rotation(q: [f64; 4]) -> Matrix3<f64> {
    let [x, y, z, w] = q;
    UnitQuaternion::from_quaternion(Quaternion::new(w, x, y, z)).to_rotation_matrix().into_inner()
}

fn build(m: &TriMesh) -> Bvh {
    Bvh::build(m, "test").unwrap_or_else(|e| panic!("{e}"))
}

/// `collide` against `collide_brute_force` on `n` random poses in `[-reach, reach]^2 x [-zreach, zreach]`;
/// returns how many collided.
fn compare_on_random_poses(robot: &TriMesh, env: &TriMesh, n: usize, reach: f64, zreach: f64, seed: u64) -> usize {
    let (rb, eb) = (build(robot), build(env));
    let mut rng = Rng::seed_from_u64(seed);
    let mut hits = 0;
    for i in 0..n {
        let r = rotation(rng.unit_quaternion());
        let t = Vector3::new(rng.uniform(-reach, reach), rng.uniform(-reach, reach), rng.uniform(-zreach, zreach));
        let expected = collide_brute_force(robot, &r, &t, env);
        assert_eq!(collide(&rb, &r, &t, &eb), expected, "pose {i}: R {r:?} t {t:?}");
        // The per-thread stack path must agree too (used by deep trees), and
        // the portable build with the one chosen at run time.
        if i % 8 == 0 {
            assert_eq!(collide_with_inline_stack(&rb, &r, &t, &eb, 0, false), expected, "pose {i}, deep stack");
        }
        if i % 8 == 4 {
            assert_eq!(collide_with_inline_stack(&rb, &r, &t, &eb, usize::MAX, true), expected, "pose {i}, portable");
        }
        hits += expected as usize;
    }
    hits
}

#[test]
fn key_in_ring_matches_brute_force() {
    let env = testmesh::ring(1.0, 3.0, 0.4, 40, 10, 24, 7);
    let robot = testmesh::key(2.5, 0.2, 6, 4);
    let n = 6000;
    let hits = compare_on_random_poses(&robot, &env, n, 4.5, 1.5, 21);
    assert!(hits > n / 5 && hits < 4 * n / 5, "{hits} of {n} collide: want a mix");
}

#[test]
fn ring_against_ring_matches_brute_force() {
    // Two trees of similar size: both sides get split.
    let env = testmesh::ring(1.0, 3.0, 0.4, 24, 8, 12, 8);
    let robot = testmesh::ring(0.3, 1.2, 0.2, 16, 6, 6, 9);
    let n = 2000;
    let hits = compare_on_random_poses(&robot, &env, n, 4.5, 1.5, 22);
    assert!(hits > n / 10 && hits < 9 * n / 10, "{hits} of {n}");
}

#[test]
fn soups_match_brute_force() {
    let env = testmesh::soup(300, 10);
    let robot = testmesh::soup(40, 11);
    let n = 2000;
    let hits = compare_on_random_poses(&robot, &env, n, 1.5, 1.5, 23);
    assert!(hits > n / 10 && hits < 9 * n / 10, "{hits} of {n}");
}

/// A needle (zero-area triangle) alone can make a collision: the trees must
/// not lose it.
#[test]
fn zero_area_needle_alone_collides() {
    let needle = TriMesh::new(vec![[0.0, 0.0, -1.0], [0.0, 0.0, 1.0]], vec![[0, 1, 1]]);
    let plate = TriMesh::new(vec![[-1.0, -1.0, 0.0], [1.0, -1.0, 0.0], [0.0, 1.0, 0.0]], vec![[0, 1, 2]]);
    let (nb, pb) = (build(&needle), build(&plate));
    let id = Matrix3::identity();
    assert!(collide(&nb, &id, &Vector3::zeros(), &pb));
    assert!(collide(&pb, &id, &Vector3::zeros(), &nb));
    assert!(!collide(&nb, &id, &Vector3::new(0.0, 0.0, 1.5), &pb));
    assert!(!collide(&nb, &id, &Vector3::new(1.5, 0.0, 0.0), &pb));
    // Touching at the needle's tip counts.
    assert!(collide(&nb, &id, &Vector3::new(0.0, 0.0, 1.0), &pb));
}

#[test]
fn empty_meshes_never_collide() {
    let m = testmesh::key(2.5, 0.2, 6, 0);
    let (b, empty) = (build(&m), build(&TriMesh::default()));
    let id = Matrix3::identity();
    assert!(!collide(&b, &id, &Vector3::zeros(), &empty));
    assert!(!collide(&empty, &id, &Vector3::zeros(), &b));
    assert!(!collide_brute_force(&m, &id, &Vector3::zeros(), &TriMesh::default()));
    // And a mesh at its own place does collide with itself.
    assert!(collide(&b, &id, &Vector3::zeros(), &b));
}

#[test]
fn non_finite_pose_counts_as_colliding() {
    let (robot, env) = (build(&testmesh::key(2.5, 0.2, 6, 0)), build(&testmesh::ring(1.0, 3.0, 0.4, 40, 10, 0, 3)));
    let far = Vector3::new(100.0, 0.0, 0.0);
    assert!(!collide(&robot, &Matrix3::identity(), &far, &env));
    assert!(collide(&robot, &Matrix3::identity(), &Vector3::new(f64::NAN, 0.0, 0.0), &env));
    let mut r = Matrix3::identity();
    r[(1, 2)] = f64::INFINITY;
    assert!(collide(&robot, &r, &far, &env));
}

#[test]
fn shared_across_threads() {
    let env = std::sync::Arc::new(build(&testmesh::ring(1.0, 3.0, 0.4, 40, 10, 8, 3)));
    let robot = std::sync::Arc::new(build(&testmesh::key(2.5, 0.2, 6, 2)));
    let poses: Vec<(Matrix3<f64>, Vector3<f64>)> = {
        let mut rng = Rng::seed_from_u64(5);
        (0..400)
            .map(|_| {
                (
                    rotation(rng.unit_quaternion()),
                    Vector3::new(rng.uniform(-4.5, 4.5), rng.uniform(-4.5, 4.5), rng.uniform(-1.0, 1.0)),
                )
            })
            .collect()
    };
    let serial: Vec<bool> = poses.iter().map(|(r, t)| collide(&robot, r, t, &env)).collect();
    let handles: Vec<_> = (0..2)
        .map(|_| {
            let (env, robot, poses) = (env.clone(), robot.clone(), poses.clone());
            std::thread::spawn(move || poses.iter().map(|(r, t)| collide(&robot, r, t, &env)).collect::<Vec<bool>>())
        })
        .collect();
    for h in handles {
        assert_eq!(h.join().unwrap_or_else(|_| panic!("thread panicked")), serial);
    }
}

/// The last touching pair is remembered per thread across queries, whatever
/// the meshes: queries that alternate between two problems, and runs of
/// nearby poses (where the remembered pair often still touches), answer as
/// brute force does.
#[test]
fn remembered_pair_never_changes_a_verdict() {
    let problems = [
        (testmesh::key(2.5, 0.2, 6, 4), testmesh::ring(1.0, 3.0, 0.4, 40, 10, 24, 7)),
        (testmesh::soup(40, 11), testmesh::soup(300, 10)),
    ];
    let trees: Vec<(Bvh, Bvh)> = problems.iter().map(|(r, e)| (build(r), build(e))).collect();
    let mut rng = Rng::seed_from_u64(23);
    let (mut hits, n) = (0, 3000);
    for i in 0..n {
        let k = (i / 7) % 2; // runs of 7 queries on one problem
        let r = rotation(rng.unit_quaternion());
        let t = Vector3::new(rng.uniform(-4.5, 4.5), rng.uniform(-4.5, 4.5), rng.uniform(-1.5, 1.5));
        for step in 0..3 {
            let t = t + Vector3::new(0.01 * step as f64, 0.0, 0.0);
            let expected = collide_brute_force(&problems[k].0, &r, &t, &problems[k].1);
            assert_eq!(collide(&trees[k].0, &r, &t, &trees[k].1), expected, "query {i}.{step} on problem {k}");
            hits += expected as usize;
        }
    }
    assert!(hits > n / 5 && hits < 3 * n - n / 5, "{hits} of {}", 3 * n);
}

/// Trees fitted with every box on z (`Bvh::build_z_aligned`) answer as brute
/// force does: at turns about z, where the query tests boxes on 5 axes, and
/// at general poses, where it uses the 15. Both the robot's base and the
/// walls' lie in z = 0, so many pairs there are coplanar and touch at the
/// edge.
#[test]
fn z_aligned_trees_match_brute_force() {
    let env = testmesh::walls(40, 4.0, 1.0, 31);
    let robot = testmesh::walls(3, 0.6, 1.0, 32);
    let z_tree = |m: &TriMesh| Bvh::build_z_aligned(m, "test").unwrap_or_else(|e| panic!("{e}"));
    let (rz, ez) = (z_tree(&robot), z_tree(&env));
    let (rf, ef) = (build(&robot), build(&env));
    let mut rng = Rng::seed_from_u64(33);
    let (mut hits, n) = (0, 4000);
    for i in 0..n {
        let (sn, cs) = rng.uniform(-3.2, 3.2).sin_cos();
        let planar = Matrix3::new(cs, -sn, 0.0, sn, cs, 0.0, 0.0, 0.0, 1.0);
        let r = if i % 4 == 3 { rotation(rng.unit_quaternion()) } else { planar };
        let z = if i % 4 == 2 { rng.uniform(-1.0, 1.0) } else { 0.0 };
        let t = Vector3::new(rng.uniform(-4.5, 4.5), rng.uniform(-4.5, 4.5), z);
        let expected = collide_brute_force(&robot, &r, &t, &env);
        assert_eq!(collide(&rz, &r, &t, &ez), expected, "pose {i}: R {r:?} t {t:?}");
        assert_eq!(collide(&rf, &r, &t, &ef), expected, "pose {i}, free trees");
        if i % 8 == 4 {
            assert_eq!(collide_with_inline_stack(&rz, &r, &t, &ez, usize::MAX, true), expected, "pose {i}, portable");
        }
        // One z-aligned tree and one free: the 15-axis test.
        assert_eq!(collide(&rz, &r, &t, &ef), expected, "pose {i}, mixed trees");
        hits += expected as usize;
    }
    assert!(hits > n / 10 && hits < 9 * n / 10, "{hits} of {n}");
}
