//! Metric tangent coordinates: the tangent vector of `StateSpace::log`
//! with each rotation coordinate multiplied by the robot's radius about its
//! centre, so a vector's length is how far it moves the robot's points —
//! translation as it is, a small rotation as angle × radius. σ, the user's
//! jitter and leash, and the pseudo-forces `Fu`, `Fa` all live in these
//! coordinates, so one σ spreads translation and rotation alike (the
//! physical size of an imprecision does not depend on which way the hand
//! slips). Without a robot (R^n, or a checker that has none) a rotation
//! counts as it does in the space's distance (SE(2): `w`; SE(3): `w / 2`,
//! OMPL's SO(3) distance being half the rotation angle).

use crate::space::{Space, StateSpace};
use crate::validity::SpaceInformation;

/// The per-coordinate factors from `log` coordinates to metric ones for a
/// robot of radius `robot_radius` (`None`: the space's distance weights).
pub fn metric_scale(space: &Space, robot_radius: Option<f64>) -> Vec<f64> {
    let mut s = vec![1.0; space.dimension()];
    let first_rot = first_rotation(space);
    let weight = match space {
        Space::RealVector(_) => 1.0,
        Space::Se2(s2) => s2.rotation_weight(),
        Space::Se3(s3) => 0.5 * s3.rotation_weight(),
    };
    let factor = match robot_radius {
        Some(r) if r.is_finite() && r > 0.0 => r,
        // A zero rotation weight would make rotations free in distance; keep
        // them at unit scale so sampling still spreads over them.
        _ if weight > 0.0 => weight,
        _ => 1.0,
    };
    for v in &mut s[first_rot..] {
        *v = factor;
    }
    s
}

/// Index of the first rotational tangent coordinate (the dimension when there is none).
pub fn first_rotation(space: &Space) -> usize {
    match space {
        Space::RealVector(_) => space.dimension(),
        Space::Se2(_) => 2,
        Space::Se3(_) => 3,
    }
}

/// The metric of a problem's space and robot.
pub fn problem_metric_scale(si: &SpaceInformation) -> Vec<f64> {
    metric_scale(&si.space, si.robot_radius())
}

/// Euclidean norm of a metric tangent vector.
#[inline]
pub fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// `metric = log(a, b) ⊙ scale`.
pub fn metric_log(space: &Space, scale: &[f64], a: &[f64], b: &[f64], out: &mut [f64]) {
    space.log(a, b, out);
    for (o, s) in out.iter_mut().zip(scale) {
        *o *= s;
    }
}

/// `retract(a, metric ⊘ scale)`; `tmp` has `dimension()` entries.
pub fn metric_retract(space: &Space, scale: &[f64], a: &[f64], v: &[f64], tmp: &mut [f64], out: &mut [f64]) {
    for ((t, x), s) in tmp.iter_mut().zip(v).zip(scale) {
        *t = x / s;
    }
    space.retract(a, tmp, out);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn metric_length_matches_distance_for_pure_parts() {
        let se2 = Space::se2([-10.0, -10.0], [10.0, 10.0]).unwrap();
        let scale = metric_scale(&se2, None);
        let a = [0.0, 0.0, 0.0];
        let b = [0.0, 0.0, 0.3];
        let mut v = vec![0.0; 3];
        metric_log(&se2, &scale, &a, &b, &mut v);
        assert!((norm(&v) - se2.distance(&a, &b)).abs() < 1e-12);

        let se3 = Space::se3([-1.0; 3], [1.0; 3]).unwrap();
        let scale = metric_scale(&se3, None);
        let (s, c) = (0.2f64).sin_cos();
        let a = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0];
        let b = [0.0, 0.0, 0.0, s, 0.0, 0.0, c]; // rotation of 0.4 rad about x
        let mut v = vec![0.0; 6];
        metric_log(&se3, &scale, &a, &b, &mut v);
        assert!((norm(&v) - se3.distance(&a, &b)).abs() < 1e-12);
        let t = [0.0, 0.3, 0.4, 0.0, 0.0, 0.0, 1.0];
        metric_log(&se3, &scale, &a, &t, &mut v);
        assert!((norm(&v) - 0.5).abs() < 1e-12);
    }

    #[test]
    fn a_robot_radius_makes_rotations_displacements() {
        let se3 = Space::se3([-1.0; 3], [1.0; 3]).unwrap();
        let scale = metric_scale(&se3, Some(4.0));
        let (s, c) = (0.05f64).sin_cos();
        let a = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0];
        let b = [0.0, 0.0, 0.0, 0.0, s, 0.0, c]; // 0.1 rad about y
        let mut v = vec![0.0; 6];
        metric_log(&se3, &scale, &a, &b, &mut v);
        assert!((norm(&v) - 0.4).abs() < 1e-12, "0.1 rad moves a point 4 away by 0.4");
        let se2 = Space::se2([-10.0, -10.0], [10.0, 10.0]).unwrap();
        assert_eq!(metric_scale(&se2, Some(2.5)), vec![1.0, 1.0, 2.5]);
        assert_eq!(metric_scale(&se2, Some(f64::NAN)), metric_scale(&se2, None));
    }

    #[test]
    fn metric_retract_inverts_metric_log() {
        let se3 = Space::se3([-1.0; 3], [1.0; 3]).unwrap();
        let scale = metric_scale(&se3, None);
        let a = [0.1, 0.2, 0.3, 0.0, 0.0, 0.0, 1.0];
        let b = [0.4, -0.2, 0.0, 0.1, 0.2, 0.0, (1.0f64 - 0.05).sqrt()];
        let (mut v, mut tmp, mut out) = (vec![0.0; 6], vec![0.0; 6], vec![0.0; 7]);
        metric_log(&se3, &scale, &a, &b, &mut v);
        metric_retract(&se3, &scale, &a, &v, &mut tmp, &mut out);
        assert!(se3.distance(&out, &b) < 1e-9);
    }
}
