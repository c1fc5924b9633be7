//! The two trees of a multi-threaded RRT-Connect, shared behind a
//! read-write lock, with each thread's new nodes kept aside until its
//! iteration ends.
//!
//! Nearest-neighbour searches and node reads (most of a step's time under
//! the lock) run on both threads at once under the read lock. An insertion
//! needs the write lock, which waits for the other thread's search under
//! way: with one write per node, an iteration whose CONNECT adds a chain of
//! nodes waited about half a search per node (Twistycool and bugtrap,
//! where searches are half the time, gained 1.4–1.5× the iterations/s on two
//! threads against 1.8–2× elsewhere). So a thread's nodes stay in its own
//! list of pending nodes, which its searches scan besides the shared index,
//! and go into the trees in one write at the end of its iteration (or when
//! `MAX_PENDING` have gathered). The other thread sees them from then on:
//! a tree one iteration stale is still a valid tree to grow.

use super::extend::Extension;
use super::grow::GrowTrees;
use super::Tree;
use crate::space::{Space, StateSpace};
use crate::sync::{read, write};
use std::sync::RwLock;

/// Ids with this bit are a thread's pending nodes (index below it); the
/// trees' own ids stay below it (2^31 nodes would be over 100 GB).
const PENDING_BIT: u32 = 1 << 31;
/// Pending nodes beyond which they are written without waiting for the
/// iteration's end (bounds the linear scan each search adds).
pub const MAX_PENDING: usize = 32;

/// One thread's view of the shared trees (see the module doc).
pub struct SharedTrees<'a> {
    trees: &'a RwLock<Tree>,
    space: &'a Space,
    states: Vec<f64>,
    parents: Vec<u32>,
    sides: Vec<u8>,
    /// The trees' id of each pending node written so far (the first `ids.len()`).
    ids: Vec<u32>,
}

impl<'a> SharedTrees<'a> {
    pub fn new(trees: &'a RwLock<Tree>, space: &'a Space) -> Self {
        SharedTrees { trees, space, states: Vec::new(), parents: Vec::new(), sides: Vec::new(), ids: Vec::new() }
    }

    /// The trees' id of `id` (a pending one once written).
    fn resolve(&self, id: u32) -> u32 {
        if id & PENDING_BIT == 0 {
            return id;
        }
        self.ids.get((id & !PENDING_BIT) as usize).copied().unwrap_or(id)
    }

    fn pending_state(&self, i: usize) -> &[f64] {
        let n = self.space.state_len();
        &self.states[i * n..(i + 1) * n]
    }

    /// Writes the pending nodes not yet written into the trees, in one write.
    fn write_pending(&mut self) {
        if self.ids.len() == self.parents.len() {
            return;
        }
        let mut tree = write(self.trees);
        // In order, so a parent among them is written (and resolves) first.
        for i in self.ids.len()..self.parents.len() {
            let parent = self.resolve(self.parents[i]);
            let id = tree.add(self.pending_state(i), parent, self.space);
            self.ids.push(id);
        }
    }

    /// Ends an iteration: every node is in the trees, and `ids` (as the
    /// iteration returned them) are translated to the trees' ids.
    pub fn finish(&mut self, ids: Option<(u32, u32)>) -> Option<(u32, u32)> {
        self.write_pending();
        let out = ids.map(|(a, b)| (self.resolve(a), self.resolve(b)));
        self.states.clear();
        self.parents.clear();
        self.sides.clear();
        self.ids.clear();
        out
    }
}

