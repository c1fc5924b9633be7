//! The default nearest-neighbour structure: one k-d tree over embedded
//! points, grown one point at a time and kept balanced by partial rebuilding.
//!
//! Points go into leaves of at most `LEAF` rows (stored column by column,
//! as `KdTree`'s); a full leaf splits at its median on its dimension of
//! largest spread. An inner node where one child holds more than `3/4` of
//! the node's points has its subtree rebuilt balanced (the partial
//! rebuilding of Overmars (1983) and of scapegoat trees, Galperin & Rivest
//! 1993), so the depth stays `O(log n)` whatever the insertion order (an
//! RRT growing down a corridor inserts in nearly sorted order) for an
//! amortised `O(log² n)` per insertion.
//!
//! Why not the logarithmic method (`KdForest`): a query there searches up to
//! `log_4(n / 32)` trees, each down to its own leaves, where here it
//! searches one. In the soak's RRT (`benchmarks/soak.py`) a query at 1M
//! nodes scanned 31 leaves against the forest's 54. What that costs: the
//! leaves no longer sit in tree order once they split, and at a million
//! points each leaf a query scans is a cache miss, so the whole tree is laid
//! out anew each time it grows by half (`RELAYOUT_GROWTH`), and a leaf's
//! ids share its block. The leaves are 1/2 to 3/4 full where the forest's
//! are full: about 45–60 bytes a SE(3) point against 32.
//!
//! The answers are exact and tie-broken by id, like every structure here,
//! so the layout (which depends on the insertion order) never shows in them.

use super::embedding::Embedding;
use super::kd_tree::{widest_dimension, LEAF};
use super::{k_nearest_by, nearest_by, state_of, NearestNeighbors};
use crate::space::Space;

mod search;

/// A child reference: an inner node's index, or a leaf's index with this bit set.
const LEAF_BIT: u32 = 1 << 31;
/// Subtrees smaller than this are left as they grow (their depth is small anyway).
const REBUILD_MIN: u32 = 4 * LEAF as u32;
/// Rows a rebuilt leaf gets at most, leaving room for the points to come.
const FILL: usize = 3 * LEAF / 4;
/// The whole tree is laid out anew each time it grows by this factor (from
/// 1024 points on): leaves adjacent in the tree are then adjacent in
/// memory, which a query's leaf scans need at a million points, where the
/// index no longer fits in the cache and splits scatter new leaves.
const RELAYOUT_GROWTH: f64 = 1.5;
const RELAYOUT_MIN: usize = 1024;

#[derive(Clone, Copy, Debug)]
struct Inner {
    dim: u16,
    /// Left holds coordinates `<= cut`, right `>= cut`.
    cut: f32,
    child: [u32; 2],
    /// Points below this node.
    count: u32,
}

#[derive(Clone, Debug)]
pub struct IncrementalKd {
    e: Embedding,
    inner: Vec<Inner>,
    free_inner: Vec<u32>,
    /// Rows held by each leaf.
    counts: Vec<u32>,
    /// One block of `(m + 1) · LEAF` words a leaf (`block_len`): the
    /// translation columns, the ids, then the rotation columns, each `LEAF`
    /// long; coordinates are `f32` bits. A scan reads the whole block in
    /// order (the ids for the rows its bounds keep).
    blocks: Vec<u32>,
    free_leaves: Vec<u32>,
    root: u32,
    len: usize,
    /// `len` at which the tree is next laid out anew.
    relayout_at: usize,
    /// The inner nodes an insertion passed through (reused, to not allocate).
    path: Vec<u32>,
    /// The inserted point's stored row (reused).
    row: Vec<f32>,
}

impl IncrementalKd {
    /// An empty tree for states of `space` (the same space must be passed to every call).
    pub fn new(space: &Space) -> Self {
        let e = Embedding::new(space);
        let m = e.m;
        let mut t = IncrementalKd {
            e,
            inner: Vec::new(),
            free_inner: Vec::new(),
            counts: Vec::new(),
            blocks: Vec::new(),
            free_leaves: Vec::new(),
            root: 0,
            len: 0,
            relayout_at: RELAYOUT_MIN,
            path: Vec::new(),
            row: Vec::with_capacity(m),
        };
        t.root = t.alloc_leaf();
        t
    }

    /// The tree of points `0..count` of `states`, built balanced in one pass
    /// (for restoring a saved tree): O(n log n).
    pub fn with_points(space: &Space, states: &[f64], count: usize) -> Self {
        let mut t = IncrementalKd::new(space);
        let mut emb = Vec::with_capacity(count * t.e.m);
        for i in 0..count {
            t.e.push(space, state_of(states, i as u32, t.e.state_len), &mut emb);
        }
        let ids: Vec<u32> = (0..count as u32).collect();
        t.layout(&ids, &emb);
        t
    }

