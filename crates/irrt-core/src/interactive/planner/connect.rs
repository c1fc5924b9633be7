//! I-RRT-Connect: the I-RRT loop on two trees, one from the start and one
//! from the goal, with the computer and the user sharing the iterations
//! (authority sharing, as in the LAAS follow-up I-RRT-C of Blin, Taïx,
//! Fillatreau and Fourquet, IROS 2016, built on RRT-Connect).
//!
//! ```text
//! each iteration:
//!     computer's turn → an RRT-Connect iteration (`planner::grow`): extend the
//!                       next side towards a uniform sample, keeping the free
//!                       part up to the obstacle, then connect the other side
//!     user's turn     → the I-RRT iteration (Algorithm 2) on the side nearest
//!                       q_user (the user leads from either end, or bridges)
//!     every new node tries to join the other side: the computer's by
//!     RRT-Connect's CONNECT, the user's when the other side is within a
//!     range of it; they meet: solved
//! ```
//!
//! Whose turn: no user, or a still one (|Fu'| < `STILL_USER`), leaves every
//! iteration to the computer, so that a user who does not move costs
//! nothing (the paper: "if the user does not move the 3D-mouse, the
//! computation time is the RRT time"). A moving user gets an iteration each
//! time it has moved σ since its last one while it is ahead of the trees
//! (σ or more from the nearest node of each), and beyond that a share
//! `1 − authority` of the iterations, spread evenly by an accumulator (no
//! random draw, so the computer's samples are those RRT-Connect draws).
//! A user walking where the trees already are earns nothing by moving: its
//! nodes there only thicken the trees, and a thicker tree near the start
//! draws the computer's extensions back to it (Twistycool, 40 seeds, the
//! path walked in 10 s: 0.72 s guided against RRT-Connect's 0.53 s before
//! this rule, 0.53 s with it; docs/irrt-connect.md).

use super::{IrrtPlanner, StepOutcome};
use crate::error::Result;
use crate::interactive::config::check_live_authority;
use crate::interactive::metric::{metric_log, norm};
use crate::interactive::sampler::Shot;
use crate::planner::extend::{Extension, ExtensionClass};
use crate::planner::grow::{
    join_within_range, rrt_connect_iteration, Balance, ExtendMode, GrowTrees, Grower, DEFAULT_MIN_VALID_FRACTION,
};
use crate::planner::Tree;
use crate::rng::Rng;
use crate::space::{Space, StateSpace};
use crate::validity::SpaceInformation;

/// A user whose normalised force |Fu'| (`force`) is below this is still:
/// a hand resting on a device drifts by less.
pub const STILL_USER: f64 = 0.05;

/// On the computer's turns, `Fa` (what the user feels) is refreshed this
/// often, in iterations: a k-nearest query per iteration would cost the
/// computer's share time that a hand cannot feel at 30,000 iterations/s.
const FA_REFRESH: u64 = 8;

/// Tells the user's random stream apart from the computer's, which is
/// RRT-Connect's for the same seed: a user's iterations do not shift the
/// computer's samples, so a guided run takes the automatic run's steps
/// until a user's node is the nearest to one of them.
pub const USER_STREAM: u64 = 0x05E2_0F1E_55ED_5EED;

/// I-RRT-Connect's part of the planner state.
pub(in crate::interactive) struct Bidirectional {
    /// The user's share owed, in iterations (`computer_turn`).
    pub turn: f64,
    /// The side whose turn it is next (RRT-Connect's alternation, before `Balance`).
    pub next_side: u8,
    /// The side nearest `q_user` (its nearest node's), led by the user's iterations.
    pub user_side: u8,
    /// The goal side's node joined to `goal_node` (the same state).
    pub bridge: Option<u32>,
    /// `q_user` at the user's last iteration (empty: none yet).
    pub last_user_sample: Vec<f64>,
    /// The computer's random stream (RRT-Connect's for the seed).
    pub rng: Rng,
    /// The first extension tried this iteration (near node, class), for `StepOutcome`.
    first_try: Option<(u32, ExtensionClass)>,
    grower: Option<Grower>,
    tangent: Vec<f64>,
    scratch: Vec<(u32, f64)>,
}

