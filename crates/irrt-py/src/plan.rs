//! `plan()`: run RRT or RRT-Connect on a `NativeProblem` without the GIL.

use std::time::Duration;

use irrt_core::interactive::planner::UserSource;
use irrt_core::interactive::IrrtPlanner;
use irrt_core::path::path_length;
use irrt_core::planner::memory::PEAK_FACTOR;
use irrt_core::planner::{
    node_bytes, nodes_within, solve_measured, PlannerChoice, PlannerResult, Storage, Termination,
};
use irrt_core::space::StateSpace;
use irrt_core::IrrtError;
use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::IntoPyResult;
use crate::irrt_config::{user_model, NativeIrrtConfig};
use crate::problem::NativeProblem;
use crate::stop::StopFlag;
use crate::tree::{copy_tree, nodes_dict};

/// Returns a dict: solved, status, time_s, iterations, nodes, checks,
/// path_length, path ((n, state_len) array), tree_bytes (held by the trees
/// and their nearest-neighbour indexes at the end). `stop`: a `StopFlag` that ends
/// the run (status "stopped") when set from another thread or a signal
/// handler; `max_memory_mb`: a budget for the planner's own storage
/// (status "memory_limit", see `irrt_core::planner::memory`).
#[pyfunction]
#[pyo3(signature = (problem, planner="rrtconnect", *, seed=0, time_limit=None, max_iterations=None, max_nodes=None,
                    range=None, goal_bias=None, simplify=false, stop=None, max_memory_mb=None))]
#[allow(clippy::too_many_arguments)]
pub fn plan<'py>(
    py: Python<'py>,
    problem: &NativeProblem,
    planner: &str,
    seed: u64,
    time_limit: Option<f64>,
    max_iterations: Option<u64>,
    max_nodes: Option<usize>,
    range: Option<f64>,
    goal_bias: Option<f64>,
    simplify: bool,
    stop: Option<&StopFlag>,
    max_memory_mb: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let choice = PlannerChoice::from_name(planner, range, goal_bias, seed).py_err()?;
    let p = &problem.problem;
    let storage = if matches!(choice, PlannerChoice::RrtConnect(_)) { Storage::RrtConnect } else { Storage::Rrt };
    let ptc = bounded(p, storage, (time_limit, max_iterations, max_nodes), stop, max_memory_mb)?;
    let (result, tree_bytes) = py.detach(|| solve_measured(p, &choice, &ptc, simplify)).py_err()?;
    let d = result_dict(py, p, result, choice.name(), None)?;
    d.set_item("tree_bytes", tree_bytes)?;
    Ok(d)
}

/// `termination(limits)` with the stop flag and the memory limit (a node
/// budget for `storage`) added; a memory limit alone is enough of a limit.
pub(crate) fn bounded(
    p: &irrt_core::Problem,
    storage: Storage,
    (time_limit, max_iterations, max_nodes): (Option<f64>, Option<u64>, Option<usize>),
    stop: Option<&StopFlag>,
    max_memory_mb: Option<f64>,
) -> PyResult<Termination> {
    let mut ptc = if max_memory_mb.is_some() && time_limit.is_none() && max_iterations.is_none() && max_nodes.is_none()
    {
        Termination::new()
    } else {
        termination(time_limit, max_iterations, max_nodes)?
    };
    if let Some(flag) = stop {
        ptc = ptc.with_stop_flag(flag.flag.clone());
    }
    if let Some(mb) = max_memory_mb {
        ptc = ptc.with_memory_nodes(memory_budget(p, storage, mb)?);
    }
    Ok(ptc)
}

/// The node budget of `mb` MiB for `storage` on `p`'s space.
pub(crate) fn memory_budget(p: &irrt_core::Problem, storage: Storage, mb: f64) -> PyResult<usize> {
    if !(mb.is_finite() && mb > 0.0) {
        return Err(IrrtError::input("max_memory_mb", "must be a positive number of MiB")).py_err();
    }
    Ok(nodes_within((mb * 1_048_576.0) as u64, &p.si.space, storage))
}

/// The node budget `max_memory_mb` gives `planner` ("rrt", "rrtconnect",
/// "irrt" or "session") on `problem`, and the peak bytes per node it assumes
/// (after the trees' fixed initial capacity, `planner::memory::fixed_bytes`).
#[pyfunction]
pub fn memory_node_budget(problem: &NativeProblem, planner: &str, max_memory_mb: f64) -> PyResult<(usize, usize)> {
    let storage = match planner {
        "rrt" => Storage::Rrt,
        "rrtconnect" => Storage::RrtConnect,
        "irrt" => Storage::Irrt,
        "session" => Storage::IrrtSession,
        other => {
            return Err(IrrtError::input(
                "planner",
                format!("unknown planner '{other}' (known: rrt, rrtconnect, irrt, session)"),
            ))
            .py_err()
        }
    };
    let p = &problem.problem;
    Ok((memory_budget(p, storage, max_memory_mb)?, PEAK_FACTOR * node_bytes(&p.si.space, storage)))
}

