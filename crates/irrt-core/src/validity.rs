//! State validity (OMPL's `StateValidityChecker` + `SpaceInformation`).
//!
//! A state is valid when it is inside the space's bounds and the robot at
//! that pose does not intersect the environment (FCL's default boolean
//! collision request; no continuous checking) — the semantics of OMPL.app.
//! Every validity query is counted, as OMPL's benchmark counts them.

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, OnceLock};

use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};

use crate::collision::distance::DistanceTree;
use crate::collision::{collide, Bvh};
use crate::hash::Fingerprint;
use crate::space::{Space, StateSpace};

/// Decides whether one state is collision-free (bounds are checked by
/// [`SpaceInformation`]).
pub trait StateValidityChecker: Send + Sync {
    fn is_collision_free(&self, state: &[f64]) -> bool;

    /// Feeds what decides this checker's verdicts (its geometry) into a
    /// problem fingerprint (saved sessions are only resumed on the same
    /// problem). A checker that does not describe itself adds nothing.
    fn describe(&self, _f: &mut Fingerprint) {}

    /// How far a unit rotation moves the robot's farthest point: the
    /// largest distance of a robot vertex from the robot frame's origin
    /// (SE(2): from its z axis). `None` for a checker without a robot.
    /// I-RRT measures rotations by it (`interactive::metric`).
    fn robot_radius(&self) -> Option<f64> {
        None
    }

    /// The rigid-body checker behind this one, for proximity queries
    /// (`clearance.rs`); `None` for other checkers.
    fn as_rigid_body(&self) -> Option<&RigidBodyChecker> {
        None
    }
}

/// The triangles of a mesh, in the order they were given (not the tree's
/// leaf order, so the fingerprint does not depend on how trees are built).
fn describe_mesh(f: &mut Fingerprint, bvh: &Bvh) {
    let mut order: Vec<usize> = (0..bvh.tris.len()).collect();
    order.sort_by_key(|&k| bvh.source_ids[k]);
    f.u64(order.len() as u64);
    for k in order {
        for corner in &bvh.tris[k] {
            corner.iter().for_each(|c| f.f64(*c));
        }
    }
}

/// A rigid robot mesh moving among a static environment mesh.
#[derive(Clone)]
pub struct RigidBodyChecker {
    robot: Bvh,
    env: Bvh,
    planar: bool,
    /// States closer than this to the environment are invalid (0: only
    /// intersection is; `clearance.rs`).
    pub(crate) min_clearance: f64,
    /// Robot and environment RSS trees, built at the first proximity query.
    pub(crate) distance_trees: Arc<OnceLock<[DistanceTree; 2]>>,
}

impl RigidBodyChecker {
    /// `planar`: states are SE(2) `x y theta` (rotation about z, z = 0);
    /// otherwise SE(3) `x y z qx qy qz qw`.
    pub fn new(robot: Bvh, env: Bvh, planar: bool) -> Self {
        RigidBodyChecker { robot, env, planar, min_clearance: 0.0, distance_trees: Arc::default() }
    }

    pub fn robot(&self) -> &Bvh {
        &self.robot
    }

    pub fn env(&self) -> &Bvh {
        &self.env
    }

    /// The robot's pose for a state: rotation and translation in the environment frame.
    pub fn pose(&self, s: &[f64]) -> (Matrix3<f64>, Vector3<f64>) {
        pose_of_state(s, self.planar)
    }

    /// SE(2) states (the robot moves in its plane).
    pub fn planar(&self) -> bool {
        self.planar
    }
}

/// Rotation and translation of a rigid-body state (SE(2) about z, or SE(3)).
pub fn pose_of_state(s: &[f64], planar: bool) -> (Matrix3<f64>, Vector3<f64>) {
    if planar {
        let (sn, cs) = s[2].sin_cos();
        let r = Matrix3::new(cs, -sn, 0.0, sn, cs, 0.0, 0.0, 0.0, 1.0);
        (r, Vector3::new(s[0], s[1], 0.0))
    } else {
        // OMPL stores (x, y, z, w); nalgebra's constructor takes (w, i, j, k).
        let q = UnitQuaternion::from_quaternion(Quaternion::new(s[6], s[3], s[4], s[5]));
        (q.to_rotation_matrix().into_inner(), Vector3::new(s[0], s[1], s[2]))
    }
}

impl StateValidityChecker for RigidBodyChecker {
    #[inline]
    fn is_collision_free(&self, s: &[f64]) -> bool {
        if self.env.is_empty() || self.robot.is_empty() {
            return true;
        }
        let (r, t) = self.pose(s);
        if self.min_clearance > 0.0 {
            return !self.closer_than(s, self.min_clearance);
        }
        !collide(&self.robot, &r, &t, &self.env)
    }