    /// Replaces everything by a balanced tree of `ids` (rows `rows`) in fresh
    /// memory, its leaves in tree order.
    fn layout(&mut self, ids: &[u32], rows: &[f32]) {
        self.inner = Vec::new();
        self.free_inner.clear();
        self.counts = Vec::new();
        self.blocks = Vec::new();
        self.free_leaves.clear();
        self.root = self.build(ids, rows, FILL);
        self.len = ids.len();
        self.relayout_at = ((self.len as f64 * RELAYOUT_GROWTH) as usize).max(RELAYOUT_MIN);
    }

    fn relayout(&mut self) {
        let (mut ids, mut rows) = (Vec::with_capacity(self.len), Vec::with_capacity(self.len * self.e.m));
        self.take_subtree(self.root, &mut ids, &mut rows);
        self.layout(&ids, &rows);
    }

    /// Bytes of heap memory held, for reporting (per point `4 m + 4` over
    /// the leaves' fill, between 1/2 and 1, plus capacity slack).
    pub fn heap_bytes(&self) -> usize {
        self.e.heap_bytes()
            + self.inner.capacity() * std::mem::size_of::<Inner>()
            + (self.free_inner.capacity()
                + self.counts.capacity()
                + self.blocks.capacity()
                + self.free_leaves.capacity())
                * 4
            + self.path.capacity() * 4
            + self.row.capacity() * 4
    }

    /// The depth of the deepest leaf (for tests of the balance).
    #[cfg(test)]
    pub(crate) fn depth(&self) -> usize {
        fn depth(t: &IncrementalKd, c: u32) -> usize {
            if c & LEAF_BIT != 0 {
                return 0;
            }
            let n = &t.inner[c as usize];
            1 + depth(t, n.child[0]).max(depth(t, n.child[1]))
        }
        depth(self, self.root)
    }

    #[inline]
    fn count(&self, c: u32) -> u32 {
        if c & LEAF_BIT != 0 {
            self.counts[(c & !LEAF_BIT) as usize]
        } else {
            self.inner[c as usize].count
        }
    }

    fn alloc_leaf(&mut self) -> u32 {
        let l = match self.free_leaves.pop() {
            Some(l) => l,
            None => {
                let l = self.counts.len();
                // Grow by an eighth rather than doubling: at a million points
                // the leaves are most of the index, and spare capacity is memory.
                let block = self.block_len();
                if self.blocks.len() == self.blocks.capacity() {
                    self.blocks.reserve_exact((self.counts.len() / 8).max(4) * block);
                }
                self.counts.push(0);
                self.blocks.resize(self.blocks.len() + block, 0);
                l as u32
            }
        };
        self.counts[l as usize] = 0;
        l | LEAF_BIT
    }

    fn alloc_inner(&mut self, node: Inner) -> u32 {
        match self.free_inner.pop() {
            Some(i) => {
                self.inner[i as usize] = node;
                i
            }
            None => {
                self.inner.push(node);
                (self.inner.len() - 1) as u32
            }
        }
    }

    #[inline]
    fn block_len(&self) -> usize {
        (self.e.m + 1) * LEAF
    }

    /// Where column `d` starts in a block (the ids are column `split`).
    #[inline]
    fn column(&self, d: usize) -> usize {
        (d + usize::from(d >= self.e.split)) * LEAF
    }

    /// Appends row `e` (length `m`) with its id to leaf `l`, which has room.
    fn push_row(&mut self, l: usize, id: u32, e: &[f32]) {
        let k = self.counts[l] as usize;
        let base = l * self.block_len();
        self.blocks[base + self.e.split * LEAF + k] = id;
        for (d, &v) in e.iter().enumerate() {
            let at = base + self.column(d) + k;
            self.blocks[at] = v.to_bits();
        }
        self.counts[l] += 1;
    }

    /// Appends the points below `c` to `ids` and `rows` (row by row) and frees its nodes.
    fn take_subtree(&mut self, c: u32, ids: &mut Vec<u32>, rows: &mut Vec<f32>) {
        if c & LEAF_BIT != 0 {
            let l = (c & !LEAF_BIT) as usize;
            let (k, base) = (self.counts[l] as usize, l * self.block_len());
            let at = base + self.e.split * LEAF;
            ids.extend_from_slice(&self.blocks[at..at + k]);
            for i in 0..k {
                rows.extend((0..self.e.m).map(|d| f32::from_bits(self.blocks[base + self.column(d) + i])));
            }
            self.free_leaves.push(l as u32);
        } else {
            let n = self.inner[c as usize];
            self.take_subtree(n.child[0], ids, rows);
            self.take_subtree(n.child[1], ids, rows);
            self.free_inner.push(c);
        }
    }

