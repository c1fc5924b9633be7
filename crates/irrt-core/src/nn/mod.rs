//! Exact nearest-neighbour search over the nodes of a tree.
//!
//! Node `i`'s state lives at `states[i * state_len .. (i + 1) * state_len]`
//! in one flat array owned by the planner; the structures here keep node ids
//! (and, for the k-d forest, embedded copies of the states) and are handed
//! `states` back at every call. Nodes are added one at a time and queried in
//! between, as in OMPL's planners (`NearestNeighbors::add` / `nearest` /
//! `nearestK`).
//!
//! Results are exact with respect to `Space::distance` and deterministic:
//! ordered by distance, ties broken by the smaller id, so every structure
//! returns exactly what brute force (`LinearNearest`) returns.
//!
//! - `LinearNearest`: brute force, the reference, and fine for tiny trees.
//! - `IncrementalKd`: the default; one k-d tree over the spaces' embedding
//!   (`StateSpace::embed`), grown point by point and kept balanced by
//!   partial rebuilding.
//! - `KdForest`: static k-d trees over the same embedding, maintained by the
//!   Bentley–Saxe logarithmic method (the default before; less memory,
//!   slower queries from 10k points on).

mod embedding;
mod incremental_kd;
mod kd_forest;
mod kd_tree;
mod linear;
#[cfg(test)]
mod tests;

pub use incremental_kd::IncrementalKd;
pub use kd_forest::KdForest;
pub use linear::LinearNearest;

use crate::space::{Space, StateSpace};

/// The nearest-neighbour structure a planner holds for one tree.
pub trait NearestNeighbors: Send {
    /// Adds node `id`, whose state is `states[id * state_len ..][.. state_len]`.
    fn add(&mut self, id: u32, states: &[f64], space: &Space);
    /// The closest node to `q` and its distance; `None` when empty.
    fn nearest(&self, q: &[f64], states: &[f64], space: &Space) -> Option<(u32, f64)>;
    /// The `k` closest nodes (all of them if fewer), ascending by distance
    /// then id, written to `out` (cleared first; reuse it to avoid allocation).
    fn k_nearest(&self, q: &[f64], k: usize, states: &[f64], space: &Space, out: &mut Vec<(u32, f64)>);
    fn len(&self) -> usize;
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
    fn clear(&mut self);
}

/// The state of node `id` in the planner's flat array.
#[inline]
pub(crate) fn state_of(states: &[f64], id: u32, len: usize) -> &[f64] {
    let i = id as usize * len;
    &states[i..i + len]
}

/// Strict order on candidates: by distance, then by id.
#[inline]
fn better(d: f64, id: u32, than_d: f64, than_id: u32) -> bool {
    d < than_d || (d == than_d && id < than_id)
}

/// Receives candidates; `bound` is the distance beyond which nothing can be accepted.
pub(crate) trait Collector {
    fn bound(&self) -> f64;
    fn offer(&mut self, id: u32, d: f64);
}

/// A structure that offers its candidates for a query to a collector;
/// `nearest_by` and `k_nearest_by` are its `NearestNeighbors` answers.
pub(crate) trait Search {
    fn search<C: Collector>(&self, q: &[f64], states: &[f64], space: &Space, col: &mut C);
}

pub(crate) fn nearest_by<S: Search>(s: &S, q: &[f64], states: &[f64], space: &Space) -> Option<(u32, f64)> {
    let mut col = Best1 { best: None };
    s.search(q, states, space, &mut col);
    col.best
}

pub(crate) fn k_nearest_by<S: Search>(
    s: &S,
    q: &[f64],
    k: usize,
    states: &[f64],
    space: &Space,
    out: &mut Vec<(u32, f64)>,
) {
    let mut col = BestK::new(k, out);
    if k > 0 {
        s.search(q, states, space, &mut col);
    }
    col.finish();
}

/// Keeps the single best candidate.
pub(crate) struct Best1 {
    pub best: Option<(u32, f64)>,
}

impl Collector for Best1 {
    #[inline]
    fn bound(&self) -> f64 {
        self.best.map_or(f64::INFINITY, |b| b.1)
    }
    #[inline]
    fn offer(&mut self, id: u32, d: f64) {
        match self.best {
            Some((bid, bd)) if !better(d, id, bd, bid) => {}
            _ => self.best = Some((id, d)),
        }
    }
}

