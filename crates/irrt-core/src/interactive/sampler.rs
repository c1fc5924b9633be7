//! SAMPLED_CONFIG (§V-B) and the variants of the §VII analysis.
//!
//! Gaussians are drawn in metric tangent coordinates (see `metric`: a
//! rotation counts as the displacement of the robot's points), one
//! Gaussian variable per dimension — σ on translation, the rotational σ on
//! rotation — rotations in the tangent space at the centre; results are
//! clamped into the bounds. Every sampler first shoots the goal with
//! probability `goal_bias` (OMPL's RRT does the same), and samples
//! uniformly while there is no user.
//!
//! The `irrt` sampler puts the Gaussian's probability centre ahead of
//! `q_user` along `Fr` (the paper: "a Gaussian probability center along
//! the Fr direction"), `SHIFT · σ · Fr` away, and stretches it along `Fr`
//! to `σ (1 + STRETCH |Fr|)`; `Fr` is dimensionless with `|Fr| ≤ 1`
//! (`force`), so at full strength the centre is 2σ ahead and the axis 3σ
//! long, and `±Fr` give mirrored distributions. `irrt`, `mag+cs` and
//! `path+cs` shoot uniformly once every `x` shots,
//! `x = x_min + round((x_max − x_min) |Fu'|)` with `Fu'` the normalised
//! user force: a still user gets a uniform shot every `x_min` (the RRT's
//! exploration the paper keeps for them), a user pushing at full strength
//! every `x_max`.
//!
//! `path` samples around the user's *predefined* path (the §VII user
//! follows one): a point chosen uniformly by arc length along all of it,
//! which is why the paper finds PATH "almost not affected by the user's
//! speed"; `path-live` samples around the path walked so far.

use super::config::{IrrtConfig, SamplerKind};
use super::metric::{metric_log, metric_retract, norm};
use super::polyline::Polyline;
use crate::rng::Rng;
use crate::space::{Space, StateSpace};

/// The centre of the `irrt` Gaussian is `SHIFT · σ · Fr` ahead of `q_user`.
pub const SHIFT: f64 = 2.0;
/// The `irrt` Gaussian's standard deviation along `Fr` is `σ (1 + STRETCH |Fr|)`.
pub const STRETCH: f64 = 2.0;

/// Where a sample came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shot {
    Goal,
    Uniform,
    /// Around the user (position, path point or ellipse).
    Guided,
    /// Not a sample of this sampler: the computer's share of I-RRT-Connect
    /// (an RRT-Connect iteration, with its own uniform sample).
    Computer,
}

/// The uniform-shot period for a normalised user force of length `fu_n` ∈ [0, 1].
pub fn uniform_period(fu_n: f64, min: u32, max: u32) -> u32 {
    let span = f64::from(max.saturating_sub(min));
    let x = f64::from(min) + (span * fu_n.clamp(0.0, 1.0)).round();
    (x as u32).clamp(min, max)
}

/// What a sample is drawn from at one iteration.
pub struct SampleInput<'a> {
    /// `(q_user, Fu')` when a user is present (`Fu'` normalised).
    pub user: Option<(&'a [f64], &'a [f64])>,
    /// `Fr`, dimensionless.
    pub fr: &'a [f64],
    pub goal: &'a [f64],
    /// σ (translation) and the standard deviation of each metric coordinate.
    pub sigma: f64,
    pub stds: &'a [f64],
    /// The uniform-shot period range (the adaptive mode moves it).
    pub period: (u32, u32),
}

pub struct Sampler {
    kind: SamplerKind,
    shots: u64,
    /// The user's path so far (flat states), one point per σ/2 of motion.
    trace: Vec<f64>,
    /// The user's predefined path (`path`).
    predefined: Polyline,
    z: Vec<f64>,
    tmp: Vec<f64>,
    centre: Vec<f64>,
}

impl Sampler {
    pub fn new(kind: SamplerKind, space: &Space) -> Self {
        let d = space.dimension();
        Sampler {
            kind,
            shots: 0,
            trace: Vec::new(),
            predefined: Polyline::default(),
            z: vec![0.0; d],
            tmp: vec![0.0; d],
            centre: vec![0.0; space.state_len()],
        }
    }

    /// A sampler that has drawn `shots` samples and recorded `trace` (a saved session).
    pub(super) fn restored(kind: SamplerKind, space: &Space, shots: u64, trace: Vec<f64>) -> Self {
        Sampler { shots, trace, ..Sampler::new(kind, space) }
    }

    pub fn kind(&self) -> SamplerKind {
        self.kind
    }

    /// Samples drawn so far (the uniform shots follow this count).
    pub fn shots(&self) -> u64 {
        self.shots
    }

