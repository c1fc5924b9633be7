//! `RrtConfig` and `RrtConnectConfig`: OMPL's two baselines' parameters with
//! the core's defaults (`irrt_core::planner::{RrtConfig, RrtConnectConfig}`),
//! checked when built; `plan` takes one or a planner's name.

use irrt_core::planner::{PlannerChoice, RrtConfig as CoreRrt, RrtConnectConfig as CoreRrtConnect};
use pyo3::prelude::*;

use crate::args::{arg, name};
use crate::errors::{input_error, IntoPyResult};
use crate::mapping::pymethods_with_value;

const RRT_FIELDS: &[&str] = &["range", "goal_bias"];
const RRT_CONNECT_FIELDS: &[&str] = &["range"];

fn rrt() -> CoreRrt {
    CoreRrt::default()
}

/// RRT: `range` the longest motion added at once (None: 20 % of the space's
/// maximum extent), `goal_bias` the probability of sampling the goal.
#[cfg_attr(feature = "stub-gen", pyo3_stub_gen::derive::gen_stub_pyclass)]
#[pyclass(module = "irrt._core", frozen, eq)]
#[derive(Clone, PartialEq)]
pub struct RrtConfig {
    #[pyo3(get)]
    range: Option<f64>,
    #[pyo3(get)]
    goal_bias: f64,
}

pymethods_with_value!(RrtConfig, "RrtConfig", RRT_FIELDS, {
    #[new]
    #[pyo3(signature = (*, range=rrt().range, goal_bias=rrt().goal_bias))]
    fn new(
        #[pyo3(from_py_with = arg::<name::range, _>)] range: Option<f64>,
        #[pyo3(from_py_with = arg::<name::goal_bias, _>)] goal_bias: f64,
    ) -> PyResult<Self> {
        PlannerChoice::from_name("rrt", range, Some(goal_bias), 0).py_err()?;
        Ok(RrtConfig { range, goal_bias })
    }
    #[getter]
    fn name(&self) -> &'static str {
        "rrt"
    }
});

/// RRT-Connect: `range` the longest motion added at once (None: 20 % of the
/// space's maximum extent).
#[cfg_attr(feature = "stub-gen", pyo3_stub_gen::derive::gen_stub_pyclass)]
#[pyclass(module = "irrt._core", frozen, eq)]
#[derive(Clone, PartialEq)]
pub struct RrtConnectConfig {
    #[pyo3(get)]
    range: Option<f64>,
}

pymethods_with_value!(RrtConnectConfig, "RrtConnectConfig", RRT_CONNECT_FIELDS, {
    #[new]
    #[pyo3(signature = (*, range=CoreRrtConnect::default().range))]
    fn new(#[pyo3(from_py_with = arg::<name::range, _>)] range: Option<f64>) -> PyResult<Self> {
        PlannerChoice::from_name("rrtconnect", range, None, 0).py_err()?;
        Ok(RrtConnectConfig { range })
    }
    #[getter]
    fn name(&self) -> &'static str {
        "rrtconnect"
    }
});

/// The planner `plan` runs: a name (with `range` and `goal_bias` from the
/// keywords) or a config (the keywords, when given, override it).
pub(crate) fn choice(
    planner: Option<&Bound<'_, PyAny>>,
    range: Option<f64>,
    goal_bias: Option<f64>,
    seed: u64,
) -> PyResult<PlannerChoice> {
    let Some(planner) = planner else {
        return PlannerChoice::from_name("rrtconnect", range, goal_bias, seed).py_err();
    };
    if let Ok(c) = planner.cast::<RrtConfig>() {
        let c = c.get();
        return PlannerChoice::from_name("rrt", range.or(c.range), Some(goal_bias.unwrap_or(c.goal_bias)), seed)
            .py_err();
    }
    if let Ok(c) = planner.cast::<RrtConnectConfig>() {
        return PlannerChoice::from_name("rrtconnect", range.or(c.get().range), goal_bias, seed).py_err();
    }
    let Ok(name) = planner.extract::<String>() else {
        return Err(input_error("planner", "expected 'rrt', 'rrtconnect', an RrtConfig or an RrtConnectConfig"));
    };
    PlannerChoice::from_name(&name, range, goal_bias, seed).py_err()
}
