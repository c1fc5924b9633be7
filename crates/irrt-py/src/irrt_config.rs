//! `NativeIrrtConfig` and `NativeUserPath`: the I-RRT parameters and a
//! simulated user, built once from Python keywords and shared by
//! `plan_irrt` and `NativeSession`.

use irrt_core::interactive::{IrrtConfig, SamplerKind, SimulatedUser, TraceUser, UserClock, UserModel};
use irrt_core::Problem;
use numpy::{PyReadonlyArray1, PyReadonlyArray2};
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
    #[pyo3(signature = (*, sampler="irrt", alpha=0.5, p=10, sigma=None, sigma_rotation=None, k=1, collision_cost=1.0,
                        adaptive=false, range=None, goal_bias=0.05, uniform_period_min=2, uniform_period_max=20,
                        fa_gain=1.0, fa_saturation=None, fu_unit=None, seed=0))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        sampler: &str,
        alpha: f64,
        p: usize,
        sigma: Option<f64>,
        sigma_rotation: Option<f64>,
        k: usize,
        collision_cost: f64,
        adaptive: bool,
        range: Option<f64>,
        goal_bias: f64,
        uniform_period_min: u32,
        uniform_period_max: u32,
        fa_gain: f64,
        fa_saturation: Option<f64>,
        fu_unit: Option<f64>,
        seed: u64,
    ) -> PyResult<Self> {
        let config = IrrtConfig {
            sampler: SamplerKind::from_name(sampler).py_err()?,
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
        let si = &problem.problem.si;
        let r = self.config.resolve(&si.space, si.robot_radius());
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
    pub(crate) leash: Option<f64>,
}

#[pymethods]
impl NativeUserPath {
    #[new]
    #[pyo3(signature = (path, *, speed, clock="iterations", jitter=0.0, fu_horizon=None, leash=None))]
    fn new(
        path: PyReadonlyArray2<'_, f64>,
        speed: f64,
        clock: &str,
        jitter: f64,
        fu_horizon: Option<f64>,
        leash: Option<f64>,
    ) -> PyResult<Self> {
        let width = path.as_array().ncols();
        let flat = flat_states(&path, width, "user_path").py_err()?;
        Ok(NativeUserPath {
            path: flat,
            speed,
            clock: UserClock::from_name(clock).py_err()?,
            jitter,
            fu_horizon,
            leash,
        })
    }
}

impl NativeUserPath {
    pub(crate) fn build(&self, problem: &Problem, seed: u64) -> PyResult<SimulatedUser> {
        let n = problem.state_len();
        if !self.path.len().is_multiple_of(n) {
            return Err(irrt_core::IrrtError::input("user_path", format!("needs rows of {n} values"))).py_err();
        }
        SimulatedUser::new(
            &problem.si.space,
            self.path.clone(),
            self.speed,
            self.clock,
            self.jitter,
            self.fu_horizon,
            seed,
        )
        .and_then(|u| u.with_leash(self.leash))
        .py_err()
    }
}

/// A recorded user trace to replay: time stamps (seconds or planner
/// iterations, per `clock`), states, and optionally Fu per sample.
#[pyclass(module = "irrt._core", frozen)]
pub struct NativeUserTrace {
    times: Vec<f64>,
    states: Vec<f64>,
    fu: Vec<f64>,
    clock: UserClock,
}

#[pymethods]
impl NativeUserTrace {
    #[new]
    #[pyo3(signature = (times, states, fu=None, *, clock="seconds"))]
    fn new(
        times: PyReadonlyArray1<'_, f64>,
        states: PyReadonlyArray2<'_, f64>,
        fu: Option<PyReadonlyArray2<'_, f64>>,
        clock: &str,
    ) -> PyResult<Self> {
        let width = states.as_array().ncols();
        Ok(NativeUserTrace {
            times: times.as_array().to_vec(),
            states: flat_states(&states, width, "user_trace").py_err()?,
            fu: match fu {
                Some(f) => {
                    let w = f.as_array().ncols();
                    flat_states(&f, w, "user_trace").py_err()?
                }
                None => Vec::new(),
            },
            clock: UserClock::from_name(clock).py_err()?,
        })
    }
}

/// The user model a Python `user=` argument describes (a path or a trace).
pub(crate) fn user_model(
    user: Option<&Bound<'_, PyAny>>,
    problem: &Problem,
    seed: u64,
) -> PyResult<Option<Box<dyn UserModel>>> {
    let Some(obj) = user else { return Ok(None) };
    if let Ok(path) = obj.cast::<NativeUserPath>() {
        return Ok(Some(Box::new(path.get().build(problem, seed)?)));
    }
    if let Ok(trace) = obj.cast::<NativeUserTrace>() {
        let t = trace.get();
        let model =
            TraceUser::new(&problem.si.space, t.clock, t.times.clone(), t.states.clone(), t.fu.clone()).py_err()?;
        return Ok(Some(Box::new(model)));
    }
    Err(irrt_core::IrrtError::input("user", "expected a NativeUserPath or a NativeUserTrace")).py_err()
}
