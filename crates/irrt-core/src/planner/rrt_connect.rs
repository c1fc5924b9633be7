//! RRT-Connect (Kuffner & LaValle 2000), as OMPL's `geometric::RRTConnect`:
//! one tree from the start and one from the goal; each iteration EXTENDs
//! one tree towards a uniform sample, then CONNECTs the other tree to the
//! new node (repeated extensions until it is trapped or reaches it), and
//! the trees swap roles. The steps and the two extension modes are in
//! `grow`; the two trees share one two-sided `Tree`.

use std::time::Instant;

use super::grow::{check_options, joined_path, rrt_connect_iteration, ExtendMode, Grower, PlainTree};
use super::{PlannerResult, Status, Termination, Tree, DEFAULT_RANGE_FRACTION, INITIAL_CAPACITY};
use crate::error::Result;
use crate::problem::Problem;
use crate::rng::Rng;
use crate::space::StateSpace;

#[derive(Clone, Debug)]
pub struct RrtConnectConfig {
    /// Longest motion added at once; `None`: 20 % of the maximum extent.
    pub range: Option<f64>,
    pub extend: ExtendMode,
    /// `to-obstacle`: the least share of a motion kept (`grow`).
    pub min_valid_fraction: f64,
    pub seed: u64,
}

impl Default for RrtConnectConfig {
    fn default() -> Self {
        RrtConnectConfig {
            range: None,
            extend: ExtendMode::default(),
            min_valid_fraction: super::grow::DEFAULT_MIN_VALID_FRACTION,
            seed: 0,
        }
    }
}

impl RrtConnectConfig {
    pub fn validate(&self) -> Result<()> {
        check_options(self.range, self.min_valid_fraction)
    }
}

pub struct RrtConnect {
    problem: Problem,
    config: RrtConnectConfig,
    tree: Tree,
}

impl RrtConnect {
    pub fn new(problem: Problem, config: RrtConnectConfig) -> Self {
        let tree = Tree::two_sided(&problem.si.space, INITIAL_CAPACITY);
        RrtConnect { problem, config, tree }
    }

    /// Both trees: side 0 grows from the start, side 1 from the goal.
    pub fn tree(&self) -> &Tree {
        &self.tree
    }

    pub fn solve(&mut self, ptc: &Termination) -> Result<PlannerResult> {
        self.config.validate()?;
        self.problem.check_start_goal()?;
        let t0 = Instant::now();
        let si = &self.problem.si;
        let checks0 = si.checks();
        let space = &si.space;
        let range = self.config.range.unwrap_or(DEFAULT_RANGE_FRACTION * space.maximum_extent());
        let mut rng = Rng::seed_from_u64(self.config.seed);
        let mut grower = Grower::new(si, self.config.extend, range, self.config.min_valid_fraction);
        let mut q_rand = vec![0.0; space.state_len()];
        if self.tree.is_empty() {
            self.tree.add_root(&self.problem.start, 0, space);
            self.tree.add_root(&self.problem.goal, 1, space);
        }
        let mut trees = PlainTree(&mut self.tree, space);
        let mut side = 0;
        let mut iterations = 0u64;
        let mut path = Vec::new();
        let status = loop {
            if let Some(reason) = ptc.reason(iterations, trees.0.len()) {
                break reason;
            }
            iterations += 1;
            let joined = rrt_connect_iteration(&mut grower, si, &mut trees, &mut rng, side, &mut q_rand);
            side = 1 - side;
            if let Some((a, b)) = joined {
                path = joined_path(trees.0, a, b);
                break Status::ExactSolution;
            }
        };
        Ok(PlannerResult {
            status,
            path,
            iterations,
            nodes: self.tree.len(),
            checks: si.checks() - checks0,
            elapsed: t0.elapsed(),
        })
    }
}
