//! One run of the I-RRT loop, an iteration at a time: `solve` loops over
//! `iterate`, and the session thread interleaves it with its own commands
//! (pause, save; `session_thread`) between two iterations.

use std::time::Instant;

use super::{IrrtPlanner, UserSource};
use crate::planner::{PlannerResult, Status, Termination};

/// Where a run started: its budget counts from there, and a simulated
/// user's seconds clock from `t0`.
pub struct SolveRun<'a> {
    ptc: &'a Termination,
    t0: Instant,
    iterations0: u64,
    checks0: u64,
    /// The user slot's last version read.
    seen: u64,
}

impl IrrtPlanner {
    /// Starts a run limited by `ptc` (its iteration budget counts from now).
    pub fn begin<'a>(&self, ptc: &'a Termination) -> SolveRun<'a> {
        SolveRun { ptc, t0: Instant::now(), iterations0: self.iterations, checks0: self.checks, seen: 0 }
    }
}

impl SolveRun<'_> {
    /// Reads the user and runs one iteration (Algorithm 2), unless the
    /// planner has solved or `ptc` says stop: then why the run ends.
    #[inline]
    pub fn iterate(&mut self, planner: &mut IrrtPlanner, source: &mut UserSource) -> Option<Status> {
        if planner.goal_node.is_some() {
            return Some(Status::ExactSolution);
        }
        if let Some(reason) = self.ptc.reason(planner.iterations - self.iterations0, planner.tree.len()) {
            return Some(reason);
        }
        planner.read_user(source, &mut self.seen, self.t0);
        planner.step();
        None
    }

    /// The run's result, ended for `status`.
    pub fn finish(self, planner: &IrrtPlanner, status: Status) -> PlannerResult {
        PlannerResult {
            status,
            path: planner.solution_path(),
            iterations: planner.iterations - self.iterations0,
            nodes: planner.tree.len(),
            checks: planner.checks - self.checks0,
            elapsed: self.t0.elapsed(),
        }
    }
}