    fn as_rigid_body(&self) -> Option<&RigidBodyChecker> {
        Some(self)
    }

    fn robot_radius(&self) -> Option<f64> {
        let planar = self.planar;
        let r = self
            .robot
            .tris
            .iter()
            .flatten()
            .map(|v| if planar { v.x.hypot(v.y) } else { v.norm() })
            .fold(0.0, f64::max);
        (r.is_finite() && r > 0.0).then_some(r)
    }

    fn describe(&self, f: &mut Fingerprint) {
        f.str(if self.planar { "rigid body se2" } else { "rigid body se3" });
        describe_mesh(f, &self.robot);
        describe_mesh(f, &self.env);
        // Only when set, so fingerprints of plain problems are unchanged.
        if self.min_clearance > 0.0 {
            f.str("min clearance");
            f.f64(self.min_clearance);
        }
    }
}

/// The space, its validity checker and the motion-check resolution, plus
/// counters (OMPL's `SpaceInformation`).
pub struct SpaceInformation {
    pub space: Space,
    checker: Arc<dyn StateValidityChecker>,
    /// OMPL's `longest_valid_segment_fraction` (of each component's extent).
    resolution: f64,
    /// `resolution` × maximum extent, as OMPL reports it.
    longest_valid_segment: f64,
    checks: CheckCount,
}

/// The validity-query count, on a cache line of its own: beside the
/// fields every check reads (`space`, `checker`), each count from one core
/// would evict them from the other core's cache (false sharing) when two
/// threads check with one `SpaceInformation` (batches, two-thread planners).
#[derive(Debug, Default)]
#[repr(align(128))]
struct CheckCount(AtomicU64);

impl std::ops::Deref for CheckCount {
    type Target = AtomicU64;
    fn deref(&self) -> &AtomicU64 {
        &self.0
    }
}

impl SpaceInformation {
    /// `resolution`: fraction of the maximum extent (OMPL's default 0.01).
    pub fn new(space: Space, checker: Arc<dyn StateValidityChecker>, resolution: f64) -> Self {
        let longest_valid_segment = resolution * space.maximum_extent();
        SpaceInformation { space, checker, resolution, longest_valid_segment, checks: CheckCount::default() }
    }

    pub fn longest_valid_segment(&self) -> f64 {
        self.longest_valid_segment
    }

    /// In bounds and collision-free; counted.
    #[inline]
    pub fn is_valid(&self, s: &[f64]) -> bool {
        self.checks.fetch_add(1, Ordering::Relaxed);
        self.is_valid_uncounted(s)
    }

    /// `is_valid` without the count, for batches that count once per chunk
    /// ([`SpaceInformation::count_checks`]).
    #[inline]
    pub(crate) fn is_valid_uncounted(&self, s: &[f64]) -> bool {
        self.space.satisfies_bounds(s) && self.checker.is_collision_free(s)
    }

    /// Adds `n` validity queries to the count.
    pub(crate) fn count_checks(&self, n: u64) {
        self.checks.fetch_add(n, Ordering::Relaxed);
    }

    /// Collision query only (no bounds, not counted): for showing a user's
    /// object penetrating obstacles, and for diagnostics.
    pub fn is_collision_free(&self, s: &[f64]) -> bool {
        self.checker.is_collision_free(s)
    }

    /// The robot's radius about its frame's origin (`StateValidityChecker::robot_radius`).
    pub fn robot_radius(&self) -> Option<f64> {
        self.checker.robot_radius()
    }

    pub fn checker(&self) -> &Arc<dyn StateValidityChecker> {
        &self.checker
    }

    pub fn checks(&self) -> u64 {
        self.checks.load(Ordering::Relaxed)
    }

    pub fn reset_checks(&self) {
        self.checks.store(0, Ordering::Relaxed);
    }

    pub fn resolution(&self) -> f64 {
        self.resolution
    }

    /// The space (kind, bounds, rotation weight), the validation resolution
    /// and the checker's geometry, into `f`.
    pub fn describe(&self, f: &mut Fingerprint) {
        let (kind, weight) = match &self.space {
            Space::RealVector(_) => ("real vector", 0.0),
            Space::Se2(s) => ("se2", s.rotation_weight()),
            Space::Se3(s) => ("se3", s.rotation_weight()),
        };
        f.str(kind);
        f.f64s(&self.space.bounds().low);
        f.f64s(&self.space.bounds().high);
        f.f64(weight);
        f.f64(self.resolution);
        self.checker.describe(f);
    }

    /// OMPL's `validSegmentCount` (per component, the largest; at least 1):
    /// the number of intervals the motion a→b is checked in.
    #[inline]
    pub fn segment_count(&self, a: &[f64], b: &[f64]) -> usize {
        self.space.valid_segment_count(a, b, self.resolution).max(1)
    }
}
