//! SAMPLED_CONFIG (§V-B) and the variants of the §VII analysis.
//!
//! All Gaussians are isotropic with standard deviation σ in metric
//! tangent coordinates (see `metric`), one Gaussian variable per dimension,
//! rotations in the tangent space at the centre; results are clamped into
//! the bounds. Every sampler first shoots the goal with probability
//! `goal_bias` (OMPL's RRT does the same), and falls back to uniform
//! sampling while there is no user.
//!
//! The `irrt` sampler stretches its Gaussian along `Fr`: σ across,
//! `σ (1 + |Fr| / σ)` along (so a force as long as σ doubles the axis), and
//! shoots uniformly once every `x` shots, `x = round(x_min (1 + |Fu| / σ))`
//! clamped to `[x_min, x_max]`: a fast, confident user gets fewer uniform
//! shots, a still user gets one every `x_min`.

use super::config::{IrrtConfig, SamplerKind};
use super::metric::{metric_log, metric_retract, norm};
use crate::rng::Rng;
use crate::space::{Space, StateSpace};

/// Where a sample came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shot {
    Goal,
    Uniform,
    /// Around the user (position, path point or ellipse).
    Guided,
}

/// The uniform-shot period of the `irrt` sampler for a user force |Fu|.
pub fn uniform_period(fu_norm: f64, sigma: f64, min: u32, max: u32) -> u32 {
    let x = f64::from(min) * (1.0 + fu_norm / sigma);
    (x.round() as u32).clamp(min, max)
}

pub struct Sampler {
    kind: SamplerKind,
    shots: u64,
    /// The user's path so far (flat states), one point per σ/2 of motion.
    trace: Vec<f64>,
    z: Vec<f64>,
    tmp: Vec<f64>,
}

impl Sampler {
    pub fn new(kind: SamplerKind, space: &Space) -> Self {
        let d = space.dimension();
        Sampler { kind, shots: 0, trace: Vec::new(), z: vec![0.0; d], tmp: vec![0.0; d] }
    }

    /// A sampler that has drawn `shots` samples and recorded `trace` (a saved session).
    pub(super) fn restored(kind: SamplerKind, space: &Space, shots: u64, trace: Vec<f64>) -> Self {
        Sampler { shots, trace, ..Sampler::new(kind, space) }
    }

    pub fn kind(&self) -> SamplerKind {
        self.kind
    }

    /// Samples drawn so far (the `irrt` sampler's uniform shots follow this count).
    pub fn shots(&self) -> u64 {
        self.shots
    }

    pub fn trace(&self) -> &[f64] {
        &self.trace
    }

    /// Appends `q` to the user's path when it moved σ/2 from the last point.
    pub fn record_user(&mut self, space: &Space, q: &[f64], sigma: f64) {
        let n = space.state_len();
        let far = match self.trace.len() {
            0 => true,
            len => space.distance(&self.trace[len - n..], q) >= 0.5 * sigma,
        };
        if far {
            self.trace.extend_from_slice(q);
        }
    }

    /// An isotropic Gaussian around `centre`, written to `out`.
    fn gaussian(&mut self, rng: &mut Rng, space: &Space, scale: &[f64], centre: &[f64], sigma: f64, out: &mut [f64]) {
        for z in self.z.iter_mut() {
            *z = sigma * rng.normal();
        }
        metric_retract(space, scale, centre, &self.z, &mut self.tmp, out);
        space.enforce_bounds(out);
    }

    /// The elliptic Gaussian around `centre`, stretched along `fr`.
    fn elliptic(&mut self, rng: &mut Rng, space: &Space, scale: &[f64], centre: &[f64], fr: &[f64], sigma: f64, out: &mut [f64]) {
        for z in self.z.iter_mut() {
            *z = sigma * rng.normal();
        }
        let len = norm(fr);
        if len > 0.0 {
            // z + (s − 1)(z·u)u with u = Fr/|Fr|, s = 1 + |Fr|/σ.
            let along: f64 = self.z.iter().zip(fr).map(|(z, f)| z * f).sum::<f64>() / len;
            let k = (len / sigma) * along / len;
            for (z, f) in self.z.iter_mut().zip(fr) {
                *z += k * f;
            }
        }
        metric_retract(space, scale, centre, &self.z, &mut self.tmp, out);
        space.enforce_bounds(out);
    }

    /// One `q_rand`. `user`: `(q_user, Fu)` when a user is present.
    #[allow(clippy::too_many_arguments)]
    pub fn sample(
        &mut self,
        rng: &mut Rng,
        space: &Space,
        scale: &[f64],
        config: &IrrtConfig,
        sigma: f64,
        user: Option<(&[f64], &[f64])>,
        fr: &[f64],
        goal: &[f64],
        out: &mut [f64],
    ) -> Shot {
        self.shots += 1;
        if rng.uniform01() < config.goal_bias {
            out.copy_from_slice(goal);
            return Shot::Goal;
        }
        let Some((q_user, fu)) = user else {
            space.sample_uniform(rng, out);
            return Shot::Uniform;
        };
        let uniform = match self.kind {
            SamplerKind::Uniform => true,
            SamplerKind::Irrt => {
                let x = uniform_period(norm(fu), sigma, config.uniform_period_min, config.uniform_period_max);
                self.shots % u64::from(x) == 0
            }
            SamplerKind::MagCs | SamplerKind::PathCs => rng.uniform01() < config.cs_fraction,
            SamplerKind::Mag | SamplerKind::Path => false,
        };
        if uniform {
            space.sample_uniform(rng, out);
            return Shot::Uniform;
        }
        match self.kind {
            SamplerKind::Irrt => self.elliptic(rng, space, scale, q_user, fr, sigma, out),
            SamplerKind::Path | SamplerKind::PathCs if !self.trace.is_empty() => {
                let n = space.state_len();
                let i = rng.below(self.trace.len() / n);
                let centre = std::mem::take(&mut self.trace);
                self.gaussian(rng, space, scale, &centre[i * n..(i + 1) * n], sigma, out);
                self.trace = centre;
            }
            _ => self.gaussian(rng, space, scale, q_user, sigma, out),
        }
        Shot::Guided
    }
}

/// Metric tangent coordinates of `q` at `centre` (for tests and statistics).
pub fn offset(space: &Space, scale: &[f64], centre: &[f64], q: &[f64]) -> Vec<f64> {
    let mut v = vec![0.0; space.dimension()];
    metric_log(space, scale, centre, q, &mut v);
    v
}
