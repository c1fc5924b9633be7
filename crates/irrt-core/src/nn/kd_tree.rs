//! A static, balanced k-d tree over embedded points, in flat arrays.
//!
//! Points are stored in tree order: the node covering rows `[lo, hi)`
//! splits at `mid = lo + (hi - lo) / 2` on dimension `dims[node]` (implicit
//! heap numbering, children `2n + 1` and `2n + 2`), with rows `[lo, mid)`
//! at or below the node's cut and rows `[mid, hi)` at or above it (the cut
//! is the median's coordinate, kept per node because deeper partitions move
//! the median row). Ranges of at most `LEAF` rows are scanned linearly. No
//! pointers, no per-node allocation: ids, embedded rows (in `f32`, see
//! `mod.rs`), and a dimension and a cut per inner node.
//!
//! Search is the usual branch and bound with per-dimension offsets to the
//! node's region (Arya & Mount's incremental distance), except the bound
//! follows the embed contract: `|off_T| + min_sign |off_R(sign)|`, the query
//! embedded once per sign (SE(3)'s q and -q) so each point is visited once.

use super::{Collector, Query};

/// Rows per leaf: small enough to prune well, large enough to amortise the
/// descent. Measured on RRT trees of 10k to 1M SE(3) nodes: 32 rows beat 16
/// by a fifth at 1M (a row's bound, in `f32`, is cheaper than a node's
/// visit); bounding boxes per leaf, to skip leaves, cost more than they saved.
/// A leaf's rows are stored column by column, so its scan bounds all its
/// rows at once, column after column, in `f32` (`Query::scan_columns`).
pub(crate) const LEAF: usize = 32;

#[derive(Clone, Debug, Default)]
pub(crate) struct KdTree {
    ids: Vec<u32>,
    /// The embedded rows (length `m`) of `ids`, in the same order, each
    /// leaf's block of rows stored column by column.
    emb: Vec<f32>,
    dims: Vec<u16>,
    cuts: Vec<f32>,
}

impl KdTree {
    pub fn len(&self) -> usize {
        self.ids.len()
    }

    /// Builds from rows `emb` (`ids.len() * m` values) belonging to `ids`.
    pub fn build(ids: &[u32], emb: &[f32], m: usize) -> KdTree {
        let n = ids.len();
        let mut inner = 1usize;
        let mut size = n;
        while size > LEAF {
            // The left child is the smaller; depth is set by the right (ceil).
            size = size - size / 2;
            inner = 2 * inner + 1;
        }
        let mut dims = vec![0u16; inner / 2];
        let mut cuts = vec![0.0; inner / 2];
        let mut perm: Vec<u32> = (0..n as u32).collect();
        split(&mut perm, 0, 0, n, emb, m, &mut dims, &mut cuts);
        let mut tree = KdTree { ids: Vec::with_capacity(n), emb: vec![0.0; n * m], dims, cuts };
        tree.ids.extend(perm.iter().map(|&p| ids[p as usize]));
        // Each leaf's rows are stored column by column (see `LEAF`).
        for_each_leaf(0, n, &mut |lo, hi| {
            let k = hi - lo;
            for (i, &p) in perm[lo..hi].iter().enumerate() {
                let row = &emb[p as usize * m..(p as usize + 1) * m];
                for (d, &v) in row.iter().enumerate() {
                    tree.emb[lo * m + d * k + i] = v;
                }
            }
        });
        tree
    }

    /// Appends the points (ids, and embedded rows in row order) to `ids` and `emb`, for merging trees.
    pub fn append_rows(&self, m: usize, ids: &mut Vec<u32>, emb: &mut Vec<f32>) {
        ids.extend_from_slice(&self.ids);
        for_each_leaf(0, self.ids.len(), &mut |lo, hi| {
            let k = hi - lo;
            let cols = &self.emb[lo * m..hi * m];
            for i in 0..k {
                emb.extend((0..m).map(|d| cols[d * k + i]));
            }
        });
    }

