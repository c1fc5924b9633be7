//! The I-RRT loop (Algorithm 2, with DESIGN.md §2's ten steps):
//!
//! ```text
//! for each iteration:
//!     q_user, Fu  ← latest user state                    (1)
//!     Fr          ← α Fu' + (1 − α) Fa'  (one unit)        (2)
//!     q_rand      ← SAMPLED_CONFIG(q_user, Fr)             (3)
//!     q_near      ← least cost among the k nearest         (4)
//!     class, q_new ← EXTEND(q_near → q_rand, ε steps)      (6)
//!     update labels of q_near, q_new                       (7)
//!     L_near      ← the p nodes nearest to q_user          (5)
//!     COM         ← label-weighted centre of L_near        (8)
//!     Fa          ← gain (COM − q_user), saturated         (9)
//!     solved if q_new connects to the goal freely          (10)
//! ```
//!
//! Reading the user (step 1) and the adaptive mode live in `planner/user_input.rs`;
//! I-RRT-Connect's goal tree and computer share (`config.connect`) in `planner/connect.rs`:
//! there this iteration is the user's share, on the tree nearest `q_user`, and step 10
//! joins the other tree instead of the goal.
//!
//! `L_near` is kept exact incrementally: recomputed by a k-nearest query
//! when the user moves, and updated with each new node otherwise. With
//! `adaptive`, σ, the uniform-shot period and α come from the measured
//! user (`adaptive`) at every user update.

use super::adaptive::{Adapted, UserMeter};
use super::config::{IrrtConfig, Resolved, SamplerKind};
use super::contact_sampler::ContactProjector;
use super::force::Forces;
use super::labels::{distance_label, NodeStats};
use super::metric::problem_metric_scale;
use super::sampler::{Sampler, Shot};
use super::user::{UserInput, UserSlot};
use super::UserModel;
use crate::error::Result;
use crate::motion::MotionValidator;
use crate::planner::extend::{Extender, ExtensionClass};
use crate::planner::{PlannerResult, Termination, Tree, NO_PARENT};
use crate::problem::Problem;
use crate::rng::Rng;
use crate::space::StateSpace;

mod connect;
pub mod parallel;
mod run;
mod slide;
mod step;
mod user_input;

pub use connect::{ConnectState, STILL_USER};
pub use run::SolveRun;

/// Where the planner reads the user from at each iteration.
pub enum UserSource {
    None,
    /// Written by another thread (a device, the viewer).
    Slot(std::sync::Arc<UserSlot>),
    /// Stepped inside the loop (deterministic with the iteration clock).
    Simulated(Box<dyn UserModel>),
}

/// What one iteration did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepOutcome {
    pub shot: Shot,
    pub class: ExtensionClass,
    pub near: u32,
    pub new_node: Option<u32>,
}

/// The fields `snapshot.rs` saves and restores are `pub(super)`.
pub struct IrrtPlanner {
    problem: Problem,
    config: IrrtConfig,
    res: Resolved,
    scale: Vec<f64>,
    pub(super) tree: Tree,
    pub(super) stats: Vec<NodeStats>,
    pub(super) classes: Vec<u8>,
    pub(super) dist_goal: Vec<f32>,
    pub(super) rng: Rng,
    pub(super) sampler: Sampler,
    extender: Extender,
    motion: MotionValidator,
    pub(super) forces: Forces,
    pub(super) user: Option<UserInput>,
    pub(super) user_moved: bool,
    pub(super) l_near: Vec<(u32, f64)>,
    pub(super) counts: [u64; 3],
    pub(super) iterations: u64,
    pub(super) goal_node: Option<u32>,
    /// Nodes whose labels changed since `take_dirty` was last called.
    dirty: Vec<u32>,
    pub(super) q_rand: Vec<f64>,
    q_new: Vec<f64>,
    zero_fu: Vec<f64>,
    pub(super) checks: u64,
    pub(super) user_latency: Option<u64>,
    /// Standard deviation per metric coordinate (σ, rotational σ).
    stds: Vec<f64>,
    /// The parameters in force this iteration (the adaptive mode moves them).
    pub(super) live: Adapted,
    pub(super) meter: UserMeter,
    start_goal: f64,
    k_near: Vec<(u32, f64)>,
    /// I-RRT-Connect's state (`config.connect`).
    pub(super) bi: Option<connect::Bidirectional>,
    /// The `contact` sampler's projection scratch (`config.sampler` is `contact`).
    contact: Option<ContactProjector>,
    /// Iterations of a computer thread (`parallel`), which a simulated user's
    /// iterations clock does not count: it walks in the session loop's own
    /// iterations (not saved: a resumed two-thread run is not exact anyway).
    pub(super) thread_iterations: u64,
}

