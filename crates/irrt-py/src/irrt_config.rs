//! `IrrtConfig` (`irrt.IRRT`): the I-RRT parameters with the core's
//! defaults (`irrt_core::interactive::IrrtConfig::default()`, the paper's
//! α = 0.5, p = 10), checked when built. The seed is not a parameter of the
//! planner but of the run: `plan_irrt` and `NativeSession` take it.

use irrt_core::interactive::{IrrtConfig as CoreConfig, SamplerKind};
use pyo3::prelude::*;

use crate::args::{arg, name};
use crate::errors::IntoPyResult;
use crate::mapping::pymethods_with_value;

const FIELDS: &[&str] = name::IRRT_CONFIG;

fn d() -> CoreConfig {
    CoreConfig::default()
}

/// I-RRT parameters, with the paper's defaults (α = 0.5, p = 10).
///
/// `sigma` is a displacement of the robot (a rotation counts as angle × the
/// problem's robot radius); by default the least of 2 % of the space's
/// maximum extent and 5 % of the robot's radius. `sigma_rotation` (radians)
/// overrides it for the rotation coordinates. `alpha` is the user's share of
/// `Fr` with both forces in one unit (`Fu / fu_unit`, default σ;
/// `Fa / fa_saturation`, default the range). `q_near` is the least
/// `d · (1 + collision_cost · Lc)` among the `k` nearest nodes (`k = 1`:
/// plain nearest). `adaptive` sets σ, the uniform-shot period and α online
/// from the measured user. `sampler="path"` samples around the simulated
/// user's predefined path; `"path-live"` around the path walked so far.
/// `range` (longest extension) defaults to 20 % of the extent, as RRT's.
/// `connect` makes it I-RRT-Connect (`irrt.IRRTConnect`): a goal tree too,
/// the computer taking the share `authority` of the iterations while the
/// user moves, and all of them while the user is still or absent.
#[cfg_attr(feature = "stub-gen", pyo3_stub_gen::derive::gen_stub_pyclass)]
#[pyclass(module = "irrt._core", frozen, eq)]
#[derive(Clone, PartialEq)]
pub struct IrrtConfig {
    pub(crate) config: CoreConfig,
}

