//! Geometric paths as flat state arrays: length and full validation.

use crate::motion::MotionValidator;
use crate::space::StateSpace;
use crate::validity::SpaceInformation;

/// Where a path first fails.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum PathDefect {
    /// State `index` is out of bounds or in collision.
    State { index: usize, out_of_bounds: bool },
    /// The motion from state `index` to `index + 1` collides.
    Motion { index: usize },
}

/// Sum of the distances between consecutive states.
pub fn path_length(si: &SpaceInformation, path: &[f64]) -> f64 {
    let n = si.space.state_len();
    path.chunks_exact(n).zip(path.chunks_exact(n).skip(1)).map(|(a, b)| si.space.distance(a, b)).sum()
}

/// Checks every state and every motion at the validation resolution.
pub fn validate_path(si: &SpaceInformation, path: &[f64]) -> Result<(), PathDefect> {
    let n = si.space.state_len();
    let mut mv = MotionValidator::new(si);
    let states: Vec<&[f64]> = path.chunks_exact(n).collect();
    for (index, s) in states.iter().enumerate() {
        if !si.is_valid(s) {
            return Err(PathDefect::State { index, out_of_bounds: !si.space.satisfies_bounds(s) });
        }
    }
    for (index, w) in states.windows(2).enumerate() {
        if !mv.check_motion(si, w[0], w[1]) {
            return Err(PathDefect::Motion { index });
        }
    }
    Ok(())
}
