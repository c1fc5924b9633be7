//! RRT-Connect (Kuffner & LaValle 2000), as OMPL's `geometric::RRTConnect`:
//! one tree from the start and one from the goal; each iteration EXTENDs
//! one tree towards a uniform sample, then CONNECTs the other tree to the
//! new node (repeated extensions until it is trapped or reaches it), and
//! the trees swap roles. The steps and the two extension modes are in
//! `grow`; the two trees share one two-sided `Tree`.

use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::Mutex;

use super::grow::{check_options, joined_path, rrt_connect_iteration, Balance, ExtendMode, Grower, PlainTree};
use super::mirrored_trees::{Mailboxes, MirroredTrees};
use super::{range_or_default, PlannerResult, SolveClock, Status, Termination, Tree, INITIAL_CAPACITY};
use crate::error::Result;
use crate::problem::Problem;
use crate::rng::Rng;
use crate::space::StateSpace;
use crate::sync::lock;

#[derive(Clone, Debug)]
pub struct RrtConnectConfig {
    /// Longest motion added at once; `None`: 20 % of the maximum extent.
    pub range: Option<f64>,
    pub extend: ExtendMode,
    /// `to-obstacle`: the least share of a motion kept (`grow`).
    pub min_valid_fraction: f64,
    /// Which tree each iteration extends (`grow::Balance`).
    pub balance: Balance,
    /// Threads growing the two trees together (`solve`); a seed gives the same run only with 1.
    pub threads: usize,
    pub seed: u64,
}

impl Default for RrtConnectConfig {
    fn default() -> Self {
        RrtConnectConfig {
            range: None,
            extend: ExtendMode::default(),
            min_valid_fraction: super::grow::DEFAULT_MIN_VALID_FRACTION,
            balance: Balance::default(),
            threads: 1,
            seed: 0,
        }
    }
}

impl RrtConnectConfig {
    pub fn validate(&self) -> Result<()> {
        if !(1..=MAX_THREADS).contains(&self.threads) {
            return Err(crate::error::IrrtError::input("threads", format!("must be in [1, {MAX_THREADS}]")));
        }
        check_options(self.range, self.min_valid_fraction)
    }
}

pub struct RrtConnect {
    problem: Problem,
    config: RrtConnectConfig,
    tree: Tree,
    /// What the other threads' copies of the trees held when the last run
    /// on threads ended (they are dropped then; `held_bytes`).
    other_copies_bytes: usize,
}

impl RrtConnect {
    pub fn new(problem: Problem, config: RrtConnectConfig) -> Self {
        let tree = Tree::two_sided(&problem.si.space, INITIAL_CAPACITY);
        RrtConnect { problem, config, tree, other_copies_bytes: 0 }
    }

    /// Both trees: side 0 grows from the start, side 1 from the goal.
    pub fn tree(&self) -> &Tree {
        &self.tree
    }

    /// What the trees and their nearest-neighbour indexes held at the end of
    /// the last run: on threads, every thread's copy.
    pub fn held_bytes(&self) -> usize {
        self.tree.node_bytes() + self.tree.index_bytes() + self.other_copies_bytes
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
        let mut q_rand = vec![0.0; space.state_len()];
        if self.tree.is_empty() {
            self.tree.add_root(&self.problem.start, 0, space);
            self.tree.add_root(&self.problem.goal, 1, space);
        }
        if self.config.threads > 1 {
            let tree = std::mem::replace(&mut self.tree, Tree::two_sided(space, 0));
            let (status, iterations, tree, others) = solve_on_threads(si, tree, &self.config, range, ptc);
            self.tree = tree;
            self.other_copies_bytes = others;
            let path = match status {
                Ok((a, b)) => joined_path(&self.tree, a, b),
                Err(_) => Vec::new(),
            };
            let status = status.map_or_else(|s| s, |_| Status::ExactSolution);
            return Ok(clock.result(si, status, path, iterations, self.tree.len()));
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
            let extended = self.config.balance.side(trees.0.sizes(), side);
            let joined = rrt_connect_iteration(&mut grower, si, &mut trees, &mut rng, extended, &mut q_rand);
            side = 1 - extended;
            if let Some((a, b)) = joined {
                path = joined_path(trees.0, a, b);
                break Status::ExactSolution;
            }
        };
        Ok(clock.result(si, status, path, iterations, self.tree.len()))
    }
}

