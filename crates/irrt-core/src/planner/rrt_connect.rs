//! RRT-Connect (Kuffner & LaValle 2000), as OMPL's `geometric::RRTConnect`:
//! one tree from the start and one from the goal; each iteration EXTENDs
//! one tree towards a uniform sample, then CONNECTs the other tree to the
//! new node (repeated extensions until it is trapped or reaches it), and
//! the trees swap roles. Motions of the goal tree are checked from the new
//! state towards the tree, since a motion check assumes its first state valid.

use std::time::Instant;

use super::{steer, PlannerResult, Status, Termination, Tree, DEFAULT_RANGE_FRACTION, INITIAL_CAPACITY, NO_PARENT};
use crate::error::Result;
use crate::motion::MotionValidator;
use crate::problem::Problem;
use crate::rng::Rng;
use crate::space::StateSpace;
use crate::validity::SpaceInformation;

#[derive(Clone, Debug, Default)]
pub struct RrtConnectConfig {
    /// Longest motion added at once; `None`: 20 % of the maximum extent.
    pub range: Option<f64>,
    pub seed: u64,
}

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Grow {
    Trapped,
    Advanced,
    Reached,
}

pub struct RrtConnect {
    problem: Problem,
    config: RrtConnectConfig,
    start_tree: Tree,
    goal_tree: Tree,
}

/// What one EXTEND step needs besides the tree.
struct Extender<'a> {
    si: &'a SpaceInformation,
    range: f64,
    motion: MotionValidator,
    q_new: Vec<f64>,
}

impl Extender<'_> {
    /// One step of at most `range` from the nearest node of `tree` towards
    /// `target`; returns the outcome and the id of the node added.
    fn grow(&mut self, tree: &mut Tree, is_start_tree: bool, target: &[f64]) -> (Grow, u32) {
        let space = &self.si.space;
        let Some((near, d)) = tree.nearest(target, space) else { return (Grow::Trapped, NO_PARENT) };
        let reach = steer(space, tree.state(near), target, d, self.range, &mut self.q_new);
        if !reach && space.distance(tree.state(near), &self.q_new) == 0.0 {
            return (Grow::Trapped, NO_PARENT);
        }
        let valid = if is_start_tree {
            self.motion.check_motion(self.si, tree.state(near), &self.q_new)
        } else {
            self.si.is_valid(&self.q_new) && self.motion.check_motion(self.si, &self.q_new, tree.state(near))
        };
        if !valid {
            return (Grow::Trapped, NO_PARENT);
        }
        let id = tree.add(&self.q_new, near, space);
        (if reach { Grow::Reached } else { Grow::Advanced }, id)
    }
}

impl RrtConnect {
    pub fn new(problem: Problem, config: RrtConnectConfig) -> Self {
        let space = &problem.si.space;
        let start_tree = Tree::new(space, INITIAL_CAPACITY);
        let goal_tree = Tree::new(space, INITIAL_CAPACITY);
        RrtConnect { problem, config, start_tree, goal_tree }
    }

    pub fn trees(&self) -> (&Tree, &Tree) {
        (&self.start_tree, &self.goal_tree)
    }

    pub fn solve(&mut self, ptc: &Termination) -> Result<PlannerResult> {
        self.problem.check_start_goal()?;
        let t0 = Instant::now();
        let si = &self.problem.si;
        let checks0 = si.checks();
        let space = &si.space;
        let range = self.config.range.unwrap_or(DEFAULT_RANGE_FRACTION * space.maximum_extent());
        let mut rng = Rng::seed_from_u64(self.config.seed);
        let mut ext = Extender { si, range, motion: MotionValidator::new(si), q_new: vec![0.0; space.state_len()] };
        let mut q_rand = vec![0.0; space.state_len()];
        let mut target = vec![0.0; space.state_len()];
        if self.start_tree.is_empty() {
            self.start_tree.add(&self.problem.start, NO_PARENT, space);
        }
        if self.goal_tree.is_empty() {
            self.goal_tree.add(&self.problem.goal, NO_PARENT, space);
        }

        let mut grow_start = true;
        let mut iterations = 0u64;
        let mut path = Vec::new();
        let status = loop {
            if let Some(reason) = ptc.reason(iterations, self.start_tree.len() + self.goal_tree.len()) {
                break reason;
            }
            iterations += 1;
            let (tree, other) = if grow_start {
                (&mut self.start_tree, &mut self.goal_tree)
            } else {
                (&mut self.goal_tree, &mut self.start_tree)
            };
            let tree_is_start = grow_start;
            grow_start = !grow_start;

            space.sample_uniform(&mut rng, &mut q_rand);
            let (g, added) = ext.grow(tree, tree_is_start, &q_rand);
            if g == Grow::Trapped {
                continue;
            }
            // CONNECT: the other tree grows towards the new node until it is
            // trapped or reaches it.
            target.copy_from_slice(tree.state(added));
            let (mut gc, mut reached_id) = ext.grow(other, !tree_is_start, &target);
            while gc == Grow::Advanced {
                (gc, reached_id) = ext.grow(other, !tree_is_start, &target);
            }
            if gc == Grow::Reached {
                let (start_end, goal_end) = if tree_is_start { (added, reached_id) } else { (reached_id, added) };
                path = self.join(start_end, goal_end);
                break Status::ExactSolution;
            }
        };
        Ok(PlannerResult {
            status,
            path,
            iterations,
            nodes: self.start_tree.len() + self.goal_tree.len(),
            checks: si.checks() - checks0,
            elapsed: t0.elapsed(),
        })
    }

    /// Start → `start_end` through the start tree, then `goal_end` → goal
    /// through the goal tree; the two ends are the same state, kept once.
    fn join(&self, start_end: u32, goal_end: u32) -> Vec<f64> {
        let n = self.problem.state_len();
        let mut path = self.start_tree.path_to(start_end);
        let mut cur = self.goal_tree.parent(goal_end);
        while cur != NO_PARENT {
            path.extend_from_slice(self.goal_tree.state(cur));
            cur = self.goal_tree.parent(cur);
        }
        debug_assert_eq!(path.len() % n, 0);
        path
    }
}