pymethods_with_value!(IrrtConfig, "IrrtConfig", FIELDS, {
    #[new]
    #[pyo3(signature = (*, sampler=d().sampler.name().to_string(), alpha=d().alpha, p=d().p, sigma=d().sigma,
                        sigma_rotation=d().sigma_rotation, k=d().k, collision_cost=d().collision_cost,
                        adaptive=d().adaptive, range=d().range, goal_bias=d().goal_bias,
                        uniform_period_min=d().uniform_period_min, uniform_period_max=d().uniform_period_max,
                        fa_gain=d().fa_gain, fa_saturation=d().fa_saturation, fu_unit=d().fu_unit,
                        connect=d().connect, authority=d().authority))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        #[pyo3(from_py_with = arg::<name::sampler, _>)] sampler: String,
        #[pyo3(from_py_with = arg::<name::alpha, _>)] alpha: f64,
        #[pyo3(from_py_with = arg::<name::p, _>)] p: usize,
        #[pyo3(from_py_with = arg::<name::sigma, _>)] sigma: Option<f64>,
        #[pyo3(from_py_with = arg::<name::sigma_rotation, _>)] sigma_rotation: Option<f64>,
        #[pyo3(from_py_with = arg::<name::k, _>)] k: usize,
        #[pyo3(from_py_with = arg::<name::collision_cost, _>)] collision_cost: f64,
        #[pyo3(from_py_with = arg::<name::adaptive, _>)] adaptive: bool,
        #[pyo3(from_py_with = arg::<name::range, _>)] range: Option<f64>,
        #[pyo3(from_py_with = arg::<name::goal_bias, _>)] goal_bias: f64,
        #[pyo3(from_py_with = arg::<name::uniform_period_min, _>)] uniform_period_min: u32,
        #[pyo3(from_py_with = arg::<name::uniform_period_max, _>)] uniform_period_max: u32,
        #[pyo3(from_py_with = arg::<name::fa_gain, _>)] fa_gain: f64,
        #[pyo3(from_py_with = arg::<name::fa_saturation, _>)] fa_saturation: Option<f64>,
        #[pyo3(from_py_with = arg::<name::fu_unit, _>)] fu_unit: Option<f64>,
        #[pyo3(from_py_with = arg::<name::connect, _>)] connect: bool,
        #[pyo3(from_py_with = arg::<name::authority, _>)] authority: f64,
    ) -> PyResult<Self> {
        let config = CoreConfig {
            sampler: SamplerKind::from_name(&sampler).py_err()?,
            alpha,
            p,
            sigma,
            sigma_rotation,
            k,
            collision_cost,
            adaptive,
            range,
            goal_bias,
            uniform_period_min,
            uniform_period_max,
            fa_gain,
            fa_saturation,
            fu_unit,
            connect,
            authority,
            seed: 0,
        };
        config.validate().py_err()?;
        Ok(IrrtConfig { config })
    }

    #[getter]
    fn sampler(&self) -> &'static str {
        self.config.sampler.name()
    }
    #[getter]
    fn alpha(&self) -> f64 {
        self.config.alpha
    }
    #[getter]
    fn p(&self) -> usize {
        self.config.p
    }
    #[getter]
    fn sigma(&self) -> Option<f64> {
        self.config.sigma
    }
    #[getter]
    fn sigma_rotation(&self) -> Option<f64> {
        self.config.sigma_rotation
    }
    #[getter]
    fn k(&self) -> usize {
        self.config.k
    }
    #[getter]
    fn collision_cost(&self) -> f64 {
        self.config.collision_cost
    }
    #[getter]
    fn adaptive(&self) -> bool {
        self.config.adaptive
    }
    #[getter]
    fn range(&self) -> Option<f64> {
        self.config.range
    }
    #[getter]
    fn goal_bias(&self) -> f64 {
        self.config.goal_bias
    }
    #[getter]
    fn uniform_period_min(&self) -> u32 {
        self.config.uniform_period_min
    }
    #[getter]
    fn uniform_period_max(&self) -> u32 {
        self.config.uniform_period_max
    }
    #[getter]
    fn connect(&self) -> bool {
        self.config.connect
    }
    #[getter]
    fn authority(&self) -> f64 {
        self.config.authority
    }
    #[getter]
    fn fa_gain(&self) -> f64 {
        self.config.fa_gain
    }
    #[getter]
    fn fa_saturation(&self) -> Option<f64> {
        self.config.fa_saturation
    }
    #[getter]
    fn fu_unit(&self) -> Option<f64> {
        self.config.fu_unit
    }

    /// σ, range and Fa saturation with the defaults resolved for `problem`.
    fn resolved(&self, problem: &crate::problem::NativeProblem) -> (f64, f64, f64) {
        let si = &problem.problem.si;
        let r = self.config.resolve(&si.space, si.robot_radius());
        (r.sigma, r.range, r.fa_saturation)
    }

    /// This config: it is the native one already (kept for callers of the
    /// former Python `IRRT.native(seed)`; the seed is given to the run).
    #[pyo3(signature = (seed=0))]
    fn native(slf: Bound<'_, Self>, seed: u64) -> Bound<'_, Self> {
        let _ = seed;
        slf
    }

    fn __hash__(slf: &Bound<'_, Self>) -> PyResult<isize> {
        slf.repr()?.hash()
    }
});

impl IrrtConfig {
    /// The core config for a run with `seed`.
    pub(crate) fn seeded(&self, seed: u64) -> CoreConfig {
        CoreConfig { seed, ..self.config.clone() }
    }

    pub(crate) fn from_core(config: &CoreConfig) -> Self {
        IrrtConfig { config: CoreConfig { seed: 0, ..config.clone() } }
    }
}