/// Keeps the `k` best candidates in a max-heap (worst on top) stored in the
/// caller's `out` vector, so steady-state queries do not allocate.
pub(crate) struct BestK<'a> {
    k: usize,
    heap: &'a mut Vec<(u32, f64)>,
}

impl<'a> BestK<'a> {
    pub fn new(k: usize, out: &'a mut Vec<(u32, f64)>) -> Self {
        out.clear();
        BestK { k, heap: out }
    }

    /// Sorts the kept candidates ascending (distance, then id).
    pub fn finish(self) {
        self.heap.sort_unstable_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)));
    }

    #[inline]
    fn worse(&self, i: usize, j: usize) -> bool {
        let (a, b) = (self.heap[i], self.heap[j]);
        better(b.1, b.0, a.1, a.0)
    }

    fn sift_down(&mut self, mut i: usize) {
        let n = self.heap.len();
        loop {
            let (l, r) = (2 * i + 1, 2 * i + 2);
            let mut top = i;
            if l < n && self.worse(l, top) {
                top = l;
            }
            if r < n && self.worse(r, top) {
                top = r;
            }
            if top == i {
                return;
            }
            self.heap.swap(i, top);
            i = top;
        }
    }
}

impl Collector for BestK<'_> {
    #[inline]
    fn bound(&self) -> f64 {
        if self.heap.len() < self.k {
            f64::INFINITY
        } else {
            self.heap[0].1
        }
    }

    fn offer(&mut self, id: u32, d: f64) {
        if self.heap.len() < self.k {
            self.heap.push((id, d));
            let mut i = self.heap.len() - 1;
            while i > 0 {
                let p = (i - 1) / 2;
                if !self.worse(i, p) {
                    break;
                }
                self.heap.swap(i, p);
                i = p;
            }
        } else if self.k > 0 {
            let (wid, wd) = self.heap[0];
            if better(d, id, wd, wid) {
                self.heap[0] = (id, d);
                self.sift_down(0);
            }
        }
    }
}

/// One query against embedded points: the query state, its embedding for
/// each sign (`nsign * m` values), and how to re-rank exactly.
pub(crate) struct Query<'a> {
    pub space: &'a Space,
    pub states: &'a [f64],
    pub state_len: usize,
    pub q: &'a [f64],
    pub qe: &'a [f64],
    pub m: usize,
    pub split: usize,
    pub nsign: usize,
    /// Pruning margin: the space's `embedding_slack` plus floating-point
    /// room, plus the stored points' rounding (`rounding_slack`).
    pub slack: f64,
    /// `qe` and the stored points are the embeddings times `scale` (a power
    /// of two, 1 unless the space's coordinates would leave `f32`'s range):
    /// bounds computed on them are multiplied by `unscale = 1 / scale`.
    pub scale: f64,
    pub unscale: f64,
    /// The translation part of the query's embedding rounded to `f32`, for
    /// `scan_columns`'s first pass; `None` where that pass could not be
    /// trusted (translation parts longer than `TRANSLATION_F32`, or
    /// coordinates whose squares could overflow `f32`).
    pub qt32: Option<[f32; TRANSLATION_F32]>,
    /// How far (in stored, scaled units) `qt32` may lie from the `f64` query.
    pub qt32_slack: f64,
}

/// A stored coordinate: an `f32`, or its bits in a block shared with ids.
pub(crate) trait Stored: Copy {
    fn value(self) -> f32;
}

impl Stored for f32 {
    #[inline]
    fn value(self) -> f32 {
        self
    }
}

impl Stored for u32 {
    #[inline]
    fn value(self) -> f32 {
        f32::from_bits(self)
    }
}

/// The longest translation part `scan_columns` bounds in `f32`.
pub(crate) const TRANSLATION_F32: usize = 16;

/// The `f32` rounding of the query's translation part (`qe[..split]`), and
/// how far it lies from it: `|round(a) - a| <= |a| 2^-24` per coordinate
/// (plus subnormals' absolute half-ulp), so `sqrt(split) · max|a| · 2^-24`.
/// `stored_max` bounds the stored rows' (scaled) coordinates: with both
/// below 2^60, squared sums of differences stay far below `f32::MAX`.
pub(crate) fn translation_f32(qe: &[f64], split: usize, stored_max: f64) -> (Option<[f32; TRANSLATION_F32]>, f64) {
    let max_abs = qe[..split].iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let reach = 2f64.powi(60);
    if split > TRANSLATION_F32 || !(max_abs < reach && stored_max < reach) {
        return (None, 0.0);
    }
    let mut out = [0.0f32; TRANSLATION_F32];
    for (o, &v) in out.iter_mut().zip(&qe[..split]) {
        *o = v as f32;
    }
    (Some(out), (split as f64).sqrt() * (max_abs * f64::from(f32::EPSILON) * 0.5 + 1.5e-45))
}

