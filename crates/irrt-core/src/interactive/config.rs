//! I-RRT parameters, with the paper's defaults (§VI: α = 0.5, p = 10).

use crate::error::{IrrtError, Result};
use crate::space::StateSpace;

/// Where `q_rand` comes from (the paper's §V-B sampler and the four
/// variants of its §VII analysis, plus plain uniform sampling).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SamplerKind {
    /// The elliptic Gaussian centred on `q_user`, stretched along `Fr`,
    /// with a uniform shot once every `x` shots, `x` set from |Fu|.
    Irrt,
    /// MAG: an isotropic Gaussian around the user's current position.
    Mag,
    /// PATH: an isotropic Gaussian around a point of the user's path so far.
    Path,
    /// MAG + CS: MAG with uniform C-space samples mixed in.
    MagCs,
    /// PATH + CS: PATH with uniform C-space samples mixed in.
    PathCs,
    /// Uniform over the bounds (RRT's sampling).
    Uniform,
}

impl SamplerKind {
    pub const NAMES: [&'static str; 6] = ["irrt", "mag", "path", "mag+cs", "path+cs", "uniform"];

    pub fn from_name(name: &str) -> Result<Self> {
        Ok(match name {
            "irrt" => SamplerKind::Irrt,
            "mag" => SamplerKind::Mag,
            "path" => SamplerKind::Path,
            "mag+cs" => SamplerKind::MagCs,
            "path+cs" => SamplerKind::PathCs,
            "uniform" => SamplerKind::Uniform,
            other => {
                return Err(IrrtError::input(
                    "sampler",
                    format!("unknown sampler '{other}' (known: {})", Self::NAMES.join(", ")),
                ))
            }
        })
    }

    pub fn name(self) -> &'static str {
        match self {
            SamplerKind::Irrt => "irrt",
            SamplerKind::Mag => "mag",
            SamplerKind::Path => "path",
            SamplerKind::MagCs => "mag+cs",
            SamplerKind::PathCs => "path+cs",
            SamplerKind::Uniform => "uniform",
        }
    }
}

/// When a problem gives no σ, σ is this fraction of the space's maximum extent.
pub const DEFAULT_SIGMA_FRACTION: f64 = 0.02;

#[derive(Clone, Debug, PartialEq)]
pub struct IrrtConfig {
    pub sampler: SamplerKind,
    /// Share of the user in `Fr = α Fu + (1 − α) Fa` (paper: 0.5).
    pub alpha: f64,
    /// Number of tree nodes near `q_user` whose centre of mass gives `Fa` (paper: 10).
    pub p: usize,
    /// Standard deviation of the samplers, in scene distance units; `None`:
    /// `DEFAULT_SIGMA_FRACTION` of the maximum extent.
    pub sigma: Option<f64>,
    /// Longest extension; `None`: 20 % of the maximum extent (as RRT's range).
    pub range: Option<f64>,
    /// Probability of sampling the goal (as OMPL's RRT: 0.05).
    pub goal_bias: f64,
    /// The `irrt` sampler's uniform-shot period `x` ranges over
    /// `[uniform_period_min, uniform_period_max]`, growing with |Fu| / σ.
    pub uniform_period_min: u32,
    pub uniform_period_max: u32,
    /// Probability of a uniform sample for `mag+cs` and `path+cs`.
    pub cs_fraction: f64,
    /// `Fa = fa_gain · (COM − q_user)`, then saturated to `fa_saturation`
    /// (`None`: the range) — in metric tangent coordinates.
    pub fa_gain: f64,
    pub fa_saturation: Option<f64>,
    pub seed: u64,
}

impl Default for IrrtConfig {
    fn default() -> Self {
        IrrtConfig {
            sampler: SamplerKind::Irrt,
            alpha: 0.5,
            p: 10,
            sigma: None,
            range: None,
            goal_bias: 0.05,
            uniform_period_min: 2,
            uniform_period_max: 20,
            cs_fraction: 0.5,
            fa_gain: 1.0,
            fa_saturation: None,
            seed: 0,
        }
    }
}

/// The configuration with every default resolved against a space.
#[derive(Clone, Debug)]
pub struct Resolved {
    pub sigma: f64,
    pub range: f64,
    pub fa_saturation: f64,
}

impl IrrtConfig {
    pub fn validate(&self) -> Result<()> {
        let finite_pos = |v: Option<f64>, f: &str| match v {
            Some(x) if !(x.is_finite() && x > 0.0) => Err(IrrtError::input(f, "must be a positive number")),
            _ => Ok(()),
        };
        if !(0.0..=1.0).contains(&self.alpha) {
            return Err(IrrtError::input("alpha", "must be in [0, 1]"));
        }
        if self.p == 0 {
            return Err(IrrtError::input("p", "must be at least 1"));
        }
        finite_pos(self.sigma, "sigma")?;
        finite_pos(self.range, "range")?;
        finite_pos(self.fa_saturation, "fa_saturation")?;
        if !(0.0..=1.0).contains(&self.goal_bias) {
            return Err(IrrtError::input("goal_bias", "must be in [0, 1]"));
        }
        if !(0.0..=1.0).contains(&self.cs_fraction) {
            return Err(IrrtError::input("cs_fraction", "must be in [0, 1]"));
        }
        if self.uniform_period_min == 0 || self.uniform_period_max < self.uniform_period_min {
            return Err(IrrtError::input("uniform_period", "need 1 <= min <= max"));
        }
        if !(self.fa_gain.is_finite() && self.fa_gain >= 0.0) {
            return Err(IrrtError::input("fa_gain", "must be a finite non-negative number"));
        }
        Ok(())
    }

    pub fn resolve(&self, space: &crate::space::Space) -> Resolved {
        let extent = space.maximum_extent();
        let range = self.range.unwrap_or(crate::planner::DEFAULT_RANGE_FRACTION * extent);
        Resolved {
            sigma: self.sigma.unwrap_or(DEFAULT_SIGMA_FRACTION * extent),
            range,
            fa_saturation: self.fa_saturation.unwrap_or(range),
        }
    }
}
