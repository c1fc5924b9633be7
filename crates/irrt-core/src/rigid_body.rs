//! A rigid-body problem built from two meshes, with OMPL.app's defaults
//! (its `SE2RigidBodyPlanning` / `SE3RigidBodyPlanning` apps): the rotation
//! weight of OMPL's compound space (SE(2) 0.5, SE(3) 1.0), a motion
//! validation resolution of 1 % of each component's extent, and a goal
//! threshold of 1e-6.
//!
//! ```no_run
//! # use irrt_core::{Problem, rigid_body::RigidBodySpace, space::Bounds, collision::TriMesh};
//! # fn meshes() -> (TriMesh, TriMesh) { unimplemented!() }
//! let (robot, environment) = meshes();
//! let bounds = Bounds::new(vec![-10.0; 3], vec![10.0; 3]);
//! let start = vec![-5.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0];
//! let goal = vec![5.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0];
//! let problem = Problem::rigid_body(RigidBodySpace::Se3, bounds, robot, environment, start, goal)
//!     .resolution(0.005)
//!     .build()?;
//! # Ok::<(), irrt_core::IrrtError>(())
//! ```

use std::sync::Arc;

use crate::collision::{Bvh, TriMesh};
use crate::error::{IrrtError, Result};
use crate::problem::Problem;
use crate::space::{se2, se3, Bounds, Se2Space, Se3Space, Space, MIN_RESOLUTION};
use crate::validity::{RigidBodyChecker, SpaceInformation};

/// OMPL's `longest_valid_segment_fraction`: motions are checked every 1 % of each component's extent.
pub const DEFAULT_RESOLUTION: f64 = 0.01;
/// OMPL.app's goal threshold: a state this close to the goal satisfies it.
pub const DEFAULT_GOAL_THRESHOLD: f64 = 1e-6;

/// The configuration space of a rigid body.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RigidBodySpace {
    /// `x y theta`, a robot moving in its plane (z = 0).
    Se2,
    /// `x y z qx qy qz qw`.
    Se3,
}

impl RigidBodySpace {
    /// `"se2"` or `"se3"`; anything else is an input error naming the field `space`.
    pub fn from_name(name: &str) -> Result<Self> {
        match name {
            "se2" => Ok(RigidBodySpace::Se2),
            "se3" => Ok(RigidBodySpace::Se3),
            other => Err(IrrtError::input("space", format!("unknown space '{other}' (known: se2, se3)"))),
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            RigidBodySpace::Se2 => "se2",
            RigidBodySpace::Se3 => "se3",
        }
    }

    /// OMPL's weight of the rotation in the compound space's distance.
    pub fn default_rotation_weight(self) -> f64 {
        match self {
            RigidBodySpace::Se2 => se2::DEFAULT_ROTATION_WEIGHT,
            RigidBodySpace::Se3 => se3::DEFAULT_ROTATION_WEIGHT,
        }
    }
}

/// The builder `Problem::rigid_body` returns: the defaults, until changed.
#[derive(Clone, Debug)]
pub struct RigidBodyProblem {
    space: RigidBodySpace,
    bounds: Bounds,
    /// The robot's, then the environment's.
    meshes: [TriMesh; 2],
    /// Start, then goal.
    states: [Vec<f64>; 2],
    rotation_weight: Option<f64>,
    resolution: f64,
    goal_threshold: f64,
}

impl Problem {
    /// A robot mesh moving among an environment mesh, from `start` to `goal`
    /// (states in the space's layout); `bounds` bound the translation.
    pub fn rigid_body(
        space: RigidBodySpace,
        bounds: Bounds,
        robot: TriMesh,
        environment: TriMesh,
        start: Vec<f64>,
        goal: Vec<f64>,
    ) -> RigidBodyProblem {
        RigidBodyProblem {
            space,
            bounds,
            meshes: [robot, environment],
            states: [start, goal],
            rotation_weight: None,
            resolution: DEFAULT_RESOLUTION,
            goal_threshold: DEFAULT_GOAL_THRESHOLD,
        }
    }
}

impl RigidBodyProblem {
    /// The rotation's weight in distances (default: `RigidBodySpace::default_rotation_weight`).
    pub fn rotation_weight(mut self, weight: f64) -> Self {
        self.rotation_weight = Some(weight);
        self
    }

