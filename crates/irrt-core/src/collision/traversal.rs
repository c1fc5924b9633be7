//! Tree-against-tree query: is any robot triangle touching any environment
//! triangle?
//!
//! The simultaneous descent of RAPID / FCL (`collisionRecurse`): test two
//! boxes, and if they overlap split the larger one (as FCL's
//! `firstOverSecond`: the robot node unless it is a leaf or the smaller —
//! by volume here, FCL compares `|half|^2`); test triangles when both are
//! leaves; stop at the first intersecting pair. Differences, all for speed,
//! none changing the verdict:
//! - an explicit stack instead of recursion, no allocation per query;
//! - a split goes two levels down the split tree at once: the up to four
//!   boxes there are tested against the other node's box in one 4-wide
//!   `f32` test (`quad.rs`; a box it cannot decide goes to the `f64` test),
//!   the nearest overlapping one (by box centre) is entered at once and the
//!   others are stacked, so a contact, if any, is found sooner;
//! - two leaves go straight to the triangle test, which rejects about as
//!   fast as a box test would;
//! - the last touching pair found on the thread is tested first: a planner's
//!   consecutive queries are near one another (along a motion, or a
//!   connect step), so a colliding one often touches by the same pair. The
//!   verdict cannot change: any pair of the two meshes touching is a
//!   collision, and the traversal would find one (maybe another). The
//!   indices are only checked to be in range, so a pair from other meshes
//!   costs one triangle test and nothing else;
//! - when both trees' boxes have their third axis on z (`Bvh::build_z_aligned`)
//!   and the pose only turns about z, the four-box tests use the 5 of the 15
//!   axes that are distinct then (`Quad::overlap_planar`);
//! - on an x86-64 CPU with AVX2 and FMA the query runs a copy compiled for
//!   them, chosen at run time (same arithmetic, so same verdicts).
//!
//! A split of the environment tree compares boxes in the environment frame
//! (robot boxes moved there, each once per query), a split of the robot tree
//! in the robot frame (the environment box moved there); triangles are
//! compared in the robot frame (environment triangles moved there, as FCL
//! does).

use nalgebra::{Matrix3, Vector3};

use super::bvh::{Bvh, Node};
use super::obb::{columns, overlap};
use super::pose::Pose;
use super::quad::{Quad, WideBox};
use super::scratch::{MovedBox, Pair, Scratch};
use super::triangle::{self, Prepared};
#[cfg(target_arch = "x86_64")]
use crate::cpu::has_x86_64_v3;

/// Stack depth served from an array on the call stack (trees this shallow
/// are the rule); deeper ones use the per-thread buffer.
const INLINE_STACK: usize = 192;

/// Does `robot`, placed at (`rotation`, `translation`) in the environment
/// frame (`x_env = rotation * x_robot + translation`), intersect `env`?
/// Touching counts; an empty mesh never collides; a pose with a non-finite
/// entry counts as colliding (never a false "free").
pub fn collide(robot: &Bvh, rotation: &Matrix3<f64>, translation: &Vector3<f64>, env: &Bvh) -> bool {
    collide_with_inline_stack(robot, rotation, translation, env, INLINE_STACK, false)
}

/// [`collide`], with the call-stack array used only up to `inline` pairs
/// (the tests pass 0 to exercise the per-thread buffer), and the portable
/// build forced when `portable` (the tests compare the two builds).
pub(crate) fn collide_with_inline_stack(
    robot: &Bvh,
    rotation: &Matrix3<f64>,
    translation: &Vector3<f64>,
    env: &Bvh,
    inline: usize,
    portable: bool,
) -> bool {
    if robot.is_empty() || env.is_empty() {
        return false;
    }
    if !rotation.iter().chain(translation.iter()).all(|v| v.is_finite()) {
        return true;
    }
    // A step down either tree (two levels of it, or one to a leaf) stacks at
    // most three pairs, and a root-to-leaves pair path has fewer than
    // depth(robot) + depth(env) steps.
    let need = 3 * (robot.depth + env.depth) + 1;
    let inline = need <= inline.min(INLINE_STACK);
    let pose = Pose::new(rotation, translation);
    let planar = robot.z_aligned && env.z_aligned && turns_about_z(rotation);
    Scratch::with(robot.nodes.len(), if inline { 0 } else { need }, |scratch| {
        #[cfg(target_arch = "x86_64")]
        if !portable && has_x86_64_v3() {
            // SAFETY: the CPU has every feature `search_x86_64_v3` is compiled for.
            return unsafe { search_x86_64_v3(robot, pose, env, scratch, inline, planar) };
        }
        #[cfg(not(target_arch = "x86_64"))]
        let _ = portable; // one build only
        search(robot, pose, env, scratch, inline, planar)
    })
}

