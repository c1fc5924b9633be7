//! The complete state of an I-RRT session between two iterations, in plain
//! values: what a saved session holds (the file layout is
//! `session_file.rs`, documented in docs/session-format.md).
//!
//! Restoring rebuilds everything derived — the nearest-neighbour index (in
//! one pass, with the layout adding the nodes in order gives; its queries
//! are exact, ties broken by id, so they answer as the saved index would),
//! the distances to the goal, the resolved parameters — so a restored planner
//! continues exactly as the saved one would have: same samples, same tree,
//! bit for bit. Scratch buffers and the publication bookkeeping are not
//! state and are not saved.

use super::config::IrrtConfig;
use super::labels::NodeStats;
use super::planner::{ConnectState, IrrtPlanner, UserSource};
use super::sampler::Sampler;
use super::simulated_user::{SimulatedUser, UserClock};
use super::trace_user::TraceUser;
use super::user::UserInput;
use super::UserModel;
use crate::error::{IrrtError, Result};
use crate::planner::{Tree, NO_PARENT};
use crate::problem::Problem;
use crate::rng::Rng;
use crate::space::{Space, StateSpace};

/// A generator's state (`Rng::state`).
pub type RngState = ([u64; 4], Option<f64>);

/// The planner's state.
#[derive(Clone, Debug, PartialEq)]
pub struct PlannerState {
    pub config: IrrtConfig,
    pub iterations: u64,
    pub checks: u64,
    /// Extension counts: Collision, Obstacle, Reached.
    pub counts: [u64; 3],
    pub goal_node: Option<u32>,
    pub user_latency: Option<u64>,
    pub user_moved: bool,
    pub rng: RngState,
    pub fa: Vec<f64>,
    pub fr: Vec<f64>,
    pub com: Vec<f64>,
    pub has_com: bool,
    /// The user as the planner last read it.
    pub user: Option<UserInput>,
    pub sampler_shots: u64,
    /// The user's path so far as the `path` samplers keep it (flat states).
    pub user_trace: Vec<f64>,
    /// `L_near`: the `p` nodes nearest to `q_user`, `(id, distance)`.
    pub l_near: Vec<(u32, f64)>,
    /// The tree: flat states, parents (root: `NO_PARENT`), extension classes, labels' counters.
    pub states: Vec<f64>,
    pub parents: Vec<u32>,
    pub classes: Vec<u8>,
    pub stats: Vec<NodeStats>,
    /// The adaptive mode's user meter (`UserMeter::save`; empty before version 2).
    pub meter: Vec<f64>,
    /// I-RRT-Connect's state and the nodes' sides (`config.connect`; from version 3).
    pub connect: Option<ConnectState>,
}

/// A user model the planner steps itself (`UserModel::save`).
#[derive(Clone, Debug, PartialEq)]
pub enum UserModelState {
    /// A `SimulatedUser`: its path and speed, its jitter stream, and (on a
    /// leash) its own clock and the planner clock it last saw.
    Path {
        path: Vec<f64>,
        speed: f64,
        clock: UserClock,
        jitter: f64,
        fu_horizon: f64,
        rng: RngState,
        leash: Option<f64>,
        own: f64,
        last_t: Option<f64>,
    },
    /// A replayed `TraceUser` and its playback cursor.
    Trace { clock: UserClock, times: Vec<f64>, states: Vec<f64>, fu: Vec<f64>, cursor: usize },
}

/// Planner and user model: everything a session continues from. Without a
/// user model the user is live (written by a device into the session).
#[derive(Clone, Debug, PartialEq)]
pub struct SessionSnapshot {
    pub planner: PlannerState,
    pub user: Option<UserModelState>,
}

impl SessionSnapshot {
    /// A copy of the state of `planner` and of the user model in `source`.
    pub fn of(planner: &IrrtPlanner, source: &UserSource) -> Self {
        let user = match source {
            UserSource::Simulated(model) => Some(model.save()),
            UserSource::None | UserSource::Slot(_) => None,
        };
        SessionSnapshot { planner: planner.snapshot(), user }
    }

    pub fn nodes(&self) -> usize {
        self.planner.parents.len()
    }
}

impl UserModelState {
    pub fn restore(self, space: &Space) -> Result<Box<dyn UserModel>> {
        Ok(match self {
            UserModelState::Path { path, speed, clock, jitter, fu_horizon, rng, leash, own, last_t } => {
                let user = SimulatedUser::new(space, path, speed, clock, jitter, Some(fu_horizon), 0)?;
                Box::new(user.with_rng_state(rng.0, rng.1).with_leash(leash)?.with_clocks(own, last_t))
            }
            UserModelState::Trace { clock, times, states, fu, cursor } => {
                Box::new(TraceUser::new(space, clock, times, states, fu)?.with_cursor(cursor)?)
            }
        })
    }
}

fn bad(message: String) -> IrrtError {
    IrrtError::input("session", message)
}