    /// Motion-validation resolution, a fraction of each component's extent in [1e-6, 1].
    pub fn resolution(mut self, resolution: f64) -> Self {
        self.resolution = resolution;
        self
    }

    pub fn goal_threshold(mut self, threshold: f64) -> Self {
        self.goal_threshold = threshold;
        self
    }

    /// Checks every value and builds the collision trees (the slow part for a large CAD mesh).
    pub fn build(self) -> Result<Problem> {
        let resolution = self.resolution;
        if !(resolution.is_finite() && (MIN_RESOLUTION..=1.0).contains(&resolution)) {
            return Err(IrrtError::input(
                "resolution",
                format!("must be in [{MIN_RESOLUTION:e}, 1], got {resolution}"),
            ));
        }
        let weight = self.rotation_weight.unwrap_or(self.space.default_rotation_weight());
        let (space, planar) = match self.space {
            RigidBodySpace::Se2 => (Space::Se2(Se2Space::new(self.bounds, weight)?), true),
            RigidBodySpace::Se3 => (Space::Se3(Se3Space::new(self.bounds, weight)?), false),
        };
        let [robot, environment] = &self.meshes;
        // An SE(2) robot only turns about z: boxes with an axis on z test
        // on 5 axes instead of 15 (`collision::Bvh::build_z_aligned`).
        let build = if planar { Bvh::build_z_aligned } else { Bvh::build };
        let checker = RigidBodyChecker::new(build(robot, "robot")?, build(environment, "environment")?, planar);
        let si = Arc::new(SpaceInformation::new(space, Arc::new(checker), resolution));
        let [start, goal] = self.states;
        Problem::new(si, start, goal, self.goal_threshold)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::space::StateSpace;

    fn triangle() -> TriMesh {
        TriMesh::new(vec![[0.0, 0.0, 0.0], [0.1, 0.0, 0.0], [0.0, 0.1, 0.0]], vec![[0, 1, 2]])
    }

    fn se2(start: [f64; 3]) -> RigidBodyProblem {
        let bounds = Bounds::new(vec![-1.0; 2], vec![1.0; 2]);
        Problem::rigid_body(RigidBodySpace::Se2, bounds, triangle(), TriMesh::default(), start.to_vec(), vec![0.5; 3])
    }

    /// The defaults are OMPL.app's: the extent counts the rotation at its
    /// default weight (SE(2): 0.5), motions are checked every 1 % of it.
    #[test]
    fn the_defaults_are_omplapps_and_each_can_be_changed() {
        let p = se2([0.0; 3]).build().unwrap();
        let diagonal = 8f64.sqrt();
        assert!((p.si.space.maximum_extent() - (diagonal + 0.5 * std::f64::consts::PI)).abs() < 1e-12);
        assert_eq!(p.si.resolution(), DEFAULT_RESOLUTION);
        assert_eq!(p.goal_threshold, DEFAULT_GOAL_THRESHOLD);
        let q = se2([0.0; 3]).rotation_weight(0.0).resolution(0.05).goal_threshold(0.1).build().unwrap();
        assert!((q.si.space.maximum_extent() - diagonal).abs() < 1e-12);
        assert_eq!(q.si.resolution(), 0.05);
        assert_eq!(q.goal_threshold, 0.1);
        assert_ne!(p.fingerprint(), q.fingerprint());
    }

    #[test]
    fn bad_values_are_input_errors_naming_their_field() {
        let field = |r: Result<Problem>| match r {
            Err(IrrtError::InvalidInput { field, .. }) => field,
            other => panic!("expected an input error, got {:?}", other.map(|p| p.start)),
        };
        assert_eq!(field(se2([0.0; 3]).resolution(0.0).build()), "resolution");
        assert_eq!(field(se2([0.0; 3]).resolution(f64::NAN).build()), "resolution");
        assert_eq!(field(se2([f64::NAN, 0.0, 0.0]).build()), "start");
        assert!(
            matches!(RigidBodySpace::from_name("se4"), Err(IrrtError::InvalidInput { field, .. }) if field == "space")
        );
        assert_eq!(RigidBodySpace::from_name("se3").unwrap().name(), "se3");
    }
}