/// Is `r` exactly a turn about z (what SE(2) poses are), so that it keeps
/// z-aligned boxes z-aligned to the last bit?
fn turns_about_z(r: &Matrix3<f64>) -> bool {
    r[(0, 2)] == 0.0 && r[(1, 2)] == 0.0 && r[(2, 0)] == 0.0 && r[(2, 1)] == 0.0 && r[(2, 2)] == 1.0
}

/// [`search`] compiled for x86-64-v3, chosen at run time so that one build
/// runs everywhere. Its arithmetic is the portable build's: Rust never fuses
/// a multiply and an add unless asked, so the verdicts are the same to the
/// bit (a test compares the two); the gain is the instruction set's
/// encodings (three-operand vector operations, `tzcnt`).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx,avx2,fma,bmi1,bmi2,lzcnt,popcnt")]
unsafe fn search_x86_64_v3(
    robot: &Bvh,
    pose: Pose,
    env: &Bvh,
    scratch: &mut Scratch,
    inline: bool,
    planar: bool,
) -> bool {
    search(robot, pose, env, scratch, inline, planar)
}

/// The query on this thread's buffers: the last touching pair first, then
/// the descent. Always inlined, so that each build above has its own copy.
#[inline(always)]
fn search(robot: &Bvh, pose: Pose, env: &Bvh, scratch: &mut Scratch, inline: bool, planar: bool) -> bool {
    let robot_tris = robot.prepared();
    if let Some((r, e)) = scratch.last_hit {
        if let (Some(p), Some(q)) = (robot_tris.get(r as usize), env.tris.get(e as usize)) {
            if triangle::intersect_prepared(p, &pose.env_tri_to_robot(q)) {
                return true;
            }
        }
    }
    let mut query = Query {
        robot: &robot.nodes,
        env: &env.nodes,
        robot_quads: &robot.quads,
        env_quads: &env.quads,
        robot_tris,
        env_tris: &env.tris,
        pose,
        moved: &mut scratch.moved,
        generation: scratch.generation,
        planar,
        hit: None,
    };
    let hit = if inline { query.run(&mut [(0, 0); INLINE_STACK]) } else { query.run(&mut scratch.stack) };
    if let Some((r, e)) = query.hit {
        scratch.last_hit = Some((robot.nodes[r as usize].tri, env.nodes[e as usize].tri));
    }
    hit
}

/// One query: both trees, the pose, and this thread's moved robot boxes.
struct Query<'a> {
    robot: &'a [Node],
    env: &'a [Node],
    robot_quads: &'a [Quad],
    env_quads: &'a [Quad],
    robot_tris: &'a [Prepared],
    env_tris: &'a [[Vector3<f64>; 3]],
    pose: Pose,
    moved: &'a mut [MovedBox],
    generation: u32,
    /// Every box z-aligned, in both frames: the four-box tests need 5 axes.
    planar: bool,
    /// The touching pair of leaves, once found.
    hit: Option<Pair>,
}