impl Query<'_> {
    /// The embed contract's lower bound on `distance(q, p)` for a point
    /// embedded as `e`: `|Δ_T| + min_sign |Δ_R(sign)|`.
    /// Returns early (with the translation part alone, already a lower
    /// bound) once that part exceeds `limit`: the common rejection.
    #[inline]
    pub fn point_lb(&self, e: &[f32], limit: f64) -> f64 {
        let (m, split) = (self.m, self.split);
        let mut st = 0.0;
        for (a, &b) in self.qe[..split].iter().zip(&e[..split]) {
            let b = f64::from(b);
            st += (a - b) * (a - b);
        }
        let scaled = limit * self.scale;
        if st > scaled * scaled {
            return st.sqrt() * self.unscale;
        }
        let mut sr = f64::INFINITY;
        for s in 0..self.nsign {
            let qs = &self.qe[s * m + split..(s + 1) * m];
            let mut acc = 0.0;
            for (a, &b) in qs.iter().zip(&e[split..m]) {
                let b = f64::from(b);
                acc += (a - b) * (a - b);
            }
            sr = sr.min(acc);
        }
        (st.sqrt() + sr.sqrt()) * self.unscale
    }

    /// Whether a region whose offsets from the query have group sums `st`
    /// (translation) and `sr` (rotation, per sign) lies beyond `bound`.
    #[inline]
    pub fn region_pruned(&self, st: f64, sr: [f64; 2], bound: f64) -> bool {
        (st.sqrt() + sr[0].min(sr[1]).sqrt()) * self.unscale > bound + self.slack
    }

    /// `scan` for one k-d tree leaf, whose rows are stored column by
    /// column: column `d` at `trans[d * stride..]` for the translation
    /// part (`d < split`), at `rot[(d - split) * stride..]` for the rest
    /// (`ids.len() <= stride, LEAF`). A first pass computes every row's
    /// squared translation offset in `f32` (vectorised, and reading only the
    /// translation columns); a row is rejected there only when that offset
    /// exceeds the limit by more than its worst rounding, so exactly the rows
    /// `point_lb` would keep go on to it. Bound on the first pass: rounding
    /// the query moves the offset by at most `qt32_slack`, and the `f32`
    /// differences, squares and sums add at most `(split + 2) 2^-24` relative
    /// error (below 2e-7 for `split <= 16`); the factor `1 + 1e-5` covers it.
    #[inline]
    pub fn scan_columns<C: Collector, T: Stored>(
        &self,
        ids: &[u32],
        trans: &[T],
        rot: &[T],
        stride: usize,
        col: &mut C,
    ) {
        let n = ids.len();
        let split = self.split;
        let mut st = [0.0f32; kd_tree::LEAF];
        let st = &mut st[..n];
        if let Some(qt) = &self.qt32 {
            for (d, &q) in qt.iter().enumerate().take(split) {
                for (acc, &v) in st.iter_mut().zip(&trans[d * stride..d * stride + n]) {
                    let t = q - v.value();
                    *acc += t * t;
                }
            }
        }
        let m = self.m;
        let mut row = [0.0f32; TRANSLATION_F32];
        let mut long = Vec::new();
        // Rows out at the bound the leaf is entered with are out at any later
        // (smaller) one: they are dropped in one pass against an `f32`
        // threshold rounded up, so only rows the exact test below would drop.
        let reach0 = self.reach(col.bound() + self.slack);
        let threshold = f32_at_least(reach0 * reach0);
        let mut keep = 0u64;
        for (i, &v) in st.iter().enumerate() {
            keep |= u64::from(v <= threshold || v.is_nan()) << i; // NaN kept, as below
        }
        while keep != 0 {
            let i = keep.trailing_zeros() as usize;
            keep &= keep - 1;
            let id = ids[i];
            let limit = col.bound() + self.slack;
            let reach = self.reach(limit);
            if f64::from(st[i]) > reach * reach {
                continue;
            }
            let at = |d: usize| if d < split { trans[d * stride + i] } else { rot[(d - split) * stride + i] }.value();
            let e: &[f32] = if m <= TRANSLATION_F32 {
                for (d, r) in row.iter_mut().enumerate().take(m) {
                    *r = at(d);
                }
                &row[..m]
            } else {
                long.clear();
                long.extend((0..m).map(at));
                &long
            };
            if self.point_lb(e, limit) <= limit {
                let d = self.space.distance(self.q, state_of(self.states, id, self.state_len));
                col.offer(id, d);
            }
        }
    }

    /// How far a row's `f32` translation offset may be from the query's and
    /// still be within `limit` (the first pass's rounding bound; see `scan_columns`).
    #[inline(always)]
    fn reach(&self, limit: f64) -> f64 {
        (limit * self.scale + self.qt32_slack) * (1.0 + 1e-5)
    }

    /// Offers the points `ids` (embedded as consecutive rows of `emb`) whose
    /// lower bound does not rule them out.
    #[inline]
    pub fn scan<C: Collector>(&self, ids: &[u32], emb: &[f32], col: &mut C) {
        for (i, &id) in ids.iter().enumerate() {
            let e = &emb[i * self.m..(i + 1) * self.m];
            let limit = col.bound() + self.slack;
            if self.point_lb(e, limit) <= limit {
                let d = self.space.distance(self.q, state_of(self.states, id, self.state_len));
                col.offer(id, d);
            }
        }
    }
}

