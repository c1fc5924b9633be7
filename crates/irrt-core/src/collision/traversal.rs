//! Tree-against-tree query: is any robot triangle touching any environment
//! triangle?
//!
//! The simultaneous descent of RAPID / FCL (`collisionRecurse`): test two
//! boxes, and if they overlap split the larger one (FCL's `firstOverSecond`:
//! the robot node unless the environment node is the bigger or the robot
//! node is a leaf); test triangles when both are leaves; stop at the first
//! intersecting pair. Differences, all for speed, none changing the verdict:
//! an explicit stack instead of recursion; children boxes tested when pushed,
//! so only overlapping pairs are stacked; and of two overlapping child pairs
//! the one with the closer box centres is visited first, which finds a
//! contact sooner when there is one.
//!
//! Boxes are compared in the environment frame (robot boxes moved there),
//! triangles in the robot frame (environment triangles moved there, as FCL).

use std::cell::RefCell;

use nalgebra::{Matrix3, Vector3};

use super::bvh::{Bvh, Node};
use super::obb::{columns, overlap, Obb};
use super::pose::Pose;
use super::triangle;

/// A pair of node indices: (robot, environment).
type Pair = (u32, u32);

/// Stack depth served from an array on the call stack; deeper trees (odd
/// meshes) use a per-thread buffer that is allocated once and reused.
const INLINE_STACK: usize = 128;
const SKIP_LEAF_BOX: bool = false;

thread_local! {
    static DEEP_STACK: RefCell<Vec<Pair>> = const { RefCell::new(Vec::new()) };
}

/// Does `robot`, placed at (`rotation`, `translation`) in the environment
/// frame (`x_env = rotation * x_robot + translation`), intersect `env`?
/// Touching counts; an empty mesh never collides.
pub fn collide(robot: &Bvh, rotation: &Matrix3<f64>, translation: &Vector3<f64>, env: &Bvh) -> bool {
    collide_with_inline_stack(robot, rotation, translation, env, INLINE_STACK)
}

/// [`collide`], with the call-stack array used only up to `inline` pairs
/// (the tests pass 0 to exercise the per-thread buffer).
#[inline(always)]
pub(crate) fn collide_with_inline_stack(robot: &Bvh, rotation: &Matrix3<f64>, translation: &Vector3<f64>, env: &Bvh, inline: usize) -> bool {
    if robot.is_empty() || env.is_empty() {
        return false;
    }
    let query = Query { robot: &robot.nodes, env: &env.nodes, robot_tris: &robot.tris, env_tris: &env.tris, pose: Pose::new(rotation, translation) };
    // Each step down the pair tree leaves at most one sibling pair behind, and
    // a root-to-leaf pair path has fewer than depth(robot) + depth(env) steps.
    let need = robot.depth + env.depth + 1;
    if need <= inline.min(INLINE_STACK) {
        let mut stack = [(0, 0); INLINE_STACK];
        return query.run(&mut stack);
    }
    DEEP_STACK.with(|cell| match cell.try_borrow_mut() {
        Ok(mut stack) => {
            if stack.len() < need {
                stack.resize(need, (0, 0));
            }
            query.run(&mut stack)
        }
        // Unreachable (no query runs inside another), but stay correct anyway.
        Err(_) => query.run(&mut vec![(0, 0); need]),
    })
}

struct Query<'a> {
    robot: &'a [Node],
    env: &'a [Node],
    robot_tris: &'a [[Vector3<f64>; 3]],
    env_tris: &'a [[Vector3<f64>; 3]],
    pose: Pose,
}

