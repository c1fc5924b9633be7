//! A simulated user (the paper's §VII analysis): follows a polyline of
//! configurations at a constant speed — C-space distance per planner
//! iteration (deterministic: the user is stepped inside the planner loop,
//! so the same seed gives the same tree) or per second (real time) — with
//! optional Gaussian jitter (imprecision; the user may penetrate
//! obstacles, as in the paper), and stops at the end of the path.
//!
//! `Fu` is the user's velocity along the path times a horizon
//! (`fu_horizon`, in the same clock units), i.e. the displacement the user
//! is about to make; jitter does not enter `Fu` (its derivative is noise).
//!
//! A user on a *leash* feels `Fa` (§V-A: "Fa is sent to the I-Device, thus
//! providing a guiding pseudo-force that will slightly influence the user's
//! movements"): while `|Fa|` — the distance from the user to the
//! label-weighted centre of the tree nodes nearest to them — exceeds the
//! leash, the user is pulled back: they walk back along their path at their
//! speed (`Fu` points back) until the tree is within the leash again, then
//! lead on. So they neither run ahead of a tree stuck at a passage nor wait
//! for it forever where it cannot follow: they go back to where it is and
//! lead it through again, as a person feeling the force does. Without a
//! leash the user ignores `Fa` and is at arc length `t · speed`, as in the
//! paper's §VII.

use super::metric::{metric_log, metric_retract, norm};
use super::polyline::Polyline;
use super::user::UserInput;
use crate::error::{IrrtError, Result};
use crate::rng::Rng;
use crate::space::{Space, StateSpace};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum UserClock {
    /// `speed` is distance per planner iteration.
    Iterations,
    /// `speed` is distance per second of wall time.
    Seconds,
}

impl UserClock {
    pub fn from_name(name: &str) -> Result<Self> {
        match name {
            "iterations" => Ok(UserClock::Iterations),
            "seconds" => Ok(UserClock::Seconds),
            other => Err(IrrtError::input("user_clock", format!("unknown clock '{other}' (iterations, seconds)"))),
        }
    }

    /// Default `Fu` horizon: 100 iterations, or half a second.
    pub fn default_horizon(self) -> f64 {
        match self {
            UserClock::Iterations => 100.0,
            UserClock::Seconds => 0.5,
        }
    }
}

#[derive(Clone, Debug)]
pub struct SimulatedUser {
    path: Polyline,
    speed: f64,
    pub clock: UserClock,
    jitter: f64,
    fu_horizon: f64,
    rng: Rng,
    tangent: Vec<f64>,
    tmp: Vec<f64>,
    nominal: Vec<f64>,
    leash: Option<f64>,
    /// The user's own clock (a leashed user's runs back while they are
    /// pulled back) and the planner clock at the last update.
    own: f64,
    last_t: Option<f64>,
}

impl SimulatedUser {
    /// `path`: flat states (at least one); `speed` > 0; `jitter` ≥ 0 (metric units).
    pub fn new(
        space: &Space,
        path: Vec<f64>,
        speed: f64,
        clock: UserClock,
        jitter: f64,
        fu_horizon: Option<f64>,
        seed: u64,
    ) -> Result<Self> {
        let n = space.state_len();
        if path.is_empty() || !path.len().is_multiple_of(n) {
            return Err(IrrtError::input("user_path", format!("needs rows of {n} values")));
        }
        if path.iter().any(|v| !v.is_finite()) {
            return Err(IrrtError::input("user_path", "contains NaN or infinity"));
        }
        if !(speed.is_finite() && speed > 0.0) {
            return Err(IrrtError::input("user_speed", "must be a positive number"));
        }
        if !(jitter.is_finite() && jitter >= 0.0) {
            return Err(IrrtError::input("user_jitter", "must be a finite non-negative number"));
        }
        let fu_horizon = fu_horizon.unwrap_or(clock.default_horizon());
        if !(fu_horizon.is_finite() && fu_horizon >= 0.0) {
            return Err(IrrtError::input("fu_horizon", "must be a finite non-negative number"));
        }
        let d = space.dimension();
        Ok(SimulatedUser {
            path: Polyline::new(space, path),
            speed,
            clock,
            jitter,
            fu_horizon,
            // The user's imprecision has its own stream, so it does not
            // depend on how many random numbers the planner drew.
            rng: Rng::seed_from_u64(seed ^ 0x005E_ED0F_05E4),
            tangent: vec![0.0; d],
            tmp: vec![0.0; d],
            nominal: vec![0.0; n],
            leash: None,
            own: 0.0,
            last_t: None,
        })
    }

