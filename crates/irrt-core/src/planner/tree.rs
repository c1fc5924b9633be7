//! A search tree in flat arrays: node i's state is `states[i*len..(i+1)*len]`,
//! its parent `parents[i]` (the root's parent is `NO_PARENT`). No allocation
//! per node once capacity is reserved; an SE(3) node costs 7 × 8 + 4 = 60
//! bytes (the nearest-neighbour index is counted separately).

use crate::nn::{KdForest, NearestNeighbors};
use crate::space::{Space, StateSpace};

pub const NO_PARENT: u32 = u32::MAX;

pub struct Tree {
    state_len: usize,
    states: Vec<f64>,
    parents: Vec<u32>,
    nn: KdForest,
}

impl Tree {
    pub fn new(space: &Space, capacity: usize) -> Self {
        let state_len = space.state_len();
        Tree {
            state_len,
            states: Vec::with_capacity(capacity * state_len),
            parents: Vec::with_capacity(capacity),
            nn: KdForest::new(space),
        }
    }

    /// A tree of the given nodes (flat states, parents), indexed in one
    /// pass (`KdForest::with_points`); the caller checks the parents.
    pub fn from_parts(space: &Space, states: Vec<f64>, parents: Vec<u32>) -> Self {
        let state_len = space.state_len();
        let nn = KdForest::with_points(space, &states, parents.len());
        Tree { state_len, states, parents, nn }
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

    /// Adds a node and indexes it; returns its id.
    pub fn add(&mut self, state: &[f64], parent: u32, space: &Space) -> u32 {
        let id = self.parents.len() as u32;
        self.states.extend_from_slice(state);
        self.parents.push(parent);
        self.nn.add(id, &self.states, space);
        id
    }

    #[inline]
    pub fn nearest(&self, q: &[f64], space: &Space) -> Option<(u32, f64)> {
        self.nn.nearest(q, &self.states, space)
    }

    pub fn k_nearest(&self, q: &[f64], k: usize, space: &Space, out: &mut Vec<(u32, f64)>) {
        self.nn.k_nearest(q, k, &self.states, space, out)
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
        self.states.capacity() * 8 + self.parents.capacity() * 4
    }

    /// Bytes held by the nearest-neighbour index.
    pub fn index_bytes(&self) -> usize {
        self.nn.heap_bytes()
    }
}
