//! Path simplification by shortcutting (after OMPL's `PathSimplifier`:
//! `reduceVertices` then `shortcutPath`). Every change is made only when
//! the new motion is valid, and the result is validated as a whole again;
//! if that ever failed, the input path is returned unchanged.

use crate::motion::MotionValidator;
use crate::path::{path_length, validate_path};
use crate::rng::Rng;
use crate::space::StateSpace;
use crate::validity::SpaceInformation;

/// Attempts per pass, relative to the number of states (OMPL uses similar budgets).
const ATTEMPTS_PER_STATE: usize = 4;
const MIN_ATTEMPTS: usize = 50;

/// A shorter valid path with the same end points (or the same path).
pub fn simplify(si: &SpaceInformation, path: &[f64], seed: u64) -> Vec<f64> {
    let n = si.space.state_len();
    if path.len() < 3 * n {
        return path.to_vec();
    }
    let mut rng = Rng::seed_from_u64(seed);
    let mut mv = MotionValidator::new(si);
    let mut states: Vec<Vec<f64>> = path.chunks_exact(n).map(<[f64]>::to_vec).collect();
    reduce_vertices(si, &mut mv, &mut rng, &mut states);
    shortcut(si, &mut mv, &mut rng, &mut states);
    reduce_vertices(si, &mut mv, &mut rng, &mut states);
    let out: Vec<f64> = states.concat();
    let shorter = path_length(si, &out) <= path_length(si, path);
    if shorter && validate_path(si, &out).is_ok() {
        out
    } else {
        path.to_vec()
    }
}

/// Removes the states between i and j when i→j is directly valid.
fn reduce_vertices(si: &SpaceInformation, mv: &mut MotionValidator, rng: &mut Rng, states: &mut Vec<Vec<f64>>) {
    let attempts = (states.len() * ATTEMPTS_PER_STATE).max(MIN_ATTEMPTS);
    for _ in 0..attempts {
        if states.len() < 3 {
            return;
        }
        let i = rng.below(states.len() - 2);
        let j = i + 2 + rng.below(states.len() - i - 2);
        if mv.check_motion(si, &states[i], &states[j]) {
            states.drain(i + 1..j);
        }
    }
}

/// Connects two random points on different segments when that is valid and shorter.
fn shortcut(si: &SpaceInformation, mv: &mut MotionValidator, rng: &mut Rng, states: &mut Vec<Vec<f64>>) {
    let n = si.space.state_len();
    let attempts = (states.len() * ATTEMPTS_PER_STATE).max(MIN_ATTEMPTS);
    let (mut a, mut b) = (vec![0.0; n], vec![0.0; n]);
    for _ in 0..attempts {
        let segments = states.len() - 1;
        if segments < 2 {
            return;
        }
        let s1 = rng.below(segments);
        let s2 = rng.below(segments);
        let (s1, s2) = if s1 < s2 { (s1, s2) } else { (s2, s1) };
        if s1 == s2 {
            continue;
        }
        let (t1, t2) = (rng.uniform01(), rng.uniform01());
        si.space.interpolate(&states[s1], &states[s1 + 1], t1, &mut a);
        si.space.interpolate(&states[s2], &states[s2 + 1], t2, &mut b);
        let old: f64 = si.space.distance(&a, &states[s1 + 1])
            + (s1 + 1..s2).map(|k| si.space.distance(&states[k], &states[k + 1])).sum::<f64>()
            + si.space.distance(&states[s2], &b);
        if si.space.distance(&a, &b) >= old {
            continue;
        }
        // s1→a and b→s2+1 are parts of checked motions, but a motion is only
        // checked at its own resolution points, so check the pieces too.
        if mv.check_motion(si, &states[s1], &a)
            && mv.check_motion(si, &a, &b)
            && mv.check_motion(si, &b, &states[s2 + 1])
        {
            states.splice(s1 + 1..=s2, [a.clone(), b.clone()]);
        }
    }
}