impl Query<'_> {
    /// `stack` must hold `3 (depth(robot) + depth(env)) + 1` pairs. Every
    /// stacked pair's boxes are known to overlap: the roots' are tested here,
    /// the others in their parent's four-box test. Always inlined (see
    /// [`search`]).
    #[inline(always)]
    fn run(&mut self, stack: &mut [Pair]) -> bool {
        if !self.both_leaves((0, 0)) && !self.boxes_overlap((0, 0)) {
            return false;
        }
        stack[0] = (0, 0);
        let mut top = 1;
        while top > 0 {
            top -= 1;
            let mut pair = stack[top];
            if self.both_leaves(pair) {
                if self.triangles_hit(pair) {
                    return true;
                }
                continue;
            }
            // `pair` overlaps and is not two leaves: dive.
            loop {
                let (r, e) = pair;
                let (rn, en) = (&self.robot[r as usize], &self.env[e as usize]);
                let split_robot = en.is_leaf() || (!rn.is_leaf() && rn.obb.cost() > en.obb.cost());
                // Two levels of the split tree at once: stack every box of
                // its quad that overlaps the other node's, and go on with the
                // nearest.
                let (quad, wide) = if split_robot {
                    (&self.robot_quads[rn.tri as usize], self.env_box_in_robot_frame(e))
                } else {
                    let moved = self.moved_box(r);
                    (&self.env_quads[en.tri as usize], WideBox::new(&moved.axes, &moved.center, &rn.obb.half))
                };
                let lanes = if self.planar { quad.overlap_planar(&wide) } else { quad.overlap(&wide) };
                let (mut mask, dist) = (lanes.overlap, lanes.dist);
                let with = |l: usize| if split_robot { (quad.entry[l], e) } else { (r, quad.entry[l]) };
                let mut unsure = lanes.unsure;
                while unsure != 0 {
                    let l = unsure.trailing_zeros() as usize;
                    if self.boxes_overlap(with(l)) {
                        mask |= 1 << l;
                    }
                    unsure &= unsure - 1;
                }
                if mask == 0 {
                    break;
                }
                let mut best = mask.trailing_zeros() as usize;
                let mut rest = mask & (mask - 1);
                while rest != 0 {
                    let l = rest.trailing_zeros() as usize;
                    if dist[l] < dist[best] {
                        best = l;
                    }
                    rest &= rest - 1;
                }
                mask &= !(1 << best);
                while mask != 0 {
                    let l = mask.trailing_zeros() as usize;
                    stack[top] = with(l);
                    top += 1;
                    mask &= mask - 1;
                }
                let next = with(best);
                if self.both_leaves(next) {
                    if self.triangles_hit(next) {
                        return true;
                    }
                    break;
                }
                pair = next;
            }
        }
        false
    }

    #[inline(always)]
    fn both_leaves(&self, (r, e): Pair) -> bool {
        self.robot[r as usize].is_leaf() && self.env[e as usize].is_leaf()
    }

    /// Robot node `r`'s box in the environment frame, moved once per query.
    #[inline(always)]
    fn moved_box(&mut self, r: u32) -> MovedBox {
        let slot = &mut self.moved[r as usize];
        if slot.generation != self.generation {
            let (m, rb) = (&self.pose.rot, &self.robot[r as usize].obb);
            *slot = MovedBox {
                generation: self.generation,
                axes: [m * rb.axes.column(0), m * rb.axes.column(1), m * rb.axes.column(2)],
                center: m * rb.center + self.pose.trans,
            };
        }
        *slot
    }

    /// Environment node `e`'s box in the robot frame, for the robot's quads.
    #[inline(always)]
    fn env_box_in_robot_frame(&self, e: u32) -> WideBox {
        let b = &self.env[e as usize].obb;
        let m = &self.pose.inv_rot;
        let axes = [m * b.axes.column(0), m * b.axes.column(1), m * b.axes.column(2)];
        WideBox::new(&axes, &self.pose.env_to_robot(&b.center), &b.half)
    }

    /// Do the two nodes' boxes overlap? Tested in the environment frame.
    #[inline(always)]
    fn boxes_overlap(&mut self, (r, e): Pair) -> bool {
        let moved = self.moved_box(r);
        let (rb, eb) = (&self.robot[r as usize].obb, &self.env[e as usize].obb);
        overlap(&columns(&eb.axes), &moved.axes, &(moved.center - eb.center), &eb.half, &rb.half)
    }

    #[inline(always)]
    fn triangles_hit(&mut self, (r, e): Pair) -> bool {
        let p = &self.robot_tris[self.robot[r as usize].tri as usize];
        let q = self.pose.env_tri_to_robot(&self.env_tris[self.env[e as usize].tri as usize]);
        let hit = triangle::intersect_prepared(p, &q);
        if hit {
            self.hit = Some((r, e));
        }
        hit
    }
}

#[cfg(test)]
mod tests {
    use super::turns_about_z;
    use nalgebra::{Matrix3, Rotation3};

    /// Every SE(2) pose takes the 5-axis test; a rotation that tilts z, by however little, does not.
    #[test]
    fn only_turns_about_z_take_the_planar_test() {
        for angle in [0.0, 1e-300, 0.3, -2.9, std::f64::consts::PI] {
            let (sn, cs) = f64::sin_cos(angle);
            assert!(turns_about_z(&Matrix3::new(cs, -sn, 0.0, sn, cs, 0.0, 0.0, 0.0, 1.0)), "{angle}");
        }
        assert!(turns_about_z(&Matrix3::identity()));
        assert!(!turns_about_z(&Rotation3::from_euler_angles(1e-9, 0.0, 0.4).into_inner()));
        assert!(!turns_about_z(&Rotation3::from_euler_angles(0.0, 0.2, 0.0).into_inner()));
    }
}