    pub fn trace(&self) -> &[f64] {
        &self.trace
    }

    /// The predefined path `path` samples around (flat states).
    pub fn set_predefined_path(&mut self, space: &Space, path: &[f64]) {
        self.predefined = Polyline::new(space, path.to_vec());
    }

    pub fn has_predefined_path(&self) -> bool {
        !self.predefined.is_empty()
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

    /// A Gaussian of standard deviations `stds` around `centre`; with `fr`,
    /// shifted ahead along it and stretched along it (the `irrt` ellipse).
    fn gaussian(
        &mut self,
        rng: &mut Rng,
        space: &Space,
        scale: &[f64],
        input: &SampleInput<'_>,
        fr: Option<&[f64]>,
        out: &mut [f64],
    ) {
        for (z, s) in self.z.iter_mut().zip(input.stds) {
            *z = s * rng.normal();
        }
        if let Some(fr) = fr {
            let len = norm(fr);
            if len > 0.0 {
                // z + (s − 1)(z·u)u + SHIFT σ Fr, with u = Fr/|Fr| and s = 1 + STRETCH |Fr|.
                let along: f64 = self.z.iter().zip(fr).map(|(z, f)| z * f).sum::<f64>() / len;
                let k = STRETCH * along;
                for (z, f) in self.z.iter_mut().zip(fr) {
                    *z += k * f + SHIFT * input.sigma * f;
                }
            }
        }
        metric_retract(space, scale, &self.centre, &self.z, &mut self.tmp, out);
        space.enforce_bounds(out);
    }

    /// An isotropic Gaussian of standard deviations `stds` around `centre`
    /// (the `contact` sampler's no-user shots, around a blocked node).
    pub(super) fn gaussian_at(
        &mut self,
        rng: &mut Rng,
        space: &Space,
        scale: &[f64],
        stds: &[f64],
        centre: &[f64],
        out: &mut [f64],
    ) {
        self.centre.copy_from_slice(centre);
        for (z, s) in self.z.iter_mut().zip(stds) {
            *z = s * rng.normal();
        }
        metric_retract(space, scale, &self.centre, &self.z, &mut self.tmp, out);
        space.enforce_bounds(out);
    }

    /// A point of the predefined path, uniform by arc length, into `self.centre`.
    fn predefined_point(&mut self, rng: &mut Rng, space: &Space) {
        let total = self.predefined.total_length();
        if total <= 0.0 {
            // No length to draw along (one vertex, or all at one place): its start.
            let n = space.state_len();
            self.centre.copy_from_slice(&self.predefined.states()[..n]);
            return;
        }
        let s = rng.uniform01() * total;
        self.predefined.point_at(space, s, &mut self.centre);
    }

    /// One `q_rand`.
    pub fn sample(
        &mut self,
        rng: &mut Rng,
        space: &Space,
        scale: &[f64],
        config: &IrrtConfig,
        input: &SampleInput<'_>,
        out: &mut [f64],
    ) -> Shot {
        self.shots += 1;
        if rng.uniform01() < config.goal_bias {
            out.copy_from_slice(input.goal);
            return Shot::Goal;
        }
        let Some((q_user, fu_n)) = input.user else {
            space.sample_uniform(rng, out);
            return Shot::Uniform;
        };
        let uniform = match self.kind {
            SamplerKind::Uniform => true,
            SamplerKind::Irrt | SamplerKind::MagCs | SamplerKind::PathCs | SamplerKind::Contact => {
                let x = uniform_period(norm(fu_n), input.period.0, input.period.1);
                self.shots.is_multiple_of(u64::from(x))
            }
            SamplerKind::Mag | SamplerKind::Path | SamplerKind::PathLive => false,
        };
        if uniform {
            space.sample_uniform(rng, out);
            return Shot::Uniform;
        }
        let n = space.state_len();
        match self.kind {
            SamplerKind::Path | SamplerKind::PathCs if self.has_predefined_path() => self.predefined_point(rng, space),
            SamplerKind::PathLive if !self.trace.is_empty() => {
                let i = rng.below(self.trace.len() / n);
                self.centre.copy_from_slice(&self.trace[i * n..(i + 1) * n]);
            }
            _ => self.centre.copy_from_slice(q_user),
        }
        let fr = (self.kind == SamplerKind::Irrt).then_some(input.fr);
        self.gaussian(rng, space, scale, input, fr, out);
        Shot::Guided
    }
}

/// Metric tangent coordinates of `q` at `centre` (for tests and statistics).
pub fn offset(space: &Space, scale: &[f64], centre: &[f64], q: &[f64]) -> Vec<f64> {
    let mut v = vec![0.0; space.dimension()];
    metric_log(space, scale, centre, q, &mut v);
    v
}
