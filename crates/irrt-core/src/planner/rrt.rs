//! RRT (LaValle 1998), as OMPL's `geometric::RRT`: sample (the goal with
//! probability `goal_bias`, else uniformly), find the nearest node, steer
//! by at most `range`, add the new state if the motion is valid; solved
//! when a node lies within the goal threshold.

use std::time::Instant;

use super::{steer, PlannerResult, Status, Termination, Tree, DEFAULT_RANGE_FRACTION, INITIAL_CAPACITY, NO_PARENT};
use crate::error::Result;
use crate::motion::MotionValidator;
use crate::problem::Problem;
use crate::rng::Rng;
use crate::space::StateSpace;

#[derive(Clone, Debug)]
pub struct RrtConfig {
    /// Longest motion added at once; `None`: 20 % of the maximum extent.
    pub range: Option<f64>,
    /// Probability of sampling the goal (OMPL: 0.05).
    pub goal_bias: f64,
    pub seed: u64,
}

impl Default for RrtConfig {
    fn default() -> Self {
        RrtConfig { range: None, goal_bias: 0.05, seed: 0 }
    }
}

pub struct Rrt {
    problem: Problem,
    config: RrtConfig,
    tree: Tree,
}

impl Rrt {
    pub fn new(problem: Problem, config: RrtConfig) -> Self {
        let tree = Tree::new(&problem.si.space, INITIAL_CAPACITY);
        Rrt { problem, config, tree }
    }

    pub fn tree(&self) -> &Tree {
        &self.tree
    }

    pub fn solve(&mut self, ptc: &Termination) -> Result<PlannerResult> {
        self.problem.check_start_goal()?;
        let t0 = Instant::now();
        let checks0 = self.problem.si.checks();
        let si = &self.problem.si;
        let space = &si.space;
        let goal = &self.problem.goal;
        let range = self.config.range.unwrap_or(DEFAULT_RANGE_FRACTION * space.maximum_extent());
        let mut rng = Rng::seed_from_u64(self.config.seed);
        let mut motion = MotionValidator::new(si);
        let n = space.state_len();
        let (mut q_rand, mut q_new) = (vec![0.0; n], vec![0.0; n]);

        if self.tree.is_empty() {
            self.tree.add(&self.problem.start, NO_PARENT, space);
        }
        let mut iterations = 0u64;
        let mut solution = None;
        let status = loop {
            if let Some(reason) = ptc.reason(iterations, self.tree.len()) {
                break reason;
            }
            iterations += 1;
            if rng.uniform01() < self.config.goal_bias {
                q_rand.copy_from_slice(goal);
            } else {
                space.sample_uniform(&mut rng, &mut q_rand);
            }
            let Some((near, d)) = self.tree.nearest(&q_rand, space) else { continue };
            steer(space, self.tree.state(near), &q_rand, d, range, &mut q_new);
            if !motion.check_motion(si, self.tree.state(near), &q_new) {
                continue;
            }
            let id = self.tree.add(&q_new, near, space);
            if space.distance(&q_new, goal) <= self.problem.goal_threshold {
                solution = Some(id);
                break Status::ExactSolution;
            }
        };
        Ok(PlannerResult {
            status,
            path: solution.map(|id| self.tree.path_to(id)).unwrap_or_default(),
            iterations,
            nodes: self.tree.len(),
            checks: si.checks() - checks0,
            elapsed: t0.elapsed(),
        })
    }
}
