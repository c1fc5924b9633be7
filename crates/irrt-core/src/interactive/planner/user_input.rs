//! The planner's side of the user (Algorithm 2, step 1): reading the user
//! source each iteration, the predefined path the `path` sampler needs, and
//! the adaptive mode's measurements (`adaptive`, the paper's §VII
//! conclusion).

use std::time::Instant;

use super::{IrrtPlanner, UserSource};
use crate::error::{IrrtError, Result};
use crate::interactive::adaptive::UserMeter;
use crate::interactive::simulated_user::UserClock;
use crate::interactive::user::UserInput;

/// The rate, per second of wall time, at which a simulated user on the
/// seconds clock reports a pose: the viewer's and a 3D mouse's rate (the
/// iterations clock reports every iteration, for determinism).
pub const SIMULATED_DEVICE_HZ: f64 = 60.0;

impl IrrtPlanner {
    /// Takes what the sampler needs from the user model the planner will
    /// be stepped with (`path` samples around its predefined path); an
    /// input error when the sampler needs a path and the user has none.
    pub fn attach_user(&mut self, source: &UserSource) -> Result<()> {
        let path = match source {
            UserSource::Simulated(sim) => sim.predefined_path(),
            _ => None,
        };
        match path {
            Some(p) if !p.is_empty() => self.sampler.set_predefined_path(&self.problem.si.space, p),
            _ if self.config.sampler.needs_predefined_path() => {
                return Err(IrrtError::input(
                    "sampler",
                    format!(
                    "'{}' samples around a predefined user path: give a simulated user with a path, or use 'path-live'",
                    self.config.sampler.name()
                ),
                ))
            }
            _ => {}
        }
        Ok(())
    }

    /// Reads the user from `source` (step 1) for clock time `t`.
    pub(in crate::interactive) fn read_user(&mut self, source: &mut UserSource, seen: &mut u64, t0: Instant) {
        let space = &self.problem.si.space;
        match source {
            UserSource::None => {}
            UserSource::Slot(slot) => {
                if slot.check(self.iterations) == *seen {
                    return;
                }
                // A copy per write (at most the device's rate), so a device
                // re-sending a still pose does not redo the L_near query.
                let before = self.user.as_ref().map(|u| u.q.clone());
                let (v, stamp) = slot.read_if_newer(*seen, &mut self.user);
                *seen = v;
                // Iterations completed between the write and this read: 1
                // when the write landed while an iteration ran.
                self.user_latency = Some(self.iterations.saturating_sub(stamp));
                if before.as_deref() != self.user.as_ref().map(|u| &u.q[..]) {
                    self.user_moved = true;
                    if let Some(u) = &self.user {
                        self.sampler.record_user(space, &u.q, self.res.sigma);
                    }
                    self.measure_user();
                }
            }
            UserSource::Simulated(sim) => {
                let t = match sim.clock() {
                    // The session loop's own iterations: a second thread's would
                    // make the user walk twice as fast as its tree can follow.
                    UserClock::Iterations => (self.iterations - self.thread_iterations) as f64,
                    UserClock::Seconds => {
                        // A device reports at its rate, not once per iteration: a new
                        // jittered pose every iteration (30,000 a second) made the
                        // hand's noise alone earn I-RRT-Connect's user iterations.
                        let t = t0.elapsed().as_secs_f64();
                        let tick = (t * SIMULATED_DEVICE_HZ) as u64 + 1;
                        if tick == *seen && self.user.is_some() {
                            return;
                        }
                        *seen = tick;
                        t
                    }
                };
                let user = self.user.get_or_insert_with(|| UserInput { q: vec![], fu: vec![] });
                sim.update(space, &self.scale, t, &self.forces.fa, user);
                self.user_moved = true;
                self.sampler.record_user(space, &user.q, self.res.sigma);
                self.measure_user();
            }
        }
    }

    /// A resumed session's meter, and the parameters it gives.
    pub(in crate::interactive) fn restore_meter(&mut self, meter: UserMeter) {
        self.meter = meter;
        if self.config.adaptive && self.meter.updates > 0 {
            let period = (self.config.uniform_period_min, self.config.uniform_period_max);
            self.live = self.meter.adapt(self.res.sigma, self.config.alpha, period, self.res.range);
            self.set_stds();
        }
    }

    /// The adaptive mode: measure the new `q_user`, set σ, the period and α.
    fn measure_user(&mut self) {
        if !self.config.adaptive {
            return;
        }
        let Some(u) = &self.user else { return };
        let si = &self.problem.si;
        let penetrating = !si.is_collision_free(&u.q);
        // The nearest of L_near (kept for Fa; one iteration old): no extra query.
        let lead = self.l_near.first().map_or(0.0, |&(_, d)| d);
        self.meter.update(&si.space, &self.scale, &u.q, self.iterations, penetrating, lead);
        let period = (self.config.uniform_period_min, self.config.uniform_period_max);
        self.live = self.meter.adapt(self.res.sigma, self.config.alpha, period, self.res.range);
        self.set_stds();
    }
}
