//! Tree-against-tree distance queries: the minimum separation with its
//! witness points, and the tolerance query "closer than d?".
//!
//! Branch and bound over pairs of nodes (PQP's and FCL's `distanceRecurse`):
//! a pair whose RSS lower bound is not below the best distance found so far
//! is pruned; otherwise the larger node is split. FCL searches depth first,
//! the child pair of smaller bound first; the minimum distance here is
//! searched best first instead (a priority queue on the bound: only pairs
//! whose bound is below the final distance are expanded — on alpha-1.5 40 %
//! fewer bounds and 60 % fewer triangle pairs than depth first), and it
//! stops at distance 0 (touching: nothing can be closer). Two inner nodes
//! of similar size are split together, and a child pair of two triangles
//! gets its distance at once instead of a bound. The tolerance
//! query wants any pair closer than d, not the closest: depth first, closer
//! child first, stopping at the first.
//!
//! RSSs are compared in the environment frame (robot ones moved there once
//! per query and cached), triangles in the robot frame with the environment
//! triangle moved there, as FCL does, so both see the same numbers.

use std::cell::RefCell;
use std::cmp::Reverse;
use std::collections::BinaryHeap;

use nalgebra::{Matrix3, Vector3};

use super::super::pose::Pose;
use super::rss::{lower_bound, Rss, REFINE_STEPS};
use super::tree::DistanceTree;
use super::tri_distance::{triangle_distance, Closest};

/// The minimum distance between robot and environment at a pose and where
/// it is attained, in the environment frame. When they touch, `distance`
/// is 0 and the points are those of the touching triangles' closest-point
/// computation (not an intersection point).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Separation {
    pub distance: f64,
    pub robot_point: Vector3<f64>,
    pub env_point: Vector3<f64>,
}

/// Per-thread buffers: moved robot RSSs (stamped with their query), the
/// stack and the queue.
struct Scratch {
    generation: u32,
    moved: Vec<(u32, Rss)>,
    queues: Queues,
}

struct Queues {
    stack: Vec<(u32, u32, f64)>,
    heap: BinaryHeap<Reverse<Entry>>,
}

impl Scratch {
    const fn new() -> Scratch {
        Scratch { generation: 0, moved: Vec::new(), queues: Queues { stack: Vec::new(), heap: BinaryHeap::new() } }
    }
}

thread_local! {
    static SCRATCH: RefCell<Scratch> = const { RefCell::new(Scratch::new()) };
}

struct Query<'a> {
    robot: &'a DistanceTree,
    env: &'a DistanceTree,
    pose: Pose,
    generation: u32,
    moved: &'a mut Vec<(u32, Rss)>,
    /// GJK steps a bound may spend (`rss::lower_bound`).
    refine: usize,
}

