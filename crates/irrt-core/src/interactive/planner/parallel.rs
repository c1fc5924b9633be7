//! Two cores for I-RRT-Connect (`threads = 2`): a computer thread runs
//! RRT-Connect's iterations on the planner's trees while the calling thread
//! runs the shared iterations (the user's, and the computer's by
//! `authority`), so a person's guidance does not take iterations from the
//! computer's share.
//!
//! The planner is behind a read-write lock, held for each short step: a
//! nearest query with a copy of the node under a read lock (both threads
//! at once: with one mutex their nearest-neighbour searches took turns), an
//! extension's record and its node, the user's sample under the write
//! lock. The motions, where the time goes, are walked outside it.
//! Nodes are only ever added, so a `q_near` found under the lock is still
//! the tree's after the walk. With two threads a run is not deterministic;
//! with one (`IrrtPlanner::solve`) it is.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, RwLock};
use std::time::Duration;

use super::IrrtPlanner;
use crate::planner::extend::Extender;
use crate::planner::grow::{
    join_within_range, rrt_connect_iteration, Balance, ExtendMode, GrowTrees, Grower, DEFAULT_MIN_VALID_FRACTION,
};
use crate::planner::Termination;
use crate::rng::Rng;
use crate::space::StateSpace;
use crate::sync::{read, write};
use crate::validity::SpaceInformation;

/// The planner's trees seen from a thread: reads shared, records exclusive.
struct SharedPlanner<'a>(&'a RwLock<IrrtPlanner>);

impl GrowTrees for SharedPlanner<'_> {
    fn nearest(&mut self, side: usize, q: &[f64], out: &mut [f64]) -> Option<(u32, f64)> {
        let p = read(self.0);
        p.tree.nearest_state_on(side, q, &p.problem.si.space, out)
    }

    fn node(&mut self, id: u32, out: &mut [f64]) -> usize {
        read(self.0).tree.copy_node(id, out)
    }

    fn extended(&mut self, near: u32, ext: &crate::planner::extend::Extension, q_new: Option<&[f64]>) -> Option<u32> {
        write(self.0).extended(near, ext, q_new)
    }
}

/// The most threads a planner uses (its two trees' worth of work): RRT-Connect's.
pub use crate::planner::rrt_connect::MAX_THREADS;

/// A paused computer thread looks for its next command this often.
const PAUSED_POLL: Duration = Duration::from_millis(5);

/// One thread's scratch and random stream.
pub struct Worker {
    si: Arc<SpaceInformation>,
    grower: Grower,
    extender: Extender,
    rng: Rng,
    side: usize,
    q_rand: Vec<f64>,
    from: Vec<f64>,
    q_new: Vec<f64>,
}

impl Worker {
    /// A worker for `planner`'s problem; `stream` tells the threads' random streams apart.
    pub fn new(planner: &IrrtPlanner, stream: u64) -> Self {
        let si = planner.problem.si.clone();
        let n = si.space.state_len();
        Worker {
            grower: Grower::new(&si, ExtendMode::ToObstacle, planner.res.range, DEFAULT_MIN_VALID_FRACTION),
            extender: Extender::new(&si),
            rng: Rng::seed_from_u64(planner.config.seed ^ stream.wrapping_mul(0x9E37_79B9_7F4A_7C15)),
            side: (stream % 2) as usize,
            q_rand: vec![0.0; n],
            from: vec![0.0; n],
            q_new: vec![0.0; n],
            si,
        }
    }

    /// A computer iteration (RRT-Connect's) on the shared planner, whose
    /// trees have `sizes` nodes; the iteration is counted by the caller.
    pub fn computer_iteration(&mut self, m: &RwLock<IrrtPlanner>, sizes: [usize; 2]) {
        let side = Balance::default().side(sizes, self.side);
        self.side = 1 - side;
        let joined = rrt_connect_iteration(
            &mut self.grower,
            &self.si,
            &mut SharedPlanner(m),
            &mut self.rng,
            side,
            &mut self.q_rand,
        );
        if let Some(j) = joined {
            write(m).set_joined(j);
        }
    }

    /// One iteration of the calling thread: the computer's or the user's, by `authority`.
    pub fn shared_iteration(&mut self, m: &RwLock<IrrtPlanner>) {
        let mut p = write(m);
        p.iterations += 1;
        if p.computer_turn() {
            let sizes = p.tree.sizes();
            drop(p);
            return self.computer_iteration(m, sizes);
        }
        let (shot, near, d_near) = p.prepare_user_step();
        if d_near == 0.0 {
            p.update_fa();
            return;
        }
        self.from.copy_from_slice(p.tree.state(near));
        self.q_rand.copy_from_slice(&p.q_rand);
        let range = p.res.range;
        drop(p);
        let ext = self.extender.extend(&self.si, &self.from, &self.q_rand, range, &mut self.q_new);
        let outcome = {
            let mut p = write(m);
            let mut outcome = p.finish_user_step(shot, near, ext, &self.q_new);
            // Rare (a blocked user iteration with the contact sampler): walked under the lock.
            p.slide_if_blocked(ext, near, &mut outcome);
            outcome
        };
        if let Some(id) = outcome.new_node {
            if let Some(j) = join_within_range(&mut self.grower, &self.si, &mut SharedPlanner(m), id) {
                write(m).set_joined(j);
            }
        }
        write(m).update_fa();
    }
}

/// The computer thread: iterations until `stop` is raised, the planner has
/// solved, or `ptc` (iterations counted from `iterations0`, both threads') says stop.
pub fn computer_thread(
    m: &RwLock<IrrtPlanner>,
    mut worker: Worker,
    ptc: &Termination,
    iterations0: u64,
    stop: &AtomicBool,
    paused: &AtomicBool,
) {
    loop {
        if stop.load(Ordering::Acquire) {
            return;
        }
        if paused.load(Ordering::Acquire) {
            std::thread::sleep(PAUSED_POLL);
            continue;
        }
        let sizes = {
            let mut p = write(m);
            if p.solved() || ptc.reason(p.iterations - iterations0, p.tree.len()).is_some() {
                return;
            }
            p.iterations += 1;
            p.thread_iterations += 1;
            p.tree.sizes()
        };
        worker.computer_iteration(m, sizes);
    }
}

/// The threads a planner with `config` uses when asked for `threads`
/// (`None`: the cores this process may use): I-RRT grows one tree from
/// one thread; I-RRT-Connect uses up to `MAX_THREADS`.
pub fn threads_for(connect: bool, threads: Option<usize>) -> crate::error::Result<usize> {
    match threads {
        Some(0) => Err(crate::error::IrrtError::input("threads", "must be at least 1")),
        Some(t) if t > 1 && !connect => {
            Err(crate::error::IrrtError::input("threads", "I-RRT grows one tree from one thread: use irrt-connect"))
        }
        Some(t) => Ok(t.min(MAX_THREADS)),
        None if !connect => Ok(1),
        None => Ok(std::thread::available_parallelism().map_or(1, |n| n.get()).min(MAX_THREADS)),
    }
}
