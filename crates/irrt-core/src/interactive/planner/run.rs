//! One run of the I-RRT loop, an iteration at a time: `solve` loops over
//! `iterate`, and the session thread interleaves it with its own commands
//! (pause, save; `session_thread`) between two iterations.

use std::sync::atomic::AtomicBool;
use std::sync::RwLock;
use std::time::Instant;

use super::parallel::{computer_thread, Worker};
use super::{IrrtPlanner, UserSource};
use crate::planner::{PlannerResult, Status, Termination};
use crate::sync::write;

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

    /// `iterate` with the planner shared with a computer thread (`parallel`).
    pub fn iterate_shared(
        &mut self,
        m: &RwLock<IrrtPlanner>,
        source: &mut UserSource,
        worker: &mut Worker,
    ) -> Option<Status> {
        {
            let mut p = write(m);
            if p.goal_node.is_some() {
                return Some(Status::ExactSolution);
            }
            if let Some(reason) = self.ptc.reason(p.iterations - self.iterations0, p.tree.len()) {
                return Some(reason);
            }
            p.read_user(source, &mut self.seen, self.t0);
        }
        worker.shared_iteration(m);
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

impl IrrtPlanner {
    /// `solve` on `threads` threads (`parallel`; 1: `solve` itself, deterministic).
    pub fn solve_threaded(
        self,
        ptc: &Termination,
        source: &mut UserSource,
        threads: usize,
    ) -> (PlannerResult, IrrtPlanner) {
        let mut planner = self;
        if threads <= 1 || planner.bi.is_none() {
            let r = planner.solve(ptc, source);
            return (r, planner);
        }
        let si_checks0 = planner.problem.si.checks();
        let mut run = planner.begin(ptc);
        let (mut mine, theirs) = (Worker::new(&planner, 1), Worker::new(&planner, 2));
        let iterations0 = planner.iterations;
        let m = RwLock::new(planner);
        let (stop, paused) = (AtomicBool::new(false), AtomicBool::new(false));
        let status = std::thread::scope(|scope| {
            scope.spawn(|| computer_thread(&m, theirs, ptc, iterations0, &stop, &paused));
            let status = loop {
                if let Some(status) = run.iterate_shared(&m, source, &mut mine) {
                    break status;
                }
            };
            stop.store(true, std::sync::atomic::Ordering::Release);
            status
        });
        let mut planner = m.into_inner().unwrap_or_else(|e| e.into_inner());
        planner.add_checks(planner.problem.si.checks() - si_checks0);
        let status = if planner.solved() { Status::ExactSolution } else { status };
        (run.finish(&planner, status), planner)
    }
}

impl IrrtPlanner {
    /// Checks made outside `step` (by the threads of a shared run).
    pub(in crate::interactive) fn add_checks(&mut self, checks: u64) {
        self.checks += checks;
    }
}
