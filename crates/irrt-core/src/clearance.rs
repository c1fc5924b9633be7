//! Clearance: the robot's distance to the environment at a state, the
//! tolerance query, the penetration estimate (`collision::distance`), and
//! problems whose valid states keep a minimum clearance (issue 14:
//! "motions valid only with clearance ≥ D", an assembly margin).
//!
//! The queries are methods of `RigidBodyChecker`; its RSS trees are built
//! at the first one and shared by the checker's clones. With a minimum
//! clearance `D > 0` a state is valid when it is in bounds and no robot
//! triangle is closer than `D` to an environment triangle (touching is
//! closer); motions are checked at the same resolution as without.

use std::sync::Arc;

use crate::batch::map_indices;
use crate::collision::distance::{self, DistanceTree, Penetration, Separation};
use crate::error::{IrrtError, Result};
use crate::problem::Problem;
use crate::validity::{RigidBodyChecker, SpaceInformation};

impl RigidBodyChecker {
    pub(crate) fn trees(&self) -> &[DistanceTree; 2] {
        self.distance_trees.get_or_init(|| [DistanceTree::from_bvh(self.robot()), DistanceTree::from_bvh(self.env())])
    }

    /// Builds the RSS trees now (they are otherwise built at the first query).
    pub fn prepare_distance(&self) {
        self.trees();
    }

    /// The minimum distance at state `s` and its witness points (0 when
    /// touching or intersecting); `None` for an empty mesh or a non-finite state.
    pub fn separation(&self, s: &[f64]) -> Option<Separation> {
        let [robot, env] = self.trees();
        let (r, t) = self.pose(s);
        distance::distance(robot, &r, &t, env)
    }

    /// Is the robot at `s` closer than `d` (> 0) to the environment, or touching it?
    pub fn closer_than(&self, s: &[f64], d: f64) -> bool {
        let [robot, env] = self.trees();
        let (r, t) = self.pose(s);
        distance::closer_than(robot, &r, &t, env, d)
    }

    /// The penetration estimate at an intersecting state (`None` when free).
    pub fn penetration(&self, s: &[f64]) -> Option<Penetration> {
        use crate::validity::StateValidityChecker;
        let (r, t) = self.pose(s);
        let radius = self.robot_radius()?;
        distance::penetration(self.robot(), &r, &t, self.env(), radius, self.planar())
    }

    /// The same checker, with states closer than `d` invalid.
    pub fn with_min_clearance(&self, d: f64) -> RigidBodyChecker {
        let mut c = self.clone();
        c.min_clearance = d;
        c
    }

    pub fn min_clearance(&self) -> f64 {
        self.min_clearance
    }
}

/// Batched queries over flat states (`state_len` values each), on up to
/// `threads` threads (default: the cores) for large batches, each answer
/// exactly the single query's.
impl RigidBodyChecker {
    /// `separation` of each state (`None` entries as there).
    pub fn separations(&self, states: &[f64], state_len: usize, threads: Option<usize>) -> Vec<Option<Separation>> {
        self.prepare_distance();
        let n = state_len;
        map_indices(states.len() / n, threads, || (), |_, i| self.separation(&states[i * n..(i + 1) * n]))
    }

    /// For each state: clearance at least `d` — free, and (for `d > 0`) no
    /// robot triangle closer than `d` to the environment.
    pub fn clearances_ok(&self, states: &[f64], state_len: usize, d: f64, threads: Option<usize>) -> Vec<bool> {
        let n = state_len;
        if d > 0.0 {
            self.prepare_distance();
        }
        map_indices(
            states.len() / n,
            threads,
            || (),
            |_, i| {
                let s = &states[i * n..(i + 1) * n];
                if d > 0.0 {
                    !self.closer_than(s, d)
                } else {
                    let (r, t) = self.pose(s);
                    !crate::collision::collide(self.robot(), &r, &t, self.env())
                }
            },
        )
    }

    /// `penetration` of each state.
    pub fn penetrations(&self, states: &[f64], state_len: usize, threads: Option<usize>) -> Vec<Option<Penetration>> {
        let n = state_len;
        map_indices(states.len() / n, threads, || (), |_, i| self.penetration(&states[i * n..(i + 1) * n]))
    }
}

