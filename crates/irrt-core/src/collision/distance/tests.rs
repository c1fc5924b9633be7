//! The tree queries against brute force over every triangle pair.

use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};

use super::super::pose::Pose;
use super::super::{collide, testmesh, Bvh, TriMesh};
use super::tri_distance::triangle_distance;
use super::*;
use crate::rng::Rng;

fn rotation(q: [f64; 4]) -> Matrix3<f64> {
    let [x, y, z, w] = q;
    UnitQuaternion::from_quaternion(Quaternion::new(w, x, y, z)).to_rotation_matrix().into_inner()
}

fn trees(m: &TriMesh) -> (Bvh, DistanceTree) {
    let b = Bvh::build(m, "test").unwrap_or_else(|e| panic!("{e}"));
    let t = DistanceTree::from_bvh(&b);
    (b, t)
}

/// Every pair, in the robot frame as the query does.
fn brute_force(robot: &TriMesh, r: &Matrix3<f64>, t: &Vector3<f64>, env: &TriMesh) -> f64 {
    let pose = Pose::new(r, t);
    let env_tris: Vec<[Vector3<f64>; 3]> =
        (0..env.triangles.len()).map(|i| pose.env_tri_to_robot(&env.corners(i).map(Vector3::from))).collect();
    let mut best = f64::INFINITY;
    for i in 0..robot.triangles.len() {
        let p = robot.corners(i).map(Vector3::from);
        for q in &env_tris {
            best = best.min(triangle_distance(&p, q).dd);
        }
    }
    best.sqrt()
}

fn compare(robot: &TriMesh, env: &TriMesh, n: usize, reach: f64, seed: u64) -> (usize, usize) {
    let ((rb, rt), (eb, et)) = (trees(robot), trees(env));
    let mut rng = Rng::seed_from_u64(seed);
    let (mut touching, mut close) = (0, 0);
    for i in 0..n {
        let r = rotation(rng.unit_quaternion());
        let t = Vector3::new(
            rng.uniform(-reach, reach),
            rng.uniform(-reach, reach),
            rng.uniform(-0.5 * reach, 0.5 * reach),
        );
        let want = brute_force(robot, &r, &t, env);
        let got = distance(&rt, &r, &t, &et).unwrap_or_else(|| panic!("pose {i}: no answer"));
        assert_eq!(got.distance, want, "pose {i}: tree {} brute force {want}", got.distance);
        let hit = collide(&rb, &r, &t, &eb);
        assert_eq!(hit, want == 0.0, "pose {i}: collide says {hit}, distance {want}");
        if want > 0.0 {
            let gap = (got.robot_point - got.env_point).norm();
            assert!((gap - want).abs() <= 1e-9 * want.max(1.0), "pose {i}: witnesses {gap} apart, distance {want}");
            // Tolerance queries on both sides of the distance.
            assert!(closer_than(&rt, &r, &t, &et, want * 1.0001));
            assert!(!closer_than(&rt, &r, &t, &et, want * 0.9999));
            // The band-limited search (its bounds refined): the same distance within its limit, none beyond.
            let below = distance_below(&rt, &r, &t, &et, 2.0 * want).map(|s| s.distance);
            assert_eq!(below, Some(want), "pose {i}: limited search {below:?}, brute force {want}");
            assert_eq!(distance_below(&rt, &r, &t, &et, want * 0.9999), None, "pose {i}");
            close += (want < 0.1) as usize;
        } else {
            touching += 1;
            assert!(closer_than(&rt, &r, &t, &et, 1e-12));
        }
    }
    (touching, close)
}

#[test]
fn key_in_ring_matches_brute_force() {
    let env = testmesh::ring(1.0, 3.0, 0.4, 32, 8, 16, 7);
    let robot = testmesh::key(2.5, 0.2, 6, 4);
    let (touching, close) = compare(&robot, &env, 1500, 4.5, 41);
    assert!(touching > 100 && touching < 1400 && close > 20, "{touching} touching, {close} close");
}

#[test]
fn soups_match_brute_force() {
    let env = testmesh::soup(200, 10);
    let robot = testmesh::soup(30, 11);
    let (touching, _) = compare(&robot, &env, 800, 3.0, 42);
    assert!(touching > 10, "{touching}");
}

#[test]
fn far_apart_and_empty_and_non_finite() {
    let (_, a) = trees(&testmesh::key(2.5, 0.2, 6, 0));
    let (_, e) = trees(&TriMesh::default());
    let id = Matrix3::identity();
    let far = Vector3::new(100.0, 0.0, 0.0);
    let s = distance(&a, &id, &far, &a).unwrap_or_else(|| panic!("no answer"));
    assert!(s.distance > 90.0 && s.distance < 100.0, "{s:?}");
    assert!(distance(&a, &id, &far, &e).is_none() && !closer_than(&a, &id, &far, &e, 1e9));
    let nan = Vector3::new(f64::NAN, 0.0, 0.0);
    assert!(distance(&a, &id, &nan, &a).is_none() && closer_than(&a, &id, &nan, &a, 1.0));
}

/// A unit cube robot sunk 0.3 into a large slab's top face: the depth is
/// 0.3 straight up, which the sphere sampling has (its pole direction is
/// off by < 15°, so within 1/cos 15°).
#[test]
fn penetration_of_a_cube_in_a_slab() {
    let cube = |lo: [f64; 3], hi: [f64; 3]| {
        let v: Vec<[f64; 3]> = (0..8)
            .map(|k| {
                [
                    if k & 1 == 0 { lo[0] } else { hi[0] },
                    if k & 2 == 0 { lo[1] } else { hi[1] },
                    if k & 4 == 0 { lo[2] } else { hi[2] },
                ]
            })
            .collect();
        let f = [[0, 1, 3, 2], [4, 6, 7, 5], [0, 4, 5, 1], [2, 3, 7, 6], [0, 2, 6, 4], [1, 5, 7, 3]];
        let t = f.iter().flat_map(|q| [[q[0], q[1], q[2]], [q[0], q[2], q[3]]]).collect();
        TriMesh::new(v, t)
    };
    let (rb, _) = trees(&cube([-0.5; 3], [0.5; 3]));
    let (eb, _) = trees(&cube([-20.0, -20.0, -2.0], [20.0, 20.0, 0.0]));
    let radius = 0.75f64.sqrt();
    let t = Vector3::new(0.0, 0.0, 0.2);
    let p = penetration(&rb, &Matrix3::identity(), &t, &eb, radius, false).unwrap_or_else(|| panic!("no estimate"));
    assert!(p.depth >= 0.3 - 1e-6 && p.depth <= 0.3 / 15f64.to_radians().cos() + 1e-6, "{p:?}");
    assert!(p.direction.z > 0.9, "{p:?}");
    assert!(!collide(&rb, &Matrix3::identity(), &(t + p.direction * p.depth), &eb));
    // Free: no estimate.
    assert!(penetration(&rb, &Matrix3::identity(), &Vector3::new(0.0, 0.0, 0.6), &eb, radius, false).is_none());
    // Planar: the robot cannot go up, it must leave sideways (20.5 > 4 radii): none.
    assert!(penetration(&rb, &Matrix3::identity(), &t, &eb, radius, true).is_none());
}