    /// Bytes held (excluding the struct itself).
    pub fn heap_bytes(&self) -> usize {
        self.ids.capacity() * 4 + self.emb.capacity() * 4 + self.dims.capacity() * 2 + self.cuts.capacity() * 4
    }

    /// Offers every point that may beat the collector's bound.
    pub fn search<C: Collector>(&self, qy: &Query, off: &mut [f64], col: &mut C) {
        if self.ids.is_empty() {
            return;
        }
        off.fill(0.0);
        self.visit(0, 0, self.ids.len(), 0.0, [0.0; 2], qy, off, col);
    }

    /// Searches below `node`, whose region `col`'s bound does not prune (`descend`).
    #[allow(clippy::too_many_arguments)]
    fn visit<C: Collector>(
        &self,
        node: usize,
        lo: usize,
        hi: usize,
        st: f64,
        sr: [f64; 2],
        qy: &Query,
        off: &mut [f64],
        col: &mut C,
    ) {
        let m = qy.m;
        if hi - lo <= LEAF {
            let (trans, rot) = self.emb[lo * m..hi * m].split_at(qy.split * (hi - lo));
            qy.scan_columns(&self.ids[lo..hi], trans, rot, hi - lo, col);
            return;
        }
        let mid = lo + (hi - lo) / 2;
        let children = [(2 * node + 1, lo, mid), (2 * node + 2, mid, hi)];
        let cut = f64::from(self.cuts[node]);
        descend(qy, off, self.dims[node] as usize, cut, st, sr, col, |c, cst, csr, off, col| {
            let (child, clo, chi) = children[c];
            self.visit(child, clo, chi, cst, csr, qy, off, col);
        });
    }
}

/// One inner node's step of the branch and bound, for a node that splits
/// dimension `d` at `cut` with group sums `st`, `sr`: visits the children
/// that `col`'s bound does not prune (`visit(0 | 1, ...)`, left then right
/// or the reverse, the lower bound first), each with `off` updated to its
/// region and the group sums that go with it, and restores `off`.
///
/// The node itself must not be pruned. Its child on the query's side of the
/// cut (for every sign) has the node's offsets, so the node's bound: it is
/// visited first and without a test (nothing was offered since the node's
/// test), and only the other child's bound is computed, once the first
/// child's search has tightened `col`'s bound.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub(crate) fn descend<C: Collector>(
    qy: &Query,
    off: &mut [f64],
    d: usize,
    cut: f64,
    st: f64,
    sr: [f64; 2],
    col: &mut C,
    mut visit: impl FnMut(usize, f64, [f64; 2], &mut [f64], &mut C),
) {
    let m = qy.m;
    // Offsets of the two children along d, per sign; only the child on
    // the far side of the cut (for that sign) moves away from the query.
    let mut left = [0.0; 2];
    let mut right = [0.0; 2];
    let mut old = [0.0; 2];
    let mut near = [0usize; 2];
    for s in 0..qy.nsign {
        let q = qy.qe[s * m + d];
        let o = off[s * m + d];
        old[s] = o;
        left[s] = if q > cut { q - cut } else { o };
        right[s] = if q < cut { cut - q } else { o };
        near[s] = usize::from(q > cut);
    }
    let children = [left, right];
    if qy.nsign == 1 || near[0] == near[1] {
        let first = near[0];
        visit(first, st, sr, off, col);
        let o = children[1 - first];
        let (cst, csr) = sums(qy, off, d, &o, st, sr);
        if !qy.region_pruned(cst, csr, col.bound()) {
            for s in 0..qy.nsign {
                off[s * m + d] = o[s];
            }
            visit(1 - first, cst, csr, off, col);
        }
    } else {
        // The signs disagree on the side (a rotation coordinate of SE(3)):
        // both children may be farther than the node.
        let (st_l, sr_l) = sums(qy, off, d, &left, st, sr);
        let (st_r, sr_r) = sums(qy, off, d, &right, st, sr);
        let lb_l = st_l.sqrt() + sr_l[0].min(sr_l[1]).sqrt();
        let lb_r = st_r.sqrt() + sr_r[0].min(sr_r[1]).sqrt();
        let sums = [(st_l, sr_l), (st_r, sr_r)];
        let order = if lb_l <= lb_r { [0, 1] } else { [1, 0] };
        for c in order {
            let (cst, csr) = sums[c];
            if qy.region_pruned(cst, csr, col.bound()) {
                continue;
            }
            for s in 0..qy.nsign {
                off[s * m + d] = children[c][s];
            }
            visit(c, cst, csr, off, col);
        }
    }
    for s in 0..qy.nsign {
        off[s * m + d] = old[s];
    }
}

