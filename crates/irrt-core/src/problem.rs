//! A motion-planning query: space information, start, goal.

use std::sync::Arc;

use crate::error::{IrrtError, Result};
use crate::space::StateSpace;
use crate::validity::SpaceInformation;

/// One start, one goal state (OMPL's `ProblemDefinition` with a `GoalState`).
#[derive(Clone)]
pub struct Problem {
    pub si: Arc<SpaceInformation>,
    pub start: Vec<f64>,
    pub goal: Vec<f64>,
    /// A state within this distance of the goal satisfies it (OMPL.app: 1e-6).
    pub goal_threshold: f64,
}

impl Problem {
    pub fn new(si: Arc<SpaceInformation>, start: Vec<f64>, goal: Vec<f64>, goal_threshold: f64) -> Result<Self> {
        let n = si.space.state_len();
        for (which, s) in [("start", &start), ("goal", &goal)] {
            if s.len() != n {
                return Err(IrrtError::input(which, format!("expected {n} values, got {}", s.len())));
            }
            if s.iter().any(|v| !v.is_finite()) {
                return Err(IrrtError::input(which, "contains NaN or infinity"));
            }
        }
        if !(goal_threshold.is_finite() && goal_threshold >= 0.0) {
            return Err(IrrtError::input("goal_threshold", "must be a finite non-negative number"));
        }
        let mut start = start;
        let mut goal = goal;
        // Rotations given as axis-angle or read from text are normalised
        // exactly once here, so every later comparison sees the same state.
        normalise_rotation(&si, &mut start);
        normalise_rotation(&si, &mut goal);
        Ok(Problem { si, start, goal, goal_threshold })
    }

    /// Start and goal must be in bounds and collision-free before planning.
    pub fn check_start_goal(&self) -> Result<()> {
        for (which, s) in [("start", &self.start), ("goal", &self.goal)] {
            if !self.si.space.satisfies_bounds(s) {
                return Err(IrrtError::InvalidState { which: which.into(), reason: "outside the bounds".into() });
            }
            if !self.si.is_collision_free(s) {
                return Err(IrrtError::InvalidState { which: which.into(), reason: "in collision".into() });
            }
        }
        Ok(())
    }

    pub fn state_len(&self) -> usize {
        self.si.space.state_len()
    }

    /// What identifies the problem, hashed (XXH64): the space, its bounds
    /// and weights, the validation resolution, the meshes (each triangle's
    /// corners, bit for bit), start, goal and goal threshold. Two problems
    /// plan alike exactly when their fingerprints agree (up to hash
    /// collisions); a saved session is only resumed on its own problem.
    pub fn fingerprint(&self) -> u64 {
        let mut f = crate::hash::Fingerprint::new("irrt problem 1");
        self.si.describe(&mut f);
        f.f64s(&self.start);
        f.f64s(&self.goal);
        f.f64(self.goal_threshold);
        f.finish()
    }
}

/// Unit quaternions (SE(3)) and angles wrapped into [-π, π) (SE(2)); the
/// translation is left alone so that an out-of-bounds start is reported.
fn normalise_rotation(si: &SpaceInformation, s: &mut [f64]) {
    match si.space {
        crate::space::Space::Se3(_) => {
            let mut n = (s[3] * s[3] + s[4] * s[4] + s[5] * s[5] + s[6] * s[6]).sqrt();
            if !(n.is_finite() && n > 0.0) {
                // The squares of a huge quaternion overflow (and would divide
                // it down to zero), a tiny one's underflow: scale it first.
                let m = s[3..7].iter().fold(0.0f64, |m, v| m.max(v.abs()));
                if m > 0.0 {
                    s[3..7].iter_mut().for_each(|v| *v /= m);
                }
                n = (s[3] * s[3] + s[4] * s[4] + s[5] * s[5] + s[6] * s[6]).sqrt();
            }
            if n > 0.0 {
                for v in &mut s[3..7] {
                    *v /= n;
                }
            }
        }
        crate::space::Space::Se2(_) => s[2] = crate::space::se2::wrap_angle(s[2]),
        crate::space::Space::RealVector(_) => {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::{Bvh, TriMesh};
    use crate::space::Space;
    use crate::validity::RigidBodyChecker;

    /// A huge or tiny (finite) quaternion normalises to the rotation it
    /// stands for, not to zero (its squares would overflow or underflow).
    #[test]
    fn huge_and_tiny_quaternions_normalise_to_their_rotation() {
        let ok = |r: Result<Bvh>| r.unwrap_or_else(|e| panic!("{e}"));
        let nothing = RigidBodyChecker::new(
            ok(Bvh::build(&TriMesh::default(), "robot")),
            ok(Bvh::build(&TriMesh::default(), "env")),
            false,
        );
        let si = Arc::new(SpaceInformation::new(
            Space::se3([-1.0; 3], [1.0; 3]).unwrap_or_else(|e| panic!("{e}")),
            Arc::new(nothing),
            0.01,
        ));
        for (q, unit) in [
            ([1e200, 0.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0]),
            ([0.0, 0.0, -3e-200, 4e-200], [0.0, 0.0, -0.6, 0.8]),
            ([0.0, 0.0, 0.0, 2.0], [0.0, 0.0, 0.0, 1.0]),
        ] {
            let start = [0.0, 0.0, 0.0, q[0], q[1], q[2], q[3]].to_vec();
            let p = Problem::new(si.clone(), start.clone(), start, 0.0).unwrap_or_else(|e| panic!("{e}"));
            for (got, want) in p.start[3..].iter().zip(unit) {
                assert!((got - want).abs() < 1e-15, "{q:?} -> {:?}", &p.start[3..]);
            }
            assert!(p.check_start_goal().is_ok());
        }
    }
}
