//! `Feedback`: what a running session published (`NativeSession.feedback()`),
//! and `Adapted`, the adaptive mode's values in force and what it measured.
//! Typed, and indexable by field name as the dicts they replace were.

use irrt_core::interactive::publish::Feedback as CoreFeedback;
use numpy::{IntoPyArray, PyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::mapping::pymethods_with_mapping;
use crate::result::counts_dict;

const FEEDBACK_FIELDS: &[&str] = &[
    "iteration",
    "nodes",
    "solved",
    "solved_at_iteration",
    "solved_at_s",
    "bridge",
    "fa",
    "fr",
    "com",
    "q_user",
    "extensions",
    "checks",
    "elapsed_s",
    "paused",
    "finished",
    "user_latency_iterations",
    "adapted",
];

/// The planner's published state: forces (metric tangent vectors at
/// `q_user`), the centre of mass of `Fa`, counters and flags.
#[cfg_attr(feature = "stub-gen", pyo3_stub_gen::derive::gen_stub_pyclass)]
#[pyclass(module = "irrt._core", frozen)]
pub struct Feedback {
    #[pyo3(get)]
    iteration: u64,
    #[pyo3(get)]
    nodes: usize,
    #[pyo3(get)]
    solved: bool,
    #[pyo3(get)]
    solved_at_iteration: Option<u64>,
    #[pyo3(get)]
    solved_at_s: Option<f64>,
    /// I-RRT-Connect, solved: the start tree's and the goal tree's node where they met.
    #[pyo3(get)]
    bridge: Option<(u32, u32)>,
    #[pyo3(get)]
    fa: Py<PyArray1<f64>>,
    #[pyo3(get)]
    fr: Py<PyArray1<f64>>,
    #[pyo3(get)]
    com: Option<Py<PyArray1<f64>>>,
    #[pyo3(get)]
    q_user: Option<Py<PyArray1<f64>>>,
    counts: [u64; 3],
    #[pyo3(get)]
    checks: u64,
    #[pyo3(get)]
    elapsed_s: f64,
    #[pyo3(get)]
    paused: bool,
    #[pyo3(get)]
    finished: bool,
    #[pyo3(get)]
    user_latency_iterations: Option<u64>,
    #[pyo3(get)]
    adapted: Py<Adapted>,
}

pymethods_with_mapping!(Feedback, FEEDBACK_FIELDS, {
    /// Extension counts by class: collision, obstacle, reached.
    #[getter]
    fn extensions<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        counts_dict(py, self.counts)
    }
});

const ADAPTED_FIELDS: &[&str] = &[
    "sigma",
    "uniform_period_max",
    "alpha",
    "precision",
    "user_speed",
    "user_wobble",
    "user_penetration",
    "user_lead",
];

/// σ, the uniform-shot period bound and α in force, and the user's measured
/// speed (per iteration), wobble, penetration share, lead and precision.
#[cfg_attr(feature = "stub-gen", pyo3_stub_gen::derive::gen_stub_pyclass)]
#[pyclass(module = "irrt._core", frozen)]
pub struct Adapted {
    #[pyo3(get)]
    sigma: f64,
    #[pyo3(get)]
    uniform_period_max: u32,
    #[pyo3(get)]
    alpha: f64,
    #[pyo3(get)]
    precision: f64,
    #[pyo3(get)]
    user_speed: f64,
    #[pyo3(get)]
    user_wobble: f64,
    #[pyo3(get)]
    user_penetration: f64,
    #[pyo3(get)]
    user_lead: f64,
}

pymethods_with_mapping!(Adapted, ADAPTED_FIELDS, {});

impl Feedback {
    pub(crate) fn new(py: Python<'_>, f: CoreFeedback) -> PyResult<Self> {
        let adapted = Adapted {
            sigma: f.sigma,
            uniform_period_max: f.uniform_period_max,
            alpha: f.alpha,
            precision: f.user_precision,
            user_speed: f.user_speed,
            user_wobble: f.user_wobble,
            user_penetration: f.user_penetration,
            user_lead: f.user_lead,
        };
        Ok(Feedback {
            iteration: f.iteration,
            nodes: f.nodes,
            solved: f.solved,
            solved_at_iteration: f.solved_at.map(|s| s.0),
            solved_at_s: f.solved_at.map(|s| s.1),
            bridge: f.bridge,
            fa: f.fa.into_pyarray(py).unbind(),
            fr: f.fr.into_pyarray(py).unbind(),
            com: f.com.map(|c| c.into_pyarray(py).unbind()),
            q_user: f.q_user.map(|q| q.into_pyarray(py).unbind()),
            counts: f.counts,
            checks: f.checks,
            elapsed_s: f.elapsed_s,
            paused: f.paused,
            finished: f.finished,
            user_latency_iterations: f.user_latency_iterations,
            adapted: Py::new(py, adapted)?,
        })
    }
}
