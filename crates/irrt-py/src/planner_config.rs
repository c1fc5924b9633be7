//! `RrtConfig` and `RrtConnectConfig`: OMPL's two baselines' parameters with
//! the core's defaults (`irrt_core::planner::{RrtConfig, RrtConnectConfig}`),
//! checked when built; `plan` takes one or a planner's name.

use irrt_core::planner::{
    Balance, DynamicDomain, ExtendMode, PlannerChoice, PlannerOptions, RrtConfig as CoreRrt,
    RrtConnectConfig as CoreRrtConnect,
};
use pyo3::prelude::*;

use crate::args::{arg, name};
use crate::errors::{input_error, IntoPyResult};
use crate::mapping::pymethods_with_value;

const RRT_FIELDS: &[&str] =
    &["range", "goal_bias", "extend", "min_valid_fraction", "dynamic_domain", "domain_radius", "domain_alpha"];
const RRT_CONNECT_FIELDS: &[&str] = &["range", "extend", "min_valid_fraction", "balance"];

fn rrt() -> CoreRrt {
    CoreRrt::default()
}

fn domain() -> DynamicDomain {
    DynamicDomain::default()
}

fn rrt_connect() -> CoreRrtConnect {
    CoreRrtConnect::default()
}

/// An extension mode by name (`ExtendMode::NAMES`).
fn mode(extend: &str) -> PyResult<ExtendMode> {
    ExtendMode::from_name(extend).py_err()
}

/// A tree balance by name (`Balance::NAMES`).
fn balance(name: &str) -> PyResult<Balance> {
    Balance::from_name(name).py_err()
}

/// RRT: `range` the longest motion added at once (None: 20 % of the space's
/// maximum extent), `goal_bias` the probability of sampling the goal,
/// `extend` "to-obstacle" (keep the free part of a blocked motion, when it
/// covers at least `min_valid_fraction` of it) or "ompl" (all or nothing).
/// `dynamic_domain`: reject a sample farther from its nearest node than
/// that node's radius, infinite until an extension from the node fails,
/// then `domain_radius` (None: the range), scaled by `1 ± domain_alpha` at
/// each later success or failure (the dynamic-domain RRT, named "ddrrt").
#[cfg_attr(feature = "stub-gen", pyo3_stub_gen::derive::gen_stub_pyclass)]
#[pyclass(module = "irrt._core", frozen, eq)]
#[derive(Clone, PartialEq)]
pub struct RrtConfig {
    #[pyo3(get)]
    range: Option<f64>,
    #[pyo3(get)]
    goal_bias: f64,
    #[pyo3(get)]
    extend: String,
    #[pyo3(get)]
    min_valid_fraction: f64,
    #[pyo3(get)]
    dynamic_domain: bool,
    #[pyo3(get)]
    domain_radius: Option<f64>,
    #[pyo3(get)]
    domain_alpha: f64,
}

pymethods_with_value!(RrtConfig, "RrtConfig", RRT_FIELDS, {
    #[new]
    #[pyo3(signature = (*, range=rrt().range, goal_bias=rrt().goal_bias, extend=rrt().extend.name().to_string(),
                        min_valid_fraction=rrt().min_valid_fraction, dynamic_domain=rrt().dynamic_domain.is_some(),
                        domain_radius=domain().radius, domain_alpha=domain().alpha))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        #[pyo3(from_py_with = arg::<name::range, _>)] range: Option<f64>,
        #[pyo3(from_py_with = arg::<name::goal_bias, _>)] goal_bias: f64,
        #[pyo3(from_py_with = arg::<name::extend, _>)] extend: String,
        #[pyo3(from_py_with = arg::<name::min_valid_fraction, _>)] min_valid_fraction: f64,
        #[pyo3(from_py_with = arg::<name::dynamic_domain, _>)] dynamic_domain: bool,
        #[pyo3(from_py_with = arg::<name::domain_radius, _>)] domain_radius: Option<f64>,
        #[pyo3(from_py_with = arg::<name::domain_alpha, _>)] domain_alpha: f64,
    ) -> PyResult<Self> {
        let c = RrtConfig { range, goal_bias, extend, min_valid_fraction, dynamic_domain, domain_radius, domain_alpha };
        c.options(0).and_then(|o| PlannerChoice::from_name(c.name(), &o).py_err())?;
        Ok(c)
    }
    /// "ddrrt" with `dynamic_domain`, else "rrt".
    #[getter]
    fn name(&self) -> &'static str {
        if self.dynamic_domain {
            "ddrrt"
        } else {
            "rrt"
        }
    }
});

