//! One entry point for the bindings and the CLI: run a named planner on a
//! problem, optionally simplify the path.

use super::{simplify::simplify, PlannerResult, Rrt, RrtConfig, RrtConnect, RrtConnectConfig, Termination, Tree};
use crate::error::{IrrtError, Result};
use crate::problem::Problem;

#[derive(Clone, Debug)]
pub enum PlannerChoice {
    Rrt(RrtConfig),
    RrtConnect(RrtConnectConfig),
}

impl PlannerChoice {
    /// `name`: `rrt` or `rrtconnect` (OMPL's names).
    pub fn from_name(name: &str, range: Option<f64>, goal_bias: Option<f64>, seed: u64) -> Result<Self> {
        if let Some(r) = range {
            if !(r.is_finite() && r > 0.0) {
                return Err(IrrtError::input("range", "must be a positive number"));
            }
        }
        match name {
            "rrt" => {
                let goal_bias = goal_bias.unwrap_or(0.05);
                if !(0.0..=1.0).contains(&goal_bias) {
                    return Err(IrrtError::input("goal_bias", "must be in [0, 1]"));
                }
                Ok(PlannerChoice::Rrt(RrtConfig { range, goal_bias, seed }))
            }
            "rrtconnect" => Ok(PlannerChoice::RrtConnect(RrtConnectConfig { range, seed })),
            other => Err(IrrtError::input("planner", format!("unknown planner '{other}' (known: rrt, rrtconnect)"))),
        }
    }

    pub fn name(&self) -> &'static str {
        match self {
            PlannerChoice::Rrt(_) => "rrt",
            PlannerChoice::RrtConnect(_) => "rrtconnect",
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
/// indexes held when it returned (`Tree::node_bytes` + `Tree::index_bytes`).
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
            (rrt.solve(ptc)?, c.seed, bytes(rrt.tree()))
        }
        PlannerChoice::RrtConnect(c) => {
            let mut rc = RrtConnect::new(problem.clone(), c.clone());
            let r = rc.solve(ptc)?;
            let (a, b) = rc.trees();
            (r, c.seed, bytes(a) + bytes(b))
        }
    };
    if simplify_path && result.solved() {
        result.path = simplify(&problem.si, &result.path, seed);
    }
    Ok((result, held))
}
