//! One entry point for the bindings and the CLI: run a named planner on a
//! problem, optionally simplify the path.

use super::{
    simplify::simplify, Kpiece, KpieceConfig, PlannerResult, Rrt, RrtConfig, RrtConnect, RrtConnectConfig, Termination,
    Tree,
};
use crate::error::{IrrtError, Result};
use crate::problem::Problem;

#[derive(Clone, Debug)]
pub enum PlannerChoice {
    Rrt(RrtConfig),
    RrtConnect(RrtConnectConfig),
    Kpiece(KpieceConfig),
}

/// Options given by name (the CLI, the bindings); `None`: the planner's default.
#[derive(Clone, Debug, Default)]
pub struct PlannerOptions {
    pub range: Option<f64>,
    /// RRT only.
    pub goal_bias: Option<f64>,
    pub extend: Option<super::ExtendMode>,
    pub min_valid_fraction: Option<f64>,
    /// RRT-Connect only.
    pub balance: Option<super::Balance>,
    /// RRT-Connect only.
    pub threads: Option<usize>,
    /// `ddrrt` only (`None`: `DynamicDomain::default()`).
    pub dynamic_domain: Option<super::DynamicDomain>,
    pub seed: u64,
}

impl PlannerChoice {
    /// `name`: `rrt`, `rrtconnect` or `kpiece` (OMPL's names) or `ddrrt`
    /// (RRT with dynamic domains), checked with its options.
    pub fn from_name(name: &str, o: &PlannerOptions) -> Result<Self> {
        if o.dynamic_domain.is_some() && name != "ddrrt" {
            return Err(IrrtError::input("dynamic_domain", format!("only ddrrt has sampling domains, not {name}")));
        }
        let choice = match name {
            "rrt" | "ddrrt" => {
                if o.threads.is_some_and(|t| t != 1) {
                    return Err(IrrtError::input("threads", "RRT grows one tree from one thread: use rrtconnect"));
                }
                if o.balance.is_some() {
                    return Err(IrrtError::input("balance", "RRT grows one tree: use rrtconnect"));
                }
                let d = RrtConfig::default();
                PlannerChoice::Rrt(RrtConfig {
                    range: o.range,
                    goal_bias: o.goal_bias.unwrap_or(d.goal_bias),
                    extend: o.extend.unwrap_or(d.extend),
                    min_valid_fraction: o.min_valid_fraction.unwrap_or(d.min_valid_fraction),
                    dynamic_domain: (name == "ddrrt").then(|| o.dynamic_domain.unwrap_or_default()),
                    seed: o.seed,
                })
            }
            "rrtconnect" => {
                let d = RrtConnectConfig::default();
                PlannerChoice::RrtConnect(RrtConnectConfig {
                    range: o.range,
                    extend: o.extend.unwrap_or(d.extend),
                    min_valid_fraction: o.min_valid_fraction.unwrap_or(d.min_valid_fraction),
                    balance: o.balance.unwrap_or(d.balance),
                    threads: o.threads.unwrap_or(d.threads),
                    seed: o.seed,
                })
            }
            "kpiece" => {
                if o.threads.is_some_and(|t| t != 1) {
                    return Err(IrrtError::input("threads", "KPIECE grows one tree from one thread: use rrtconnect"));
                }
                if o.balance.is_some() {
                    return Err(IrrtError::input("balance", "KPIECE grows one tree: use rrtconnect"));
                }
                if o.extend.is_some() {
                    return Err(IrrtError::input(
                        "extend",
                        "KPIECE always keeps the free part of a motion (min_valid_fraction)",
                    ));
                }
                let d = KpieceConfig::default();
                PlannerChoice::Kpiece(KpieceConfig {
                    range: o.range,
                    goal_bias: o.goal_bias.unwrap_or(d.goal_bias),
                    min_valid_fraction: o.min_valid_fraction.unwrap_or(d.min_valid_fraction),
                    seed: o.seed,
                    ..d
                })
            }
            other => {
                return Err(IrrtError::input(
                    "planner",
                    format!("unknown planner '{other}' (known: rrt, rrtconnect, kpiece, ddrrt)"),
                ))
            }
        };
        match &choice {
            PlannerChoice::Rrt(c) => c.validate()?,
            PlannerChoice::RrtConnect(c) => c.validate()?,
            PlannerChoice::Kpiece(c) => c.validate()?,
        }
        Ok(choice)
    }

    pub fn name(&self) -> &'static str {
        match self {
            PlannerChoice::Rrt(c) => c.name(),
            PlannerChoice::RrtConnect(_) => "rrtconnect",
            PlannerChoice::Kpiece(_) => "kpiece",
        }
    }
}

/// Solves, then shortcuts the path when asked (the shortcut result is re-validated).
pub fn solve(
    problem: &Problem,
    choice: &PlannerChoice,
    ptc: &Termination,
    simplify_path: bool,
) -> Result<PlannerResult> {
    solve_measured(problem, choice, ptc, simplify_path).map(|(result, _)| result)
}

/// `solve`, and the bytes the planner's trees and their nearest-neighbour
/// indexes held when it returned (`Tree::node_bytes` + `Tree::index_bytes`,
/// and a dynamic-domain RRT's radii).
pub fn solve_measured(
    problem: &Problem,
    choice: &PlannerChoice,
    ptc: &Termination,
    simplify_path: bool,
) -> Result<(PlannerResult, usize)> {
    let bytes = |t: &Tree| t.node_bytes() + t.index_bytes();
    let (mut result, seed, held) = match choice {
        PlannerChoice::Rrt(c) => {
            let mut rrt = Rrt::new(problem.clone(), c.clone());
            (rrt.solve(ptc)?, c.seed, bytes(rrt.tree()) + rrt.domain_bytes())
        }
        PlannerChoice::RrtConnect(c) => {
            let mut rc = RrtConnect::new(problem.clone(), c.clone());
            let r = rc.solve(ptc)?;
            (r, c.seed, rc.held_bytes())
        }
        PlannerChoice::Kpiece(c) => {
            let mut k = Kpiece::new(problem.clone(), c.clone());
            (k.solve(ptc)?, c.seed, bytes(k.tree()))
        }
    };
    if simplify_path && result.solved() {
        result.path = simplify(&problem.si, &result.path, seed);
    }
    Ok((result, held))
}