/// Calls `f(lo, hi)` on every leaf's row range of a tree over rows `[lo, hi)`, in order.
fn for_each_leaf(lo: usize, hi: usize, f: &mut impl FnMut(usize, usize)) {
    if hi - lo <= LEAF {
        if hi > lo {
            f(lo, hi);
        }
        return;
    }
    let mid = lo + (hi - lo) / 2;
    for_each_leaf(lo, mid, f);
    for_each_leaf(mid, hi, f);
}

/// Group sums of squared offsets after replacing dimension `d` by `new`.
/// Recomputed over the group rather than updated by subtraction, which
/// could cancel and overstate the bound.
#[inline(always)]
fn sums(qy: &Query, off: &[f64], d: usize, new: &[f64; 2], st: f64, sr: [f64; 2]) -> (f64, [f64; 2]) {
    let (m, split) = (qy.m, qy.split);
    if d < split {
        // Translation coordinates do not depend on the sign.
        let mut acc = 0.0;
        for (k, &o) in off[..split].iter().enumerate() {
            let o = if k == d { new[0] } else { o };
            acc += o * o;
        }
        (acc, sr)
    } else {
        let mut out = [0.0; 2];
        for (s, slot) in out.iter_mut().enumerate().take(qy.nsign) {
            let row = &off[s * m..(s + 1) * m];
            let mut acc = 0.0;
            for (k, &o) in row.iter().enumerate().skip(split) {
                let o = if k == d { new[s] } else { o };
                acc += o * o;
            }
            *slot = acc;
        }
        if qy.nsign == 1 {
            out[1] = out[0];
        }
        (st, out)
    }
}

/// Recursively partitions `perm[lo..hi]` around its median on the
/// dimension of largest spread.
#[allow(clippy::too_many_arguments)]
fn split(
    perm: &mut [u32],
    node: usize,
    lo: usize,
    hi: usize,
    emb: &[f32],
    m: usize,
    dims: &mut [u16],
    cuts: &mut [f32],
) {
    if hi - lo <= LEAF {
        return;
    }
    let d = widest_dimension(&perm[lo..hi], emb, m);
    let mid = lo + (hi - lo) / 2;
    perm[lo..hi].select_nth_unstable_by(mid - lo, |&a, &b| emb[a as usize * m + d].total_cmp(&emb[b as usize * m + d]));
    dims[node] = d as u16;
    cuts[node] = emb[perm[mid] as usize * m + d];
    split(perm, 2 * node + 1, lo, mid, emb, m, dims, cuts);
    split(perm, 2 * node + 2, mid, hi, emb, m, dims, cuts);
}

/// The dimension along which rows `perm` of `rows` (length `m`) spread most (the first on ties).
pub(crate) fn widest_dimension(perm: &[u32], rows: &[f32], m: usize) -> usize {
    let mut best = (0usize, f32::NEG_INFINITY);
    for d in 0..m {
        let (mut lo, mut hi) = (f32::INFINITY, f32::NEG_INFINITY);
        for &p in perm {
            let v = rows[p as usize * m + d];
            lo = lo.min(v);
            hi = hi.max(v);
        }
        if hi - lo > best.1 {
            best = (d, hi - lo);
        }
    }
    best.0
}
