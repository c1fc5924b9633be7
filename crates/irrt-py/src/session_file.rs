//! Saved sessions from Python: `NativeSavedSession.read(path)` decodes a
//! file (docs/session-format.md) once; `check_problem` refuses another
//! problem; `start` resumes it as a new `NativeSession`. Reading, checking
//! and restoring release the GIL (a million-node file takes a moment).

use std::path::PathBuf;

use irrt_core::interactive::planner::parallel::threads_for;
use irrt_core::interactive::{SavedSession, Session, UserModelState};
use pyo3::prelude::*;

use crate::errors::IntoPyResult;
use crate::irrt_config::IrrtConfig;
use crate::plan::termination;
use crate::problem::NativeProblem;
use crate::session::NativeSession;
use crate::user::{NativeUserPath, NativeUserTrace};

#[cfg_attr(feature = "stub-gen", pyo3_stub_gen::derive::gen_stub_pyclass)]
#[pyclass(module = "irrt._core", frozen)]
pub struct NativeSavedSession {
    saved: SavedSession,
}

#[cfg_attr(feature = "stub-gen", pyo3_stub_gen::derive::gen_stub_pymethods)]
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

    /// The I-RRT parameters the session was started with (the seed is `seed`).
    fn config(&self) -> IrrtConfig {
        IrrtConfig::from_core(&self.saved.snapshot.planner.config)
    }
    #[getter]
    fn seed(&self) -> u64 {
        self.saved.snapshot.planner.config.seed
    }

    /// The simulated user (a `NativeUserPath` or a `NativeUserTrace` with
    /// its parameters), or None for a live user (a device).
    fn user(&self, py: Python<'_>) -> PyResult<Option<Py<PyAny>>> {
        let Some(u) = &self.saved.snapshot.user else { return Ok(None) };
        let n = self.saved.snapshot.planner.com.len();
        let dim = self.saved.snapshot.planner.fa.len();
        Ok(Some(match u {
            UserModelState::Path { path, speed, clock, jitter, fu_horizon, leash, .. } => {
                let user = NativeUserPath::saved(path.clone(), n, *speed, *clock, *jitter, Some(*fu_horizon), *leash);
                Py::new(py, user)?.into_any()
            }
            UserModelState::Trace { clock, times, states, fu, .. } => {
                let user = NativeUserTrace::saved(times.clone(), (states.clone(), n), (fu.clone(), dim), *clock);
                Py::new(py, user)?.into_any()
            }
        }))
    }

    /// Raises SessionFileError unless the file was saved for `problem`.
    fn check_problem(&self, py: Python<'_>, problem: &NativeProblem) -> PyResult<()> {
        py.detach(|| self.saved.check_problem(&problem.problem)).py_err()
    }

    /// A new session continuing from the file on `problem` (checked first);
    /// the limits count from the saved iteration. `live_user`: drop a saved
    /// simulated user, the session takes its user from `set_user` (a device).
    #[pyo3(signature = (problem, *, time_limit=None, max_iterations=None, max_nodes=None, live_user=false, threads=None))]
    #[allow(clippy::too_many_arguments)] // the keywords of a Python call
    fn start(
        &self,
        py: Python<'_>,
        problem: Bound<'_, NativeProblem>,
        time_limit: Option<f64>,
        max_iterations: Option<u64>,
        max_nodes: Option<usize>,
        live_user: bool,
        threads: Option<usize>,
    ) -> PyResult<NativeSession> {
        let ptc = termination(time_limit, max_iterations, max_nodes)?;
        let threads = threads_for(self.saved.snapshot.planner.config.connect, threads).py_err()?;
        let p = problem.get().problem.clone();
        let session = py
            .detach(|| {
                self.saved.check_problem(&p)?;
                let mut snapshot = self.saved.snapshot.clone();
                if live_user {
                    snapshot.user = None;
                }
                Session::start_from_threaded(p, snapshot, ptc, threads)
            })
            .py_err()?;
        Ok(NativeSession::resumed(
            session,
            problem.unbind(),
            self.seed(),
            self.saved.snapshot.planner.config.planner_name(),
        ))
    }
}
