//! The iteration-rate cap of a session (`Session::set_max_rate`): the
//! planner thread sleeps between iterations, never the interaction loop.

use std::time::{Duration, Instant};

/// Each iteration is due `1 / rate` after the previous one; the thread
/// sleeps once it is 2 ms ahead, and a cap set or changed (or a pause)
/// restarts the schedule instead of catching up.
#[derive(Default)]
pub(super) struct Pace {
    due: Option<Instant>,
    rate: f64,
}

impl Pace {
    /// After an iteration; `rate` in iterations per second (0 or NaN: no cap).
    pub fn wait(&mut self, rate: f64) {
        if rate.is_nan() || rate <= 0.0 {
            self.due = None;
            return;
        }
        let now = Instant::now();
        let due = match self.due {
            Some(d) if rate == self.rate && d + Duration::from_millis(100) > now => d,
            _ => now,
        };
        self.rate = rate;
        let next = due + Duration::from_secs_f64(1.0 / rate);
        if next > now + Duration::from_millis(2) {
            std::thread::sleep(next - now);
        }
        self.due = Some(next);
    }
}
