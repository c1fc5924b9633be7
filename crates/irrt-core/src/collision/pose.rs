//! The robot's pose, prepared once per query.
//!
//! Triangle pairs are tested in the robot's frame with the environment
//! triangle moved there — what FCL does for `collide(robot, tf, env, I)`
//! (its `relativeTransform` gives `R = Rᵀ`, `T = Rᵀ(0 − t)`, and the leaf
//! test maps `q ↦ R q + T`). The sums below are associated the way Eigen 3.4
//! evaluates those products on x86-64 (checked bit for bit), so that given
//! the same vertices and pose the triangle tests see the same numbers as FCL
//! and grazing contacts get the same verdict.

use nalgebra::{Matrix3, Vector3};

#[derive(Clone, Copy, Debug)]
pub(crate) struct Pose {
    /// Robot frame to environment frame.
    pub rot: Matrix3<f64>,
    pub trans: Vector3<f64>,
    /// Environment frame to robot frame.
    pub inv_rot: Matrix3<f64>,
    pub inv_trans: Vector3<f64>,
}

impl Pose {
    pub fn new(rot: &Matrix3<f64>, trans: &Vector3<f64>) -> Pose {
        let inv_rot = rot.transpose();
        let m = &inv_rot;
        let t = -trans;
        // Eigen's transposed-matrix times vector: ((a + b) + c) on every row.
        let inv_trans = Vector3::from_fn(|i, _| (m[(i, 0)] * t[0] + m[(i, 1)] * t[1]) + m[(i, 2)] * t[2]);
        Pose { rot: *rot, trans: *trans, inv_rot, inv_trans }
    }

    /// An environment point in the robot frame, `inv_rot * p + inv_trans`,
    /// summed as Eigen sums `Matrix3d * Vector3d` (two rows by SSE2 packets,
    /// the last by its scalar reduction).
    #[inline(always)]
    pub fn env_to_robot(&self, p: &Vector3<f64>) -> Vector3<f64> {
        let m = &self.inv_rot;
        let x = (m[(0, 0)] * p[0] + m[(0, 1)] * p[1]) + m[(0, 2)] * p[2];
        let y = (m[(1, 0)] * p[0] + m[(1, 1)] * p[1]) + m[(1, 2)] * p[2];
        let z = m[(2, 0)] * p[0] + (m[(2, 1)] * p[1] + m[(2, 2)] * p[2]);
        Vector3::new(x + self.inv_trans[0], y + self.inv_trans[1], z + self.inv_trans[2])
    }

    #[inline(always)]
    pub fn env_tri_to_robot(&self, t: &[Vector3<f64>; 3]) -> [Vector3<f64>; 3] {
        [self.env_to_robot(&t[0]), self.env_to_robot(&t[1]), self.env_to_robot(&t[2])]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inverse_maps_back() {
        let r = nalgebra::Rotation3::from_euler_angles(0.3, -1.1, 2.0).into_inner();
        let t = Vector3::new(1.0, -2.0, 30.0);
        let pose = Pose::new(&r, &t);
        let p = Vector3::new(0.5, 0.25, -4.0);
        let q = pose.env_to_robot(&(r * p + t));
        assert!((q - p).norm() < 1e-12, "{q:?}");
    }
}