impl Query<'_> {
    /// The RSS lower bound of a pair, the robot's RSS moved to the
    /// environment frame once per query.
    #[inline(always)]
    fn bound(&mut self, r: u32, e: u32, limit: f64) -> f64 {
        let slot = &mut self.moved[r as usize];
        if slot.0 != self.generation {
            *slot = (self.generation, self.robot.nodes[r as usize].rss.moved(&self.pose.rot, &self.pose.trans));
        }
        lower_bound(&slot.1, &self.env.nodes[e as usize].rss, limit, self.refine)
    }

    /// Squared distance and closest points (robot frame) of two leaves.
    #[inline(always)]
    fn leaves(&self, r: u32, e: u32) -> Closest {
        let p = &self.robot.tris[self.robot.nodes[r as usize].tri as usize];
        let q = self.pose.env_tri_to_robot(&self.env.tris[self.env.nodes[e as usize].tri as usize]);
        triangle_distance(p, &q)
    }

    /// The larger node of a non-leaf pair is split: its two child pairs.
    #[inline(always)]
    fn children(&self, r: u32, e: u32) -> [(u32, u32); 2] {
        let (rn, en) = (&self.robot.nodes[r as usize], &self.env.nodes[e as usize]);
        if en.is_leaf() || (!rn.is_leaf() && rn.rss.size() > en.rss.size()) {
            [(rn.child, e), (rn.child + 1, e)]
        } else {
            [(r, en.child), (r, en.child + 1)]
        }
    }

    #[inline(always)]
    fn both_leaves(&self, r: u32, e: u32) -> bool {
        self.robot.nodes[r as usize].is_leaf() && self.env.nodes[e as usize].is_leaf()
    }

    /// The closest leaf pair: best first (the pair of least bound is
    /// expanded next, so only pairs whose bound is below the final distance
    /// are ever expanded).
    fn nearest(&mut self, heap: &mut BinaryHeap<Reverse<Entry>>, limit: f64) -> Option<Closest> {
        let mut best: Option<Closest> = None;
        let mut best_d = limit;
        heap.clear();
        let mut next = Some(Entry::new(self.bound(0, 0, best_d), 0, 0));
        // `next`: the pair to expand, taken from the queue or, when a child's
        // bound is still the least, straight from its expansion (no queue
        // round trip on the way down).
        while let Some(entry) = next.take().or_else(|| heap.pop().map(|Reverse(e)| e)) {
            let (b, r, e) = entry.get();
            if b >= best_d {
                // From the queue (a kept child is always below `best_d`):
                // every other queued pair's bound is at least this one's.
                break;
            }
            if self.both_leaves(r, e) {
                let c = self.leaves(r, e);
                let d = c.dd.sqrt();
                if d < best_d {
                    best_d = d;
                    best = Some(c);
                    if d == 0.0 {
                        break;
                    }
                }
                continue;
            }
            let (rn, en) = (&self.robot.nodes[r as usize], &self.env.nodes[e as usize]);
            let mut kids = [(0u32, 0u32, f64::INFINITY); 4];
            // Two inner nodes within 8x of each other across (`size` is
            // squared) are split together: four child pairs at once, fewer
            // pairs and queue entries on the way down (alpha-1.5 up to twice
            // as fast); a node far smaller than the other is left whole
            // (splitting it too made cubicles, a 40-triangle robot, 3x slower;
            // within 2x only lost alpha's gain).
            let (rs, es) = (rn.rss.size(), en.rss.size());
            let count = if !rn.is_leaf() && !en.is_leaf() && rs <= 64.0 * es && es <= 64.0 * rs {
                let (rc, ec) = (rn.child, en.child);
                kids[0] = (rc, ec, 0.0);
                kids[1] = (rc, ec + 1, 0.0);
                kids[2] = (rc + 1, ec, 0.0);
                kids[3] = (rc + 1, ec + 1, 0.0);
                4
            } else {
                let [p, q] = self.children(r, e);
                kids[0] = (p.0, p.1, 0.0);
                kids[1] = (q.0, q.1, 0.0);
                2
            };
            for k in kids.iter_mut().take(count) {
                if self.both_leaves(k.0, k.1) {
                    // Two triangles: their distance at once, no bound and no
                    // queue entry.
                    let c = self.leaves(k.0, k.1);
                    let d = c.dd.sqrt();
                    if d < best_d {
                        best_d = d;
                        best = Some(c);
                        if d == 0.0 {
                            return best;
                        }
                    }
                    k.2 = f64::INFINITY;
                } else {
                    k.2 = self.bound(k.0, k.1, best_d);
                }
            }
            let kids = &mut kids[..count];
            kids.sort_unstable_by(|x, y| x.2.total_cmp(&y.2));
            for &(p, q, b) in kids.iter().skip(1) {
                if b < best_d {
                    heap.push(Reverse(Entry::new(b, p, q)));
                }
            }
            let (p, q, bn) = kids[0];
            if bn < best_d {
                let least = heap.peek().is_none_or(|Reverse(top)| bn <= top.get().0);
                if least {
                    next = Some(Entry::new(bn, p, q));
                } else {
                    heap.push(Reverse(Entry::new(bn, p, q)));
                }
            }
        }
        best
    }

    /// A leaf pair closer than `limit`, if any: depth first, the child pair
    /// of smaller bound first, stopping at the first one found.
    fn any_closer(&mut self, stack: &mut Vec<(u32, u32, f64)>, limit: f64) -> Option<Closest> {
        stack.clear();
        stack.push((0, 0, self.bound(0, 0, limit)));
        while let Some((r, e, b)) = stack.pop() {
            if b >= limit {
                continue;
            }
            if self.both_leaves(r, e) {
                let c = self.leaves(r, e);
                if c.dd.sqrt() < limit {
                    return Some(c);
                }
                continue;
            }
            let [p, q] = self.children(r, e);
            let (bp, bq) = (self.bound(p.0, p.1, limit), self.bound(q.0, q.1, limit));
            let ((near, bn), (far, bf)) = if bq < bp { ((q, bq), (p, bp)) } else { ((p, bp), (q, bq)) };
            if bf < limit {
                stack.push((far.0, far.1, bf));
            }
            if bn < limit {
                stack.push((near.0, near.1, bn));
            }
        }
        None
    }
}