    /// A balanced subtree of the points `ids` (rows of `rows`): median
    /// splits on the dimension of largest spread down to leaves of at most
    /// `fill` rows, allocated in tree order.
    fn build(&mut self, ids: &[u32], rows: &[f32], fill: usize) -> u32 {
        let mut perm: Vec<u32> = (0..ids.len() as u32).collect();
        self.build_range(&mut perm, ids, rows, fill)
    }

    fn build_range(&mut self, perm: &mut [u32], ids: &[u32], rows: &[f32], fill: usize) -> u32 {
        let m = self.e.m;
        if perm.len() <= fill {
            let c = self.alloc_leaf();
            let l = (c & !LEAF_BIT) as usize;
            for &p in perm.iter() {
                let p = p as usize;
                self.push_row(l, ids[p], &rows[p * m..(p + 1) * m]);
            }
            return c;
        }
        let d = widest_dimension(perm, rows, m);
        // Split where whole leaves of nearly `fill` rows fall on each side
        // (the median when that leaf count is even), so every leaf gets
        // `n / ceil(n / fill)` rows rather than anything down to `fill / 2`.
        let n = perm.len();
        let leaves = n.div_ceil(fill);
        let mid = n * (leaves / 2) / leaves;
        perm.select_nth_unstable_by(mid, |&a, &b| rows[a as usize * m + d].total_cmp(&rows[b as usize * m + d]));
        let cut = rows[perm[mid] as usize * m + d];
        let (left, right) = perm.split_at_mut(mid);
        let l = self.build_range(left, ids, rows, fill);
        let r = self.build_range(right, ids, rows, fill);
        self.alloc_inner(Inner { dim: d as u16, cut, child: [l, r], count: (left.len() + right.len()) as u32 })
    }

    /// Replaces the child reference `old` of the node at `path[at - 1]` (the root when `at == 0`) by `new`.
    fn relink(&mut self, at: usize, old: u32, new: u32) {
        if at == 0 {
            self.root = new;
        } else {
            let p = &mut self.inner[self.path[at - 1] as usize];
            let side = usize::from(p.child[1] == old);
            p.child[side] = new;
        }
    }
}

impl NearestNeighbors for IncrementalKd {
    fn add(&mut self, id: u32, states: &[f64], space: &Space) {
        let mut row = std::mem::take(&mut self.row);
        row.clear();
        self.e.push(space, state_of(states, id, self.e.state_len), &mut row);
        self.path.clear();
        let mut c = self.root;
        while c & LEAF_BIT == 0 {
            self.path.push(c);
            let n = self.inner[c as usize];
            let v = row[n.dim as usize];
            // Either side is correct for a point on the cut: take the smaller,
            // so equal points spread instead of piling on one side.
            let side = if v < n.cut {
                0
            } else if v > n.cut {
                1
            } else {
                usize::from(self.count(n.child[0]) > self.count(n.child[1]))
            };
            self.inner[c as usize].count += 1;
            c = n.child[side];
        }
        let l = (c & !LEAF_BIT) as usize;
        if (self.counts[l] as usize) < LEAF {
            self.push_row(l, id, &row);
        } else {
            // A full leaf splits into a balanced pair of leaves.
            let (mut ids, mut rows) = (Vec::with_capacity(LEAF + 1), Vec::with_capacity((LEAF + 1) * self.e.m));
            self.take_subtree(c, &mut ids, &mut rows);
            ids.push(id);
            rows.extend_from_slice(&row);
            let new = self.build(&ids, &rows, LEAF);
            self.relink(self.path.len(), c, new);
        }
        self.len += 1;
        if self.len >= self.relayout_at {
            self.relayout();
            self.row = row;
            return;
        }
        // The highest node that lost its balance, if any, is rebuilt.
        for at in 0..self.path.len() {
            let i = self.path[at];
            let n = self.inner[i as usize];
            let heavy = self.count(n.child[0]).max(self.count(n.child[1]));
            if n.count >= REBUILD_MIN && u64::from(heavy) * 4 > u64::from(n.count) * 3 {
                let (mut ids, mut rows) = (Vec::with_capacity(n.count as usize), Vec::new());
                self.take_subtree(i, &mut ids, &mut rows);
                let new = self.build(&ids, &rows, FILL);
                self.relink(at, i, new);
                break;
            }
        }
        self.row = row;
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
        self.inner.clear();
        self.free_inner.clear();
        self.counts.clear();
        self.blocks.clear();
        self.free_leaves.clear();
        self.e.clear();
        self.len = 0;
        self.relayout_at = RELAYOUT_MIN;
        self.root = self.alloc_leaf();
    }
}
