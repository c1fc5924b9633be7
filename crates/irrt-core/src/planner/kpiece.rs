//! KPIECE (Şucan, Kavraki, "Kinodynamic motion planning by interior-exterior
//! cell exploration", WAFR 2008), as OMPL's `geometric::KPIECE1`, the peer's
//! best planner on UniqueSolutionMaze. The tree's states are projected on a
//! grid (`kpiece_grid.rs`); each iteration:
//! 1. picks a cell: with probability `border_fraction` (or the share of
//!    exterior cells, if larger) the exterior cell of highest importance,
//!    else the interior one;
//! 2. picks a motion of that cell, newer ones likelier (OMPL's half-normal
//!    pick, focus 3);
//! 3. samples a state near it (uniformly within `range` in the tangent
//!    space, the range shared between translation and rotation as OMPL's
//!    compound sampler shares it by weight), or the goal with probability
//!    `goal_bias`;
//! 4. walks the motion at the validation resolution and keeps the state
//!    reached when the free part is the whole motion or more than
//!    `min_valid_fraction` of it (OMPL's `minValidPathFraction`); otherwise
//!    the cell's score is multiplied by `failed_expansion_factor`.
//!
//! Solved when a kept state is within the goal threshold. Deterministic for a
//! seed.

use super::kpiece_grid::Grid;
use super::{range_or_default, PlannerResult, SolveClock, Status, Termination, Tree, INITIAL_CAPACITY, NO_PARENT};
use crate::error::{IrrtError, Result};
use crate::motion::MotionValidator;
use crate::problem::Problem;
use crate::rng::Rng;
use crate::space::{Space, StateSpace};

#[derive(Clone, Debug)]
pub struct KpieceConfig {
    /// How far from a tree state the next sample may be; `None`: 20 % of the
    /// maximum extent (OMPL's default).
    pub range: Option<f64>,
    /// Probability of sampling the goal (OMPL: 0.05).
    pub goal_bias: f64,
    /// Least probability of expanding an exterior cell (OMPL: 0.9).
    pub border_fraction: f64,
    /// A cell's score is multiplied by this when its expansion fails (OMPL: 0.5).
    pub failed_expansion_factor: f64,
    /// Least share of a blocked motion that is kept (OMPL: 0.2).
    pub min_valid_fraction: f64,
    pub seed: u64,
}

impl Default for KpieceConfig {
    fn default() -> Self {
        KpieceConfig {
            range: None,
            goal_bias: 0.05,
            border_fraction: 0.9,
            failed_expansion_factor: 0.5,
            min_valid_fraction: 0.2,
            seed: 0,
        }
    }
}

impl KpieceConfig {
    pub fn validate(&self) -> Result<()> {
        if !(0.0..=1.0).contains(&self.goal_bias) {
            return Err(IrrtError::input("goal_bias", "must be in [0, 1]"));
        }
        if !(0.0..=1.0).contains(&self.border_fraction) {
            return Err(IrrtError::input("border_fraction", "must be in [0, 1]"));
        }
        if !(self.failed_expansion_factor > 0.0 && self.failed_expansion_factor <= 1.0) {
            return Err(IrrtError::input("failed_expansion_factor", "must be in (0, 1]"));
        }
        super::grow::check_options(self.range, self.min_valid_fraction)
    }
}

pub struct Kpiece {
    problem: Problem,
    config: KpieceConfig,
    tree: Tree,
    /// The tree's nodes by cell; kept with the tree, so that another
    /// `solve` goes on growing both.
    grid: Grid,
}

impl Kpiece {
    pub fn new(problem: Problem, config: KpieceConfig) -> Self {
        // KPIECE picks the node to extend by its cells: its tree needs no nearest-neighbour index.
        let tree = Tree::unindexed(&problem.si.space, INITIAL_CAPACITY);
        let grid = Grid::new(&problem.si.space);
        Kpiece { problem, config, tree, grid }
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
        let c = &self.config;
        let range = range_or_default(c.range, space);
        let mut rng = Rng::seed_from_u64(c.seed);
        let mut validator = MotionValidator::new(si);
        let grid = &mut self.grid;
        let (mut target, mut reached) = (vec![0.0; space.state_len()], vec![0.0; space.state_len()]);
        let mut tangent = vec![0.0; space.dimension()];
        let near = NearSampler::new(space, range);
        let mut iterations = 0u64;
        let mut solution = None;
        if self.tree.is_empty() {
            let root = self.tree.add(&self.problem.start, NO_PARENT, space);
            grid.add_motion(root, &self.problem.start, space.distance(&self.problem.start, goal), 1);
        }
        let status = loop {
            if let Some(reason) = ptc.reason(iterations, self.tree.len()) {
                break reason;
            }
            iterations += 1;
            let Some((cell, from)) = grid.select(&mut rng, c.border_fraction) else {
                return Err(IrrtError::PlannerFailure("KPIECE: no cell to expand (the root's is missing)".into()));
            };
            let from_state = self.tree.state(from);
            if rng.uniform01() < c.goal_bias {
                target.copy_from_slice(goal);
            } else {
                near.sample(space, &mut rng, from_state, &mut tangent, &mut target);
            }
            let fraction = validator.last_valid_fraction(si, from_state, &target);
            if fraction < 1.0 && fraction <= c.min_valid_fraction {
                grid.expansion_failed(cell, c.failed_expansion_factor);
                continue;
            }
            if fraction < 1.0 {
                space.interpolate(from_state, &target, fraction, &mut reached);
            } else {
                reached.copy_from_slice(&target);
            }
            let id = self.tree.add(&reached, from, space);
            let to_goal = space.distance(&reached, goal);
            grid.add_motion(id, &reached, to_goal, iterations);
            grid.expanded(cell);
            if to_goal <= self.problem.goal_threshold {
                solution = Some(id);
                break Status::ExactSolution;
            }
        };
        let path = solution.map(|id| self.tree.path_to(id)).unwrap_or_default();
        Ok(clock.result(si, status, path, iterations, self.tree.len()))
    }
}

/// OMPL's `sampleUniformNear` for the spaces here: each tangent component
/// uniform in `±range · share`, translation's share `1 / (1 + w)` and
/// rotation's `w / (1 + w)` (`w` the rotation weight; OMPL's compound
/// sampler divides the distance by the components' weights), then the
/// bounds enforced.
struct NearSampler {
    /// Per tangent component, its half-width.
    half: Vec<f64>,
}

impl NearSampler {
    fn new(space: &Space, range: f64) -> Self {
        let (translation, w) = match space {
            Space::RealVector(_) => (space.dimension(), 0.0),
            Space::Se2(s) => (2, s.rotation_weight()),
            Space::Se3(s) => (3, s.rotation_weight()),
        };
        let half = (0..space.dimension())
            .map(|i| if i < translation { range / (1.0 + w) } else { range * w / (1.0 + w) })
            .collect();
        NearSampler { half }
    }

    fn sample(&self, space: &Space, rng: &mut Rng, from: &[f64], tangent: &mut [f64], out: &mut [f64]) {
        for (v, &h) in tangent.iter_mut().zip(&self.half) {
            *v = rng.uniform(-h, h);
        }
        space.retract(from, tangent, out);
        space.enforce_bounds(out);
    }
}
