//! The branch and bound of `IncrementalKd` (see `kd_tree::descend`),
//! compiled twice: portable, and for x86-64-v3 (AVX2 and FMA), chosen at
//! run time as `collision::traversal`'s descent is, so one build runs on
//! every x86-64. The leaves' `f32` scans are most of a query; AVX's eight
//! lanes take them in fewer instructions (13–15 % fewer in the search on
//! slot and silencer, callgrind). Rust never fuses a multiply
//! and an add unless asked, so both copies compute the same bounds to the
//! bit, and the answers are exact either way (the bounds only prune).

use super::{IncrementalKd, LEAF, LEAF_BIT};
use crate::nn::kd_tree::descend;
use crate::nn::{Collector, Query, Search};
use crate::space::Space;

impl IncrementalKd {
    /// Searches below `c`, whose region `col`'s bound does not prune
    /// (`descend`), in the copy `V3` names.
    #[inline(always)]
    fn visit<C: Collector, const V3: bool>(
        &self,
        c: u32,
        st: f64,
        sr: [f64; 2],
        qy: &Query,
        off: &mut [f64],
        col: &mut C,
    ) {
        #[cfg(target_arch = "x86_64")]
        if V3 {
            // SAFETY: `V3` is only set once the CPU is known to have the features.
            return unsafe { self.visit_x86_64_v3(c, st, sr, qy, off, col) };
        }
        self.visit_portable(c, st, sr, qy, off, col);
    }

    fn visit_portable<C: Collector>(&self, c: u32, st: f64, sr: [f64; 2], qy: &Query, off: &mut [f64], col: &mut C) {
        self.visit_body::<C, false>(c, st, sr, qy, off, col);
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx,avx2,fma,bmi1,bmi2,lzcnt,popcnt")]
    unsafe fn visit_x86_64_v3<C: Collector>(
        &self,
        c: u32,
        st: f64,
        sr: [f64; 2],
        qy: &Query,
        off: &mut [f64],
        col: &mut C,
    ) {
        self.visit_body::<C, true>(c, st, sr, qy, off, col);
    }

    #[inline(always)]
    fn visit_body<C: Collector, const V3: bool>(
        &self,
        c: u32,
        st: f64,
        sr: [f64; 2],
        qy: &Query,
        off: &mut [f64],
        col: &mut C,
    ) {
        if c & LEAF_BIT != 0 {
            let l = (c & !LEAF_BIT) as usize;
            let (k, split) = (self.counts[l] as usize, self.e.split * LEAF);
            let block = &self.blocks[l * self.block_len()..(l + 1) * self.block_len()];
            let (trans, rest) = block.split_at(split);
            let (ids, rot) = rest.split_at(LEAF);
            qy.scan_columns(&ids[..k], trans, rot, LEAF, col);
            return;
        }
        let n = &self.inner[c as usize];
        descend(qy, off, n.dim as usize, f64::from(n.cut), st, sr, col, |side, cst, csr, off, col| {
            self.visit::<C, V3>(n.child[side], cst, csr, qy, off, col);
        });
    }

    /// The search on the portable copy (`portable`) or the CPU's best.
    pub(crate) fn search_with<C: Collector>(
        &self,
        q: &[f64],
        states: &[f64],
        space: &Space,
        col: &mut C,
        portable: bool,
    ) {
        if self.len == 0 {
            return;
        }
        #[cfg(target_arch = "x86_64")]
        let v3 = !portable && crate::cpu::has_x86_64_v3();
        #[cfg(not(target_arch = "x86_64"))]
        let _ = portable; // one build only
        self.e.query(q, states, space, |qy, off| {
            off.fill(0.0);
            #[cfg(target_arch = "x86_64")]
            if v3 {
                return self.visit::<C, true>(self.root, 0.0, [0.0; 2], qy, off, col);
            }
            self.visit::<C, false>(self.root, 0.0, [0.0; 2], qy, off, col);
        });
    }
}

impl Search for IncrementalKd {
    fn search<C: Collector>(&self, q: &[f64], states: &[f64], space: &Space, col: &mut C) {
        self.search_with(q, states, space, col, false);
    }
}
