//! `plan()`: run RRT, RRT-Connect, KPIECE or DD-RRT on a `NativeProblem` without the GIL.

use std::time::Duration;

use irrt_core::interactive::planner::parallel::threads_for;
use irrt_core::interactive::planner::UserSource;
use irrt_core::interactive::IrrtPlanner;
use irrt_core::planner::memory::PEAK_FACTOR;
use irrt_core::planner::{node_bytes, nodes_within, solve_measured, PlannerChoice, Storage, Termination};
use irrt_core::space::StateSpace;
use irrt_core::IrrtError;
use pyo3::prelude::*;

use crate::args::{arg, name};
use crate::errors::IntoPyResult;
use crate::irrt_config::IrrtConfig;
use crate::planner_config::{choice, Overrides};
use crate::problem::NativeProblem;
use crate::result::{plan_result, PlanResult};
use crate::stop::StopFlag;
use crate::tree::{copy_tree, NodeBatch};
use crate::user::user_model;

/// RRT, RRT-Connect, KPIECE or the dynamic-domain RRT (`planner`: a name,
/// "rrt", "rrtconnect", "kpiece" or "ddrrt", or an `RrtConfig` /
/// `RrtConnectConfig`, default RRT-Connect;
/// `range`, `goal_bias` and `extend` ("to-obstacle" or "ompl"; not KPIECE,
/// which keeps a motion's free part) and `balance` (RRT-Connect: "balanced" or "alternate") override it; `threads`: RRT-Connect
/// grows its trees on this many threads, 1 or 2). The `Result`
/// has `tree_bytes` (held by the trees and their nearest-neighbour indexes
/// at the end). `stop`: a `StopFlag` that ends
/// the run (status "stopped") when set from another thread or a signal
/// handler; `max_memory_mb`: a budget for the planner's own storage
/// (status "memory_limit", see `irrt_core::planner::memory`).
#[cfg_attr(feature = "stub-gen", pyo3_stub_gen::derive::gen_stub_pyfunction)]
#[pyfunction]
#[pyo3(signature = (problem, planner=None, *, seed=0, time_limit=None, max_iterations=None, max_nodes=None,
                    range=None, goal_bias=None, extend=None, balance=None, simplify=false, stop=None, max_memory_mb=None, threads=None))]
