//! `Result`: what a planner returns (`plan`, `plan_irrt`, a finished
//! session), with the problem's space and the seed, as `irrt.Result`.

use irrt_core::path::path_length;
use irrt_core::planner::PlannerResult;
use irrt_core::space::StateSpace;
use irrt_core::IrrtError;
use numpy::{IntoPyArray, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::IntoPyResult;
use crate::mapping::pymethods_with_value;
use crate::tree::NodeBatch;

/// I-RRT's extension classes, in the order of `ExtensionClass`.
const CLASSES: [&str; 3] = ["collision", "obstacle", "reached"];

const FIELDS: &[&str] = &[
    "planner",
    "solved",
    "status",
    "time_s",
    "iterations",
    "nodes",
    "checks",
    "path_length",
    "path",
    "space",
    "seed",
    "extensions",
    "tree_bytes",
    "tree",
];

/// Extension counts by class name.
pub(crate) fn counts_dict(py: Python<'_>, c: [u64; 3]) -> PyResult<Bound<'_, PyDict>> {
    let e = PyDict::new(py);
    for (name, n) in CLASSES.iter().zip(c) {
        e.set_item(name, n)?;
    }
    Ok(e)
}

/// What a planner returns. `path` is (n, state_len), start first, goal last.
/// `extensions`: I-RRT only, counts by class (collision, obstacle, reached);
/// `tree_bytes`: what the trees and their nearest-neighbour indexes held at
/// the end (`plan` only, not a session); `tree`: I-RRT with `tree=True` only,
/// the final tree (not in `to_json`).
#[cfg_attr(feature = "stub-gen", pyo3_stub_gen::derive::gen_stub_pyclass)]
#[pyclass(module = "irrt._core", name = "Result", frozen)]
pub struct PlanResult {
    #[pyo3(get)]
    planner: String,
    #[pyo3(get)]
    solved: bool,
    #[pyo3(get)]
    status: String,
    #[pyo3(get)]
    time_s: f64,
    #[pyo3(get)]
    iterations: u64,
    #[pyo3(get)]
    nodes: usize,
    #[pyo3(get)]
    checks: u64,
    #[pyo3(get)]
    path_length: Option<f64>,
    #[pyo3(get)]
    path: Py<PyArray2<f64>>,
    #[pyo3(get)]
    space: String,
    #[pyo3(get)]
    seed: u64,
    extensions: Option<Vec<(String, u64)>>,
    #[pyo3(get)]
    tree_bytes: Option<usize>,
    #[pyo3(get)]
    tree: Option<Py<NodeBatch>>,
}

pymethods_with_value!(PlanResult, "Result", FIELDS, {
    #[new]
    #[pyo3(signature = (*, planner, solved, status, time_s, iterations, nodes, checks, path_length, path, space, seed,
                        extensions=None, tree_bytes=None, tree=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        planner: String,
        solved: bool,
        status: String,
        time_s: f64,
        iterations: u64,
        nodes: usize,
        checks: u64,
        path_length: Option<f64>,
        path: Py<PyArray2<f64>>,
        space: String,
        seed: u64,
        extensions: Option<Bound<'_, PyDict>>,
        tree_bytes: Option<usize>,
        tree: Option<Py<NodeBatch>>,
    ) -> PyResult<Self> {
        let extensions = match extensions {
            None => None,
            Some(d) => Some(d.iter().map(|(k, v)| Ok((k.extract()?, v.extract()?))).collect::<PyResult<_>>()?),
        };
        Ok(PlanResult {
            planner,
            solved,
            status,
            time_s,
            iterations,
            nodes,
            checks,
            path_length,
            path,
            space,
            seed,
            extensions,
            tree_bytes,
            tree,
        })
    }

    #[getter]
    fn extensions<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        let Some(e) = &self.extensions else { return Ok(None) };
        let d = PyDict::new(py);
        for (k, v) in e {
            d.set_item(k, v)?;
        }
        Ok(Some(d))
    }

    /// Every field but `tree`, and `path` as lists: what `irrt plan --json` prints.
    fn to_json<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyDict>> {
        let py = slf.py();
        let d = PyDict::new(py);
        for f in
            ["planner", "solved", "status", "time_s", "iterations", "nodes", "checks", "path_length", "space", "seed"]
        {
            d.set_item(f, slf.getattr(f)?)?;
        }
        let me = slf.get();
        if me.extensions.is_some() {
            d.set_item("extensions", slf.getattr("extensions")?)?;
        }
        if let Some(b) = me.tree_bytes {
            d.set_item("tree_bytes", b)?;
        }
        d.set_item("path", me.path.bind(py).call_method0("tolist")?)?;
        Ok(d)
    }
});

/// The native result as a `Result` for `problem` run with `seed`;
/// `counts`: I-RRT's extension classes.
pub(crate) fn plan_result(
    py: Python<'_>,
    problem: &crate::problem::NativeProblem,
    result: PlannerResult,
    (planner, seed): (&str, u64),
    counts: Option<[u64; 3]>,
) -> PyResult<PlanResult> {
    let p = &problem.problem;
    let n = p.si.space.state_len();
    let rows = result.path.len() / n;
    let length = path_length(&p.si, &result.path);
    let solved = result.solved();
    let path = numpy::ndarray::Array2::from_shape_vec((rows, n), result.path)
        .map_err(|e| IrrtError::PlannerFailure(e.to_string()))
        .py_err()?;
    Ok(PlanResult {
        planner: planner.to_string(),
        solved,
        status: result.status.as_str().to_string(),
        time_s: result.elapsed.as_secs_f64(),
        iterations: result.iterations,
        nodes: result.nodes,
        checks: result.checks,
        path_length: if rows > 0 { Some(length) } else { None },
        path: path.into_pyarray(py).unbind(),
        space: problem.space_name.to_string(),
        seed,
        extensions: counts.map(|c| CLASSES.iter().map(|s| s.to_string()).zip(c).collect()),
        tree_bytes: None,
        tree: None,
    })
}

impl PlanResult {
    pub(crate) fn with_tree(mut self, tree_bytes: usize, tree: Option<Py<NodeBatch>>) -> Self {
        self.tree_bytes = Some(tree_bytes);
        self.tree = tree;
        self
    }
}