impl GrowTrees for SharedTrees<'_> {
    fn nearest(&mut self, side: usize, q: &[f64], out: &mut [f64]) -> Option<(u32, f64)> {
        let mut best = {
            let tree = read(self.trees);
            let found = tree.nearest_on(side, q, self.space);
            if let Some((id, _)) = found {
                out.copy_from_slice(tree.state(id));
            }
            found
        };
        // The written ones are in the trees' index already.
        for i in self.ids.len()..self.parents.len() {
            if usize::from(self.sides[i]) != side {
                continue;
            }
            let d = self.space.distance(q, self.pending_state(i));
            if best.is_none_or(|(_, bd)| d < bd) {
                best = Some((PENDING_BIT | i as u32, d));
                out.copy_from_slice(self.pending_state(i));
            }
        }
        best
    }

    fn node(&mut self, id: u32, out: &mut [f64]) -> usize {
        if id & PENDING_BIT != 0 {
            let i = (id & !PENDING_BIT) as usize;
            out.copy_from_slice(self.pending_state(i));
            return usize::from(self.sides[i]);
        }
        let tree = read(self.trees);
        out.copy_from_slice(tree.state(id));
        tree.side(id)
    }

    fn extended(&mut self, near: u32, _ext: &Extension, q_new: Option<&[f64]>) -> Option<u32> {
        let q = q_new?;
        let side = if near & PENDING_BIT != 0 {
            self.sides[(near & !PENDING_BIT) as usize]
        } else {
            read(self.trees).side(near) as u8
        };
        let i = self.parents.len();
        self.states.extend_from_slice(q);
        self.parents.push(near);
        self.sides.push(side);
        if i + 1 - self.ids.len() >= MAX_PENDING {
            self.write_pending();
        }
        Some(PENDING_BIT | i as u32)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planner::extend::ExtensionClass;

    const EXT: Extension = Extension { class: ExtensionClass::Reached, covered: 1.0 };

    /// A chain of pending nodes, longer than `MAX_PENDING` so part of it is
    /// written mid-iteration: the thread's searches see every node at once,
    /// the trees only written ones, and at the end every node is in the
    /// trees on its parent's side, below its parent, with the ids handed
    /// out during the iteration resolving to the trees' ones.
    #[test]
    fn pending_nodes_are_searched_at_once_and_written_below_their_parents() {
        let space = Space::real_vector(vec![-100.0, -1.0], vec![100.0, 1.0]).unwrap();
        let mut tree = Tree::two_sided(&space, 16);
        tree.add_root(&[0.0, 0.0], 0, &space);
        tree.add_root(&[50.0, 0.0], 1, &space);
        let trees = RwLock::new(tree);
        let mut shared = SharedTrees::new(&trees, &space);
        let mut out = [0.0; 2];
        let n = MAX_PENDING + 5;
        let mut handed = Vec::new();
        let mut near = 0;
        for k in 1..=n {
            let q = [-(k as f64), 0.0];
            near = shared.extended(near, &EXT, Some(&q)).unwrap();
            handed.push(near);
            // The thread sees its newest node at once (by its trees' id once written).
            let (id, d) = shared.nearest(0, &[-(k as f64) - 0.25, 0.0], &mut out).unwrap();
            assert_eq!((shared.resolve(id), d), (shared.resolve(near), 0.25));
            assert_eq!(out, q);
            assert_eq!(shared.node(near, &mut out), 0);
        }
        // The first MAX_PENDING went in with one write; the rest wait for the end.
        assert_eq!(read(&trees).len(), 2 + MAX_PENDING);
        assert_eq!(read(&trees).nearest_on(0, &[-(n as f64), 0.0], &space).map(|x| x.0), Some(1 + MAX_PENDING as u32));
        // A goal-side node below the goal root is searched on its side only.
        let g = shared.extended(1, &EXT, Some(&[60.0, 0.0])).unwrap();
        assert_eq!(shared.nearest(1, &[61.0, 0.0], &mut out), Some((g, 1.0)));
        assert_eq!(shared.nearest(0, &[61.0, 0.0], &mut out).map(|x| x.1), Some(61.0));
        let joined = shared.finish(Some((handed[n - 1], g)));
        let tree = read(&trees);
        assert_eq!(tree.len(), 2 + n + 1);
        let (a, b) = joined.unwrap();
        assert_eq!((tree.state(a), tree.side(a)), (&[-(n as f64), 0.0][..], 0));
        assert_eq!((tree.state(b), tree.side(b), tree.parent(b)), (&[60.0, 0.0][..], 1, 1));
        // The chain runs back to the start root, one unit a node.
        let path = tree.path_to(a);
        let xs: Vec<f64> = path.chunks(2).map(|s| s[0]).collect();
        assert_eq!(xs, (0..=n).map(|k| -(k as f64)).collect::<Vec<_>>());
    }
}
