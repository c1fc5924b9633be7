//! `NativeIrrtConfig` and `NativeUserPath`: the I-RRT parameters and a
//! simulated user, built once from Python keywords and shared by
//! `plan_irrt` and `NativeSession`.

use irrt_core::interactive::{IrrtConfig, SamplerKind, SimulatedUser, UserClock};
use irrt_core::Problem;
use numpy::PyReadonlyArray2;
use pyo3::prelude::*;

use crate::errors::IntoPyResult;
use crate::problem::flat_states;

#[pyclass(module = "irrt._core", frozen)]
#[derive(Clone)]
pub struct NativeIrrtConfig {
    pub(crate) config: IrrtConfig,
}

#[pymethods]
impl NativeIrrtConfig {
    #[new]
    #[pyo3(signature = (*, sampler="irrt", alpha=0.5, p=10, sigma=None, range=None, goal_bias=0.05,
                        uniform_period_min=2, uniform_period_max=20, cs_fraction=0.5, fa_gain=1.0,
                        fa_saturation=None, seed=0))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        sampler: &str,
        alpha: f64,
        p: usize,
        sigma: Option<f64>,
        range: Option<f64>,
        goal_bias: f64,
        uniform_period_min: u32,
        uniform_period_max: u32,
        cs_fraction: f64,
        fa_gain: f64,
        fa_saturation: Option<f64>,
        seed: u64,
    ) -> PyResult<Self> {
        let config = IrrtConfig {
            sampler: SamplerKind::from_name(sampler).py_err()?,
            alpha,
            p,
            sigma,
            range,
            goal_bias,
            uniform_period_min,
            uniform_period_max,
            cs_fraction,
            fa_gain,
            fa_saturation,
            seed,
        };
        config.validate().py_err()?;
        Ok(NativeIrrtConfig { config })
    }

    #[getter]
    fn sampler(&self) -> &'static str {
        self.config.sampler.name()
    }
    #[getter]
    fn seed(&self) -> u64 {
        self.config.seed
    }
    /// σ, range and Fa saturation with the defaults resolved for `problem`.
    fn resolved(&self, problem: &crate::problem::NativeProblem) -> (f64, f64, f64) {
        let r = self.config.resolve(&problem.problem.si.space);
        (r.sigma, r.range, r.fa_saturation)
    }
}

/// A simulated user: a polyline followed at a speed per iteration or second.
#[pyclass(module = "irrt._core", frozen)]
pub struct NativeUserPath {
    pub(crate) path: Vec<f64>,
    pub(crate) speed: f64,
    pub(crate) clock: UserClock,
    pub(crate) jitter: f64,
    pub(crate) fu_horizon: Option<f64>,
}

#[pymethods]
impl NativeUserPath {
    #[new]
    #[pyo3(signature = (path, *, speed, clock="iterations", jitter=0.0, fu_horizon=None))]
    fn new(path: PyReadonlyArray2<'_, f64>, speed: f64, clock: &str, jitter: f64, fu_horizon: Option<f64>) -> PyResult<Self> {
        let width = path.as_array().ncols();
        let flat = flat_states(&path, width, "user_path").py_err()?;
        Ok(NativeUserPath { path: flat, speed, clock: UserClock::from_name(clock).py_err()?, jitter, fu_horizon })
    }
}

impl NativeUserPath {
    pub(crate) fn build(&self, problem: &Problem, seed: u64) -> PyResult<SimulatedUser> {
        let n = problem.state_len();
        if self.path.len() % n != 0 {
            return Err(irrt_core::IrrtError::input("user_path", format!("needs rows of {n} values"))).py_err();
        }
        SimulatedUser::new(&problem.si.space, self.path.clone(), self.speed, self.clock, self.jitter, self.fu_horizon, seed)
            .py_err()
    }
}
