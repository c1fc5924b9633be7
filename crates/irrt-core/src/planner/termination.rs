//! Planner termination conditions (OMPL's `PlannerTerminationCondition`):
//! a time limit, an iteration budget, a node budget, a memory limit (as a
//! node budget, `memory.rs`) and an external stop flag, any combination.
//! Tests stop planners on iterations, never on time.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

use super::Status;

#[derive(Clone, Debug, Default)]
pub struct Termination {
    deadline: Option<Instant>,
    max_iterations: Option<u64>,
    max_nodes: Option<usize>,
    memory_nodes: Option<usize>,
    stop: Option<Arc<AtomicBool>>,
}

impl Termination {
    pub fn new() -> Self {
        Self::default()
    }

    pub fn with_time_limit(mut self, limit: Duration) -> Self {
        self.deadline = Some(Instant::now() + limit);
        self
    }

    pub fn with_max_iterations(mut self, n: u64) -> Self {
        self.max_iterations = Some(n);
        self
    }

    pub fn with_max_nodes(mut self, n: usize) -> Self {
        self.max_nodes = Some(n);
        self
    }

    /// The node budget a memory limit allows (`memory::nodes_within`); reaching it is `MemoryLimit`.
    pub fn with_memory_nodes(mut self, n: usize) -> Self {
        self.memory_nodes = Some(n);
        self
    }

    pub fn with_stop_flag(mut self, flag: Arc<AtomicBool>) -> Self {
        self.stop = Some(flag);
        self
    }

    pub fn max_nodes(&self) -> Option<usize> {
        self.max_nodes
    }

    /// Why to stop now, if at all, after `iterations` iterations with `nodes` nodes.
    #[inline]
    pub fn reason(&self, iterations: u64, nodes: usize) -> Option<Status> {
        if let Some(flag) = &self.stop {
            if flag.load(Ordering::Relaxed) {
                return Some(Status::Stopped);
            }
        }
        if self.max_iterations.is_some_and(|m| iterations >= m) {
            return Some(Status::IterationLimit);
        }
        if self.max_nodes.is_some_and(|m| nodes >= m) {
            return Some(Status::NodeLimit);
        }
        if self.memory_nodes.is_some_and(|m| nodes >= m) {
            return Some(Status::MemoryLimit);
        }
        if self.deadline.is_some_and(|d| Instant::now() >= d) {
            return Some(Status::Timeout);
        }
        None
    }
}
