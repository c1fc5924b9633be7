//! A tree seen two levels at a time: four boxes of one tree tested against
//! one box of the other in one pass of 4-wide `f32` arithmetic.
//!
//! Where the traversal splits a node it needs its two children and, most
//! often, theirs. A `Quad` of inner node `n` holds the boxes of
//! `n`'s grandchildren (a child that is a leaf stands for itself), so one
//! call tests up to four of them with the 15-axis test of `obb.rs`, in
//! SIMD lanes (the layout of the "multi bounding volume hierarchies" of
//! Wald et al., "Getting rid of packets", 2008, and of Embree's BVH4).
//! Only inner nodes at even depth get one: the traversal starts at the
//! roots and enters each tree two levels a step, so no other node is ever
//! split.
//!
//! The test must never separate boxes that overlap (the verdict would
//! change); a false "overlap" only costs a descent. A lane is separated
//! only when some axis separates the boxes by more than `SLACK` times the
//! sum of the offset's and both boxes' extents (84 `f32` epsilons). A bound
//! of the rounding in the test's ~20 operations, with the axes rounded to
//! `f32`, is about 3e-6 of that sum; the tests here find errors above 1e-8
//! of it and none above 1e-6. A lane
//! separated in `f32` by less than that is left to `obb::overlap` in `f64`,
//! so the pruning is the scalar test's. Box centres stay `f64`, so the offset
//! between two boxes is exact to its own rounding, however far from the
//! origin the scene is.
//!
//! The traversal splits either tree this way: the environment's quads are
//! tested against a robot box moved to the environment frame, the robot's
//! against an environment box moved to the robot frame.

use nalgebra::Vector3;
use wide::f32x4;

use super::bvh::Node;

/// Relative slack of the `f32` separation (see the module doc).
const SLACK: f32 = 1e-5;
/// RAPID's / FCL's slack on the absolute rotation entries (as `obb.rs`).
const ROTATION_EPS: f32 = 1e-6;
/// Half extent of an unused lane: separated from every box.
const EMPTY_HALF: f32 = -1e30;
/// Entry of an unused lane.
pub(crate) const NO_ENTRY: u32 = u32::MAX;

/// Up to four boxes of one tree, lane by lane, in the tree's frame.
#[derive(Clone, Debug)]
#[repr(C, align(64))]
pub(crate) struct Quad {
    /// Box axis `i`, component `k`, at `axes[3 i + k]`.
    axes: [f32x4; 9],
    half: [f32x4; 3],
    center: [[f64; 4]; 3],
    /// The tree node of each lane (`NO_ENTRY` when unused).
    pub entry: [u32; 4],
}

/// One box of the other tree, in the quad's frame, broadcast to the four lanes.
#[derive(Clone, Copy, Debug)]
pub(crate) struct WideBox {
    /// Axis `j`, component `k`, at `axes[3 j + k]`.
    axes: [f32x4; 9],
    half: [f32x4; 3],
    center: Vector3<f64>,
}

impl WideBox {
    pub fn new(axes: &[Vector3<f64>; 3], center: &Vector3<f64>, half: &Vector3<f64>) -> WideBox {
        let a = |j: usize, k: usize| f32x4::splat(axes[j][k] as f32);
        WideBox {
            axes: [a(0, 0), a(0, 1), a(0, 2), a(1, 0), a(1, 1), a(1, 2), a(2, 0), a(2, 1), a(2, 2)],
            half: [0, 1, 2].map(|k| f32x4::splat(half[k] as f32)),
            center: *center,
        }
    }
}

impl Quad {
    /// The quad of inner node `n` of `nodes`.
    fn of(nodes: &[Node], n: usize) -> Quad {
        let mut entries = [NO_ENTRY; 4];
        let mut count = 0;
        let c = nodes[n].child;
        for child in [c, c + 1] {
            let g = nodes[child as usize].child;
            let lanes = if g == 0 { &[child][..] } else { &[g, g + 1][..] };
            for &l in lanes {
                entries[count] = l;
                count += 1;
            }
        }
        let mut axes = [[0.0f32; 4]; 9];
        let mut half = [[EMPTY_HALF; 4]; 3];
        let mut center = [[0.0f64; 4]; 3];
        for (l, &e) in entries.iter().enumerate().filter(|(_, &e)| e != NO_ENTRY) {
            let b = &nodes[e as usize].obb;
            for i in 0..3 {
                for k in 0..3 {
                    axes[3 * i + k][l] = b.axes[(k, i)] as f32;
                }
                half[i][l] = b.half[i] as f32;
                center[i][l] = b.center[i];
            }
        }
        Quad { axes: axes.map(f32x4::from), half: half.map(f32x4::from), center, entry: entries }
    }

