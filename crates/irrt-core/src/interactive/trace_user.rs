//! Replaying a recorded user (issue: record and replay): a trace of
//! timestamped `q_user` and `Fu` samples, as an interactive session records
//! them, played back as a simulated user — by the recorded wall-clock times
//! (`Seconds`) or by the planner iteration at which each sample was
//! recorded (`Iterations`, deterministic: one person's guidance becomes a
//! reproducible benchmark case). Between samples the state is interpolated
//! (shortest arc / slerp) and `Fu` linearly; before the first sample the
//! user is at the first; after the last, still at the last with `Fu = 0`.

use super::simulated_user::UserClock;
use super::user::UserInput;
use super::UserModel;
use crate::error::{IrrtError, Result};
use crate::space::{Space, StateSpace};

#[derive(Clone, Debug)]
pub struct TraceUser {
    clock: UserClock,
    times: Vec<f64>,
    states: Vec<f64>,
    fu: Vec<f64>,
    /// Index of the segment used last (playback moves forward).
    cursor: usize,
}

impl TraceUser {
    /// `times` (non-decreasing, one per sample, in the clock's units),
    /// `states` flat, `fu` flat metric tangent vectors (or empty: zero).
    pub fn new(space: &Space, clock: UserClock, times: Vec<f64>, states: Vec<f64>, fu: Vec<f64>) -> Result<Self> {
        let (n, d) = (space.state_len(), space.dimension());
        let count = times.len();
        if count == 0 || states.len() != count * n {
            return Err(IrrtError::input("user_trace", format!("needs one state of {n} values per time stamp")));
        }
        let fu = if fu.is_empty() { vec![0.0; count * d] } else { fu };
        if fu.len() != count * d {
            return Err(IrrtError::input("user_trace", format!("needs one Fu of {d} values per time stamp")));
        }
        if times.iter().chain(&states).chain(&fu).any(|v| !v.is_finite()) {
            return Err(IrrtError::input("user_trace", "contains NaN or infinity"));
        }
        if times.windows(2).any(|w| w[1] < w[0]) {
            return Err(IrrtError::input("user_trace", "time stamps must not decrease"));
        }
        Ok(TraceUser { clock, times, states, fu, cursor: 0 })
    }

    /// Resumes playback at segment `cursor` (a saved session).
    pub fn with_cursor(mut self, cursor: usize) -> Result<Self> {
        if cursor > 0 && cursor + 1 >= self.times.len() {
            return Err(IrrtError::input("user_trace", format!("cursor {cursor} is past the last segment")));
        }
        self.cursor = cursor;
        Ok(self)
    }

    pub fn len(&self) -> usize {
        self.times.len()
    }

    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }

    /// Clock time of the last sample.
    pub fn duration(&self) -> f64 {
        self.times.last().copied().unwrap_or(0.0)
    }
}

impl UserModel for TraceUser {
    fn clock(&self) -> UserClock {
        self.clock
    }

    fn save(&self) -> super::UserModelState {
        super::UserModelState::Trace {
            clock: self.clock,
            times: self.times.clone(),
            states: self.states.clone(),
            fu: self.fu.clone(),
            cursor: self.cursor,
        }
    }

    /// A recording does not feel `Fa`: it replays what the person did.
    fn update(&mut self, space: &Space, _scale: &[f64], t: f64, _fa: &[f64], out: &mut UserInput) {
        let (n, d) = (space.state_len(), space.dimension());
        out.q.resize(n, 0.0);
        out.fu.resize(d, 0.0);
        let last = self.times.len() - 1;
        if t >= self.times[last] {
            out.q.copy_from_slice(&self.states[last * n..]);
            out.fu.iter_mut().for_each(|f| *f = 0.0);
            return;
        }
        if t <= self.times[0] {
            out.q.copy_from_slice(&self.states[..n]);
            out.fu.copy_from_slice(&self.fu[..d]);
            return;
        }
        // Playback is forward in time: start from the cursor, else search.
        if !(self.times[self.cursor] <= t && t < self.times[self.cursor + 1]) {
            self.cursor = self.times.partition_point(|&x| x <= t).saturating_sub(1).min(last - 1);
        }
        let i = self.cursor;
        let (t0, t1) = (self.times[i], self.times[i + 1]);
        let s = if t1 > t0 { ((t - t0) / (t1 - t0)).clamp(0.0, 1.0) } else { 1.0 };
        space.interpolate(&self.states[i * n..(i + 1) * n], &self.states[(i + 1) * n..(i + 2) * n], s, &mut out.q);
        for (k, f) in out.fu.iter_mut().enumerate() {
            *f = (1.0 - s) * self.fu[i * d + k] + s * self.fu[(i + 1) * d + k];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn replays_by_time_with_interpolation_and_stops_at_the_end() {
        let sp = Space::se2([-10.0, -10.0], [10.0, 10.0]).unwrap();
        let times = vec![0.0, 10.0, 20.0];
        let states = vec![0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 2.0, 0.0];
        let fu = vec![1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0];
        let mut u = TraceUser::new(&sp, UserClock::Iterations, times, states, fu).unwrap();
        let mut inp = UserInput { q: vec![], fu: vec![] };
        u.update(&sp, &[1.0, 1.0, 1.0], 5.0, &[], &mut inp);
        assert_eq!(inp.q, vec![0.5, 0.0, 0.0]);
        assert_eq!(inp.fu, vec![0.5, 0.5, 0.0]);
        u.update(&sp, &[1.0, 1.0, 1.0], 15.0, &[], &mut inp);
        assert_eq!(inp.q, vec![1.0, 1.0, 0.0]);
        u.update(&sp, &[1.0, 1.0, 1.0], 2.0, &[], &mut inp); // going back in time also works
        assert!((inp.q[0] - 0.2).abs() < 1e-12);
        u.update(&sp, &[1.0, 1.0, 1.0], 99.0, &[], &mut inp);
        assert_eq!(inp.q, vec![1.0, 2.0, 0.0]);
        assert_eq!(inp.fu, vec![0.0; 3]);
    }

    #[test]
    fn rejects_bad_traces() {
        let sp = Space::se2([-10.0, -10.0], [10.0, 10.0]).unwrap();
        let c = UserClock::Seconds;
        assert!(TraceUser::new(&sp, c, vec![], vec![], vec![]).is_err());
        assert!(TraceUser::new(&sp, c, vec![0.0], vec![0.0; 4], vec![]).is_err());
        assert!(TraceUser::new(&sp, c, vec![1.0, 0.0], vec![0.0; 6], vec![]).is_err());
        assert!(TraceUser::new(&sp, c, vec![0.0], vec![f64::NAN, 0.0, 0.0], vec![]).is_err());
        assert!(TraceUser::new(&sp, c, vec![0.0], vec![0.0; 3], vec![0.0; 2]).is_err());
    }
}
