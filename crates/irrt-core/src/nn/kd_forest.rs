//! Bentley–Saxe's logarithmic method over static k-d trees (the default
//! before `IncrementalKd`, which answers faster from 10k points on; this one
//! holds less memory: full leaves).
//!
//! New points go to a small linear buffer; when it holds `BUFFER` points it
//! is merged into slot 0, and a slot that reaches `BUFFER · RADIX^(j+1)`
//! points is carried into slot `j + 1` (a base-`RADIX` counter rather than
//! the classic binary one: a query searches at most `log_RADIX(n / BUFFER)`
//! trees — 6 at 100k nodes instead of up to 12 — for `RADIX / 2` rebuilds
//! of each point per level). Insertion costs amortised O(RADIX log² n); a
//! query searches every tree (largest first, to tighten the bound early)
//! and the buffer against one shared best bound.
//!
//! OMPL's default for these planners is GNAT (`NearestNeighborsGNAT`), a
//! metric tree; here the spaces provide a Euclidean embedding whose
//! distances bound theirs from below (`StateSpace::embed`), which lets
//! plain k-d trees prune exactly, re-ranking survivors with
//! `Space::distance`. SE(3) queries are embedded with both quaternion signs.

use super::embedding::Embedding;
use super::kd_tree::KdTree;
use super::{k_nearest_by, nearest_by, state_of, Collector, NearestNeighbors, Search};
use crate::space::Space;

/// Points kept unindexed; also the size of the smallest tree.
const BUFFER: usize = 32;
/// Growth factor between slots: larger means fewer trees per query, more
/// rebuilds per insert. Measured (callgrind, 30k SE(3) nodes): 4 costs 17 %
/// fewer instructions a query than 2 and as much per insert+query as 2; 8
/// saves 24 % a query but rebuilds 2.5× as much.
const RADIX: usize = 4;

#[derive(Clone, Debug)]
pub struct KdForest {
    e: Embedding,
    buf_ids: Vec<u32>,
    buf_emb: Vec<f32>,
    /// Slot `j`: fewer than `BUFFER · RADIX^(j+1)` points (possibly none).
    trees: Vec<KdTree>,
    len: usize,
}

impl KdForest {
    /// An empty forest for states of `space` (the same space must be passed to every call).
    pub fn new(space: &Space) -> Self {
        let e = Embedding::new(space);
        let m = e.m;
        KdForest {
            e,
            buf_ids: Vec::with_capacity(BUFFER),
            buf_emb: Vec::with_capacity(BUFFER * m),
            trees: Vec::new(),
            len: 0,
        }
    }

    /// The forest of points `0..count` of `states`, laid out as adding them
    /// one by one would (the oldest points in the largest tree, the newest
    /// in the buffer), each tree built once: O(n log n) rather than the
    /// incremental O(n log² n) — for restoring a saved tree. Queries are
    /// exact with ties broken by id, so they answer the same either way.
    pub fn with_points(space: &Space, states: &[f64], count: usize) -> Self {
        let mut f = KdForest::new(space);
        let embed = |f: &mut KdForest, from: usize, to: usize| {
            let mut emb = Vec::with_capacity((to - from) * f.e.m);
            for i in from..to {
                f.e.push(space, state_of(states, i as u32, f.e.state_len), &mut emb);
            }
            ((from as u32..to as u32).collect::<Vec<u32>>(), emb)
        };
        // Slot j holds digit j of `count / BUFFER` in base RADIX times
        // `BUFFER · RADIX^j` points, the oldest in the highest slot.
        let full = count / BUFFER;
        let mut unit = vec![BUFFER];
        while unit.last().is_some_and(|&u| u * RADIX <= full * BUFFER) {
            unit.push(unit[unit.len() - 1] * RADIX);
        }
        f.trees = vec![KdTree::default(); unit.len()];
        let mut start = 0;
        for j in (0..unit.len()).rev() {
            let size = (full * BUFFER / unit[j]) % RADIX * unit[j];
            if size > 0 {
                let (ids, emb) = embed(&mut f, start, start + size);
                f.trees[j] = KdTree::build(&ids, &emb, f.e.m);
                start += size;
            }
        }
        (f.buf_ids, f.buf_emb) = embed(&mut f, start, count);
        f.buf_ids.reserve(BUFFER);
        f.buf_emb.reserve(BUFFER * f.e.m);
        f.len = count;
        f
    }

