//! A penetration estimate for a pose where robot and environment intersect.
//!
//! Method (a sampled translational penetration depth): along each of a
//! fixed set of unit directions (SE(3): 64 on a Fibonacci sphere; planar
//! robots: 32 in the plane), find the shortest translation of the robot that
//! makes it collision-free — march in steps of 1/16 of the robot's radius,
//! then bisect the last step to 1e-9 of it; the estimate is the shortest
//! over the directions, with that direction. The exact translational depth
//! is the minimum over all directions, so the estimate is an upper bound on
//! it, within the direction sampling's resolution (the nearest sampled
//! direction is within ~15° on the sphere, ~6° in the plane).
//!
//! Assumptions: only triangle intersection counts as contact (as in
//! `collide`), so a robot wholly inside a closed environment shell, or a
//! shell wholly inside the robot, is "free" and has no depth — the method
//! measures how far triangles interpenetrate, and needs no closed meshes;
//! and a direction where no free pose lies within 4 robot radii is skipped.
//! It costs a few thousand collision queries (milliseconds), not a 1 kHz
//! haptic-loop budget.

use nalgebra::{Matrix3, Vector3};

use super::super::bvh::Bvh;
use super::super::traversal::collide;

/// Depth and direction: translating the robot by `depth · direction`
/// (environment frame) frees it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Penetration {
    pub depth: f64,
    pub direction: Vector3<f64>,
}

/// The sampled directions: in the xy plane (`planar`) or over the sphere.
fn directions(planar: bool) -> Vec<Vector3<f64>> {
    if planar {
        return (0..32)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / 32.0;
                Vector3::new(a.cos(), a.sin(), 0.0)
            })
            .collect();
    }
    let n = 64;
    let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    (0..n)
        .map(|k| {
            let z = 1.0 - (2.0 * k as f64 + 1.0) / n as f64;
            let r = (1.0 - z * z).sqrt();
            let a = golden * k as f64;
            Vector3::new(r * a.cos(), r * a.sin(), z)
        })
        .collect()
}

/// The estimate for the robot at (`rotation`, `translation`); `None` when
/// the pose is free (or not finite), or no sampled direction frees the
/// robot within 4 radii. `radius`: the robot's radius about its origin.
pub fn penetration(
    robot: &Bvh,
    rotation: &Matrix3<f64>,
    translation: &Vector3<f64>,
    env: &Bvh,
    radius: f64,
    planar: bool,
) -> Option<Penetration> {
    let finite = rotation.iter().chain(translation.iter()).all(|v| v.is_finite());
    if !(finite && radius.is_finite() && radius > 0.0 && collide(robot, rotation, translation, env)) {
        return None;
    }
    let hits = |n: &Vector3<f64>, s: f64| collide(robot, rotation, &(translation + n * s), env);
    let step = radius / 16.0;
    let reach = 4.0 * radius;
    let mut best: Option<Penetration> = None;
    for n in directions(planar) {
        // No need to march past the best depth so far.
        let limit = best.map_or(reach, |b| b.depth);
        let mut inside = 0.0;
        let mut free = None;
        let mut s = step;
        while s <= limit + step {
            if !hits(&n, s) {
                free = Some(s);
                break;
            }
            inside = s;
            s += step;
        }
        let Some(mut out) = free else { continue };
        while out - inside > 1e-9 * radius {
            let mid = 0.5 * (inside + out);
            if hits(&n, mid) {
                inside = mid;
            } else {
                out = mid;
            }
        }
        if best.is_none_or(|b| out < b.depth) {
            best = Some(Penetration { depth: out, direction: n });
        }
    }
    best
}
