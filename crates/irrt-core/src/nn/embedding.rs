//! What the k-d structures share: the space's embedding of stored points
//! (rounded to `f32`, scaled where `f32`'s range needs it) and the query
//! built against them.

use super::{embedding_scale, pruning_slack, push_embedded, rounding_slack, Query, QueryF32};
use crate::space::{Space, StateSpace};

/// Embedding lengths up to this use stack scratch for queries.
const STACK_M: usize = 16;

#[derive(Clone, Debug)]
pub(crate) struct Embedding {
    pub m: usize,
    pub split: usize,
    nsign: usize,
    pub state_len: usize,
    slack: f64,
    /// The stored embeddings' factor (`embedding_scale`).
    scale: f64,
    /// Largest magnitude of a stored (unscaled) embedding coordinate, for `rounding_slack`.
    max_abs: f64,
    /// Room for one embedding in `f64` (`push`).
    scratch: Vec<f64>,
}

impl Embedding {
    pub fn new(space: &Space) -> Self {
        let m = space.embedding_len();
        Embedding {
            m,
            split: space.embedding_split(),
            nsign: if space.embedding_has_sign() { 2 } else { 1 },
            state_len: space.state_len(),
            slack: pruning_slack(space),
            scale: embedding_scale(space),
            max_abs: 0.0,
            scratch: vec![0.0; m],
        }
    }

    /// Appends the stored (scaled, `f32`) embedding of `s` to `emb`.
    pub fn push(&mut self, space: &Space, s: &[f64], emb: &mut Vec<f32>) {
        let e = push_embedded(space, s, self.scale, &mut self.scratch, emb);
        self.max_abs = self.max_abs.max(e);
    }

    /// Forgets the stored points' magnitude (the structure was emptied).
    pub fn clear(&mut self) {
        self.max_abs = 0.0;
    }

    pub fn heap_bytes(&self) -> usize {
        self.scratch.capacity() * 8
    }

    /// Embeds `q` (both signs where needed) and calls `f` with the query
    /// and scratch for the per-dimension offsets (`2 m` values).
    pub fn query<R>(&self, q: &[f64], states: &[f64], space: &Space, f: impl FnOnce(&Query, &mut [f64]) -> R) -> R {
        let (m, ns) = (self.m, self.nsign);
        // Query embeddings (ns · m) then offsets (2 · m), on the stack when small.
        let mut stack = [0.0; 4 * STACK_M];
        let mut heap = Vec::new();
        let scratch: &mut [f64] = if m <= STACK_M {
            &mut stack[..4 * m]
        } else {
            heap.resize(4 * m, 0.0);
            &mut heap
        };
        let (qe, off) = scratch.split_at_mut(2 * m);
        for s in 0..ns {
            let sign = if s == 0 { 1.0 } else { -1.0 };
            let row = &mut qe[s * m..(s + 1) * m];
            space.embed(q, sign, row);
            if self.scale != 1.0 {
                row.iter_mut().for_each(|v| *v *= self.scale);
            }
        }
        let qy = Query {
            space,
            states,
            state_len: self.state_len,
            q,
            qe: &qe[..ns * m],
            m,
            split: self.split,
            nsign: ns,
            slack: self.slack + rounding_slack(m, self.max_abs, self.scale),
            scale: self.scale,
            unscale: 1.0 / self.scale,
            f32: QueryF32::new(&qe[..ns * m], m, self.split, ns, self.max_abs * self.scale),
        };
        f(&qy, off)
    }
}