    /// Points per slot, smallest slot first (for tests of the layout).
    #[cfg(test)]
    pub(crate) fn slot_sizes(&self) -> Vec<usize> {
        self.trees.iter().map(KdTree::len).collect()
    }

    /// Bytes of heap memory held, for reporting (per point: `4 m + 4` plus
    /// a fraction of a byte for inner nodes, plus capacity slack).
    pub fn heap_bytes(&self) -> usize {
        self.buf_ids.capacity() * 4
            + self.buf_emb.capacity() * 4
            + self.e.heap_bytes()
            + self.trees.iter().map(KdTree::heap_bytes).sum::<usize>()
    }

    /// Merges the buffer into slot 0; a slot that reaches its capacity
    /// (`BUFFER · RADIX^(j+1)`) is carried, with everything below it, into
    /// the next slot, so every point is rebuilt about `RADIX / 2` times per
    /// level and a query searches at most `log_RADIX(n / BUFFER)` trees.
    fn flush(&mut self) {
        let mut total = self.buf_ids.len();
        let mut j = 0;
        let mut cap = BUFFER * RADIX;
        while j < self.trees.len() {
            total += self.trees[j].len();
            if total < cap {
                break;
            }
            j += 1;
            cap *= RADIX;
        }
        // Slots 0..=j (those that exist) and the buffer go into slot j.
        let mut ids = Vec::with_capacity(total);
        let mut emb = Vec::with_capacity(total * self.e.m);
        ids.append(&mut self.buf_ids);
        emb.append(&mut self.buf_emb);
        let last = j.min(self.trees.len().saturating_sub(1));
        for t in self.trees.iter_mut().take(last + 1) {
            std::mem::take(t).append_rows(self.e.m, &mut ids, &mut emb);
        }
        let tree = KdTree::build(&ids, &emb, self.e.m);
        if j >= self.trees.len() {
            self.trees.resize_with(j + 1, KdTree::default);
        }
        self.trees[j] = tree;
    }
}

impl Search for KdForest {
    /// Runs `col` over every tree and the buffer.
    fn search<C: Collector>(&self, q: &[f64], states: &[f64], space: &Space, col: &mut C) {
        self.e.query(q, states, space, |qy, off| {
            for t in self.trees.iter().rev() {
                t.search(qy, off, col);
            }
            qy.scan(&self.buf_ids, &self.buf_emb, col);
        });
    }
}

impl NearestNeighbors for KdForest {
    fn add(&mut self, id: u32, states: &[f64], space: &Space) {
        self.e.push(space, state_of(states, id, self.e.state_len), &mut self.buf_emb);
        self.buf_ids.push(id);
        self.len += 1;
        if self.buf_ids.len() >= BUFFER {
            self.flush();
            self.buf_ids.reserve(BUFFER);
            self.buf_emb.reserve(BUFFER * self.e.m);
        }
    }

    fn nearest(&self, q: &[f64], states: &[f64], space: &Space) -> Option<(u32, f64)> {
        nearest_by(self, q, states, space)
    }

    fn k_nearest(&self, q: &[f64], k: usize, states: &[f64], space: &Space, out: &mut Vec<(u32, f64)>) {
        k_nearest_by(self, q, k, states, space, out);
    }

    fn len(&self) -> usize {
        self.len
    }

    fn clear(&mut self) {
        self.buf_ids.clear();
        self.buf_emb.clear();
        self.trees.clear();
        self.e.clear();
        self.len = 0;
    }
}