impl RrtConfig {
    fn options(&self, seed: u64) -> PyResult<PlannerOptions> {
        Ok(PlannerOptions {
            range: self.range,
            goal_bias: Some(self.goal_bias),
            extend: Some(mode(&self.extend)?),
            min_valid_fraction: Some(self.min_valid_fraction),
            balance: None,
            threads: None,
            dynamic_domain: self
                .dynamic_domain
                .then_some(DynamicDomain { radius: self.domain_radius, alpha: self.domain_alpha }),
            seed,
        })
    }
}

/// RRT-Connect: `range` the longest motion added at once (None: 20 % of the
/// space's maximum extent), `extend` and `min_valid_fraction` as RRT's,
/// `balance` which tree an iteration extends: "balanced" (the turns
/// alternate, but a tree with fewer than half the other's nodes is
/// extended until it has not) or "alternate" (OMPL's turns).
#[cfg_attr(feature = "stub-gen", pyo3_stub_gen::derive::gen_stub_pyclass)]
#[pyclass(module = "irrt._core", frozen, eq)]
#[derive(Clone, PartialEq)]
pub struct RrtConnectConfig {
    #[pyo3(get)]
    range: Option<f64>,
    #[pyo3(get)]
    extend: String,
    #[pyo3(get)]
    min_valid_fraction: f64,
    #[pyo3(get)]
    balance: String,
}

pymethods_with_value!(RrtConnectConfig, "RrtConnectConfig", RRT_CONNECT_FIELDS, {
    #[new]
    #[pyo3(signature = (*, range=rrt_connect().range, extend=rrt_connect().extend.name().to_string(),
                        min_valid_fraction=rrt_connect().min_valid_fraction,
                        balance=rrt_connect().balance.name().to_string()))]
    fn new(
        #[pyo3(from_py_with = arg::<name::range, _>)] range: Option<f64>,
        #[pyo3(from_py_with = arg::<name::extend, _>)] extend: String,
        #[pyo3(from_py_with = arg::<name::min_valid_fraction, _>)] min_valid_fraction: f64,
        #[pyo3(from_py_with = arg::<name::balance, _>)] balance: String,
    ) -> PyResult<Self> {
        let c = RrtConnectConfig { range, extend, min_valid_fraction, balance };
        c.options(0).and_then(|o| PlannerChoice::from_name("rrtconnect", &o).py_err())?;
        Ok(c)
    }
    #[getter]
    fn name(&self) -> &'static str {
        "rrtconnect"
    }
});

impl RrtConnectConfig {
    fn options(&self, seed: u64) -> PyResult<PlannerOptions> {
        Ok(PlannerOptions {
            range: self.range,
            goal_bias: None,
            extend: Some(mode(&self.extend)?),
            min_valid_fraction: Some(self.min_valid_fraction),
            balance: Some(balance(&self.balance)?),
            threads: None,
            dynamic_domain: None,
            seed,
        })
    }
}

/// The keywords of `plan` that override a planner's options.
pub(crate) struct Overrides<'a> {
    pub range: Option<f64>,
    pub goal_bias: Option<f64>,
    pub extend: Option<&'a str>,
    pub balance: Option<&'a str>,
    pub threads: Option<usize>,
}

/// The planner `plan` runs: a name (with the options from the keywords)
/// or a config (the keywords, when given, override it).
pub(crate) fn choice(planner: Option<&Bound<'_, PyAny>>, o: &Overrides<'_>, seed: u64) -> PyResult<PlannerChoice> {
    let extend = o.extend.map(mode).transpose()?;
    let balance = o.balance.map(self::balance).transpose()?;
    let (name, mut options) = match planner {
        None => ("rrtconnect".to_string(), PlannerOptions { seed, ..PlannerOptions::default() }),
        Some(p) => {
            if let Ok(c) = p.cast::<RrtConfig>() {
                (c.get().name().to_string(), c.get().options(seed)?)
            } else if let Ok(c) = p.cast::<RrtConnectConfig>() {
                ("rrtconnect".to_string(), c.get().options(seed)?)
            } else if let Ok(name) = p.extract::<String>() {
                (name, PlannerOptions { seed, ..PlannerOptions::default() })
            } else {
                return Err(input_error(
                    "planner",
                    "expected 'rrt', 'rrtconnect', 'kpiece', 'ddrrt', an RrtConfig or an RrtConnectConfig",
                ));
            }
        }
    };
    options.range = o.range.or(options.range);
    options.goal_bias = o.goal_bias.or(options.goal_bias);
    options.extend = extend.or(options.extend);
    options.balance = balance.or(options.balance);
    options.threads = o.threads;
    PlannerChoice::from_name(&name, &options).py_err()
}
