//! Memory limits as node budgets: what one node costs in a planner's own
//! storage, so a limit in bytes becomes a `Termination` node budget and a
//! planner that reaches it returns `Status::MemoryLimit` instead of being
//! killed by the kernel.
//!
//! Every per-node array is counted at its peak, not its steady size: the
//! tree's vectors grow by doubling (up to twice their length allocated), and
//! the incremental k-d tree's leaves are between half full and full and are
//! copied out when the tree is laid out anew (its old leaves, at most
//! `2 × 1.125` of its points' bytes, and the copy, one more). Hence
//! `PEAK_FACTOR` over an index counted at half-full leaves. Each tree
//! also starts with room for `INITIAL_CAPACITY` nodes, a fixed cost taken
//! off the limit first (`fixed_bytes`). What the process holds besides (the
//! problem's meshes, Python, a viewer's copies) is not counted.
//! `benchmarks/soak.py` measures the resident memory per node against these
//! figures.

use super::INITIAL_CAPACITY;
use crate::interactive::labels::NodeStats;
use crate::space::{Space, StateSpace};

/// Peak over steady bytes of a doubling vector or a rebuilt index.
pub const PEAK_FACTOR: usize = 2;

/// Which planner's storage a node budget is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Storage {
    /// RRT: one tree.
    Rrt,
    /// RRT with dynamic domains: one tree and a radius (`f32`) per node.
    DynamicDomainRrt,
    /// RRT-Connect: two trees in one two-sided tree (a side byte per node).
    RrtConnect,
    /// RRT-Connect on this many threads (more than one): a copy of both
    /// trees per thread, each with the two ids that name a node across the
    /// copies (`mirrored_trees`).
    RrtConnectThreads(usize),
    /// I-RRT run in the calling thread (`plan_irrt`): the tree plus node labels.
    Irrt,
    /// I-RRT in a `Session`: as `Irrt`, plus the copy published for readers.
    IrrtSession,
}

/// Steady bytes one node holds in `storage` for states of `space`.
pub fn node_bytes(space: &Space, storage: Storage) -> usize {
    let (n, m) = (space.state_len(), space.embedding_len());
    let tree = 8 * n + 4; // state, parent
    let index = 2 * (4 * m + 4); // k-d tree: f32 embedding and id, leaves at worst half full
                                 // Stats, extension class, distance to the goal (f32), the tree's side (I-RRT-Connect; counted for I-RRT too).
    let labels = std::mem::size_of::<NodeStats>() + 1 + 4 + 1;
    let published = 8 * n + 4 + 1 + 4 + 4 + 1; // state, parent, class, two f32 labels, side
    match storage {
        Storage::Rrt => tree + index,
        Storage::DynamicDomainRrt => tree + index + 4,
        Storage::RrtConnect => tree + 1 + index,
        Storage::RrtConnectThreads(n) => n.max(1) * (tree + 1 + index + 4 + 4),
        Storage::Irrt => tree + index + labels,
        Storage::IrrtSession => tree + index + labels + published,
    }
}

/// Bytes allocated before the first node: the tree's room for
/// `INITIAL_CAPACITY` states and parents (and sides, when two-sided: RRT-Connect's,
/// I-RRT-Connect's, counted for I-RRT too).
pub fn fixed_bytes(space: &Space, storage: Storage) -> usize {
    let side = usize::from(!matches!(storage, Storage::Rrt | Storage::DynamicDomainRrt));
    let copies = if let Storage::RrtConnectThreads(n) = storage { n.max(1) } else { 1 };
    copies * INITIAL_CAPACITY * (8 * space.state_len() + 4 + side)
}

/// The node budget that keeps `storage` under `bytes` at its peak: what is
/// left after `fixed_bytes`, over the peak bytes of a node (at least 1, the
/// root: a limit below the fixed cost is reached at once).
pub fn nodes_within(bytes: u64, space: &Space, storage: Storage) -> usize {
    let per_node = (PEAK_FACTOR * node_bytes(space, storage)) as u64;
    let left = bytes.saturating_sub(fixed_bytes(space, storage) as u64);
    usize::try_from(left / per_node).unwrap_or(usize::MAX).max(1)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planner::{Rrt, RrtConfig, Status, Termination};
    use crate::problem::Problem;
    use crate::validity::{SpaceInformation, StateValidityChecker};
    use std::sync::Arc;

    struct Free;
    impl StateValidityChecker for Free {
        fn is_collision_free(&self, _: &[f64]) -> bool {
            true
        }
    }

    #[test]
    fn an_se3_node_is_counted_with_its_index() {
        let space = Space::se3([-1.0; 3], [1.0; 3]).unwrap();
        assert_eq!(node_bytes(&space, Storage::Rrt), 60 + 2 * 32); // the index: 7 f32 and an id, leaves half full
        assert!(node_bytes(&space, Storage::IrrtSession) > node_bytes(&space, Storage::Irrt));
        assert_eq!(node_bytes(&space, Storage::DynamicDomainRrt), node_bytes(&space, Storage::Rrt) + 4);
        assert_eq!(fixed_bytes(&space, Storage::DynamicDomainRrt), fixed_bytes(&space, Storage::Rrt));
        assert_eq!(fixed_bytes(&space, Storage::RrtConnect), fixed_bytes(&space, Storage::Rrt) + 4096);
        // Two threads: two copies, each node named by two ids across them.
        let two = Storage::RrtConnectThreads(2);
        assert_eq!(node_bytes(&space, two), 2 * (node_bytes(&space, Storage::RrtConnect) + 8));
        assert_eq!(fixed_bytes(&space, two), 2 * fixed_bytes(&space, Storage::RrtConnect));
        assert_eq!(nodes_within(1 << 20, &space, Storage::Rrt), ((1 << 20) - 4096 * 60) / 248);
        assert_eq!(nodes_within(0, &space, Storage::Rrt), 1);
    }

    #[test]
    fn a_memory_limit_stops_the_planner_with_its_own_status_and_keeps_the_bytes_under_it() {
        let space = Space::se3([-1.0; 3], [1.0; 3]).unwrap();
        let si = Arc::new(SpaceInformation::new(space.clone(), Arc::new(Free), 0.01));
        // The goal is out of reach of one range step and the bias is 0: the tree only grows.
        let p =
            Problem::new(si, vec![-1.0, -1.0, -1.0, 0.0, 0.0, 0.0, 1.0], vec![1.0, 1.0, 1.0, 0.0, 0.0, 0.0, 1.0], 1e-9)
                .unwrap();
        let limit = 1u64 << 20;
        let budget = nodes_within(limit, &space, Storage::Rrt);
        let mut rrt = Rrt::new(p, RrtConfig { goal_bias: 0.0, seed: 1, ..RrtConfig::default() });
        let r = rrt.solve(&Termination::new().with_memory_nodes(budget).with_max_iterations(10_000_000)).unwrap();
        assert_eq!((r.status, r.nodes), (Status::MemoryLimit, budget));
        assert!((rrt.tree().node_bytes() + rrt.tree().index_bytes()) as u64 <= limit);
    }
}