impl Query<'_> {
    /// `stack` must hold `depth(robot) + depth(env) + 1` pairs.
    fn run(&self, stack: &mut [Pair]) -> bool {
        let root = (0, 0);
        if self.boxes_overlap(root).is_none() {
            return false;
        }
        if self.both_leaves(root) {
            return self.triangles_hit(root);
        }
        stack[0] = root;
        let mut top = 1;
        while top > 0 {
            top -= 1;
            let (r, e) = stack[top];
            let (rn, en) = (&self.robot[r as usize], &self.env[e as usize]);
            let split_robot = en.is_leaf() || (!rn.is_leaf() && rn.obb.size() > en.obb.size());
            // Both children are tested against the same node, so the part of
            // the relative transform that depends on it is computed once.
            let (a, b, da, db) = if split_robot {
                let c = rn.child;
                let (da, db) = self.robot_children_overlap(en, c);
                ((c, e), (c + 1, e), da, db)
            } else {
                let c = en.child;
                let (da, db) = self.env_children_overlap(rn, c);
                ((r, c), (r, c + 1), da, db)
            };
            let (near, far) = match (da, db) {
                (Some(da), Some(db)) if db < da => (b, Some(a)),
                (Some(_), Some(_)) => (a, Some(b)),
                (Some(_), None) => (a, None),
                (None, Some(_)) => (b, None),
                (None, None) => continue,
            };
            // Leaf pairs are settled at once, the nearer first; the others are
            // stacked with the nearer on top.
            let near_leaves = self.both_leaves(near);
            if near_leaves && self.triangles_hit(near) {
                return true;
            }
            if let Some(far) = far {
                if self.both_leaves(far) {
                    if self.triangles_hit(far) {
                        return true;
                    }
                } else {
                    stack[top] = far;
                    top += 1;
                }
            }
            if !near_leaves {
                stack[top] = near;
                top += 1;
            }
        }
        false
    }

    #[inline(always)]
    fn both_leaves(&self, (r, e): Pair) -> bool {
        self.robot[r as usize].is_leaf() && self.env[e as usize].is_leaf()
    }

    /// `None` if the boxes are separated, else the squared distance of their centres.
    fn boxes_overlap(&self, (r, e): Pair) -> Option<f64> {
        let (rb, eb) = (&self.robot[r as usize].obb, &self.env[e as usize].obb);
        let (y, center) = self.robot_box_in_env(rb);
        overlap(&columns(&eb.axes), &y, &(center - eb.center), &Vector3::zeros(), &eb.half, &rb.half)
    }

    /// A robot box's axes and centre in the environment frame.
    #[inline(always)]
    fn robot_box_in_env(&self, rb: &Obb) -> ([Vector3<f64>; 3], Vector3<f64>) {
        let r = &self.pose.rot;
        let y = [r * rb.axes.column(0), r * rb.axes.column(1), r * rb.axes.column(2)];
        (y, r * rb.center + self.pose.trans)
    }

    /// [`Self::boxes_overlap`] of robot nodes `c` and `c + 1` against the
    /// environment box `eb`, whose axes and centre are moved into the robot
    /// frame once for both.
    #[inline(always)]
    fn robot_children_overlap(&self, en: &Node, c: u32) -> (Option<f64>, Option<f64>) {
        let eb = &en.obb;
        let ri = &self.pose.inv_rot;
        let x = [ri * eb.axes.column(0), ri * eb.axes.column(1), ri * eb.axes.column(2)];
        let off = eb.axes.tr_mul(&(self.pose.trans - eb.center));
        let el = en.is_leaf();
        let test = |n: &Node| if SKIP_LEAF_BOX && el && n.is_leaf() { Some(0.0) } else { let rb = &n.obb; overlap(&x, &columns(&rb.axes), &rb.center, &off, &eb.half, &rb.half) };
        (test(&self.robot[c as usize]), test(&self.robot[c as usize + 1]))
    }

    /// [`Self::boxes_overlap`] of environment nodes `c` and `c + 1` against
    /// the robot box `rb`, moved to the environment frame once for both.
    #[inline(always)]
    fn env_children_overlap(&self, rn: &Node, c: u32) -> (Option<f64>, Option<f64>) {
        let rb = &rn.obb;
        let (y, center) = self.robot_box_in_env(rb);
        let zero = Vector3::zeros();
        let rl = rn.is_leaf();
        let test = |n: &Node| if SKIP_LEAF_BOX && rl && n.is_leaf() { Some(0.0) } else { let eb = &n.obb; overlap(&columns(&eb.axes), &y, &(center - eb.center), &zero, &eb.half, &rb.half) };
        (test(&self.env[c as usize]), test(&self.env[c as usize + 1]))
    }

    #[inline(always)]
    fn triangles_hit(&self, (r, e): Pair) -> bool {
        let p = &self.robot_tris[self.robot[r as usize].tri as usize];
        let q = self.pose.env_tri_to_robot(&self.env_tris[self.env[e as usize].tri as usize]);
        triangle::intersect(p, &q)
    }
}
