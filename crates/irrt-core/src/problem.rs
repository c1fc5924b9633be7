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
            let n = (s[3] * s[3] + s[4] * s[4] + s[5] * s[5] + s[6] * s[6]).sqrt();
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
