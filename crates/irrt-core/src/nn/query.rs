//! One query against a structure's embedded points (`mod.rs`): the embed
//! contract's exact lower bound, and the scan of a k-d leaf, which bounds
//! all of its rows in `f32` first.

use super::kd_tree::LEAF;
use super::{state_of, Collector};
use crate::space::{Space, StateSpace};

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
    /// The query rounded to `f32`, for `scan_columns`; `None` where that
    /// scan could not be trusted (see `QueryF32::new`).
    pub f32: Option<QueryF32>,
}

/// The longest translation and rotation parts `scan_columns` bounds in `f32`.
pub(crate) const TRANSLATION_F32: usize = 16;
pub(crate) const ROTATION_F32: usize = 8;

/// The query's embedding (each sign's) rounded to `f32`, and how far the
/// bound to it may lie below the bound to the `f64` query.
#[derive(Clone, Copy, Debug)]
pub(crate) struct QueryF32 {
    t: [f32; TRANSLATION_F32],
    r: [[f32; ROTATION_F32]; 2],
    /// In stored (scaled) units.
    slack: f64,
}

impl QueryF32 {
    /// From the `nsign` embeddings `qe` (`m` values each, scaled), for
    /// stored rows whose coordinates are at most `stored_max` in magnitude.
    /// Rounding moves each part of the bound by at most the norm of that
    /// part's rounding (the triangle inequality): `|round(a) - a| <= |a|
    /// 2^-24` per coordinate (plus subnormals' absolute half-ulp), so
    /// `sqrt(len) · max|a| · 2^-24` a part. `None` for parts longer than
    /// the arrays, or coordinates from 2^60 on: below it, squared sums of
    /// differences stay far below `f32::MAX`.
    pub fn new(qe: &[f64], m: usize, split: usize, nsign: usize, stored_max: f64) -> Option<QueryF32> {
        let reach = 2f64.powi(60);
        if split > TRANSLATION_F32 || m - split > ROTATION_F32 || stored_max.is_nan() || stored_max >= reach {
            return None;
        }
        let max_abs = |v: &[f64]| v.iter().fold(0.0f64, |a, x| a.max(x.abs()));
        let t_max = max_abs(&qe[..split]);
        let r_max = (0..nsign).map(|s| max_abs(&qe[s * m + split..(s + 1) * m])).fold(0.0, f64::max);
        if t_max.is_nan() || r_max.is_nan() || t_max >= reach || r_max >= reach {
            return None;
        }
        let mut out = QueryF32 { t: [0.0; TRANSLATION_F32], r: [[0.0; ROTATION_F32]; 2], slack: 0.0 };
        for (o, &v) in out.t.iter_mut().zip(&qe[..split]) {
            *o = v as f32;
        }
        for s in 0..nsign {
            for (o, &v) in out.r[s].iter_mut().zip(&qe[s * m + split..(s + 1) * m]) {
                *o = v as f32;
            }
        }
        let half_ulps = |len: usize, max: f64| (len as f64).sqrt() * (max * f64::from(f32::EPSILON) * 0.5 + 1.5e-45);
        out.slack = half_ulps(split, t_max) + half_ulps(m - split, r_max);
        Some(out)
    }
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

// `scan_columns` keeps a leaf's rows in a 64-bit mask.
const _: () = assert!(LEAF <= 64);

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
    #[inline(always)]
    pub fn region_pruned(&self, st: f64, sr: [f64; 2], bound: f64) -> bool {
        (st.sqrt() + sr[0].min(sr[1]).sqrt()) * self.unscale > bound + self.slack
    }

    /// `scan` for one k-d tree leaf, whose rows are stored column by
    /// column: column `d` at `trans[d * stride..]` for the translation
    /// part (`d < split`), at `rot[(d - split) * stride..]` for the rest
    /// (`ids.len() <= stride, LEAF`).
    ///
    /// Every row's bound is computed at once in `f32` (vectorised, column
    /// by column), and a row goes on to the exact distance unless that
    /// bound exceeds the limit by more than its worst rounding, so every row
    /// the exact bound (`point_lb`) would keep does. The rounding: the
    /// query's moves the bound by at most `QueryF32::slack`; the `f32`
    /// differences, squares, sums, square roots and their sum add at most
    /// `(len + 4) 2^-24` relative error (below 2e-6 for parts of up to 16
    /// coordinates), which the factor `1 + 1e-5` covers. A NaN bound keeps
    /// its row.
    #[inline(always)]
    pub fn scan_columns<C: Collector, T: Stored>(
        &self,
        ids: &[u32],
        trans: &[T],
        rot: &[T],
        stride: usize,
        col: &mut C,
    ) {
        let Some(q32) = &self.f32 else {
            return self.scan_columns_exact(ids, trans, rot, stride, col);
        };
        let n = ids.len();
        let (split, rot_len) = (self.split, self.m - self.split);
        let mut st = [0.0f32; LEAF];
        let st = &mut st[..n];
        for (d, &q) in q32.t.iter().enumerate().take(split) {
            for (acc, &v) in st.iter_mut().zip(&trans[d * stride..d * stride + n]) {
                let t = q - v.value();
                *acc += t * t;
            }
        }
        let mut lb = [0.0f32; LEAF];
        let lb = &mut lb[..n];
        if rot_len == 0 {
            lb.iter_mut().zip(st.iter()).for_each(|(l, &t)| *l = t.sqrt());
        } else {
            let mut sr = [[0.0f32; LEAF]; 2];
            for (s, acc) in sr.iter_mut().enumerate().take(self.nsign) {
                for (d, &q) in q32.r[s].iter().enumerate().take(rot_len) {
                    for (a, &v) in acc[..n].iter_mut().zip(&rot[d * stride..d * stride + n]) {
                        let t = q - v.value();
                        *a += t * t;
                    }
                }
            }
            if self.nsign == 1 {
                sr[1] = sr[0];
            }
            for (i, l) in lb.iter_mut().enumerate() {
                *l = st[i].sqrt() + sr[0][i].min(sr[1][i]).sqrt();
            }
        }
        // Rows out at the bound the leaf is entered with are out at any later
        // (smaller) one: they are dropped in one pass against an `f32`
        // threshold rounded up, so only rows the test below would drop.
        let reach = |limit: f64| (limit * self.scale + q32.slack) * (1.0 + 1e-5);
        let threshold = f32_at_least(reach(col.bound() + self.slack));
        let mut keep = 0u64;
        for (i, &v) in lb.iter().enumerate() {
            keep |= u64::from(v <= threshold || v.is_nan()) << i; // NaN kept
        }
        while keep != 0 {
            let i = keep.trailing_zeros() as usize;
            keep &= keep - 1;
            if f64::from(lb[i]) > reach(col.bound() + self.slack) {
                continue;
            }
            let id = ids[i];
            let d = self.space.distance(self.q, state_of(self.states, id, self.state_len));
            col.offer(id, d);
        }
    }