/// Floating-point room added to the embedding slack when pruning: rounding
/// in embeddings and distances is a few ulps of the coordinates' magnitude.
pub(crate) fn pruning_slack(space: &Space) -> f64 {
    let scale = 1.0 + space.bounds().max_abs() + space.maximum_extent();
    space.embedding_slack() + 1e-10 * scale
}

/// The stored embeddings are rounded to `f32` (half the memory and memory
/// traffic of `f64`, which at a million nodes is most of a query's time).
/// Bounds are then computed to the rounded points, exactly; each lies within
/// `|e - round(e)| <= sqrt(m) · max|e| · 2^-24` of the one to the true
/// point (both parts of the bound are Euclidean norms), so pruning adds this
/// (doubled) to its slack and stays exact; survivors are re-ranked with
/// `Space::distance` on the planner's `f64` states.
/// (The second term covers subnormal results, whose rounding is absolute.)
pub(crate) fn rounding_slack(m: usize, max_abs: f64, scale: f64) -> f64 {
    2.0 * (m as f64).sqrt() * (max_abs * f64::from(f32::EPSILON) + 1.5e-45 / scale)
}

/// The power of two the embeddings of `space` are scaled by before rounding
/// to `f32`: 1, unless its coordinates (bounded by the bounds' magnitude plus
/// the maximum extent, which covers weighted rotations) reach beyond 2^100
/// or stay below 2^-100, where `f32` would overflow or lose precision.
pub(crate) fn embedding_scale(space: &Space) -> f64 {
    let reach = space.bounds().max_abs() + space.maximum_extent();
    let exponent = reach.log2().ceil();
    if (-100.0..=100.0).contains(&exponent) || !exponent.is_finite() {
        1.0
    } else {
        2f64.powi(100 - exponent as i32)
    }
}

/// Embeds `s` (sign +1) into `scratch`, appends it times `scale` rounded to
/// `f32` to `emb`, and returns the largest magnitude of its (unscaled) coordinates.
pub(crate) fn push_embedded(space: &Space, s: &[f64], scale: f64, scratch: &mut [f64], emb: &mut Vec<f32>) -> f64 {
    space.embed(s, 1.0, scratch);
    emb.extend(scratch.iter().map(|&v| (v * scale) as f32));
    scratch.iter().fold(0.0, |a: f64, v| a.max(v.abs()))
}

// `scan_columns` keeps a leaf's rows in a 64-bit mask.
const _: () = assert!(kd_tree::LEAF <= 64);

/// The least `f32` not below `x` (infinite for NaN: drops nothing).
#[inline(always)]
fn f32_at_least(x: f64) -> f32 {
    if x.is_nan() {
        return f32::INFINITY;
    }
    let t = x as f32;
    if f64::from(t) < x {
        t.next_up()
    } else {
        t
    }
}
