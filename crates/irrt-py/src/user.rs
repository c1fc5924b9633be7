//! `NativeUserPath` and `NativeUserTrace`: a simulated user and a recorded
//! one, built once from Python keywords and shared by `plan_irrt` and
//! `NativeSession`.

use irrt_core::interactive::{SimulatedUser, TraceUser, UserClock, UserModel};
use irrt_core::Problem;
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;

use crate::arrays::flat_states;
use crate::errors::IntoPyResult;

/// A simulated user: a polyline followed at a speed per iteration or second.
#[cfg_attr(feature = "stub-gen", pyo3_stub_gen::derive::gen_stub_pyclass)]
#[pyclass(module = "irrt._core", frozen)]
pub struct NativeUserPath {
    pub(crate) path: Vec<f64>,
    pub(crate) speed: f64,
    pub(crate) clock: UserClock,
    pub(crate) jitter: f64,
    pub(crate) fu_horizon: Option<f64>,
    pub(crate) leash: Option<f64>,
    width: usize,
}

#[cfg_attr(feature = "stub-gen", pyo3_stub_gen::derive::gen_stub_pymethods)]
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
            width,
        })
    }

    /// The path, (n, state_len).
    #[getter]
    fn path<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        rows(py, &self.path, self.width)
    }
    #[getter]
    fn speed(&self) -> f64 {
        self.speed
    }
    #[getter]
    fn clock(&self) -> &'static str {
        self.clock.name()
    }
    #[getter]
    fn jitter(&self) -> f64 {
        self.jitter
    }
    #[getter]
    fn fu_horizon(&self) -> Option<f64> {
        self.fu_horizon
    }
    #[getter]
    fn leash(&self) -> Option<f64> {
        self.leash
    }
}

/// Flat values as `(rows, width)` rows.
fn rows<'py>(py: Python<'py>, flat: &[f64], width: usize) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let width = width.max(1);
    let whole = flat.len() / width * width;
    let arr = Array2::from_shape_vec((flat.len() / width, width), flat[..whole].to_vec())
        .map_err(|e| crate::errors::input_error("user", &e.to_string()))?;
    Ok(arr.into_pyarray(py))
}

impl NativeUserPath {
    /// A saved user (flat `path` in rows of `width`).
    pub(crate) fn saved(
        path: Vec<f64>,
        width: usize,
        speed: f64,
        clock: UserClock,
        jitter: f64,
        fu_horizon: Option<f64>,
        leash: Option<f64>,
    ) -> Self {
        NativeUserPath { path, speed, clock, jitter, fu_horizon, leash, width }
    }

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
#[cfg_attr(feature = "stub-gen", pyo3_stub_gen::derive::gen_stub_pyclass)]
#[pyclass(module = "irrt._core", frozen)]
pub struct NativeUserTrace {
    times: Vec<f64>,
    states: Vec<f64>,
    fu: Vec<f64>,
    clock: UserClock,
    widths: (usize, usize),
}

#[cfg_attr(feature = "stub-gen", pyo3_stub_gen::derive::gen_stub_pymethods)]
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
        let fu_width = fu.as_ref().map_or(0, |f| f.as_array().ncols());
        Ok(NativeUserTrace {
            times: times.as_array().to_vec(),
            states: flat_states(&states, width, "user_trace").py_err()?,
            fu: match fu {
                Some(f) => flat_states(&f, fu_width, "user_trace").py_err()?,
                None => Vec::new(),
            },
            clock: UserClock::from_name(clock).py_err()?,
            widths: (width, fu_width),
        })
    }

    #[getter]
    fn times<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.times.clone().into_pyarray(py)
    }
    /// The states, (n, state_len).
    #[getter]
    fn states<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        rows(py, &self.states, self.widths.0)
    }
    /// Fu per sample, (n, dimension); no rows without a recorded Fu.
    #[getter]
    fn fu<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        rows(py, &self.fu, self.widths.1)
    }
    #[getter]
    fn clock(&self) -> &'static str {
        self.clock.name()
    }
}

impl NativeUserTrace {
    /// A saved trace (flat states and Fu with their widths).
    pub(crate) fn saved(
        times: Vec<f64>,
        (states, width): (Vec<f64>, usize),
        (fu, fu_width): (Vec<f64>, usize),
        clock: UserClock,
    ) -> Self {
        NativeUserTrace { times, states, fu, clock, widths: (width, fu_width) }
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
