//! Parameters adapted to the user (the paper's §VII conclusion: the
//! sampler, σ and the user's speed "should be adapted for each case";
//! tracking suits fast, precise users, a uniform component inexperienced
//! ones).
//!
//! `UserMeter` measures the user online, from each new `q_user`, with
//! exponential averages over about `WINDOW` user updates:
//! - **speed**: metric displacement per planner iteration;
//! - **wobble**: the jitter around the user's own trend, `|Δq − mean Δq| / √2`
//!   with the trend `mean Δq` averaged over the last `TREND` updates only
//!   (so a fast user's turns do not count as jitter); an independent jitter
//!   of standard deviation J per axis gives about J √d;
//! - **penetration**: the share of updates with the user's object inside
//!   an obstacle;
//! - **lead**: how far the user is ahead of the tree (distance to the
//!   nearest node), averaged over the last `TREND` updates only, so the
//!   regimes below switch as soon as the tree falls behind or catches up.
//!
//! From them, with `σ₀`, `α₀` and `[x_min, x_max]` the configured values:
//! - precision `P = (1 − penetration) · σ₀ / (σ₀ + wobble)` ∈ (0, 1];
//! - caught-up share `c = clamp(1 − lead / (4 σ₀), 0, 1)`: 1 when the tree
//!   is at the user (a slow user, or one waiting), 0 when it is 4 σ₀ or more
//!   behind (a fast user);
//! - `σ = σ₀ (0.7 + 0.6 c)`: a fast user the tree lags behind is tracked
//!   more tightly (0.7 σ₀); where the tree has caught up, it explores
//!   around and ahead of them (1.3 σ₀). (A wider range, 0.4–2 σ₀, was
//!   tried first: at 0.4 σ₀ the tree lost a fast, imprecise user.)
//! - lost share `L = clamp((lead − range) / range, 0, 1)`: the tree cannot
//!   reach the user's samples any more (the user ran ahead, or waits far
//!   away at the end of their path);
//! - uniform-shot bound `x_max' = x_min + round((x_max − x_min) (1 − 0.8 c) P (1 − L))`:
//!   a slow or imprecise user, or one the tree has lost, leaves more to the
//!   planner's own exploration, a fast precise one gets the tracking;
//! - `α = α₀ (1 − 0.5 L)`: a user the tree has lost leaves half of their
//!   share of `Fr` to `Fa`, which brings the samples back towards the tree.
//!   (Lowering α for imprecise users, tried first, lost the tree on the
//!   labyrinth: their motion still leads, their scatter is noise.)
//!
//! The rules were set from `benchmarks/adaptive_vs_fixed.py` (fast and
//! slow, precise and imprecise simulated users on the labyrinth, Twistycool
//! and bugtrap): tight σ paid for fast users, exploration for slow ones.

use super::metric::{metric_log, norm};
use crate::space::{Space, StateSpace};

/// User updates the averages span (their time constant).
pub const WINDOW: f64 = 200.0;
/// User updates the trend of the wobble spans.
pub const TREND: f64 = 20.0;

/// The values the adaptive mode sets.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Adapted {
    pub sigma: f64,
    pub period_max: u32,
    pub alpha: f64,
    pub precision: f64,
}

/// The user measured online (all averages start at zero).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct UserMeter {
    pub speed: f64,
    pub wobble: f64,
    pub penetration: f64,
    pub lead: f64,
    pub updates: u64,
    mean_step: Vec<f64>,
    last: Vec<f64>,
    last_iteration: u64,
    step: Vec<f64>,
}

impl UserMeter {
    /// The meter's averages as numbers (a saved session), and back.
    pub fn save(&self) -> Vec<f64> {
        let mut v =
            vec![self.speed, self.wobble, self.penetration, self.lead, self.updates as f64, self.last_iteration as f64];
        v.push(self.mean_step.len() as f64);
        v.extend_from_slice(&self.mean_step);
        v.extend_from_slice(&self.last);
        v
    }

    pub fn restore(v: &[f64]) -> Option<Self> {
        let d = *v.get(6)? as usize;
        if v.len() < 7 + d {
            return None;
        }
        Some(UserMeter {
            speed: v[0],
            wobble: v[1],
            penetration: v[2],
            lead: v[3],
            updates: v[4] as u64,
            last_iteration: v[5] as u64,
            mean_step: v[7..7 + d].to_vec(),
            last: v[7 + d..].to_vec(),
            step: vec![0.0; d],
        })
    }