impl PlannerState {
    /// Sizes and references consistent with each other and with states of
    /// `n` values in `d` dimensions.
    pub fn check(&self, n: usize, d: usize) -> Result<()> {
        let count = self.parents.len();
        if count == 0 {
            return Err(bad("the tree has no root".into()));
        }
        if self.states.len() != count * n || self.classes.len() != count || self.stats.len() != count {
            return Err(bad(format!(
                "{count} nodes but {} state values (expected {}), {} classes, {} label counters",
                self.states.len(),
                count * n,
                self.classes.len(),
                self.stats.len()
            )));
        }
        if self.parents[0] != NO_PARENT {
            return Err(bad("node 0 is not the root".into()));
        }
        self.check_connect(count)?;
        // I-RRT-Connect's goal root (node 1) has no parent either.
        let goal_root = usize::from(self.connect.is_some());
        if let Some(i) = (goal_root + 1..count).find(|&i| self.parents[i] as usize >= i) {
            return Err(bad(format!("node {i} has parent {}, not an earlier node", self.parents[i])));
        }
        if let Some(i) = self.classes.iter().position(|&c| c > 2) {
            return Err(bad(format!("node {i} has extension class {}", self.classes[i])));
        }
        if self.states.iter().any(|v| !v.is_finite()) {
            return Err(bad("a node state is not finite".into()));
        }
        if self.goal_node.is_some_and(|g| g as usize >= count) {
            return Err(bad("the goal node is not in the tree".into()));
        }
        if self.l_near.len() > self.config.p || self.l_near.iter().any(|&(id, _)| id as usize >= count) {
            return Err(bad("the nodes near the user are not in the tree".into()));
        }
        let user_ok = self.user.as_ref().is_none_or(|u| u.q.len() == n && u.fu.len() == d);
        if self.fa.len() != d
            || self.fr.len() != d
            || self.com.len() != n
            || !user_ok
            || !self.user_trace.len().is_multiple_of(n)
        {
            return Err(bad(format!("forces, user or user path do not fit a space of {n} values and {d} dimensions")));
        }
        Ok(())
    }

    /// I-RRT-Connect's state present exactly when configured, and its sides
    /// those of a start tree rooted at node 0 and a goal tree at node 1.
    fn check_connect(&self, count: usize) -> Result<()> {
        let Some(c) = &self.connect else {
            return if self.config.connect {
                Err(bad("an I-RRT-Connect session without its goal tree".into()))
            } else {
                Ok(())
            };
        };
        if !self.config.connect {
            return Err(bad("an I-RRT session with a goal tree".into()));
        }
        if count < 2 || self.parents[1] != NO_PARENT || c.sides.len() != count || c.sides[..2] != [0, 1] {
            return Err(bad("node 1 is not the goal tree's root, or the sides do not match the nodes".into()));
        }
        let parent_side = |i: usize| c.sides.get(self.parents[i] as usize).copied();
        if let Some(i) = (2..count).find(|&i| parent_side(i) != Some(c.sides[i])) {
            return Err(bad(format!("node {i} is not on its parent's side")));
        }
        if c.bridge.is_some_and(|b| b as usize >= count) || c.next_side > 1 || c.user_side > 1 || !c.turn.is_finite() {
            return Err(bad("the goal tree's bridge, sides or share are out of range".into()));
        }
        Ok(())
    }
}

impl IrrtPlanner {
    /// A copy of the planner's state (a few memcpy's of the node arrays).
    pub fn snapshot(&self) -> PlannerState {
        PlannerState {
            config: self.config().clone(),
            iterations: self.iterations,
            checks: self.checks,
            counts: self.counts,
            goal_node: self.goal_node,
            user_latency: self.user_latency,
            user_moved: self.user_moved,
            rng: self.rng.state(),
            fa: self.forces.fa.clone(),
            fr: self.forces.fr.clone(),
            com: self.forces.com.clone(),
            has_com: self.forces.has_com,
            user: self.user.clone(),
            sampler_shots: self.sampler.shots(),
            user_trace: self.sampler.trace().to_vec(),
            l_near: self.l_near.clone(),
            states: self.tree.states().to_vec(),
            parents: self.tree.parents().to_vec(),
            classes: self.classes.clone(),
            stats: self.stats.clone(),
            meter: self.meter.save(),
            connect: self.bi.as_ref().map(|b| b.state(&self.tree)),
        }
    }

    /// The planner `state` was taken from, on `problem` (the caller checks
    /// that it is the same problem, e.g. by its fingerprint).
    pub fn restore(problem: Problem, state: PlannerState) -> Result<Self> {
        let space = problem.si.space.clone();
        state.check(space.state_len(), space.dimension())?;
        let mut p = IrrtPlanner::new(problem, state.config.clone())?;
        p.tree = match &state.connect {
            Some(c) => Tree::two_sided_from_parts(&space, state.states, state.parents, c.sides.clone()),
            None => Tree::from_parts(&space, state.states, state.parents),
        };
        let (tree, sides) = (&p.tree, state.connect.as_ref().map(|c| &c.sides[..]));
        p.dist_goal = (0..tree.len())
            .map(|i| {
                let side = sides.map_or(0, |s| usize::from(s[i]));
                space.distance(tree.state(i as u32), p.target_of(side)) as f32
            })
            .collect();
        if let (Some(bi), Some(c)) = (p.bi.as_mut(), &state.connect) {
            bi.restore(c);
        }
        p.stats = state.stats;
        p.classes = state.classes;
        p.rng = Rng::from_state(state.rng.0, state.rng.1);
        p.sampler = Sampler::restored(state.config.sampler, &space, state.sampler_shots, state.user_trace);
        p.forces.fa = state.fa;
        p.forces.fr = state.fr;
        p.forces.com = state.com;
        p.forces.has_com = state.has_com;
        p.user = state.user;
        p.user_moved = state.user_moved;
        p.l_near = state.l_near;
        p.counts = state.counts;
        p.iterations = state.iterations;
        p.goal_node = state.goal_node;
        p.checks = state.checks;
        p.user_latency = state.user_latency;
        if let Some(m) = super::adaptive::UserMeter::restore(&state.meter) {
            p.restore_meter(m);
        }
        Ok(p)
    }
}