    /// Makes the user walk back while `|Fa|` exceeds `leash` (metric units; `None`: ignores `Fa`).
    pub fn with_leash(mut self, leash: Option<f64>) -> Result<Self> {
        if let Some(l) = leash {
            if !(l.is_finite() && l > 0.0) {
                return Err(IrrtError::input("user_leash", "must be a positive number"));
            }
        }
        self.leash = leash;
        Ok(self)
    }

    /// Continues a leashed user's clocks (`UserModelState::Path`).
    pub fn with_clocks(mut self, own: f64, last_t: Option<f64>) -> Self {
        self.own = own;
        self.last_t = last_t;
        self
    }

    /// The user's own clock for planner clock `t`, after feeling `fa`, and
    /// the direction they walk in: 1 forwards, −1 pulled back, 0 at the start.
    fn advance(&mut self, t: f64, fa: &[f64]) -> (f64, f64) {
        let Some(leash) = self.leash else {
            return (t.max(0.0), 1.0);
        };
        let back = norm(fa) > leash;
        let dt = self.last_t.map_or(0.0, |last| (t - last).max(0.0));
        if self.last_t.is_none() {
            self.own = t.max(0.0);
        } else if back {
            self.own = (self.own - dt).max(0.0);
        } else {
            // Not past the end: a user who waited there walks back at once.
            self.own = (self.own + dt).min(self.duration());
        }
        self.last_t = Some(t);
        let direction = if !back {
            1.0
        } else if self.own > 0.0 {
            -1.0
        } else {
            0.0
        };
        (self.own, direction)
    }

    /// Continues with a saved jitter stream (`Rng::state`).
    pub fn with_rng_state(mut self, s: [u64; 4], spare: Option<f64>) -> Self {
        self.rng = Rng::from_state(s, spare);
        self
    }

    pub fn total_length(&self) -> f64 {
        self.path.total_length()
    }

    /// Clock time at which the user reaches the end of the path.
    pub fn duration(&self) -> f64 {
        self.total_length() / self.speed
    }

    /// At the end of the path at planner clock `t` (a leashed user: at its last update).
    pub fn finished(&self, t: f64) -> bool {
        let own = if self.leash.is_some() { self.own } else { t };
        own * self.speed >= self.total_length()
    }

    /// The state at arc length `s` along the path (clamped to its ends), and the segment index.
    fn nominal_at(&mut self, space: &Space, s: f64) -> usize {
        self.path.point_at(space, s, &mut self.nominal)
    }
}

impl super::UserModel for SimulatedUser {
    fn clock(&self) -> UserClock {
        self.clock
    }

    fn predefined_path(&self) -> Option<&[f64]> {
        Some(self.path.states())
    }

    fn save(&self) -> super::UserModelState {
        super::UserModelState::Path {
            path: self.path.states().to_vec(),
            speed: self.speed,
            clock: self.clock,
            jitter: self.jitter,
            fu_horizon: self.fu_horizon,
            rng: self.rng.state(),
            leash: self.leash,
            own: self.own,
            last_t: self.last_t,
        }
    }