/// A minimum clearance must be a finite number ≥ 0 (`field` names it in the error).
pub fn check_clearance(field: &str, d: f64) -> Result<f64> {
    if d.is_finite() && d >= 0.0 {
        Ok(d)
    } else {
        Err(IrrtError::input(field, format!("must be a finite number >= 0, got {d}")))
    }
}

/// `problem` with states valid only at clearance ≥ `d` (0: the plain problem).
pub fn with_min_clearance(problem: &Problem, d: f64) -> Result<Problem> {
    let d = check_clearance("min_clearance", d)?;
    let checker = rigid_body(problem)?.with_min_clearance(d);
    let si = &problem.si;
    let si = SpaceInformation::new(si.space.clone(), Arc::new(checker), si.resolution());
    Problem::new(Arc::new(si), problem.start.clone(), problem.goal.clone(), problem.goal_threshold)
}

/// The problem's rigid-body checker, or an input error for other problems.
pub fn rigid_body(problem: &Problem) -> Result<&RigidBodyChecker> {
    problem.si.checker().as_rigid_body().ok_or_else(|| {
        IrrtError::input("problem", "proximity queries need a rigid-body problem (robot and environment meshes)")
    })
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::collision::TriMesh;
    use crate::rigid_body::RigidBodySpace;
    use crate::space::Bounds;

    fn square(c: [f64; 2], h: f64) -> TriMesh {
        let v = vec![
            [c[0] - h, c[1] - h, 0.0],
            [c[0] + h, c[1] - h, 0.0],
            [c[0] + h, c[1] + h, 0.0],
            [c[0] - h, c[1] + h, 0.0],
        ];
        TriMesh::new(v, vec![[0, 1, 2], [0, 2, 3]])
    }

    /// A square robot of side 1 and a square obstacle of side 2 centred at (3, 0), in SE(2).
    pub(crate) fn problem() -> Problem {
        let bounds = Bounds::new(vec![-10.0; 2], vec![10.0; 2]);
        Problem::rigid_body(
            RigidBodySpace::Se2,
            bounds,
            square([0.0, 0.0], 0.5),
            square([3.0, 0.0], 1.0),
            vec![-5.0, 0.0, 0.0],
            vec![-4.0, 0.0, 0.0],
        )
        .build()
        .unwrap_or_else(|e| panic!("{e}"))
    }

    #[test]
    fn clearance_decides_validity_and_the_fingerprint() {
        let p = problem();
        let c = rigid_body(&p).unwrap_or_else(|e| panic!("{e}"));
        // Robot square's right edge at x + 0.5, obstacle's left at 2.
        let s = c.separation(&[0.5, 0.0, 0.0]).unwrap_or_else(|| panic!("no answer"));
        assert!((s.distance - 1.0).abs() < 1e-12, "{s:?}");
        assert!((s.robot_point.x - 1.0).abs() < 1e-12 && (s.env_point.x - 2.0).abs() < 1e-12);
        let q = with_min_clearance(&p, 1.5).unwrap_or_else(|e| panic!("{e}"));
        assert!(p.si.is_valid(&[0.5, 0.0, 0.0]) && !q.si.is_valid(&[0.5, 0.0, 0.0]));
        assert!(q.si.is_valid(&[-0.1, 0.0, 0.0]));
        assert_ne!(p.fingerprint(), q.fingerprint());
        assert_eq!(p.fingerprint(), with_min_clearance(&p, 0.0).unwrap_or_else(|e| panic!("{e}")).fingerprint());
        for bad in [-1.0, f64::NAN, f64::INFINITY] {
            assert!(
                matches!(with_min_clearance(&p, bad), Err(IrrtError::InvalidInput { field, .. }) if field == "min_clearance")
            );
        }
        // Overlapping: distance 0 and a depth of 0.5, to the left (the robot spans [1.5, 2.5], the obstacle from 2).
        let s = c.separation(&[2.0, 0.0, 0.0]).unwrap_or_else(|| panic!("no answer"));
        assert_eq!(s.distance, 0.0);
        let pen = c.penetration(&[2.0, 0.0, 0.0]).unwrap_or_else(|| panic!("no estimate"));
        assert!((pen.depth - 0.5).abs() < 1e-6 && pen.direction.x < -0.99, "{pen:?}");
        assert!(c.penetration(&[0.0, 0.0, 0.0]).is_none());
    }
}