    /// The quads of `nodes`' tree (`nodes[0]` its root): one per inner node at
    /// even depth, whose `tri` field is set to its quad's index.
    pub fn build(nodes: &mut [Node]) -> Vec<Quad> {
        let mut quads = Vec::new();
        if nodes.is_empty() || nodes[0].is_leaf() {
            return quads;
        }
        let mut work = vec![0usize];
        while let Some(n) = work.pop() {
            let q = Quad::of(nodes, n);
            nodes[n].tri = quads.len() as u32;
            for &e in q.entry.iter().filter(|&&e| e != NO_ENTRY) {
                if !nodes[e as usize].is_leaf() {
                    work.push(e as usize);
                }
            }
            quads.push(q);
        }
        quads
    }

    /// `b`'s centre minus each lane's (in `f64`, then rounded), and its square.
    #[inline(always)]
    fn offsets(&self, b: &WideBox) -> ([f32x4; 3], [f32; 4]) {
        let d: [f32x4; 3] = [0, 1, 2].map(|k| {
            let c = &self.center[k];
            let o = b.center[k];
            f32x4::from([(o - c[0]) as f32, (o - c[1]) as f32, (o - c[2]) as f32, (o - c[3]) as f32])
        });
        (d, (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).to_array())
    }

    /// Which lanes' boxes overlap `b`, which the `f32` test cannot decide,
    /// and each lane's squared centre distance to `b`'s (to visit the
    /// nearest first).
    #[inline(always)]
    pub fn overlap(&self, b: &WideBox) -> Lanes {
        let (d, dist) = self.offsets(b);
        let (x, y, a, bh) = (&self.axes, &b.axes, &self.half, &b.half);
        let dot = |i: usize, v: &[f32x4; 3]| x[3 * i] * v[0] + x[3 * i + 1] * v[1] + x[3 * i + 2] * v[2];
        let yj = |j: usize| [y[3 * j], y[3 * j + 1], y[3 * j + 2]];
        let (y0, y1, y2) = (yj(0), yj(1), yj(2));
        let eps = f32x4::splat(ROTATION_EPS);
        let mut sep = Separation::new(&d, a, bh);
        let (t0, t1, t2) = (dot(0, &d), dot(1, &d), dot(2, &d));
        let row = |i: usize| (dot(i, &y0), dot(i, &y1), dot(i, &y2));
        let (c00, c01, c02) = row(0);
        let (c10, c11, c12) = row(1);
        let (c20, c21, c22) = row(2);
        let [f00, f01, f02, f10, f11, f12, f20, f21, f22] =
            [c00, c01, c02, c10, c11, c12, c20, c21, c22].map(|c| c.abs() + eps);
        let (a0, a1, a2, b0, b1, b2) = (a[0], a[1], a[2], bh[0], bh[1], bh[2]);
        // The lane boxes' face normals, then the other box's.
        sep.axis(t0, a0 + b0 * f00 + b1 * f01 + b2 * f02);
        sep.axis(t1, a1 + b0 * f10 + b1 * f11 + b2 * f12);
        sep.axis(t2, a2 + b0 * f20 + b1 * f21 + b2 * f22);
        if sep.all_far() {
            return Lanes { overlap: 0, unsure: 0, dist };
        }
        sep.axis(t0 * c00 + t1 * c10 + t2 * c20, b0 + a0 * f00 + a1 * f10 + a2 * f20);
        sep.axis(t0 * c01 + t1 * c11 + t2 * c21, b1 + a0 * f01 + a1 * f11 + a2 * f21);
        sep.axis(t0 * c02 + t1 * c12 + t2 * c22, b2 + a0 * f02 + a1 * f12 + a2 * f22);
        if sep.all_far() {
            return Lanes { overlap: 0, unsure: 0, dist };
        }
        // The nine edge-edge axes: A_i x B_j, in A's frame e_i x C_j.
        sep.axis(t2 * c10 - t1 * c20, a1 * f20 + a2 * f10 + b1 * f02 + b2 * f01);
        sep.axis(t2 * c11 - t1 * c21, a1 * f21 + a2 * f11 + b0 * f02 + b2 * f00);
        sep.axis(t2 * c12 - t1 * c22, a1 * f22 + a2 * f12 + b0 * f01 + b1 * f00);
        sep.axis(t0 * c20 - t2 * c00, a0 * f20 + a2 * f00 + b1 * f12 + b2 * f11);
        sep.axis(t0 * c21 - t2 * c01, a0 * f21 + a2 * f01 + b0 * f12 + b2 * f10);
        sep.axis(t0 * c22 - t2 * c02, a0 * f22 + a2 * f02 + b0 * f11 + b1 * f10);
        sep.axis(t1 * c00 - t0 * c10, a0 * f10 + a1 * f00 + b1 * f22 + b2 * f21);
        sep.axis(t1 * c01 - t0 * c11, a0 * f11 + a1 * f01 + b0 * f22 + b2 * f20);
        sep.axis(t1 * c02 - t0 * c12, a0 * f12 + a1 * f02 + b0 * f21 + b1 * f20);
        sep.lanes(dist)
    }
}