impl IrrtPlanner {
    pub fn new(problem: Problem, config: IrrtConfig) -> Result<Self> {
        config.validate()?;
        problem.check_start_goal()?;
        let space = &problem.si.space;
        let n = space.state_len();
        let res = config.resolve(space, problem.si.robot_radius());
        let scale = problem_metric_scale(&problem.si);
        let live =
            Adapted { sigma: res.sigma, period_max: config.uniform_period_max, alpha: config.alpha, precision: 1.0 };
        let mut planner = IrrtPlanner {
            stds: Vec::new(),
            live,
            meter: UserMeter::default(),
            start_goal: space.distance(&problem.start, &problem.goal),
            k_near: Vec::with_capacity(config.k),
            contact: (config.sampler == SamplerKind::Contact).then(|| ContactProjector::new(space)),
            thread_iterations: 0,
            bi: config.connect.then(|| connect::Bidirectional::new(&problem.si, res.range, config.seed)),
            res,
            scale,
            tree: if config.connect {
                Tree::two_sided(space, crate::planner::INITIAL_CAPACITY)
            } else {
                Tree::new(space, crate::planner::INITIAL_CAPACITY)
            },
            stats: Vec::new(),
            classes: Vec::new(),
            dist_goal: Vec::new(),
            // I-RRT-Connect's computer draws RRT-Connect's stream (`Bidirectional`);
            // the user's iterations draw their own.
            rng: Rng::seed_from_u64(if config.connect { config.seed ^ connect::USER_STREAM } else { config.seed }),
            sampler: Sampler::new(config.sampler, space),
            extender: Extender::new(&problem.si),
            motion: MotionValidator::new(&problem.si),
            forces: Forces::new(space),
            user: None,
            user_moved: false,
            l_near: Vec::with_capacity(config.p + 1),
            counts: [0; 3],
            iterations: 0,
            goal_node: None,
            dirty: Vec::new(),
            q_rand: vec![0.0; n],
            q_new: vec![0.0; n],
            zero_fu: vec![0.0; space.dimension()],
            checks: 0,
            user_latency: None,
            config,
            problem,
        };
        planner.set_stds();
        let start = planner.problem.start.clone();
        planner.add_node(&start, NO_PARENT, ExtensionClass::Reached);
        if planner.config.connect {
            let goal = planner.problem.goal.clone();
            let id = planner.tree.add_root(&goal, 1, &planner.problem.si.space);
            planner.node_added(id, &goal, ExtensionClass::Reached);
        }
        Ok(planner)
    }

    /// Standard deviations for σ = `live.sigma`, the rotational σ in proportion.
    fn set_stds(&mut self) {
        let d = self.problem.si.space.dimension();
        let first_rot = super::metric::first_rotation(&self.problem.si.space);
        let k = self.live.sigma / self.res.sigma;
        self.stds = (0..d).map(|i| if i < first_rot { self.live.sigma } else { k * self.res.sigma_rotation }).collect();
    }

    fn add_node(&mut self, q: &[f64], parent: u32, class: ExtensionClass) -> u32 {
        let id = self.tree.add(q, parent, &self.problem.si.space);
        self.node_added(id, q, class);
        id
    }

    /// The labels and the user's nearest nodes of node `id` just added.
    fn node_added(&mut self, id: u32, q: &[f64], class: ExtensionClass) {
        let space = &self.problem.si.space;
        self.stats.push(NodeStats::new_node(class));
        self.classes.push(class as u8);
        let target = self.target_of(self.tree.side(id));
        self.dist_goal.push(space.distance(q, target) as f32);
        if let Some(u) = &self.user {
            let d = space.distance(&u.q, q);
            insert_nearest(&mut self.l_near, self.config.p, (id, d));
        }
    }