/// `Bidirectional` in plain values, with the tree's sides: what a saved session holds.
#[derive(Clone, Debug, PartialEq)]
pub struct ConnectState {
    pub sides: Vec<u8>,
    pub bridge: Option<u32>,
    pub turn: f64,
    pub next_side: u8,
    pub user_side: u8,
    pub last_user_sample: Vec<f64>,
    /// The computer's random stream (from format version 4; `None`: a version-3 session, whose
    /// computer starts from the seed's stream).
    pub rng: Option<crate::interactive::snapshot::RngState>,
}

impl Bidirectional {
    pub fn new(si: &SpaceInformation, range: f64, seed: u64) -> Self {
        Bidirectional {
            rng: Rng::seed_from_u64(seed),
            turn: 0.0,
            next_side: 0,
            user_side: 0,
            bridge: None,
            last_user_sample: Vec::new(),
            first_try: None,
            grower: Some(Grower::new(si, ExtendMode::ToObstacle, range, DEFAULT_MIN_VALID_FRACTION)),
            tangent: vec![0.0; si.space.dimension()],
            scratch: Vec::new(),
        }
    }

    /// `L_near` over both sides: the `p` nodes nearest to `q`, ascending
    /// (ties by id); the user's side is its first node's.
    pub fn near_user(&mut self, tree: &Tree, q: &[f64], p: usize, space: &Space, out: &mut Vec<(u32, f64)>) {
        tree.k_nearest_on(0, q, p, space, out);
        tree.k_nearest_on(1, q, p, space, &mut self.scratch);
        out.append(&mut self.scratch);
        out.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)));
        out.truncate(p);
        self.user_side = out.first().map_or(0, |&(id, _)| tree.side(id) as u8);
    }

    pub fn state(&self, tree: &Tree) -> ConnectState {
        ConnectState {
            sides: tree.sides().to_vec(),
            bridge: self.bridge,
            turn: self.turn,
            next_side: self.next_side,
            user_side: self.user_side,
            last_user_sample: self.last_user_sample.clone(),
            rng: Some(self.rng.state()),
        }
    }

    pub fn restore(&mut self, s: &ConnectState) {
        self.bridge = s.bridge;
        self.turn = s.turn;
        self.next_side = s.next_side;
        self.user_side = s.user_side;
        self.last_user_sample.clone_from(&s.last_user_sample);
        if let Some((state, spare)) = s.rng {
            self.rng = Rng::from_state(state, spare);
        }
    }
}

impl IrrtPlanner {
    /// Changes the computer's share from the next iteration on, keeping
    /// the trees and what the user is owed (`turn`): a person tunes how
    /// autonomous the computer is while it plans (RO-MAN 2016, "Tuning
    /// interaction in motion planning with contact"). I-RRT-Connect only.
    pub fn set_authority(&mut self, authority: f64) -> Result<()> {
        check_live_authority(self.config.connect, authority)?;
        self.config.authority = authority;
        Ok(())
    }

    /// Whether this iteration is the computer's (module doc).
    pub(super) fn computer_turn(&mut self) -> bool {
        let (Some(u), Some(bi)) = (&self.user, &mut self.bi) else { return true };
        if norm(&u.fu) < STILL_USER * self.res.fu_unit {
            return true;
        }
        let space = &self.problem.si.space;
        let moved = bi.last_user_sample.is_empty() || {
            metric_log(space, &self.scale, &bi.last_user_sample, &u.q, &mut bi.tangent);
            norm(&bi.tangent) >= self.live.sigma
        };
        // Two nearest queries per σ moved, not per iteration: a move behind the trees is spent.
        let behind = moved
            && !(0..2).all(|side| {
                self.tree.nearest_on(side, &u.q, space).is_none_or(|(id, _)| {
                    metric_log(space, &self.scale, self.tree.state(id), &u.q, &mut bi.tangent);
                    norm(&bi.tangent) >= self.live.sigma
                })
            });
        if behind {
            bi.last_user_sample.clone_from(&u.q);
        }
        if !moved || behind {
            bi.turn += 1.0 - self.config.authority;
            if bi.turn < 1.0 {
                return true;
            }
            bi.turn -= 1.0;
        }
        bi.last_user_sample.clone_from(&u.q);
        false
    }