    /// The user's input at clock time `t` (iterations or seconds since the start).
    fn update(&mut self, space: &Space, scale: &[f64], t: f64, fa: &[f64], out: &mut UserInput) {
        let n = space.state_len();
        let (own, direction) = self.advance(t, fa);
        let s = own * self.speed;
        let seg = self.nominal_at(space, s);
        out.q.resize(n, 0.0);
        out.fu.resize(space.dimension(), 0.0);
        out.fu.iter_mut().for_each(|v| *v = 0.0);
        if direction != 0.0 && s < self.total_length() && self.path.segments() > 0 {
            let (a, b) = self.path.segment(n, seg);
            metric_log(space, scale, a, b, &mut self.tangent);
            let len = norm(&self.tangent);
            if len > 0.0 {
                let k = direction * self.speed * self.fu_horizon / len;
                for (f, v) in out.fu.iter_mut().zip(&self.tangent) {
                    *f = k * v;
                }
            }
        }
        if self.jitter > 0.0 {
            for v in self.tangent.iter_mut() {
                *v = self.jitter * self.rng.normal();
            }
            metric_retract(space, scale, &self.nominal, &self.tangent, &mut self.tmp, &mut out.q);
            space.enforce_bounds(&mut out.q);
        } else {
            out.q.copy_from_slice(&self.nominal);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::interactive::UserModel;

    /// No planner force: a leashed user walks as an unleashed one.
    const NO_FA: &[f64] = &[];

    fn space() -> Space {
        Space::se2([-10.0, -10.0], [10.0, 10.0]).unwrap()
    }

    #[test]
    fn follows_the_path_at_its_speed_and_stops_at_the_end() {
        let sp = space();
        let path = vec![0.0, 0.0, 0.0, 4.0, 0.0, 0.0, 4.0, 3.0, 0.0];
        let mut u = SimulatedUser::new(&sp, path, 0.5, UserClock::Iterations, 0.0, Some(10.0), 1).unwrap();
        assert!((u.total_length() - 7.0).abs() < 1e-12);
        let mut inp = UserInput { q: vec![], fu: vec![] };
        u.update(&sp, &[1.0, 1.0, 1.0], 4.0, NO_FA, &mut inp); // s = 2
        assert!((inp.q[0] - 2.0).abs() < 1e-12 && inp.q[1].abs() < 1e-12);
        assert!((inp.fu[0] - 5.0).abs() < 1e-12, "Fu = speed × horizon along the path: {:?}", inp.fu);
        u.update(&sp, &[1.0, 1.0, 1.0], 10.0, NO_FA, &mut inp); // s = 5: one unit up the second segment
        assert!((inp.q[0] - 4.0).abs() < 1e-12 && (inp.q[1] - 1.0).abs() < 1e-12);
        assert!((inp.fu[1] - 5.0).abs() < 1e-12);
        u.update(&sp, &[1.0, 1.0, 1.0], 1e6, NO_FA, &mut inp);
        assert!((inp.q[0] - 4.0).abs() < 1e-12 && (inp.q[1] - 3.0).abs() < 1e-12);
        assert!(inp.fu.iter().all(|v| *v == 0.0), "a user at the end is still");
        assert!(u.finished(14.0) && !u.finished(13.9));
    }

    #[test]
    fn jitter_is_gaussian_around_the_path_and_reproducible() {
        let sp = space();
        let path = vec![0.0, 0.0, 0.0, 4.0, 0.0, 0.0];
        let mut a = SimulatedUser::new(&sp, path.clone(), 0.1, UserClock::Iterations, 0.2, None, 3).unwrap();
        let mut b = SimulatedUser::new(&sp, path, 0.1, UserClock::Iterations, 0.2, None, 3).unwrap();
        let (mut ia, mut ib) = (UserInput { q: vec![], fu: vec![] }, UserInput { q: vec![], fu: vec![] });
        let mut sum_y2 = 0.0;
        let n = 4000;
        for i in 0..n {
            a.update(&sp, &[1.0, 1.0, 1.0], 10.0, NO_FA, &mut ia);
            b.update(&sp, &[1.0, 1.0, 1.0], 10.0, NO_FA, &mut ib);
            assert_eq!(ia.q, ib.q, "same seed, same user (iteration {i})");
            sum_y2 += ia.q[1] * ia.q[1];
        }
        let sd = (sum_y2 / n as f64).sqrt();
        assert!((sd - 0.2).abs() < 0.02, "jitter sd {sd}");
    }

    #[test]
    fn rejects_bad_paths() {
        let sp = space();
        assert!(SimulatedUser::new(&sp, vec![0.0; 4], 1.0, UserClock::Seconds, 0.0, None, 0).is_err());
        assert!(SimulatedUser::new(&sp, vec![0.0, f64::NAN, 0.0], 1.0, UserClock::Seconds, 0.0, None, 0).is_err());
        assert!(SimulatedUser::new(&sp, vec![0.0; 3], 0.0, UserClock::Seconds, 0.0, None, 0).is_err());
    }

    #[test]
    fn a_leashed_user_is_pulled_back_while_fa_exceeds_the_leash_and_then_leads_on() {
        let sp = space();
        let path = vec![0.0, 0.0, 0.0, 10.0, 0.0, 0.0];
        let new = || SimulatedUser::new(&sp, path.clone(), 0.5, UserClock::Iterations, 0.0, Some(10.0), 1).unwrap();
        let mut u = new().with_leash(Some(1.0)).unwrap();
        let mut inp = UserInput { q: vec![], fu: vec![] };
        let (near, far) = ([0.5, 0.0, 0.0], [0.0, 1.5, 0.0]);
        for t in 0..=4 {
            u.update(&sp, &[1.0, 1.0, 1.0], f64::from(t), &near, &mut inp);
        }
        assert!((inp.q[0] - 2.0).abs() < 1e-12, "|Fa| within the leash: walks at its speed ({})", inp.q[0]);
        assert!(inp.fu[0] > 0.0);
        for t in 5..=7 {
            u.update(&sp, &[1.0, 1.0, 1.0], f64::from(t), &far, &mut inp);
            let back = 2.0 - 0.5 * f64::from(t - 4);
            assert!((inp.q[0] - back).abs() < 1e-12, "pulled back at t = {t}: {} != {back}", inp.q[0]);
            assert!(inp.fu[0] < 0.0, "Fu points back along the path");
        }
        for t in 8..=10 {
            u.update(&sp, &[1.0, 1.0, 1.0], f64::from(t), &far, &mut inp);
            assert!(inp.q[0].abs() < 1e-12, "back at the start it stays: {}", inp.q[0]);
            assert!(inp.fu.iter().all(|v| *v == 0.0), "and is still");
        }
        u.update(&sp, &[1.0, 1.0, 1.0], 12.0, &near, &mut inp); // two iterations of walking on
        assert!((inp.q[0] - 1.0).abs() < 1e-12, "leads on from where it was: {}", inp.q[0]);
        for t in 13..=100 {
            u.update(&sp, &[1.0, 1.0, 1.0], f64::from(t), &near, &mut inp); // reaches the end (t = 30) and stays there
        }
        assert!((inp.q[0] - 10.0).abs() < 1e-12 && u.finished(100.0));
        u.update(&sp, &[1.0, 1.0, 1.0], 101.0, &far, &mut inp);
        assert!((inp.q[0] - 9.5).abs() < 1e-12, "waiting at the end does not bank time: {}", inp.q[0]);
        // Without a leash the same forces change nothing.
        let mut free = new();
        free.update(&sp, &[1.0, 1.0, 1.0], 12.0, &far, &mut inp);
        assert!((inp.q[0] - 6.0).abs() < 1e-12);
        assert!(new().with_leash(Some(0.0)).is_err() && new().with_leash(Some(f64::NAN)).is_err());
    }
}