#[allow(clippy::too_many_arguments)]
pub fn plan(
    py: Python<'_>,
    problem: &NativeProblem,
    planner: Option<&Bound<'_, PyAny>>,
    #[pyo3(from_py_with = arg::<name::seed, _>)] seed: u64,
    #[pyo3(from_py_with = arg::<name::time_limit, _>)] time_limit: Option<f64>,
    #[pyo3(from_py_with = arg::<name::max_iterations, _>)] max_iterations: Option<u64>,
    #[pyo3(from_py_with = arg::<name::max_nodes, _>)] max_nodes: Option<usize>,
    #[pyo3(from_py_with = arg::<name::range, _>)] range: Option<f64>,
    #[pyo3(from_py_with = arg::<name::goal_bias, _>)] goal_bias: Option<f64>,
    #[pyo3(from_py_with = arg::<name::extend, _>)] extend: Option<String>,
    #[pyo3(from_py_with = arg::<name::balance, _>)] balance: Option<String>,
    #[pyo3(from_py_with = arg::<name::simplify, _>)] simplify: bool,
    stop: Option<&StopFlag>,
    #[pyo3(from_py_with = arg::<name::max_memory_mb, _>)] max_memory_mb: Option<f64>,
    #[pyo3(from_py_with = arg::<name::threads, _>)] threads: Option<usize>,
) -> PyResult<PlanResult> {
    let choice = choice(
        planner,
        &Overrides { range, goal_bias, extend: extend.as_deref(), balance: balance.as_deref(), threads },
        seed,
    )?;
    let p = &problem.problem;
    let storage = match &choice {
        PlannerChoice::RrtConnect(c) if c.threads > 1 => Storage::RrtConnectThreads(c.threads),
        PlannerChoice::RrtConnect(_) => Storage::RrtConnect,
        PlannerChoice::Rrt(c) if c.dynamic_domain.is_some() => Storage::DynamicDomainRrt,
        _ => Storage::Rrt,
    };
    let ptc = bounded(p, storage, (time_limit, max_iterations, max_nodes), stop, max_memory_mb)?;
    let (result, tree_bytes) = py.detach(|| solve_measured(p, &choice, &ptc, simplify)).py_err()?;
    Ok(plan_result(py, problem, result, (choice.name(), seed), None)?.with_tree(tree_bytes, None))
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

/// The node budget `max_memory_mb` gives `planner` ("rrt", "ddrrt",
/// "rrtconnect", "irrt" or "session") on `problem`, and the peak bytes per node it assumes
/// (after the trees' fixed initial capacity, `planner::memory::fixed_bytes`).
#[cfg_attr(feature = "stub-gen", pyo3_stub_gen::derive::gen_stub_pyfunction)]
#[pyfunction]
pub fn memory_node_budget(problem: &NativeProblem, planner: &str, max_memory_mb: f64) -> PyResult<(usize, usize)> {
    let storage = match planner {
        "rrt" => Storage::Rrt,
        "ddrrt" => Storage::DynamicDomainRrt,
        "rrtconnect" => Storage::RrtConnect,
        "irrt" => Storage::Irrt,
        "session" => Storage::IrrtSession,
        other => {
            return Err(IrrtError::input(
                "planner",
                format!("unknown planner '{other}' (known: rrt, ddrrt, rrtconnect, irrt, session)"),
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

/// I-RRT in the calling thread (GIL released), with an optional simulated
/// user stepped inside the loop; a `Result` as `plan`'s plus `extensions`,
/// and with `tree` the final tree (a `NodeBatch`, copied before the GIL is
/// taken back).
#[cfg_attr(feature = "stub-gen", pyo3_stub_gen::derive::gen_stub_pyfunction)]
#[pyfunction]
#[pyo3(signature = (problem, config, *, seed=0, user=None, time_limit=None, max_iterations=None, max_nodes=None, simplify=false,
                    stop=None, max_memory_mb=None, tree=false, threads=None))]
#[allow(clippy::too_many_arguments)]
pub fn plan_irrt(
    py: Python<'_>,
    problem: &NativeProblem,
    config: &IrrtConfig,
    #[pyo3(from_py_with = arg::<name::seed, _>)] seed: u64,
    user: Option<&Bound<'_, PyAny>>,
    #[pyo3(from_py_with = arg::<name::time_limit, _>)] time_limit: Option<f64>,
    #[pyo3(from_py_with = arg::<name::max_iterations, _>)] max_iterations: Option<u64>,
    #[pyo3(from_py_with = arg::<name::max_nodes, _>)] max_nodes: Option<usize>,
    #[pyo3(from_py_with = arg::<name::simplify, _>)] simplify: bool,
    stop: Option<&StopFlag>,
    #[pyo3(from_py_with = arg::<name::max_memory_mb, _>)] max_memory_mb: Option<f64>,
    #[pyo3(from_py_with = arg::<name::tree, _>)] tree: bool,
    #[pyo3(from_py_with = arg::<name::threads, _>)] threads: Option<usize>,
) -> PyResult<PlanResult> {
    let p = &problem.problem;
    let threads = threads_for(config.config.connect, threads).py_err()?;
    let ptc = bounded(p, Storage::Irrt, (time_limit, max_iterations, max_nodes), stop, max_memory_mb)?;
    let cfg = config.seeded(seed);
    let planner_name = cfg.planner_name();
    let mut source = match user_model(user, p, cfg.seed)? {
        Some(u) => UserSource::Simulated(u),
        None => UserSource::None,
    };
    let (mut result, counts, tree_bytes, nodes) = py
        .detach(|| -> irrt_core::Result<_> {
            let mut planner = IrrtPlanner::new(p.clone(), cfg)?;
            planner.attach_user(&source)?;
            let (r, planner) = planner.solve_threaded(&ptc, &mut source, threads);
            let t = planner.tree();
            let nodes = tree.then(|| copy_tree(&planner));
            Ok((r, planner.counts(), t.node_bytes() + t.index_bytes(), nodes))
        })
        .py_err()?;
    if simplify && result.solved() {
        result.path = py.detach(|| irrt_core::planner::simplify::simplify(&p.si, &result.path, seed));
    }
    let tree = match nodes {
        Some(b) => Some(Py::new(py, NodeBatch::new(py, b, p.si.space.state_len())?)?),
        None => None,
    };
    Ok(plan_result(py, problem, result, (planner_name, seed), Some(counts))?.with_tree(tree_bytes, tree))
}
