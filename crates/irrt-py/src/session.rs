//! `NativeSession`: I-RRT in its own native thread (irrt_core::interactive::Session).
//! Every method returns at once: none waits for the planner, and none holds
//! the GIL while it touches shared state.

use std::path::PathBuf;
use std::time::Duration;

use irrt_core::interactive::planner::parallel::threads_for;
use irrt_core::interactive::Session;
#[cfg(not(feature = "fault-injection"))]
use irrt_core::IrrtError;
use numpy::{IntoPyArray, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::IntoPyResult;
use crate::feedback::Feedback;
use crate::irrt_config::IrrtConfig;
use crate::plan::termination;
use crate::problem::NativeProblem;
use crate::result::{plan_result, PlanResult};
use crate::tree::NodeBatch;
use crate::user::user_model;

#[cfg_attr(feature = "stub-gen", pyo3_stub_gen::derive::gen_stub_pyclass)]
#[pyclass(module = "irrt._core", frozen)]
pub struct NativeSession {
    session: Session,
    /// The problem as Python built it (the space's name for results).
    problem: Py<NativeProblem>,
    seed: u64,
    /// `irrt` or `irrt-connect`, for results.
    planner: &'static str,
}

#[cfg_attr(feature = "stub-gen", pyo3_stub_gen::derive::gen_stub_pymethods)]
#[pymethods]
impl NativeSession {
    /// Builds the planner and starts its thread.
    #[new]
    #[pyo3(signature = (problem, config, *, seed=0, user=None, time_limit=None, max_iterations=None, max_nodes=None,
                        threads=None, _panic_at_iteration=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        problem: Bound<'_, NativeProblem>,
        config: &IrrtConfig,
        seed: u64,
        user: Option<&Bound<'_, PyAny>>,
        time_limit: Option<f64>,
        max_iterations: Option<u64>,
        max_nodes: Option<usize>,
        threads: Option<usize>,
        _panic_at_iteration: Option<u64>,
    ) -> PyResult<Self> {
        let ptc = termination(time_limit, max_iterations, max_nodes)?;
        let p = problem.get().problem.clone();
        let sim = user_model(user, &p, seed)?;
        let cfg = config.seeded(seed);
        let planner = cfg.planner_name();
        let threads = threads_for(cfg.connect, threads).py_err()?;
        // Fault injection exists only in builds with the `fault-injection` feature (the tests').
        #[cfg(feature = "fault-injection")]
        let session =
            py.detach(|| Session::start_with_fault(p, cfg, sim, ptc, _panic_at_iteration, threads)).py_err()?;
        #[cfg(not(feature = "fault-injection"))]
        let session = match _panic_at_iteration {
            Some(_) => Err(IrrtError::input(
                "_panic_at_iteration",
                "this irrt._core was built without the fault-injection feature",
            )),
            None => py.detach(|| Session::start_threaded(p, cfg, sim, ptc, threads)),
        }
        .py_err()?;
        Ok(NativeSession { session, problem: problem.unbind(), seed, planner })
    }

    /// The user's state: `q` a state; `fu` a metric tangent vector or None
    /// (then `Fu` comes from the velocity between calls).
    #[pyo3(signature = (q, fu=None))]
    fn set_user(
        &self,
        py: Python<'_>,
        q: PyReadonlyArray1<'_, f64>,
        fu: Option<PyReadonlyArray1<'_, f64>>,
    ) -> PyResult<()> {
        let q: Vec<f64> = q.as_array().to_vec();
        let fu: Option<Vec<f64>> = fu.map(|f| f.as_array().to_vec());
        py.detach(|| self.session.set_user(&q, fu.as_deref())).py_err()
    }

    fn clear_user(&self, py: Python<'_>) {
        py.detach(|| self.session.clear_user());
    }

    /// What the planner published last: forces, counters, flags (`Feedback`).
    fn feedback(&self, py: Python<'_>) -> PyResult<Feedback> {
        self.raise_if_failed()?;
        let f = py.detach(|| self.session.feedback());
        Feedback::new(py, f)
    }

    /// Nodes `since..` (`NodeBatch`).
    #[pyo3(signature = (since=0))]
    fn nodes(&self, py: Python<'_>, since: usize) -> PyResult<NodeBatch> {
        let b = py.detach(|| self.session.nodes_since(since));
        NodeBatch::new(py, b, self.session.problem().state_len())
    }

    /// The current labels of every published node, without the states:
    /// collision_labels, distance_labels (float32, one per node).
    fn labels<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let (collision, distance) = py.detach(|| self.session.labels());
        let d = PyDict::new(py);
        d.set_item("collision_labels", collision.into_pyarray(py))?;
        d.set_item("distance_labels", distance.into_pyarray(py))?;
        Ok(d)
    }

    /// At most `rate` planner iterations per second (None: no cap), at once.
    #[pyo3(signature = (rate=None))]
    fn set_max_rate(&self, rate: Option<f64>) -> PyResult<()> {
        self.session.set_max_rate(rate).py_err()
    }

    /// I-RRT-Connect's authority (the computer's share while the user
    /// moves), taken before the planner's next iteration; the trees are kept.
    fn set_authority(&self, authority: f64) -> PyResult<()> {
        self.session.set_authority(authority).py_err()
    }

    fn pause(&self) {
        self.session.pause();
    }
    fn resume(&self) {
        self.session.resume();
    }
    fn stop(&self) {
        self.session.stop();
    }
    #[getter]
    fn finished(&self) -> bool {
        self.session.is_finished()
    }

    /// Saves the session to `path` (docs/session-format.md) running, paused
    /// or finished: the planner stops only to copy its state, the file is
    /// written in this thread (without the GIL). Returns bytes, nodes, iterations.
    #[pyo3(signature = (path, *, label="", meta=""))]
    fn save<'py>(&self, py: Python<'py>, path: PathBuf, label: &str, meta: &str) -> PyResult<Bound<'py, PyDict>> {
        let info = py.detach(|| self.session.save(&path, label, meta)).py_err()?;
        let d = PyDict::new(py);
        d.set_item("bytes", info.bytes)?;
        d.set_item("nodes", info.nodes)?;
        d.set_item("iterations", info.iterations)?;
        Ok(d)
    }

    /// Waits (without the GIL) up to `timeout` seconds; True when finished.
    fn wait(&self, py: Python<'_>, timeout: f64) -> bool {
        let t = Duration::from_secs_f64(timeout.clamp(0.0, 1e6));
        py.detach(|| self.session.wait(t))
    }

    /// None while running; the `Result` when finished; raises
    /// PlannerError if the planner thread failed.
    fn result(&self, py: Python<'_>) -> PyResult<Option<PlanResult>> {
        match self.session.result() {
            None => Ok(None),
            Some(Err(e)) => Err(e).py_err(),
            Some(Ok(r)) => {
                let problem = self.problem.bind(py).get();
                Ok(Some(plan_result(py, problem, r.result, (self.planner, self.seed), Some(r.counts))?))
            }
        }
    }
}

impl NativeSession {
    pub(crate) fn resumed(session: Session, problem: Py<NativeProblem>, seed: u64, planner: &'static str) -> Self {
        NativeSession { session, problem, seed, planner }
    }

    fn raise_if_failed(&self) -> PyResult<()> {
        match self.session.result() {
            Some(Err(e)) => Err(e).py_err(),
            _ => Ok(()),
        }
    }
}
