//! I-RRT parameters, with the paper's defaults (§VI: α = 0.5, p = 10), and
//! I-RRT-Connect's (`connect`, `authority`; `planner/connect.rs`).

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
    /// PATH: an isotropic Gaussian around a point of the user's *predefined*
    /// path (§VII: the simulated user follows one), chosen uniformly by arc
    /// length; needs a user that has one.
    Path,
    /// PATH (live): around a point of the path the user has walked so far.
    PathLive,
    /// MAG + CS: MAG with the force-dependent uniform shot of the `irrt` sampler.
    MagCs,
    /// PATH + CS: PATH with the force-dependent uniform shot of the `irrt` sampler.
    PathCs,
    /// Uniform over the bounds (RRT's sampling).
    Uniform,
    /// CONTACT: `mag+cs` with every other shot moved onto the obstacles'
    /// surface; with no user, around the most blocked nodes (`contact_sampler`).
    Contact,
}

impl SamplerKind {
    pub const NAMES: [&'static str; 8] =
        ["irrt", "mag", "path", "path-live", "mag+cs", "path+cs", "uniform", "contact"];

    pub fn from_name(name: &str) -> Result<Self> {
        Ok(match name {
            "irrt" => SamplerKind::Irrt,
            "mag" => SamplerKind::Mag,
            "path" => SamplerKind::Path,
            "path-live" => SamplerKind::PathLive,
            "mag+cs" => SamplerKind::MagCs,
            "path+cs" => SamplerKind::PathCs,
            "uniform" => SamplerKind::Uniform,
            "contact" => SamplerKind::Contact,
            other => {
                return Err(IrrtError::input(
                    "sampler",
                    format!("unknown sampler '{other}' (known: {})", Self::NAMES.join(", ")),
                ))
            }
        })
    }

    /// Samples around the predefined path (needs a user with one).
    pub fn needs_predefined_path(self) -> bool {
        matches!(self, SamplerKind::Path | SamplerKind::PathCs)
    }

    pub fn name(self) -> &'static str {
        match self {
            SamplerKind::Irrt => "irrt",
            SamplerKind::Mag => "mag",
            SamplerKind::Path => "path",
            SamplerKind::PathLive => "path-live",
            SamplerKind::MagCs => "mag+cs",
            SamplerKind::PathCs => "path+cs",
            SamplerKind::Uniform => "uniform",
            SamplerKind::Contact => "contact",
        }
    }
}

/// When no σ is given: this fraction of the space's maximum extent ...
pub const DEFAULT_SIGMA_FRACTION: f64 = 0.02;
/// ... but at most this fraction of the robot's radius (a displacement of
/// the robot; see `metric`): one rule for every problem, so a long robot
/// in a big scene (bugtrap's rod) is not given a σ that turns it by tens
/// of degrees.
pub const DEFAULT_SIGMA_ROBOT_FRACTION: f64 = 0.05;

/// Default `k` and `collision_cost` of the choice of `q_near`.
pub const DEFAULT_K: usize = 1;
pub const DEFAULT_COLLISION_COST: f64 = 1.0;
/// The largest `k` accepted (a k-nearest query per iteration).
pub const MAX_K: usize = 64;

#[derive(Clone, Debug, PartialEq)]
pub struct IrrtConfig {
    pub sampler: SamplerKind,
    /// Share of the user in `Fr = α Fu + (1 − α) Fa` (paper: 0.5).
    pub alpha: f64,
    /// Number of tree nodes near `q_user` whose centre of mass gives `Fa` (paper: 10).
    pub p: usize,
    /// Standard deviation of the samplers, a displacement of the robot
    /// (`metric`); `None`: the least of `DEFAULT_SIGMA_FRACTION` × the
    /// maximum extent and `DEFAULT_SIGMA_ROBOT_FRACTION` × the robot's radius.
    pub sigma: Option<f64>,
    /// Standard deviation of the rotation coordinates in radians; `None`:
    /// σ as a displacement (σ / robot radius radians).
    pub sigma_rotation: Option<f64>,
    /// `q_near` is the node of least cost `d (1 + collision_cost · Lc)`
    /// among the `k` nearest to `q_rand` (§IV: "the most interesting nodes");
    /// `k = 1` is plain nearest.
    pub k: usize,
    pub collision_cost: f64,
    /// Set σ, the uniform-shot period and α online from the measured user
    /// (`adaptive`); the fixed values above are then its starting point and
    /// σ its reference.
    pub adaptive: bool,
    /// Longest extension; `None`: 20 % of the maximum extent (as RRT's range).
    pub range: Option<f64>,
    /// Probability of sampling the goal (as OMPL's RRT: 0.05).
    pub goal_bias: f64,
    /// The uniform-shot period `x` of `irrt`, `mag+cs` and `path+cs` ranges
    /// over `[uniform_period_min, uniform_period_max]`, growing linearly
    /// with the normalised |Fu| (`force`): a still user gets a uniform shot
    /// every `uniform_period_min`, a user pushing at full strength every
    /// `uniform_period_max`.
    pub uniform_period_min: u32,
    pub uniform_period_max: u32,
    /// `Fa = fa_gain · (COM − q_user)`, then saturated to `fa_saturation`
    /// (`None`: the range) — in metric tangent coordinates; its normalised
    /// form is `Fa / fa_saturation`.
    pub fa_gain: f64,
    pub fa_saturation: Option<f64>,
    /// The length of a full-strength `Fu` (`None`: σ): the normalised user
    /// force is `Fu / fu_unit`, its length clamped to 1.
    pub fu_unit: Option<f64>,
    /// I-RRT-Connect: a goal tree too, grown by the computer's share
    /// (RRT-Connect's iterations) and by the user's (I-RRT's iteration on
    /// the tree nearest `q_user`); every new node tries to join the other tree.
    pub connect: bool,
    /// I-RRT-Connect: the computer's share of the iterations while the user
    /// moves (a still user, or none, leaves every iteration to the computer).
    pub authority: f64,
    pub seed: u64,
}

