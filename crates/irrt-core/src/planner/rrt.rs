//! RRT (LaValle 1998), as OMPL's `geometric::RRT`: sample (the goal with
//! probability `goal_bias`, else uniformly), find the nearest node, steer
//! by at most `range`, add the new state if the motion is valid; solved
//! when a node lies within the goal threshold. The extension is OMPL's
//! all-or-nothing one or keeps the free part up to the obstacle (`grow`).

use super::grow::{check_options, ExtendMode, Grow, Grower, PlainTree};
use super::{
    PlannerResult, SolveClock, Status, Termination, Tree, DEFAULT_RANGE_FRACTION, INITIAL_CAPACITY, NO_PARENT,
};
use crate::error::{IrrtError, Result};
use crate::problem::Problem;
use crate::rng::Rng;
use crate::space::StateSpace;

#[derive(Clone, Debug)]
pub struct RrtConfig {
    /// Longest motion added at once; `None`: 20 % of the maximum extent.
    pub range: Option<f64>,
    /// Probability of sampling the goal (OMPL: 0.05).
    pub goal_bias: f64,
    pub extend: ExtendMode,
    /// `to-obstacle`: the least share of a motion kept (`grow`).
    pub min_valid_fraction: f64,
    pub seed: u64,
}

impl Default for RrtConfig {
    fn default() -> Self {
        RrtConfig {
            range: None,
            goal_bias: 0.05,
            extend: ExtendMode::default(),
            min_valid_fraction: super::grow::DEFAULT_MIN_VALID_FRACTION,
            seed: 0,
        }
    }
}

impl RrtConfig {
    pub fn validate(&self) -> Result<()> {
        if !(0.0..=1.0).contains(&self.goal_bias) {
            return Err(IrrtError::input("goal_bias", "must be in [0, 1]"));
        }
        check_options(self.range, self.min_valid_fraction)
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
        self.config.validate()?;
        self.problem.check_start_goal()?;
        let si = &self.problem.si;
        let clock = SolveClock::start(si);
        let space = &si.space;
        let goal = &self.problem.goal;
        let range = self.config.range.unwrap_or(DEFAULT_RANGE_FRACTION * space.maximum_extent());
        let mut rng = Rng::seed_from_u64(self.config.seed);
        let mut grower = Grower::new(si, self.config.extend, range, self.config.min_valid_fraction);
        let mut q_rand = vec![0.0; space.state_len()];
        if self.tree.is_empty() {
            self.tree.add(&self.problem.start, NO_PARENT, space);
        }
        let mut tree = PlainTree(&mut self.tree, space);
        let mut iterations = 0u64;
        let mut solution = None;
        let status = loop {
            if let Some(reason) = ptc.reason(iterations, tree.0.len()) {
                break reason;
            }
            iterations += 1;
            if rng.uniform01() < self.config.goal_bias {
                q_rand.copy_from_slice(goal);
            } else {
                space.sample_uniform(&mut rng, &mut q_rand);
            }
            let (grow, id) = grower.grow(si, &mut tree, 0, &q_rand);
            if grow == Grow::Trapped {
                continue;
            }
            if space.distance(tree.0.state(id), goal) <= self.problem.goal_threshold {
                solution = Some(id);
                break Status::ExactSolution;
            }
        };
        let path = solution.map(|id| self.tree.path_to(id)).unwrap_or_default();
        Ok(clock.result(si, status, path, iterations, self.tree.len()))
    }
}