/// The most threads RRT-Connect uses.
pub const MAX_THREADS: usize = 2;

/// The joined pair, or why a run ended without one.
type Outcome = std::result::Result<(u32, u32), Status>;

/// RRT-Connect's iterations on `config.threads` threads at once, each on
/// its own copy of the two trees, sending the other the nodes it adds at
/// the end of each iteration (`mirrored_trees`). The joined pair (ids in
/// the returned copy) or why the run ended, the iterations (all threads'),
/// the copy of the thread that ended the run, with every node the other
/// sent, and the bytes the other copies held.
fn solve_on_threads(
    si: &crate::validity::SpaceInformation,
    tree: Tree,
    config: &RrtConnectConfig,
    range: f64,
    ptc: &Termination,
) -> (Outcome, u64, Tree, usize) {
    let mail = Mailboxes::new(config.threads);
    let iterations = AtomicU64::new(0);
    // The first thread to end the run writes why (and which it was), the others see it at their next
    // iteration; a join found by an iteration already under way still counts over a spent budget.
    let end: Mutex<Option<(usize, Outcome)>> = Mutex::new(None);
    let ended = AtomicBool::new(false);
    let finish = |k: usize, why: Outcome| {
        let mut e = lock(&end);
        if e.is_none() || (why.is_ok() && matches!(*e, Some((_, Err(_))))) {
            *e = Some((k, why));
        }
        ended.store(true, Ordering::Release);
    };
    let worker = |k: usize, tree: Tree| {
        let mut grower = Grower::new(si, config.extend, range, config.min_valid_fraction);
        let mut rng = Rng::seed_from_u64(config.seed ^ (k as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15));
        let mut q_rand = vec![0.0; si.space.state_len()];
        let mut side = k % 2;
        let mut trees = MirroredTrees::new(k, tree, &si.space, &mail);
        loop {
            if ended.load(Ordering::Acquire) {
                return trees;
            }
            // Counted before it runs, and given back if the budget is spent: exactly N iterations at most.
            let done = iterations.fetch_add(1, Ordering::Relaxed);
            if let Some(reason) = ptc.reason(done, trees.tree().len()) {
                iterations.fetch_sub(1, Ordering::Relaxed);
                finish(k, Err(reason));
                return trees;
            }
            let extended = config.balance.side(trees.tree().sizes(), side);
            let joined = rrt_connect_iteration(&mut grower, si, &mut trees, &mut rng, extended, &mut q_rand);
            trees.exchange();
            side = 1 - extended;
            if let Some(j) = joined {
                finish(k, Ok(j));
                return trees;
            }
        }
    };
    let mut copies: Vec<MirroredTrees> = std::thread::scope(|scope| {
        let helpers: Vec<_> = (1..config.threads)
            .map(|k| {
                let (w, t) = (&worker, tree.clone());
                scope.spawn(move || w(k, t))
            })
            .collect();
        let mut copies = vec![worker(0, tree)];
        // A helper that panicked has already reported it; the run goes on with the copies left.
        copies.extend(helpers.into_iter().filter_map(|h| h.join().ok()));
        copies
    });
    let end = end.into_inner().unwrap_or_else(|e| e.into_inner());
    let (k, why) = end.unwrap_or((0, Err(Status::Stopped)));
    // Every thread has sent all it added: the ender's copy takes the rest.
    let mut trees = copies.swap_remove(copies.iter().position(|c| c.me() == k).unwrap_or(0));
    trees.receive();
    let others = copies.iter().map(|c| c.tree().node_bytes() + c.tree().index_bytes()).sum();
    (why, iterations.into_inner(), trees.into_tree(), others)
}
