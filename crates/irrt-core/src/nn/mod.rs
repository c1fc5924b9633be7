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
mod query;
#[cfg(test)]
mod tests;

pub use incremental_kd::IncrementalKd;
pub use kd_forest::KdForest;
pub use linear::LinearNearest;
pub(crate) use query::{Query, QueryF32};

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
