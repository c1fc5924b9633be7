//! A search tree in flat arrays: node i's state is `states[i*len..(i+1)*len]`,
//! its parent `parents[i]` (the root's parent is `NO_PARENT`). No allocation
//! per node once capacity is reserved; an SE(3) node costs 7 × 8 + 4 = 60
//! bytes (the nearest-neighbour index is counted separately).
//!
//! A two-sided tree (`Tree::two_sided`, for the bidirectional planners)
//! holds two trees in the same arrays, one from each root: node ids are
//! shared, each node has a side (0: the start's, 1: the goal's), and each
//! side has its own nearest-neighbour index, so a query sees one tree only.

use crate::nn::{IncrementalKd, NearestNeighbors};
use crate::space::{Space, StateSpace};

pub const NO_PARENT: u32 = u32::MAX;

#[derive(Clone)]
pub struct Tree {
    state_len: usize,
    states: Vec<f64>,
    parents: Vec<u32>,
    nn: IncrementalKd,
    /// The goal side's index, and every node's side (empty when one-sided).
    two: Option<(IncrementalKd, Vec<u8>)>,
    /// Whether nodes go into `nn` (`Tree::unindexed`: not).
    indexed: bool,
}

impl Tree {
    pub fn new(space: &Space, capacity: usize) -> Self {
        let state_len = space.state_len();
        Tree {
            state_len,
            states: Vec::with_capacity(capacity * state_len),
            parents: Vec::with_capacity(capacity),
            nn: IncrementalKd::new(space),
            two: None,
            indexed: true,
        }
    }

    /// A one-sided tree without a nearest-neighbour index, for a planner
    /// that picks the node to extend by other means (KPIECE's cells): no
    /// index memory or insertion cost. Its nearest-node queries find nothing.
    pub fn unindexed(space: &Space, capacity: usize) -> Self {
        Tree { indexed: false, ..Tree::new(space, capacity) }
    }

    /// An empty tree of two sides (see the module doc).
    pub fn two_sided(space: &Space, capacity: usize) -> Self {
        let mut t = Tree::new(space, capacity);
        t.two = Some((IncrementalKd::new(space), Vec::with_capacity(capacity)));
        t
    }

    /// A two-sided tree of the given nodes; the caller checks parents and sides.
    pub fn two_sided_from_parts(space: &Space, states: Vec<f64>, parents: Vec<u32>, sides: Vec<u8>) -> Self {
        let mut t = Tree::two_sided(space, parents.len());
        for (i, &parent) in parents.iter().enumerate() {
            let s = &states[i * t.state_len..(i + 1) * t.state_len];
            if parent == NO_PARENT {
                t.add_root(s, usize::from(sides[i]), space);
            } else {
                t.add(s, parent, space);
            }
        }
        t
    }

    pub fn is_two_sided(&self) -> bool {
        self.two.is_some()
    }

    /// Node `i`'s side: 0 in a one-sided tree.
    #[inline]
    pub fn side(&self, i: u32) -> usize {
        self.two.as_ref().map_or(0, |(_, sides)| usize::from(sides[i as usize]))
    }

    /// Every node's side (empty when one-sided).
    pub fn sides(&self) -> &[u8] {
        self.two.as_ref().map_or(&[], |(_, sides)| sides)
    }

    /// A tree of the given nodes (flat states, parents), indexed in one
    /// pass (`IncrementalKd::with_points`); the caller checks the parents.
    pub fn from_parts(space: &Space, states: Vec<f64>, parents: Vec<u32>) -> Self {
        let state_len = space.state_len();
        let nn = IncrementalKd::with_points(space, &states, parents.len());
        Tree { state_len, states, parents, nn, two: None, indexed: true }
    }

    #[inline]
    pub fn len(&self) -> usize {
        self.parents.len()
    }

    #[inline]
    pub fn is_empty(&self) -> bool {
        self.parents.is_empty()
    }

    #[inline]
    pub fn state(&self, i: u32) -> &[f64] {
        let i = i as usize * self.state_len;
        &self.states[i..i + self.state_len]
    }

    #[inline]
    pub fn parent(&self, i: u32) -> u32 {
        self.parents[i as usize]
    }

    pub fn states(&self) -> &[f64] {
        &self.states
    }

    pub fn parents(&self) -> &[u32] {
        &self.parents
    }