/// Termination from the Python keywords; at least one limit is required.
pub(crate) fn termination(
    time_limit: Option<f64>,
    max_iterations: Option<u64>,
    max_nodes: Option<usize>,
) -> PyResult<Termination> {
    if time_limit.is_none() && max_iterations.is_none() && max_nodes.is_none() {
        return Err(IrrtError::input("time_limit", "give a time limit, an iteration budget or a node budget")).py_err();
    }
    let mut ptc = Termination::new();
    if let Some(t) = time_limit {
        if !(t.is_finite() && t > 0.0) {
            return Err(IrrtError::input("time_limit", "must be a positive number of seconds")).py_err();
        }
        ptc = ptc.with_time_limit(Duration::from_secs_f64(t));
    }
    if let Some(n) = max_iterations {
        ptc = ptc.with_max_iterations(n);
    }
    if let Some(n) = max_nodes {
        ptc = ptc.with_max_nodes(n);
    }
    Ok(ptc)
}

/// The result as a dict; `counts`: I-RRT's extension classes.
pub(crate) fn result_dict<'py>(
    py: Python<'py>,
    p: &irrt_core::Problem,
    result: PlannerResult,
    planner: &str,
    counts: Option<[u64; 3]>,
) -> PyResult<Bound<'py, PyDict>> {
    let n = p.si.space.state_len();
    let rows = result.path.len() / n;
    let length = path_length(&p.si, &result.path);
    let solved = result.solved();
    let path = numpy::ndarray::Array2::from_shape_vec((rows, n), result.path)
        .map_err(|e| IrrtError::PlannerFailure(e.to_string()))
        .py_err()?;
    let d = PyDict::new(py);
    d.set_item("planner", planner)?;
    d.set_item("solved", solved)?;
    d.set_item("status", result.status.as_str())?;
    d.set_item("time_s", result.elapsed.as_secs_f64())?;
    d.set_item("iterations", result.iterations)?;
    d.set_item("nodes", result.nodes)?;
    d.set_item("checks", result.checks)?;
    d.set_item("path_length", if rows > 0 { Some(length) } else { None })?;
    d.set_item("path", path.into_pyarray(py))?;
    if let Some(c) = counts {
        d.set_item("extensions", counts_dict(py, c)?)?;
    }
    Ok(d)
}

/// Extension counts by class name.
pub(crate) fn counts_dict<'py>(py: Python<'py>, c: [u64; 3]) -> PyResult<Bound<'py, PyDict>> {
    let e = PyDict::new(py);
    e.set_item("collision", c[0])?;
    e.set_item("obstacle", c[1])?;
    e.set_item("reached", c[2])?;
    Ok(e)
}

/// I-RRT in the calling thread (GIL released), with an optional simulated
/// user stepped inside the loop; same dict as `plan` plus `extensions`, and
/// with `tree` the final tree (`tree::nodes_dict`, copied before the GIL is
/// taken back).
#[pyfunction]
#[pyo3(signature = (problem, config, *, user=None, time_limit=None, max_iterations=None, max_nodes=None, simplify=false,
                    stop=None, max_memory_mb=None, tree=false))]
#[allow(clippy::too_many_arguments)]
pub fn plan_irrt<'py>(
    py: Python<'py>,
    problem: &NativeProblem,
    config: &NativeIrrtConfig,
    user: Option<&Bound<'py, PyAny>>,
    time_limit: Option<f64>,
    max_iterations: Option<u64>,
    max_nodes: Option<usize>,
    simplify: bool,
    stop: Option<&StopFlag>,
    max_memory_mb: Option<f64>,
    tree: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let p = &problem.problem;
    let ptc = bounded(p, Storage::Irrt, (time_limit, max_iterations, max_nodes), stop, max_memory_mb)?;
    let cfg = config.config.clone();
    let mut source = match user_model(user, p, cfg.seed)? {
        Some(u) => UserSource::Simulated(u),
        None => UserSource::None,
    };
    let seed = cfg.seed;
    let (mut result, counts, tree_bytes, nodes) = py
        .detach(|| -> irrt_core::Result<_> {
            let mut planner = IrrtPlanner::new(p.clone(), cfg)?;
            planner.attach_user(&source)?;
            let r = planner.solve(&ptc, &mut source);
            let t = planner.tree();
            let nodes = tree.then(|| copy_tree(&planner));
            Ok((r, planner.counts(), t.node_bytes() + t.index_bytes(), nodes))
        })
        .py_err()?;
    if simplify && result.solved() {
        result.path = py.detach(|| irrt_core::planner::simplify::simplify(&p.si, &result.path, seed));
    }
    let d = result_dict(py, p, result, "irrt", Some(counts))?;
    d.set_item("tree_bytes", tree_bytes)?;
    if let Some(b) = nodes {
        d.set_item("tree", nodes_dict(py, b, p.si.space.state_len())?)?;
    }
    Ok(d)
}