/// A new authority for a running planner (`IrrtPlanner::set_authority`,
/// `Session::set_authority`): I-RRT-Connect's only, in [0, 1].
pub(crate) fn check_live_authority(connect: bool, authority: f64) -> Result<()> {
    if !connect {
        return Err(IrrtError::input("authority", "only I-RRT-Connect (connect = true) shares authority"));
    }
    if !(0.0..=1.0).contains(&authority) {
        return Err(IrrtError::input("authority", format!("must be in [0, 1], got {authority}")));
    }
    Ok(())
}

/// The default `authority`: the computer takes every iteration but the
/// one a moving user earns each time it has moved σ (`planner/connect.rs`).
/// At a person's pace that already keeps the tree with the hand through a
/// narrow passage (bugtrap, analysis: as fast as I-RRT), while a steady user
/// share costs the computer's own search its share where it would have
/// solved alone (Twistycool, 10 seeds, one thread: 1.02 s at 1.0, 1.39 s at
/// 0.9, 2.87 s at 0.5, RRT-Connect alone 0.99 s; docs/irrt-connect.md).
pub const DEFAULT_AUTHORITY: f64 = 1.0;

impl Default for IrrtConfig {
    fn default() -> Self {
        IrrtConfig {
            sampler: SamplerKind::Irrt,
            alpha: 0.5,
            p: 10,
            sigma: None,
            sigma_rotation: None,
            k: DEFAULT_K,
            collision_cost: DEFAULT_COLLISION_COST,
            adaptive: false,
            range: None,
            goal_bias: 0.05,
            uniform_period_min: 2,
            uniform_period_max: 20,
            fa_gain: 1.0,
            fa_saturation: None,
            fu_unit: None,
            connect: false,
            authority: DEFAULT_AUTHORITY,
            seed: 0,
        }
    }
}

/// The configuration with every default resolved against a space.
#[derive(Clone, Debug)]
pub struct Resolved {
    pub sigma: f64,
    /// σ of the rotation coordinates, in metric units.
    pub sigma_rotation: f64,
    pub range: f64,
    pub fa_saturation: f64,
    pub fu_unit: f64,
}

impl IrrtConfig {
    /// The planner's name: `irrt`, or `irrt-connect` with `connect`.
    pub fn planner_name(&self) -> &'static str {
        if self.connect {
            "irrt-connect"
        } else {
            "irrt"
        }
    }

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
        finite_pos(self.sigma_rotation, "sigma_rotation")?;
        finite_pos(self.range, "range")?;
        finite_pos(self.fa_saturation, "fa_saturation")?;
        finite_pos(self.fu_unit, "fu_unit")?;
        if !(1..=MAX_K).contains(&self.k) {
            return Err(IrrtError::input("k", format!("must be in [1, {MAX_K}]")));
        }
        if !(self.collision_cost.is_finite() && self.collision_cost >= 0.0) {
            return Err(IrrtError::input("collision_cost", "must be a finite non-negative number"));
        }
        if !(0.0..=1.0).contains(&self.goal_bias) {
            return Err(IrrtError::input("goal_bias", "must be in [0, 1]"));
        }
        if self.uniform_period_min == 0 || self.uniform_period_max < self.uniform_period_min {
            return Err(IrrtError::input("uniform_period", "need 1 <= min <= max"));
        }
        if !(0.0..=1.0).contains(&self.authority) {
            return Err(IrrtError::input("authority", "must be in [0, 1]"));
        }
        if !(self.fa_gain.is_finite() && self.fa_gain >= 0.0) {
            return Err(IrrtError::input("fa_gain", "must be a finite non-negative number"));
        }
        Ok(())
    }

    /// Defaults resolved for a problem's space and robot (radius `None`: no robot).
    pub fn resolve(&self, space: &crate::space::Space, robot_radius: Option<f64>) -> Resolved {
        let extent = space.maximum_extent();
        let range = crate::planner::range_or_default(self.range, space);
        let by_extent = DEFAULT_SIGMA_FRACTION * extent;
        let sigma = self.sigma.unwrap_or(match robot_radius {
            Some(r) if r > 0.0 => by_extent.min(DEFAULT_SIGMA_ROBOT_FRACTION * r),
            _ => by_extent,
        });
        let radius = robot_radius.filter(|r| *r > 0.0);
        let sigma_rotation = match (self.sigma_rotation, radius) {
            (Some(rad), Some(r)) => rad * r,
            (Some(rad), None) => rad * super::metric::metric_scale(space, None).last().copied().unwrap_or(1.0),
            (None, _) => sigma,
        };
        Resolved {
            sigma,
            sigma_rotation,
            range,
            fa_saturation: self.fa_saturation.unwrap_or(range),
            fu_unit: self.fu_unit.unwrap_or(sigma),
        }
    }
}