    /// Adds a node on its parent's side (a root: on side 0) and indexes
    /// it; returns its id.
    pub fn add(&mut self, state: &[f64], parent: u32, space: &Space) -> u32 {
        let side = if parent == NO_PARENT { 0 } else { self.side(parent) };
        self.push(state, parent, side, space)
    }

    /// Adds a root on `side` (1 only in a two-sided tree).
    pub fn add_root(&mut self, state: &[f64], side: usize, space: &Space) -> u32 {
        self.push(state, NO_PARENT, side, space)
    }

    fn push(&mut self, state: &[f64], parent: u32, side: usize, space: &Space) -> u32 {
        let id = self.parents.len() as u32;
        self.states.extend_from_slice(state);
        self.parents.push(parent);
        match (&mut self.two, side) {
            (Some((_, sides)), 0) => {
                sides.push(0);
                self.nn.add(id, &self.states, space);
            }
            (Some((goal_nn, sides)), _) => {
                sides.push(1);
                goal_nn.add(id, &self.states, space);
            }
            (None, _) if self.indexed => self.nn.add(id, &self.states, space),
            (None, _) => {}
        }
        id
    }

    fn index(&self, side: usize) -> &IncrementalKd {
        match (&self.two, side) {
            (Some((goal_nn, _)), 1) => goal_nn,
            _ => &self.nn,
        }
    }

    /// The number of nodes of each side (one-sided: all, and none).
    pub fn sizes(&self) -> [usize; 2] {
        match &self.two {
            Some((goal_nn, _)) => [self.nn.len(), goal_nn.len()],
            None => [self.len(), 0],
        }
    }

    /// The nearest node of side 0 (of the whole tree when one-sided).
    #[inline]
    pub fn nearest(&self, q: &[f64], space: &Space) -> Option<(u32, f64)> {
        debug_assert!(self.indexed, "a nearest query on an unindexed tree");
        self.nn.nearest(q, &self.states, space)
    }

    /// The nearest node of `side`.
    #[inline]
    pub fn nearest_on(&self, side: usize, q: &[f64], space: &Space) -> Option<(u32, f64)> {
        debug_assert!(self.indexed, "a nearest query on an unindexed tree");
        self.index(side).nearest(q, &self.states, space)
    }

    /// [`Tree::nearest_on`] with the node's state copied into `out` (what
    /// the planners' `GrowTrees::nearest` returns).
    #[inline]
    pub fn nearest_state_on(&self, side: usize, q: &[f64], space: &Space, out: &mut [f64]) -> Option<(u32, f64)> {
        let (id, d) = self.nearest_on(side, q, space)?;
        out.copy_from_slice(self.state(id));
        Some((id, d))
    }

    /// Node `id`'s state copied into `out`; its side (`GrowTrees::node`).
    #[inline]
    pub fn copy_node(&self, id: u32, out: &mut [f64]) -> usize {
        out.copy_from_slice(self.state(id));
        self.side(id)
    }

    pub fn k_nearest(&self, q: &[f64], k: usize, space: &Space, out: &mut Vec<(u32, f64)>) {
        debug_assert!(self.indexed, "a nearest query on an unindexed tree");
        self.nn.k_nearest(q, k, &self.states, space, out)
    }

    /// The `k` nearest nodes of `side`, ascending.
    pub fn k_nearest_on(&self, side: usize, q: &[f64], k: usize, space: &Space, out: &mut Vec<(u32, f64)>) {
        self.index(side).k_nearest(q, k, &self.states, space, out)
    }

    /// States from the root to node `i`, flat.
    pub fn path_to(&self, i: u32) -> Vec<f64> {
        let mut ids = Vec::new();
        let mut cur = i;
        while cur != NO_PARENT {
            ids.push(cur);
            cur = self.parent(cur);
        }
        let mut out = Vec::with_capacity(ids.len() * self.state_len);
        for id in ids.iter().rev() {
            out.extend_from_slice(self.state(*id));
        }
        out
    }

    /// Bytes held by the node arrays (not the nearest-neighbour index).
    pub fn node_bytes(&self) -> usize {
        let sides = self.two.as_ref().map_or(0, |(_, s)| s.capacity());
        self.states.capacity() * 8 + self.parents.capacity() * 4 + sides
    }

    /// Bytes held by the nearest-neighbour index (both sides').
    pub fn index_bytes(&self) -> usize {
        self.nn.heap_bytes() + self.two.as_ref().map_or(0, |(nn, _)| nn.heap_bytes())
    }
}
