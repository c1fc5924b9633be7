//! Sliding extensions, with the `contact` sampler (issue 14's "sliding
//! along the obstacle surface"; the insertion and sliding operations of
//! I-RRT-C, Blin, Taïx, Fillatreau and Fourquet, IROS 2016).
//!
//! A hand guiding a part along a slot or into a hole is never within the
//! clearance (0.06 mm in `peg-slide`): the user's poses collide, and an
//! extension towards one stops at the first contact, often at its first
//! step. What jams the part is mostly the pose's error across the slot and
//! its orientation, not its direction of travel. So when the extension of
//! a shot around a user whose own pose collides (a hand pressing the part
//! into an obstacle) stops short (Obstacle or Collision), it goes on from
//! the last free node by **translation only** (the node's orientation
//! kept), towards the sample's position, in up to `SLIDE_LEGS` straight
//! legs. (Sliding every blocked extension made bugtrap's iterations 20×
//! dearer.)
//!
//! ```text
//! at = the extension's new node (or q_near when it collided at once)
//! repeat SLIDE_LEGS times:
//!     d   = position(q_rand) − position(at), less its part into each normal met
//!     walk at → at + d (orientation of at), at the validation resolution
//!     the last free state, if any, becomes a node (parent: at), and at = it
//!     reached → stop
//!     n   = the contact normal at `at`: its closest points' direction,
//!           environment to robot (one distance query)
//! ```
//!
//! Every edge is a straight motion checked like any other; nothing random
//! is drawn, so a resumed session continues bit for bit. Measured in
//! docs/contact-sampling.md.

use super::{IrrtPlanner, StepOutcome};
use crate::interactive::sampler::Shot;
use crate::planner::extend::{Extension, ExtensionClass};
use crate::space::StateSpace;

/// Legs of one slide (a part in a slot meets a wall, then the one across).
pub const SLIDE_LEGS: usize = 3;

impl IrrtPlanner {
    /// After a user iteration's extension `ext` from `near`: the slide, when
    /// the contact sampler is on, the shot was around a user whose pose
    /// collides (a hand pressing the part into an obstacle) and `ext`
    /// stopped short; `outcome.new_node` becomes the slide's last node.
    pub(super) fn slide_if_blocked(&mut self, ext: Extension, near: u32, outcome: &mut StepOutcome) {
        if self.contact.is_none() || ext.class == ExtensionClass::Reached || outcome.shot != Shot::Guided {
            return;
        }
        let Some(user) = &self.user else { return };
        if self.problem.si.is_valid(&user.q) {
            return;
        }
        if let Some(id) = self.slide(outcome.new_node.unwrap_or(near)) {
            outcome.new_node = Some(id);
        }
    }

    fn slide(&mut self, from: u32) -> Option<u32> {
        let si = self.problem.si.clone();
        // The position's coordinates lead the state (x, y[, z]); SE(2) and
        // SE(3) only: in a vector space a translation is the whole motion.
        let k = si.space.bounds().len();
        let n = si.space.state_len();
        let rigid = si.checker().as_rigid_body()?;
        if k >= n || k > 3 {
            return None;
        }
        let mut normals = [[0.0; 3]; SLIDE_LEGS - 1];
        let (mut at, mut last) = (from, None);
        let mut start = vec![0.0; n];
        let mut target = vec![0.0; n];
        let mut out = vec![0.0; n];
        // Leg `leg` has met `leg` normals.
        for leg in 0..SLIDE_LEGS {
            start.copy_from_slice(self.tree.state(at));
            let mut d = [0.0; 3];
            for i in 0..k {
                d[i] = self.q_rand[i] - start[i];
            }
            // Twice over: removing one normal's part may add another's.
            for _ in 0..2 {
                for nrm in &normals[..leg] {
                    let dn: f64 = (0..k).map(|i| d[i] * nrm[i]).sum();
                    if dn < 0.0 {
                        (0..k).for_each(|i| d[i] -= dn * nrm[i]);
                    }
                }
            }
            if d.iter().all(|&v| v == 0.0) {
                break; // nothing left to slide by (a node there would repeat `at`)
            }
            target.copy_from_slice(&start);
            (0..k).for_each(|i| target[i] += d[i]);
            let walk = self.extender.extend(&si, &start, &target, self.res.range, &mut out);
            if walk.class != ExtensionClass::Collision {
                let id = self.add_node(&out, at, walk.class);
                if self.bi.is_none() {
                    self.try_goal(id, &out);
                }
                (at, last) = (id, Some(id));
            }
            if walk.class == ExtensionClass::Reached || leg + 1 == SLIDE_LEGS || self.goal_node.is_some() {
                break;
            }
            let s = rigid.separation(self.tree.state(at))?;
            let w = s.robot_point - s.env_point;
            let len = (0..k).map(|i| w[i] * w[i]).sum::<f64>().sqrt();
            if len.is_nan() || len <= 0.0 {
                break;
            }
            (0..k).for_each(|i| normals[leg][i] = w[i] / len);
        }
        last
    }
}

#[cfg(test)]
mod tests {
    use crate::collision::TriMesh;
    use crate::interactive::config::{IrrtConfig, SamplerKind};
    use crate::interactive::planner::IrrtPlanner;
    use crate::planner::extend::{Extension, ExtensionClass};
    use crate::problem::Problem;
    use crate::rigid_body::RigidBodySpace;
    use crate::space::Bounds;