    /// One user update at planner iteration `iteration`.
    #[allow(clippy::too_many_arguments)]
    pub fn update(&mut self, space: &Space, scale: &[f64], q: &[f64], iteration: u64, penetrating: bool, lead: f64) {
        let d = space.dimension();
        let k = 1.0 / WINDOW.min(self.updates as f64 + 1.0);
        if self.last.len() == q.len() {
            // Steps are one fewer than updates: their average starts at the first step.
            let k = 1.0 / WINDOW.min(self.updates as f64);
            self.step.resize(d, 0.0);
            metric_log(space, scale, &self.last, q, &mut self.step);
            let dt = iteration.saturating_sub(self.last_iteration).max(1) as f64;
            self.speed += k * (norm(&self.step) / dt - self.speed);
            if self.updates == 1 {
                self.mean_step = self.step.clone(); // the trend starts at the first step
            } else {
                let kt = 1.0 / TREND.min(self.updates as f64);
                let mut dev = 0.0;
                for (m, s) in self.mean_step.iter_mut().zip(&self.step) {
                    dev += (s - *m) * (s - *m);
                    *m += kt * (s - *m);
                }
                self.wobble += k * (dev.sqrt() / std::f64::consts::SQRT_2 - self.wobble);
            }
        }
        self.penetration += k * (f64::from(u8::from(penetrating)) - self.penetration);
        self.lead += (1.0 / TREND.min(self.updates as f64 + 1.0)) * (lead - self.lead);
        self.last.clear();
        self.last.extend_from_slice(q);
        self.last_iteration = iteration;
        self.updates += 1;
    }

    /// The rules of the module doc.
    pub fn adapt(&self, sigma0: f64, alpha0: f64, period: (u32, u32), range: f64) -> Adapted {
        let precision = (1.0 - self.penetration).clamp(0.0, 1.0) * sigma0 / (sigma0 + self.wobble);
        let caught_up = (1.0 - self.lead / (4.0 * sigma0)).clamp(0.0, 1.0);
        let sigma = sigma0 * (0.7 + 0.6 * caught_up);
        let span = f64::from(period.1.saturating_sub(period.0));
        let lost = if range > 0.0 { ((self.lead - range) / range).clamp(0.0, 1.0) } else { 0.0 };
        let period_max = period.0 + (span * (1.0 - 0.8 * caught_up) * precision * (1.0 - lost)).round() as u32;
        let alpha = alpha0 * (1.0 - 0.5 * lost);
        Adapted { sigma, period_max, alpha, precision }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::interactive::metric::metric_scale;
    use crate::rng::Rng;

    fn measure(jitter: f64, speed: f64, penetrate_every: u64) -> UserMeter {
        let sp = Space::se2([-100.0, -100.0], [100.0, 100.0]).unwrap();
        let scale = metric_scale(&sp, Some(1.0));
        let mut rng = Rng::seed_from_u64(3);
        let mut m = UserMeter::default();
        for i in 0..2000u64 {
            let x = -50.0 + speed * i as f64;
            let q = [x + jitter * rng.normal(), jitter * rng.normal(), 0.0];
            m.update(&sp, &scale, &q, i, penetrate_every > 0 && i % penetrate_every == 0, 0.5);
        }
        m
    }

    #[test]
    fn the_meter_measures_speed_wobble_and_penetration() {
        let steady = measure(0.0, 0.01, 0);
        assert!((steady.speed - 0.01).abs() < 1e-9 && steady.wobble < 1e-9 && steady.penetration == 0.0);
        let shaky = measure(0.1, 0.01, 4);
        // Two jittered axes of 0.1: |Δ| − trend ≈ 0.1 √2 √2 / √2.
        assert!(shaky.wobble > 0.1 && shaky.wobble < 0.2, "{}", shaky.wobble);
        assert!((shaky.penetration - 0.25).abs() < 0.05, "{}", shaky.penetration);
        assert!((shaky.lead - 0.5).abs() < 1e-9);
        let back = UserMeter::restore(&shaky.save()).unwrap();
        assert_eq!(back.save(), shaky.save());
    }

    #[test]
    fn fast_users_are_tracked_slow_ones_explored_imprecise_ones_given_less_authority() {
        let (s0, a0, period, range) = (0.05, 0.5, (2, 20), 2.0);
        let mut fast = measure(0.0, 0.01, 0);
        fast.lead = 1.0; // the tree 20 σ behind
        let mut slow = measure(0.0, 0.01, 0);
        slow.lead = 0.0; // the tree at the user
        let (f, s) = (fast.adapt(s0, a0, period, range), slow.adapt(s0, a0, period, range));
        assert!((f.sigma - 0.7 * s0).abs() < 1e-12 && (s.sigma - 1.3 * s0).abs() < 1e-12, "{f:?} {s:?}");
        assert_eq!(f.period_max, 20);
        assert!(s.period_max < 7, "{s:?}");
        let mut shaky = measure(0.1, 0.01, 4);
        shaky.lead = 1.0;
        let sh = shaky.adapt(s0, a0, period, range);
        assert!(sh.precision < 0.5 && sh.period_max < f.period_max && sh.alpha == f.alpha, "{sh:?} {f:?}");
        // A user a whole range ahead of the tree gives Fa the lead; two ranges: the tree explores.
        let mut far = measure(0.0, 0.01, 0);
        far.lead = 10.0;
        let lost = far.adapt(s0, a0, period, range);
        assert!((lost.alpha - 0.25).abs() < 1e-12 && lost.period_max == 2, "{lost:?}");
    }
}
