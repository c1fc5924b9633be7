//! Contact force for a haptic device (issue 14): a spring along the
//! contact normal that engages when the robot comes within a band `δ` of
//! the environment, and keeps pushing when it penetrates.
//!
//! With `d` the clearance (`clearance.rs`) and `n` the unit normal from
//! the environment's closest point to the robot's:
//! - `d ≥ δ`: no force;
//! - `0 < d < δ`: `F = min(k·(δ − d), F_max) · n` — linear in the
//!   proximity `δ − d`, zero at the band's edge, `k·δ` at contact;
//! - intersecting: `F = min(k·(δ + depth), F_max) · u`, with `depth` and `u`
//!   the penetration estimate (`collision::distance::penetration`), so the
//!   force keeps growing through contact along the way out.
//!
//! `k` (force per length) and `F_max` (saturation, force) are in the
//! caller's units; the force acts on the robot. Cost: a distance query
//! limited to the band — fast enough for a 1 kHz loop near contact
//! (`benchmarks/distance_throughput.py --contact`); an intersecting pose
//! needs the penetration estimate, milliseconds, outside that budget.

use nalgebra::Vector3;

use crate::collision::distance::distance_below;
use crate::error::{IrrtError, Result};
use crate::validity::RigidBodyChecker;

/// The spring's parameters, checked by [`ContactModel::new`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactModel {
    pub band: f64,
    pub gain: f64,
    pub saturation: f64,
}

/// The force on the robot and the contact it comes from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactForce {
    pub force: Vector3<f64>,
    /// Clearance (> 0), or minus the penetration depth (≤ 0); infinity when
    /// farther than the band.
    pub signed_distance: f64,
}

impl ContactModel {
    /// `band` δ > 0, `gain` k ≥ 0 and `saturation` F_max > 0, all finite.
    pub fn new(band: f64, gain: f64, saturation: f64) -> Result<ContactModel> {
        let check = |field: &str, v: f64, zero_ok: bool| {
            if v.is_finite() && (v > 0.0 || (zero_ok && v == 0.0)) {
                Ok(v)
            } else {
                let want = if zero_ok { ">= 0" } else { "> 0" };
                Err(IrrtError::input(field, format!("must be a finite number {want}, got {v}")))
            }
        };
        Ok(ContactModel {
            band: check("band", band, false)?,
            gain: check("gain", gain, true)?,
            saturation: check("saturation", saturation, false)?,
        })
    }

    fn magnitude(&self, proximity: f64) -> f64 {
        (self.gain * proximity).min(self.saturation)
    }

    /// The contact force at state `s`.
    pub fn force(&self, checker: &RigidBodyChecker, s: &[f64]) -> ContactForce {
        let none = ContactForce { force: Vector3::zeros(), signed_distance: f64::INFINITY };
        let [robot, env] = checker.trees();
        let (r, t) = checker.pose(s);
        let Some(sep) = distance_below(robot, &r, &t, env, self.band) else { return none };
        if sep.distance > 0.0 {
            let n = (sep.robot_point - sep.env_point) / sep.distance;
            return ContactForce { force: n * self.magnitude(self.band - sep.distance), signed_distance: sep.distance };
        }
        match checker.penetration(s) {
            Some(p) => {
                ContactForce { force: p.direction * self.magnitude(self.band + p.depth), signed_distance: -p.depth }
            }
            // Touching without a measurable depth: no direction to push along.
            None => ContactForce { force: Vector3::zeros(), signed_distance: 0.0 },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::clearance::rigid_body;
    use crate::clearance::tests::problem;

    #[test]
    fn spring_in_the_band_saturates_and_pushes_out_of_penetration() {
        let p = problem();
        let c = rigid_body(&p).unwrap_or_else(|e| panic!("{e}"));
        let m = ContactModel::new(0.5, 10.0, 4.0).unwrap_or_else(|e| panic!("{e}"));
        // Clearance 1 (robot's right edge at 1, obstacle from 2): beyond the band.
        assert_eq!(m.force(c, &[0.5, 0.0, 0.0]).force, Vector3::zeros());
        // Clearance 0.2: 10 x (0.5 - 0.2) = 3, pushing -x.
        let f = m.force(c, &[1.3, 0.0, 0.0]);
        assert!(
            (f.force - Vector3::new(-3.0, 0.0, 0.0)).norm() < 1e-9 && (f.signed_distance - 0.2).abs() < 1e-12,
            "{f:?}"
        );
        // Clearance 0.05: 4.5, saturated at 4.
        assert!((m.force(c, &[1.45, 0.0, 0.0]).force.norm() - 4.0).abs() < 1e-12);
        // Penetrating by 0.3: pushed out along -x, saturated.
        let f = m.force(c, &[1.8, 0.0, 0.0]);
        assert!(f.force.x < -3.99 && (f.signed_distance + 0.3).abs() < 1e-6, "{f:?}");
        for (band, gain, sat) in [(0.0, 1.0, 1.0), (1.0, -1.0, 1.0), (1.0, 1.0, f64::NAN), (f64::INFINITY, 1.0, 1.0)] {
            assert!(ContactModel::new(band, gain, sat).is_err());
        }
    }
}