    /// The 12 triangles of the box `lo..hi`.
    fn cuboid(lo: [f64; 3], hi: [f64; 3], v: &mut Vec<[f64; 3]>, t: &mut Vec<[u32; 3]>) {
        let b = v.len() as u32;
        for i in 0..8 {
            v.push([[lo[0], hi[0]][i & 1], [lo[1], hi[1]][(i >> 1) & 1], [lo[2], hi[2]][(i >> 2) & 1]]);
        }
        for f in [[0, 1, 3, 2], [4, 6, 7, 5], [0, 4, 5, 1], [2, 3, 7, 6], [0, 2, 6, 4], [1, 5, 7, 3]] {
            t.push([b + f[0], b + f[1], b + f[2]]);
            t.push([b + f[0], b + f[2], b + f[3]]);
        }
    }

    /// A unit cube in a channel along x, 0.05 of play either side in y and
    /// above its floor.
    fn channel() -> Problem {
        let (mut rv, mut rt, mut ev, mut et) = (vec![], vec![], vec![], vec![]);
        cuboid([-0.5; 3], [0.5; 3], &mut rv, &mut rt);
        cuboid([-6.0, -2.0, -1.5], [6.0, 2.0, -0.55], &mut ev, &mut et);
        cuboid([-6.0, 0.55, -0.55], [6.0, 2.0, 1.0], &mut ev, &mut et);
        cuboid([-6.0, -2.0, -0.55], [6.0, -0.55, 1.0], &mut ev, &mut et);
        let bounds = Bounds::new(vec![-5.0, -1.0, -1.0], vec![5.0, 1.0, 1.0]);
        let start = vec![-4.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0];
        let goal = vec![4.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0];
        Problem::rigid_body(RigidBodySpace::Se3, bounds, TriMesh::new(rv, rt), TriMesh::new(ev, et), start, goal)
            .resolution(0.001)
            .build()
            .unwrap()
    }

    /// A range short of the goal from the channel's first half (no goal
    /// join ends a slide early).
    fn planner(sampler: SamplerKind) -> IrrtPlanner {
        IrrtPlanner::new(channel(), IrrtConfig { sampler, range: Some(6.0), ..IrrtConfig::default() }).unwrap()
    }

    /// A sample off the channel's axis and turned (a hand's pose, colliding):
    /// the slide keeps the root's orientation, loses the part into the wall
    /// and goes on along the channel; every edge is a free straight motion.
    #[test]
    fn a_blocked_extension_slides_along_the_wall() {
        let mut p = planner(SamplerKind::Contact);
        let (s, c) = (0.05f64.sin(), 0.05f64.cos());
        p.q_rand = vec![2.0, 0.4, 0.1, 0.0, 0.0, s, c];
        assert!(!p.problem.si.is_valid(&p.q_rand));
        let last = p.slide(0).expect("a slide");
        let si = p.problem.si.clone();
        let q = p.tree.state(last).to_vec();
        assert!(q[0] > 1.9, "along the channel: {q:?}");
        assert_eq!(&q[3..], &p.tree.state(0)[3..], "orientation kept");
        // The root, a node a leg, and maybe the goal joined from the last.
        assert!((2..=2 + super::SLIDE_LEGS).contains(&p.tree.len()), "{} nodes", p.tree.len());
        for id in 1..p.tree.len() as u32 {
            let parent = p.tree.parent(id);
            let edge = [p.tree.state(parent), p.tree.state(id)].concat();
            assert!(crate::path::validate_path(&si, &edge).is_ok(), "edge {parent} -> {id}");
        }
    }

    /// Only after a blocked extension of a guided shot, with the contact
    /// sampler, and while the user's pose collides.
    #[test]
    fn only_a_pressing_users_blocked_extensions_slide() {
        use crate::interactive::sampler::Shot;
        use crate::interactive::user::UserInput;
        let blocked = Extension { class: ExtensionClass::Collision, covered: 0.0 };
        let reached = Extension { class: ExtensionClass::Reached, covered: 1.0 };
        let pressing = [0.0, 0.3, 0.0, 0.0, 0.0, 0.0, 1.0];
        let free = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0];
        for (sampler, ext, shot, user, slides) in [
            (SamplerKind::Contact, blocked, Shot::Guided, Some(pressing), true),
            (SamplerKind::Contact, reached, Shot::Guided, Some(pressing), false),
            (SamplerKind::Contact, blocked, Shot::Uniform, Some(pressing), false),
            (SamplerKind::Contact, blocked, Shot::Guided, Some(free), false),
            (SamplerKind::Contact, blocked, Shot::Guided, None, false),
            (SamplerKind::Irrt, blocked, Shot::Guided, Some(pressing), false),
        ] {
            let mut p = planner(sampler);
            p.user = user.map(|q| UserInput { q: q.to_vec(), fu: vec![0.0; 6] });
            p.q_rand = vec![2.0, 0.4, 0.0, 0.0, 0.0, 0.0, 1.0];
            let mut outcome = super::StepOutcome { shot, class: ext.class, near: 0, new_node: None };
            p.slide_if_blocked(ext, 0, &mut outcome);
            let case = format!("{sampler:?} {ext:?} {shot:?} {user:?}");
            assert_eq!(outcome.new_node.is_some(), slides, "{case}");
            assert_eq!(p.tree.len() > 1, slides, "{case}");
        }
    }
}