    /// Where a side's tree goes: the goal from the start, the start from the goal.
    pub(super) fn target_of(&self, side: usize) -> &[f64] {
        if side == 0 {
            &self.problem.goal
        } else {
            &self.problem.start
        }
    }

    /// Replaces the user state (`None`: no user).
    pub fn set_user(&mut self, input: Option<UserInput>) {
        self.user = input;
        self.user_moved = true;
        if let Some(u) = &self.user {
            self.sampler.record_user(&self.problem.si.space, &u.q, self.res.sigma);
        }
    }

    /// Adds a node directly (tests of the choice of `q_near`).
    #[cfg(test)]
    pub(super) fn add_node_for_tests(&mut self, q: &[f64], parent: u32) -> u32 {
        self.add_node(q, parent, ExtensionClass::Reached)
    }

    /// Runs iterations until solved or `ptc` says stop (OMPL's `solve`).
    pub fn solve(&mut self, ptc: &Termination, source: &mut UserSource) -> PlannerResult {
        let mut run = self.begin(ptc);
        let status = loop {
            if let Some(status) = run.iterate(self, source) {
                break status;
            }
        };
        run.finish(self, status)
    }

    pub fn solution_path(&self) -> Vec<f64> {
        match (self.goal_node, self.bi.as_ref().and_then(|b| b.bridge)) {
            (Some(a), Some(b)) => crate::planner::grow::joined_path(&self.tree, a, b),
            (Some(g), None) => self.tree.path_to(g),
            _ => Vec::new(),
        }
    }

    /// I-RRT-Connect, solved: (start tree's node, goal tree's node) where the trees met.
    pub fn bridge(&self) -> Option<(u32, u32)> {
        self.goal_node.zip(self.bi.as_ref().and_then(|b| b.bridge))
    }

    pub fn solved(&self) -> bool {
        self.goal_node.is_some()
    }
    pub fn tree(&self) -> &Tree {
        &self.tree
    }
    pub fn stats(&self) -> &[NodeStats] {
        &self.stats
    }
    pub fn classes(&self) -> &[u8] {
        &self.classes
    }
    pub fn distance_to_goal(&self) -> &[f32] {
        &self.dist_goal
    }
    /// Extension counts: Collision, Obstacle, Reached.
    pub fn counts(&self) -> [u64; 3] {
        self.counts
    }
    pub fn iterations(&self) -> u64 {
        self.iterations
    }
    pub fn checks(&self) -> u64 {
        self.checks
    }
    pub fn forces(&self) -> &Forces {
        &self.forces
    }
    /// For the last user input read from a slot: iterations completed
    /// between its write and its first use.
    pub fn user_latency(&self) -> Option<u64> {
        self.user_latency
    }
    pub fn user(&self) -> Option<&UserInput> {
        self.user.as_ref()
    }
    pub fn near_user(&self) -> &[(u32, f64)] {
        &self.l_near
    }
    pub fn resolved(&self) -> &Resolved {
        &self.res
    }
    pub fn problem(&self) -> &Problem {
        &self.problem
    }
    pub fn config(&self) -> &IrrtConfig {
        &self.config
    }
    pub fn sampler(&self) -> &Sampler {
        &self.sampler
    }
    /// Nodes whose labels changed since the last call.
    pub fn take_dirty(&mut self, out: &mut Vec<u32>) {
        out.append(&mut self.dirty);
    }
    pub fn collision_label(&self, id: u32) -> f64 {
        self.stats[id as usize].collision_label()
    }
    pub fn distance_label(&self, id: u32) -> f64 {
        distance_label(f64::from(self.dist_goal[id as usize]), self.start_goal)
    }
    /// σ, uniform-shot period bound and α in force (the adaptive mode's, or the configured ones).
    pub fn live(&self) -> &Adapted {
        &self.live
    }
    pub fn meter(&self) -> &UserMeter {
        &self.meter
    }
}

/// Keeps `list` the `p` nearest `(id, distance)` pairs, ascending, ties by id.
fn insert_nearest(list: &mut Vec<(u32, f64)>, p: usize, item: (u32, f64)) {
    let key = |x: &(u32, f64)| (x.1, x.0);
    if list.len() == p && list.last().is_some_and(|l| key(&item) >= key(l)) {
        return;
    }
    let pos = list.partition_point(|x| key(x) < key(&item));
    list.insert(pos, item);
    list.truncate(p);
}