/// A queued pair ordered by its bound (non-negative, so its bits order as it does).
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
struct Entry(u64, u32, u32);

impl Entry {
    #[inline(always)]
    fn new(bound: f64, r: u32, e: u32) -> Entry {
        Entry(bound.to_bits(), r, e)
    }

    #[inline(always)]
    fn get(self) -> (f64, u32, u32) {
        (f64::from_bits(self.0), self.1, self.2)
    }
}

fn with_query<R>(
    robot: &DistanceTree,
    rotation: &Matrix3<f64>,
    translation: &Vector3<f64>,
    env: &DistanceTree,
    refine: usize,
    f: impl FnOnce(&mut Query<'_>, &mut Queues) -> R,
) -> R {
    let run = |s: &mut Scratch| {
        s.generation = s.generation.wrapping_add(1);
        if s.generation == 0 {
            s.moved.iter_mut().for_each(|m| m.0 = 0);
            s.generation = 1;
        }
        if s.moved.len() < robot.nodes.len() {
            s.moved.resize(robot.nodes.len(), (0, robot.nodes[0].rss));
        }
        let mut q = Query {
            robot,
            env,
            pose: Pose::new(rotation, translation),
            generation: s.generation,
            moved: &mut s.moved,
            refine,
        };
        f(&mut q, &mut s.queues)
    };
    SCRATCH.with(|cell| match cell.try_borrow_mut() {
        Ok(mut s) => run(&mut s),
        Err(_) => run(&mut Scratch::new()),
    })
}

/// The minimum distance between `robot` at (`rotation`, `translation`)
/// (`x_env = rotation·x_robot + translation`) and `env`, with its witness
/// points; `None` when a mesh is empty or the pose is not finite.
pub fn distance(
    robot: &DistanceTree,
    rotation: &Matrix3<f64>,
    translation: &Vector3<f64>,
    env: &DistanceTree,
) -> Option<Separation> {
    distance_below(robot, rotation, translation, env, f64::INFINITY)
}

/// [`distance`] when it is below `limit`, else `None`: the search starts
/// from `limit` and prunes every pair whose bound reaches it, so far poses
/// cost little (the contact force's band query).
pub fn distance_below(
    robot: &DistanceTree,
    rotation: &Matrix3<f64>,
    translation: &Vector3<f64>,
    env: &DistanceTree,
    limit: f64,
) -> Option<Separation> {
    if robot.is_empty() || env.is_empty() || !rotation.iter().chain(translation.iter()).all(|v| v.is_finite()) {
        return None;
    }
    // A search limited to a band meets mostly pairs near contact, where the
    // cheap bound is loose: there GJK refinement pays (callgrind on the
    // contact force's near-contact poses: alpha-1.5 −11 %, its slowest 5 %
    // −42 %, the silencer's slowest −7 %). From infinity it does not: on
    // near-contact poses alpha-1.5 −10 % but Home +4 %, cubicles +7 %; nor in
    // the depth-first tolerance query (alpha-1.5 +1 %).
    let refine = if limit.is_finite() { REFINE_STEPS } else { 0 };
    let c = with_query(robot, rotation, translation, env, refine, |q, b| q.nearest(&mut b.heap, limit))?;
    Some(Separation {
        distance: c.dd.sqrt(),
        robot_point: rotation * c.p + translation,
        env_point: rotation * c.q + translation,
    })
}

/// Is some robot triangle closer than `tolerance` to some environment
/// triangle (touching included)? Stops at the first such pair. Empty
/// meshes are never close; a non-finite pose always is (as in `collide`).
/// A tolerance of 0 asks nothing (use `collide` for contact).
pub fn closer_than(
    robot: &DistanceTree,
    rotation: &Matrix3<f64>,
    translation: &Vector3<f64>,
    env: &DistanceTree,
    tolerance: f64,
) -> bool {
    if robot.is_empty() || env.is_empty() {
        return false;
    }
    if !rotation.iter().chain(translation.iter()).all(|v| v.is_finite()) {
        return true;
    }
    with_query(robot, rotation, translation, env, 0, |q, b| q.any_closer(&mut b.stack, tolerance)).is_some()
}