    /// `scan_columns` without the `f32` pass: each row's exact bound.
    fn scan_columns_exact<C: Collector, T: Stored>(
        &self,
        ids: &[u32],
        trans: &[T],
        rot: &[T],
        stride: usize,
        col: &mut C,
    ) {
        let (m, split) = (self.m, self.split);
        let mut row = Vec::with_capacity(m);
        for (i, &id) in ids.iter().enumerate() {
            row.clear();
            row.extend(
                (0..m).map(|d| if d < split { trans[d * stride + i] } else { rot[(d - split) * stride + i] }.value()),
            );
            let limit = col.bound() + self.slack;
            if self.point_lb(&row, limit) <= limit {
                let d = self.space.distance(self.q, state_of(self.states, id, self.state_len));
                col.offer(id, d);
            }
        }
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

/// The least `f32` not below `x` (infinite for NaN: drops nothing).
#[inline(always)]
pub(crate) fn f32_at_least(x: f64) -> f32 {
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

#[cfg(test)]
mod tests {
    use super::super::embedding::Embedding;
    use super::*;
    use crate::rng::Rng;

    /// Keeps every offer at a fixed bound.
    struct Fixed(f64, Vec<u32>);

    impl Collector for Fixed {
        fn bound(&self) -> f64 {
            self.0
        }
        fn offer(&mut self, id: u32, _d: f64) {
            self.1.push(id);
        }
    }

    /// The `f32` pass drops no row the exact bound keeps, with the bound set
    /// to rows' own exact bounds (the rows on the edge), on spaces with and
    /// without rotation signs and far from the origin.
    #[test]
    fn the_f32_scan_keeps_every_row_the_exact_bound_keeps() {
        let spaces = [
            Space::real_vector(vec![-1e3; 5], vec![1e3; 5]).unwrap(),
            Space::se2([-1e4, -1e4], [1e4, 1e4]).unwrap(),
            Space::se3([1e5, -1.0, 0.0], [1e5 + 1.0, 1.0, 1.0]).unwrap(),
        ];
        let mut rng = Rng::seed_from_u64(7);
        for space in &spaces {
            let len = space.state_len();
            let mut e = Embedding::new(space);
            for trial in 0..200 {
                let n = 1 + trial % LEAF;
                let mut states = vec![0.0; (n + 1) * len];
                for s in states.chunks_exact_mut(len) {
                    space.sample_uniform(&mut rng, s);
                }
                // Rows near the query: differences of a few ulps to a few units.
                let spread = 10f64.powi(-(trial as i32 % 12));
                let q = states[n * len..].to_vec();
                for s in states[..n * len].chunks_exact_mut(len) {
                    let mut v = vec![0.0; space.dimension()];
                    v.iter_mut().for_each(|x| *x = spread * rng.normal());
                    let mut out = vec![0.0; len];
                    space.retract(&q, &v, &mut out);
                    space.enforce_bounds(&mut out);
                    s.copy_from_slice(&out);
                }
                let mut rows = Vec::new();
                for s in states[..n * len].chunks_exact(len) {
                    e.push(space, s, &mut rows);
                }
                let (m, split) = (e.m, e.split);
                let at = |i: usize, d: usize| rows[i * m + d];
                let trans: Vec<f32> =
                    (0..split).flat_map(|d| (0..LEAF).map(move |i| if i < n { at(i, d) } else { 0.0 })).collect();
                let rot: Vec<f32> =
                    (split..m).flat_map(|d| (0..LEAF).map(move |i| if i < n { at(i, d) } else { 0.0 })).collect();
                let ids: Vec<u32> = (0..n as u32).collect();
                e.query(&q, &states, space, |qy, _| {
                    assert!(qy.f32.is_some());
                    for edge in 0..n {
                        let exact = |i: usize| qy.point_lb(&rows[i * m..(i + 1) * m], f64::INFINITY);
                        let bound = exact(edge) - qy.slack;
                        let mut col = Fixed(bound, Vec::new());
                        qy.scan_columns(&ids, &trans, &rot, LEAF, &mut col);
                        for i in 0..n {
                            let limit = bound + qy.slack;
                            if qy.point_lb(&rows[i * m..(i + 1) * m], limit) <= limit {
                                assert!(col.1.contains(&(i as u32)), "{space:?} trial {trial}: row {i} dropped");
                            }
                        }
                    }
                });
                e.clear();
            }
        }
    }
}
