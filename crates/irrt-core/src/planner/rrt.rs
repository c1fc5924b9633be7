//! RRT (LaValle 1998), as OMPL's `geometric::RRT`: sample (the goal with
//! probability `goal_bias`, else uniformly), find the nearest node, steer
//! by at most `range`, add the new state if the motion is valid; solved
//! when a node lies within the goal threshold. The extension is OMPL's
//! all-or-nothing one or keeps the free part up to the obstacle (`grow`).
//! With a `DynamicDomain`, samples outside their nearest node's domain are
//! rejected (`dynamic_domain`: the dynamic-domain RRT, planner `ddrrt`).

use super::dynamic_domain::{DomainTree, DynamicDomain};
use super::grow::{check_options, ExtendMode, Grow, GrowTrees, Grower, PlainTree};
use super::{range_or_default, PlannerResult, SolveClock, Status, Termination, Tree, INITIAL_CAPACITY, NO_PARENT};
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
    /// Sampling domains (`None`: RRT's, the whole space).
    pub dynamic_domain: Option<DynamicDomain>,
    pub seed: u64,
}

impl Default for RrtConfig {
    fn default() -> Self {
        RrtConfig {
            range: None,
            goal_bias: 0.05,
            extend: ExtendMode::default(),
            min_valid_fraction: super::grow::DEFAULT_MIN_VALID_FRACTION,
            dynamic_domain: None,
            seed: 0,
        }
    }
}

impl RrtConfig {
    pub fn validate(&self) -> Result<()> {
        if !(0.0..=1.0).contains(&self.goal_bias) {
            return Err(IrrtError::input("goal_bias", "must be in [0, 1]"));
        }
        if let Some(d) = &self.dynamic_domain {
            d.validate()?;
        }
        check_options(self.range, self.min_valid_fraction)
    }

    /// The planner's name: `ddrrt` with dynamic domains, else `rrt`.
    pub fn name(&self) -> &'static str {
        if self.dynamic_domain.is_some() {
            "ddrrt"
        } else {
            "rrt"
        }
    }
}

pub struct Rrt {
    problem: Problem,
    config: RrtConfig,
    tree: Tree,
    /// The nodes' domain radii, with `dynamic_domain` (kept with the tree for a next solve).
    radii: Vec<f32>,
}

impl Rrt {
    pub fn new(problem: Problem, config: RrtConfig) -> Self {
        let tree = Tree::new(&problem.si.space, INITIAL_CAPACITY);
        Rrt { problem, config, tree, radii: Vec::new() }
    }

    pub fn tree(&self) -> &Tree {
        &self.tree
    }

    /// Bytes held by the nodes' domain radii (none without `dynamic_domain`).
    pub fn domain_bytes(&self) -> usize {
        self.radii.capacity() * std::mem::size_of::<f32>()
    }

    pub fn solve(&mut self, ptc: &Termination) -> Result<PlannerResult> {
        self.config.validate()?;
        self.problem.check_start_goal()?;
        let si = &self.problem.si;
        let clock = SolveClock::start(si);
        let space = &si.space;
        let range = range_or_default(self.config.range, space);
        let mut rng = Rng::seed_from_u64(self.config.seed);
        let mut grower = Grower::new(si, self.config.extend, range, self.config.min_valid_fraction);
        if self.tree.is_empty() {
            self.tree.add(&self.problem.start, NO_PARENT, space);
        }
        let plain = PlainTree(&mut self.tree, space);
        let (status, iterations, solution) = match &self.config.dynamic_domain {
            Some(domain) => {
                let mut tree = DomainTree::new(plain, &mut self.radii, domain, range);
                grow_to_goal(&self.problem, &self.config, ptc, &mut grower, &mut tree, &mut rng)
            }
            None => grow_to_goal(&self.problem, &self.config, ptc, &mut grower, &mut { plain }, &mut rng),
        };
        let path = solution.map(|id| self.tree.path_to(id)).unwrap_or_default();
        Ok(clock.result(si, status, path, iterations, self.tree.len()))
    }
}

/// The RRT loop on `tree`: the status, the iterations, and the node that reached the goal.
fn grow_to_goal<T: GrowTrees + OfTree>(
    problem: &Problem,
    config: &RrtConfig,
    ptc: &Termination,
    grower: &mut Grower,
    tree: &mut T,
    rng: &mut Rng,
) -> (Status, u64, Option<u32>) {
    let si = &problem.si;
    let space = &si.space;
    let goal = &problem.goal;
    let mut q_rand = vec![0.0; space.state_len()];
    let mut iterations = 0u64;
    loop {
        if let Some(reason) = ptc.reason(iterations, tree.nodes().len()) {
            return (reason, iterations, None);
        }
        iterations += 1;
        if rng.uniform01() < config.goal_bias {
            q_rand.copy_from_slice(goal);
        } else {
            space.sample_uniform(rng, &mut q_rand);
        }
        let (grow, id) = grower.grow(si, tree, 0, &q_rand);
        if grow == Grow::Trapped {
            continue;
        }
        if space.distance(tree.nodes().state(id), goal) <= problem.goal_threshold {
            return (Status::ExactSolution, iterations, Some(id));
        }
    }
}

/// The tree a `GrowTrees` of RRT wraps.
trait OfTree {
    fn nodes(&self) -> &Tree;
}

impl OfTree for PlainTree<'_> {
    fn nodes(&self) -> &Tree {
        self.0
    }
}

impl OfTree for DomainTree<'_> {
    fn nodes(&self) -> &Tree {
        self.plain.0
    }
}
