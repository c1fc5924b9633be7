//! Per-thread buffers of the query, allocated once and reused, so that a
//! query allocates nothing and `Bvh` stays free of interior mutability.

use std::cell::RefCell;

use nalgebra::Vector3;

/// A pair of node indices: (robot, environment).
pub(crate) type Pair = (u32, u32);

/// A robot box moved to the environment frame during query `generation`.
#[derive(Clone, Copy)]
pub(crate) struct MovedBox {
    pub generation: u32,
    pub axes: [Vector3<f64>; 3],
    pub center: Vector3<f64>,
}

impl MovedBox {
    const STALE: MovedBox =
        MovedBox { generation: 0, axes: [Vector3::new(0.0, 0.0, 0.0); 3], center: Vector3::new(0.0, 0.0, 0.0) };
}

/// The moved robot boxes — a robot node meets many environment nodes, and
/// moving its box once per query rather than once per test measured a few
/// per cent faster — the stack for trees too deep for the inline one, and
/// the last touching triangle pair found on this thread.
pub(crate) struct Scratch {
    /// Stamp of the current query; 0 is never current.
    pub generation: u32,
    pub moved: Vec<MovedBox>,
    pub stack: Vec<Pair>,
    /// (robot, environment) indices into the trees' `tris` of the last pair
    /// found touching, whatever the trees were: see `traversal::collide`.
    pub last_hit: Option<(u32, u32)>,
}

impl Scratch {
    /// Starts a query on a robot tree of `nodes` nodes, with a stack of at
    /// least `stack` pairs: every moved box becomes stale.
    pub fn begin(&mut self, nodes: usize, stack: usize) {
        self.generation = self.generation.wrapping_add(1);
        if self.generation == 0 {
            // Wrapped: stamps from 2^32 queries ago could look current.
            self.moved.iter_mut().for_each(|m| m.generation = 0);
            self.generation = 1;
        }
        if self.moved.len() < nodes {
            self.moved.resize(nodes, MovedBox::STALE);
        }
        if self.stack.len() < stack {
            self.stack.resize(stack, (0, 0));
        }
    }

    /// A fresh buffer, for the (unreachable) case of a query running inside
    /// another on the same thread.
    pub fn new_for(nodes: usize, stack: usize) -> Scratch {
        let mut s = Scratch { generation: 0, moved: Vec::new(), stack: Vec::new(), last_hit: None };
        s.begin(nodes, stack);
        s
    }

    /// Runs `f` with this thread's buffers.
    pub fn with<R>(nodes: usize, stack: usize, f: impl FnOnce(&mut Scratch) -> R) -> R {
        thread_local! {
            static SCRATCH: RefCell<Scratch> =
                const { RefCell::new(Scratch { generation: 0, moved: Vec::new(), stack: Vec::new(), last_hit: None }) };
        }
        SCRATCH.with(|cell| match cell.try_borrow_mut() {
            Ok(mut scratch) => {
                scratch.begin(nodes, stack);
                f(&mut scratch)
            }
            Err(_) => f(&mut Scratch::new_for(nodes, stack)),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn generations_stale_old_boxes_and_survive_wrapping() {
        let mut s = Scratch::new_for(4, 3);
        assert_eq!((s.moved.len(), s.stack.len()), (4, 3));
        let g = s.generation;
        s.moved[2].generation = g;
        s.begin(4, 3);
        assert_ne!(s.moved[2].generation, s.generation, "a new query sees no old box");
        s.generation = u32::MAX;
        s.moved[1].generation = 1;
        s.begin(6, 5);
        assert_eq!(s.generation, 1);
        assert!(s.moved.iter().all(|m| m.generation == 0), "wrapping clears every stamp");
        assert_eq!((s.moved.len(), s.stack.len()), (6, 5));
    }
}
