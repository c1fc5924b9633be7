//! Planners (OMPL's `Planner`): RRT, RRT-Connect and KPIECE with OMPL's
//! defaults, RRT with dynamic domains (`dynamic_domain`), and path
//! simplification. Each planner reads like its pseudocode; the
//! machinery (trees in flat arrays, motion checks, termination) lives in
//! the sibling modules.

pub mod dynamic_domain;
pub mod extend;
pub mod grow;
pub mod kpiece;
mod kpiece_grid;
pub mod memory;
mod mirrored_trees;
pub mod request;
pub mod rrt;
pub mod rrt_connect;
pub mod simplify;
pub mod termination;
pub mod tree;

#[cfg(test)]
mod tests;

pub use dynamic_domain::DynamicDomain;
pub use grow::{Balance, ExtendMode};
pub use kpiece::{Kpiece, KpieceConfig};
pub use memory::{fixed_bytes, node_bytes, nodes_within, Storage};
pub use request::{solve, solve_measured, PlannerChoice, PlannerOptions};
pub use rrt::{Rrt, RrtConfig};
pub use rrt_connect::{RrtConnect, RrtConnectConfig};
pub use termination::Termination;
pub use tree::{Tree, NO_PARENT};

use std::time::Duration;

/// Why a planner returned.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Status {
    /// A path from start to goal was found.
    ExactSolution,
    Timeout,
    IterationLimit,
    NodeLimit,
    /// The node budget derived from a memory limit was reached (`memory`).
    MemoryLimit,
    /// The external stop flag was raised.
    Stopped,
}

impl Status {
    pub fn as_str(self) -> &'static str {
        match self {
            Status::ExactSolution => "exact_solution",
            Status::Timeout => "timeout",
            Status::IterationLimit => "iteration_limit",
            Status::NodeLimit => "node_limit",
            Status::MemoryLimit => "memory_limit",
            Status::Stopped => "stopped",
        }
    }
}

/// What a planner returns: the path (flat states, start first) and statistics.
#[derive(Clone, Debug)]
pub struct PlannerResult {
    pub status: Status,
    pub path: Vec<f64>,
    pub iterations: u64,
    /// Nodes in all trees.
    pub nodes: usize,
    /// State validity checks made by this solve.
    pub checks: u64,
    pub elapsed: Duration,
}

impl PlannerResult {
    pub fn solved(&self) -> bool {
        self.status == Status::ExactSolution
    }
}

/// A solve's clock and the validity checks counted before it began: what a
/// planner's `PlannerResult` measures from.
pub(crate) struct SolveClock {
    t0: std::time::Instant,
    checks0: u64,
}

impl SolveClock {
    pub fn start(si: &crate::validity::SpaceInformation) -> Self {
        SolveClock { t0: std::time::Instant::now(), checks0: si.checks() }
    }

    /// The result of the solve ended now with `status`.
    pub fn result(
        &self,
        si: &crate::validity::SpaceInformation,
        status: Status,
        path: Vec<f64>,
        iterations: u64,
        nodes: usize,
    ) -> PlannerResult {
        PlannerResult {
            status,
            path,
            iterations,
            nodes,
            checks: si.checks() - self.checks0,
            elapsed: self.t0.elapsed(),
        }
    }
}

/// OMPL's default range: 20 % of the space's maximum extent
/// (`magic::MAX_MOTION_LENGTH_AS_SPACE_EXTENT_FRACTION`).
pub const DEFAULT_RANGE_FRACTION: f64 = 0.2;

/// `range`, or OMPL's default for `space` when unset (every planner's rule,
/// and the dynamic-domain RRT's first radius through it).
pub fn range_or_default(range: Option<f64>, space: &crate::space::Space) -> f64 {
    use crate::space::StateSpace;
    range.unwrap_or(DEFAULT_RANGE_FRACTION * space.maximum_extent())
}

/// Trees start with room for this many nodes and grow by doubling.
pub(crate) const INITIAL_CAPACITY: usize = 4096;

/// Moves from `from` towards `to` by at most `range`; returns whether `to` itself was taken.
#[inline]
pub(crate) fn steer(
    space: &crate::space::Space,
    from: &[f64],
    to: &[f64],
    distance: f64,
    range: f64,
    out: &mut [f64],
) -> bool {
    use crate::space::StateSpace;
    if distance > range {
        space.interpolate(from, to, range / distance, out);
        false
    } else {
        out.copy_from_slice(to);
        true
    }
}