impl Quad {
    /// [`Quad::overlap`] when every box here and `b` has its third axis on
    /// `+z` and its others in the x y plane (trees fitted `Fit::ZAligned`,
    /// at a pose that turns about z). The boxes' relative rotation is then a
    /// turn in the plane, and the 15 axes reduce to 5: each box's two in the
    /// plane, and z (the two boxes' third face normals coincide; an edge
    /// axis is z again, or one of the in-plane normals). Each of the five is
    /// the 15-axis test's own, with its zero terms left out: the same sums to
    /// the bit, so every lane this test separates (far or near) that one
    /// separates too.
    #[inline(always)]
    pub fn overlap_planar(&self, b: &WideBox) -> Lanes {
        let (d, dist) = self.offsets(b);
        let (x, y, a, bh) = (&self.axes, &b.axes, &self.half, &b.half);
        let eps = f32x4::splat(ROTATION_EPS);
        let mut sep = Separation::new(&d, a, bh);
        // Axis i of a box is (axes[3 i], axes[3 i + 1], 0).
        let (t0, t1) = (x[0] * d[0] + x[1] * d[1], x[3] * d[0] + x[4] * d[1]);
        let (c00, c01) = (x[0] * y[0] + x[1] * y[1], x[0] * y[3] + x[1] * y[4]);
        let (c10, c11) = (x[3] * y[0] + x[4] * y[1], x[3] * y[3] + x[4] * y[4]);
        let [f00, f01, f10, f11] = [c00, c01, c10, c11].map(|c| c.abs() + eps);
        let (a0, a1, a2, b0, b1, b2) = (a[0], a[1], a[2], bh[0], bh[1], bh[2]);
        // The lane boxes' normals in the plane, and z (`c22 = 1`, the other
        // entries with z are 0, `|0| + eps = eps`).
        sep.axis(t0, a0 + b0 * f00 + b1 * f01 + b2 * eps);
        sep.axis(t1, a1 + b0 * f10 + b1 * f11 + b2 * eps);
        sep.axis(d[2], a2 + b0 * eps + b1 * eps + b2 * (f32x4::splat(1.0) + eps));
        // The other box's normals in the plane.
        sep.axis(t0 * c00 + t1 * c10, b0 + a0 * f00 + a1 * f10 + a2 * eps);
        sep.axis(t0 * c01 + t1 * c11, b1 + a0 * f01 + a1 * f11 + a2 * eps);
        sep.lanes(dist)
    }
}

/// The lanes' verdicts so far, axis by axis: `far`, separated by more than
/// the slack (certainly separated), and `near`, separated in `f32` but
/// perhaps only by rounding.
struct Separation {
    far: f32x4,
    near: f32x4,
    tol: f32x4,
}

impl Separation {
    /// The slack for offsets `d` between boxes of half extents `a` and `b`.
    #[inline(always)]
    fn new(d: &[f32x4; 3], a: &[f32x4; 3], b: &[f32x4; 3]) -> Separation {
        let no = f32x4::splat(0.0).simd_gt(f32x4::splat(0.0));
        let tol =
            (d[0].abs() + d[1].abs() + d[2].abs() + a[0] + a[1] + a[2] + b[0] + b[1] + b[2]) * f32x4::splat(SLACK);
        Separation { far: no, near: no, tol }
    }

    /// One axis: the offset's projection `lhs` against the boxes' radii `rhs`.
    #[inline(always)]
    fn axis(&mut self, lhs: f32x4, rhs: f32x4) {
        let gap = lhs.abs() - rhs;
        self.far |= gap.simd_gt(self.tol);
        self.near |= gap.simd_gt(f32x4::splat(0.0));
    }

    #[inline(always)]
    fn all_far(&self) -> bool {
        self.far.all()
    }

    #[inline(always)]
    fn lanes(self, dist: [f32; 4]) -> Lanes {
        let (far, near) = (self.far.to_bitmask() & 0xf, self.near.to_bitmask() & 0xf);
        Lanes { overlap: !near & 0xf, unsure: near & !far, dist }
    }
}

/// What `Quad::overlap` found, lane by lane (bit `l` for lane `l`).
pub(crate) struct Lanes {
    /// Overlapping in `f32` on all 15 axes.
    pub overlap: u32,
    /// Separated in `f32`, but by less than rounding could account for: the
    /// `f64` test decides.
    pub unsure: u32,
    /// Squared distance between the lane's box centre and the other box's.
    pub dist: [f32; 4],
}

#[cfg(test)]
#[path = "quad_tests.rs"]
mod tests;
