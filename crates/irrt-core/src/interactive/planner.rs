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
use super::config::{IrrtConfig, Resolved};
use super::force::Forces;
use super::labels::{com_weight, distance_label, extension_cost, relative, NodeStats};
use super::metric::problem_metric_scale;
use super::sampler::{SampleInput, Sampler, Shot};
use super::user::{UserInput, UserSlot};
use super::UserModel;
use crate::error::Result;
use crate::motion::MotionValidator;
use crate::planner::extend::{Extender, Extension, ExtensionClass};
use crate::planner::{PlannerResult, Termination, Tree, NO_PARENT};
use crate::problem::Problem;
use crate::rng::Rng;
use crate::space::StateSpace;

mod connect;
pub mod parallel;
mod run;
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
            bi: config.connect.then(|| connect::Bidirectional::new(&problem.si, res.range)),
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
            rng: Rng::seed_from_u64(config.seed),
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

    /// One I-RRT iteration (I-RRT-Connect: the computer's or the user's).
    pub fn step(&mut self) -> StepOutcome {
        let checks0 = self.problem.si.checks();
        self.iterations += 1;
        if self.bi.is_some() && self.computer_turn() {
            let outcome = self.computer_step();
            self.checks += self.problem.si.checks() - checks0;
            return outcome;
        }
        let si = self.problem.si.clone();
        let (shot, near, d_near) = self.prepare_user_step();
        if d_near == 0.0 {
            // A sample on a node (the goal drawn again, say) teaches nothing:
            // no extension, no label, not a collision.
            self.update_fa();
            self.checks += si.checks() - checks0;
            return StepOutcome { shot, class: ExtensionClass::Reached, near, new_node: None };
        }
        let ext = self.extender.extend(&si, self.tree.state(near), &self.q_rand, self.res.range, &mut self.q_new);
        let q_new = std::mem::take(&mut self.q_new);
        let outcome = self.finish_user_step(shot, near, ext, &q_new);
        self.q_new = q_new;
        if let (Some(id), true) = (outcome.new_node, self.bi.is_some()) {
            self.join_from(id);
        }
        self.update_fa();
        self.checks += si.checks() - checks0;
        outcome
    }

    /// Steps 1–4 of the user's iteration (I-RRT's every one): `Fr`, `q_rand`
    /// (in `self.q_rand`) and `q_near` on the side the user leads: the shot,
    /// `q_near` and its distance (0: the sample is on a node).
    pub(super) fn prepare_user_step(&mut self) -> (Shot, u32, f64) {
        if self.bi.is_some() && self.user_moved {
            self.update_fa(); // the side nearest the user, before choosing on it
        }
        let side = self.bi.as_ref().map_or(0, |b| usize::from(b.user_side));
        let space = &self.problem.si.space;
        let fu: &[f64] = self.user.as_ref().map_or(&self.zero_fu, |u| &u.fu);
        self.forces.update_fr(self.live.alpha, fu, self.res.fu_unit, self.res.fa_saturation);
        let input = SampleInput {
            user: self.user.as_ref().map(|u| (&u.q[..], &self.forces.fu_n[..])),
            fr: &self.forces.fr,
            goal: if side == 0 { &self.problem.goal } else { &self.problem.start },
            sigma: self.live.sigma,
            stds: &self.stds,
            period: (self.config.uniform_period_min, self.live.period_max),
        };
        let shot = self.sampler.sample(&mut self.rng, space, &self.scale, &self.config, &input, &mut self.q_rand);
        let (near, d_near) = self.choose_near(side);
        (shot, near, d_near)
    }

    /// Steps 6 (its outcome) and 7, and I-RRT's step 10: the labels of
    /// `q_near`, the new node `q_new` unless the extension collided, the goal.
    pub(super) fn finish_user_step(&mut self, shot: Shot, near: u32, ext: Extension, q_new: &[f64]) -> StepOutcome {
        self.counts[ext.class as usize] += 1;
        self.stats[near as usize].record(ext.class, ext.covered);
        self.dirty.push(near);
        let mut new_node = None;
        if ext.class != ExtensionClass::Collision {
            let id = self.add_node(q_new, near, ext.class);
            new_node = Some(id);
            if self.bi.is_none() {
                self.try_goal(id, q_new);
            }
        }
        StepOutcome { shot, class: ext.class, near, new_node }
    }

    /// Adds a node directly (tests of the choice of `q_near`).
    #[cfg(test)]
    pub(super) fn add_node_for_tests(&mut self, q: &[f64], parent: u32) -> u32 {
        self.add_node(q, parent, ExtensionClass::Reached)
    }

    /// Step 4: the node of `side` of least `extension_cost` among the k nearest to `q_rand`.
    pub(super) fn choose_near(&mut self, side: usize) -> (u32, f64) {
        let space = &self.problem.si.space;
        if self.config.k <= 1 {
            return self.tree.nearest_on(side, &self.q_rand, space).unwrap_or((0, 0.0));
        }
        self.tree.k_nearest_on(side, &self.q_rand, self.config.k, space, &mut self.k_near);
        let cost = |&(id, d): &(u32, f64)| {
            extension_cost(d, self.stats[id as usize].collision_label(), self.config.collision_cost)
        };
        self.k_near.iter().copied().min_by(|a, b| cost(a).total_cmp(&cost(b))).unwrap_or((0, 0.0))
    }

    /// Step 10: the new node connects to the goal with a free motion.
    fn try_goal(&mut self, id: u32, q_new: &[f64]) {
        let si = &self.problem.si;
        let d = si.space.distance(q_new, &self.problem.goal);
        if d <= self.problem.goal_threshold {
            self.goal_node = Some(id);
        } else if d <= self.res.range && self.motion.check_motion(si, q_new, &self.problem.goal) {
            let goal = self.problem.goal.clone(); // once, on success
            let g = self.add_node(&goal, id, ExtensionClass::Reached);
            self.goal_node = Some(g);
        }
    }

    /// Steps 5, 8, 9.
    fn update_fa(&mut self) {
        let Some(u) = &self.user else {
            self.forces.clear();
            return;
        };
        let space = &self.problem.si.space;
        if self.user_moved {
            if let Some(bi) = &mut self.bi {
                bi.near_user(&self.tree, &u.q, self.config.p, space, &mut self.l_near);
            } else {
                self.tree.k_nearest(&u.q, self.config.p, space, &mut self.l_near);
            }
            self.user_moved = false;
        }
        self.fa_from_near_user();
    }

    /// Steps 8, 9 from `L_near` as it is.
    fn fa_from_near_user(&mut self) {
        let Some(u) = &self.user else { return };
        let space = &self.problem.si.space;
        let (tree, stats, dist) = (&self.tree, &self.stats, &self.dist_goal);
        let goal_d = |id: u32| f64::from(dist[id as usize]);
        let lo = self.l_near.iter().map(|&(id, _)| goal_d(id)).fold(f64::INFINITY, f64::min);
        let hi = self.l_near.iter().map(|&(id, _)| goal_d(id)).fold(f64::NEG_INFINITY, f64::max);
        let neighbours = self.l_near.iter().map(|&(id, _)| {
            let w = com_weight(stats[id as usize].collision_label(), relative(goal_d(id), lo, hi));
            (tree.state(id), w)
        });
        self.forces.update_fa(space, &self.scale, &u.q, neighbours, self.config.fa_gain, self.res.fa_saturation);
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
