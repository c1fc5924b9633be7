//! Saved sessions from Python: `NativeSavedSession.read(path)` decodes a
//! file (docs/session-format.md) once; `check_problem` refuses another
//! problem; `start` resumes it as a new `NativeSession`. Reading, checking
//! and restoring release the GIL (a million-node file takes a moment).

use std::path::PathBuf;

use irrt_core::interactive::{SavedSession, Session, UserClock, UserModelState};
use numpy::ndarray::Array2;
use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::IntoPyResult;
use crate::plan::termination;
use crate::problem::NativeProblem;
use crate::session::NativeSession;

#[pyclass(module = "irrt._core", frozen)]
pub struct NativeSavedSession {
    saved: SavedSession,
}

fn clock_name(c: UserClock) -> &'static str {
    match c {
        UserClock::Iterations => "iterations",
        UserClock::Seconds => "seconds",
    }
}

/// Flat values as `(rows, width)` rows.
fn rows<'py>(py: Python<'py>, flat: &[f64], width: usize) -> PyResult<Bound<'py, PyAny>> {
    let width = width.max(1);
    let arr = Array2::from_shape_vec((flat.len() / width, width), flat[..flat.len() / width * width].to_vec())
        .map_err(|e| pyo3::exceptions::PyValueError::new_err(e.to_string()))?;
    Ok(arr.into_pyarray(py).into_any())
}

#[pymethods]
impl NativeSavedSession {
    /// Reads and decodes `path`; raises SessionFileError (naming the file)
    /// when it is not a session, is newer, truncated or damaged.
    #[staticmethod]
    fn read(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        let saved = py.detach(|| irrt_core::interactive::session_file::read(&path)).py_err()?;
        Ok(NativeSavedSession { saved })
    }

    #[getter]
    fn path(&self) -> &str {
        &self.saved.path
    }
    #[getter]
    fn version(&self) -> u32 {
        self.saved.version
    }
    /// The problem fingerprint the file was saved for, as 16 hex digits.
    #[getter]
    fn fingerprint(&self) -> String {
        format!("{:016x}", self.saved.fingerprint)
    }
    #[getter]
    fn label(&self) -> &str {
        &self.saved.label
    }
    #[getter]
    fn meta(&self) -> &str {
        &self.saved.meta
    }
    #[getter]
    fn nodes(&self) -> usize {
        self.saved.snapshot.nodes()
    }
    #[getter]
    fn iterations(&self) -> u64 {
        self.saved.snapshot.planner.iterations
    }
    #[getter]
    fn solved(&self) -> bool {
        self.saved.snapshot.planner.goal_node.is_some()
    }

    /// The I-RRT parameters and seed, as `irrt.IRRT`'s keywords plus `seed`.
    fn config<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let c = &self.saved.snapshot.planner.config;
        let d = PyDict::new(py);
        d.set_item("sampler", c.sampler.name())?;
        d.set_item("alpha", c.alpha)?;
        d.set_item("p", c.p)?;
        d.set_item("sigma", c.sigma)?;
        d.set_item("range", c.range)?;
        d.set_item("goal_bias", c.goal_bias)?;
        d.set_item("uniform_period_min", c.uniform_period_min)?;
        d.set_item("uniform_period_max", c.uniform_period_max)?;
        d.set_item("fa_gain", c.fa_gain)?;
        d.set_item("fa_saturation", c.fa_saturation)?;
        d.set_item("sigma_rotation", c.sigma_rotation)?;
        d.set_item("k", c.k)?;
        d.set_item("collision_cost", c.collision_cost)?;
        d.set_item("adaptive", c.adaptive)?;
        d.set_item("fu_unit", c.fu_unit)?;
        d.set_item("seed", c.seed)?;
        Ok(d)
    }

    /// The simulated user (`kind` "path" or "trace" and its parameters), or
    /// None for a live user (a device).
    fn user<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        let Some(u) = &self.saved.snapshot.user else { return Ok(None) };
        let n = self.saved.snapshot.planner.com.len();
        let dim = self.saved.snapshot.planner.fa.len();
        let d = PyDict::new(py);
        match u {
            UserModelState::Path { path, speed, clock, jitter, fu_horizon, leash, .. } => {
                d.set_item("kind", "path")?;
                d.set_item("path", rows(py, path, n)?)?;
                d.set_item("speed", speed)?;
                d.set_item("clock", clock_name(*clock))?;
                d.set_item("jitter", jitter)?;
                d.set_item("fu_horizon", fu_horizon)?;
                d.set_item("leash", leash)?;
            }
            UserModelState::Trace { clock, times, states, fu, .. } => {
                d.set_item("kind", "trace")?;
                d.set_item("times", times.clone().into_pyarray(py))?;
                d.set_item("states", rows(py, states, n)?)?;
                d.set_item("fu", rows(py, fu, dim)?)?;
                d.set_item("clock", clock_name(*clock))?;
            }
        }
        Ok(Some(d))
    }

    /// Raises SessionFileError unless the file was saved for `problem`.
    fn check_problem(&self, py: Python<'_>, problem: &NativeProblem) -> PyResult<()> {
        py.detach(|| self.saved.check_problem(&problem.problem)).py_err()
    }

    /// A new session continuing from the file on `problem` (checked first);
    /// the limits count from the saved iteration. `live_user`: drop a saved
    /// simulated user, the session takes its user from `set_user` (a device).
    #[pyo3(signature = (problem, *, time_limit=None, max_iterations=None, max_nodes=None, live_user=false))]
    fn start(
        &self,
        py: Python<'_>,
        problem: &NativeProblem,
        time_limit: Option<f64>,
        max_iterations: Option<u64>,
        max_nodes: Option<usize>,
        live_user: bool,
    ) -> PyResult<NativeSession> {
        let ptc = termination(time_limit, max_iterations, max_nodes)?;
        let p = problem.problem.clone();
        let session = py
            .detach(|| {
                self.saved.check_problem(&p)?;
                let mut snapshot = self.saved.snapshot.clone();
                if live_user {
                    snapshot.user = None;
                }
                Session::start_from(p, snapshot, ptc)
            })
            .py_err()?;
        Ok(NativeSession::from(session))
    }
}