    /// The computer's iteration: RRT-Connect's, on the planner's trees and labels.
    pub(super) fn computer_step(&mut self) -> StepOutcome {
        let si = self.problem.si.clone();
        let nodes0 = self.tree.len();
        let Some(bi) = self.bi.as_mut() else {
            return StepOutcome { shot: Shot::Computer, class: ExtensionClass::Reached, near: 0, new_node: None };
        };
        // RRT-Connect's default rule, on both trees with the user's nodes.
        let side = Balance::default().side(self.tree.sizes(), usize::from(bi.next_side));
        bi.next_side = (1 - side) as u8;
        bi.first_try = None;
        let mut grower = bi.grower.take();
        let mut rng = std::mem::replace(&mut bi.rng, Rng::seed_from_u64(0));
        let mut q_rand = std::mem::take(&mut self.q_rand);
        let joined = grower.as_mut().and_then(|g| rrt_connect_iteration(g, &si, self, &mut rng, side, &mut q_rand));
        if let Some(bi) = self.bi.as_mut() {
            bi.rng = rng;
        }
        self.q_rand = q_rand;
        self.joined(joined, grower);
        if self.iterations.is_multiple_of(FA_REFRESH) {
            self.update_fa();
        }
        let (near, class) = self.bi.as_ref().and_then(|b| b.first_try).unwrap_or((0, ExtensionClass::Collision));
        let new_node = (self.tree.len() > nodes0).then_some(nodes0 as u32);
        StepOutcome { shot: Shot::Computer, class, near, new_node }
    }

    /// Step 10 of I-RRT-Connect: the user's new node tries to join the
    /// other side (`join_within_range`: the user's nodes do not pull the
    /// other tree towards them, which would spend the computer's share
    /// where the user already is).
    pub(super) fn join_from(&mut self, id: u32) {
        let si = self.problem.si.clone();
        let mut grower = self.bi.as_mut().and_then(|b| b.grower.take());
        let joined = grower.as_mut().and_then(|g| join_within_range(g, &si, self, id));
        self.joined(joined, grower);
    }

    /// Puts the grower back; records the joined pair, if any.
    fn joined(&mut self, joined: Option<(u32, u32)>, grower: Option<Grower>) {
        if let Some(bi) = self.bi.as_mut() {
            bi.grower = grower;
        }
        if let Some(j) = joined {
            self.set_joined(j);
        }
    }

    /// The trees met at (start side's node, goal side's node): solved (the first meeting counts).
    pub(super) fn set_joined(&mut self, (a, b): (u32, u32)) {
        if let (None, Some(bi)) = (self.goal_node, self.bi.as_mut()) {
            self.goal_node = Some(a);
            bi.bridge = Some(b);
        }
    }
}

impl GrowTrees for IrrtPlanner {
    fn nearest(&mut self, side: usize, q: &[f64], out: &mut [f64]) -> Option<(u32, f64)> {
        self.tree.nearest_state_on(side, q, &self.problem.si.space, out)
    }

    fn node(&mut self, id: u32, out: &mut [f64]) -> usize {
        self.tree.copy_node(id, out)
    }

    /// The computer's extensions count in the labels as the user's do.
    fn extended(&mut self, near: u32, ext: &Extension, q_new: Option<&[f64]>) -> Option<u32> {
        self.counts[ext.class as usize] += 1;
        self.stats[near as usize].record(ext.class, ext.covered);
        self.dirty.push(near);
        if let Some(bi) = self.bi.as_mut() {
            bi.first_try.get_or_insert((near, ext.class));
        }
        q_new.map(|q| self.add_node(q, near, ext.class))
    }
}
