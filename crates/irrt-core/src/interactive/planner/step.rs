//! One I-RRT iteration (Algorithm 2, steps 1–10; the module doc of
//! `planner` lists them): the user's iteration in three parts — prepare
//! (steps 1–4: `Fr`, `q_rand`, `q_near`), the walk (step 6, `Extender`),
//! finish (steps 6–7 and I-RRT's step 10) — so that a shared planner
//! (`parallel`) walks outside its lock; and `Fa` (steps 5, 8, 9).

use super::{IrrtPlanner, StepOutcome};
use crate::interactive::contact_sampler::{ContactProjector, CONTACT_EVERY};
use crate::interactive::labels::{com_weight, extension_cost, relative};
use crate::interactive::sampler::{SampleInput, Shot};
use crate::planner::extend::{Extension, ExtensionClass};
use crate::space::StateSpace;

impl IrrtPlanner {
    /// One I-RRT iteration (I-RRT-Connect: the computer's or the user's).
    pub fn step(&mut self) -> StepOutcome {
        let checks0 = self.problem.si.checks();
        self.iterations += 1;
        if self.bi.is_some() && self.computer_turn() {
            let outcome = self.computer_step();
            self.checks += self.problem.si.checks() - checks0;
            return outcome;
        }
        let si = self.problem.si.clone();
        let (shot, near, d_near) = self.prepare_user_step();
        if d_near == 0.0 {
            // A sample on a node (the goal drawn again, say) teaches nothing:
            // no extension, no label, not a collision.
            self.update_fa();
            self.checks += si.checks() - checks0;
            return StepOutcome { shot, class: ExtensionClass::Reached, near, new_node: None };
        }
        let ext = self.extender.extend(&si, self.tree.state(near), &self.q_rand, self.res.range, &mut self.q_new);
        let q_new = std::mem::take(&mut self.q_new);
        let mut outcome = self.finish_user_step(shot, near, ext, &q_new);
        self.q_new = q_new;
        self.slide_if_blocked(ext, near, &mut outcome);
        if let (Some(id), true) = (outcome.new_node, self.bi.is_some()) {
            self.join_from(id);
        }
        self.update_fa();
        self.checks += si.checks() - checks0;
        outcome
    }

    /// Steps 1–4 of the user's iteration (I-RRT's every one): `Fr`, `q_rand`
    /// (in `self.q_rand`) and `q_near` on the side the user leads: the shot,
    /// `q_near` and its distance (0: the sample is on a node).
    pub(in crate::interactive) fn prepare_user_step(&mut self) -> (Shot, u32, f64) {
        if self.bi.is_some() && self.user_moved {
            self.update_fa(); // the side nearest the user, before choosing on it
        }
        let side = self.bi.as_ref().map_or(0, |b| usize::from(b.user_side));
        let space = &self.problem.si.space;
        let fu: &[f64] = self.user.as_ref().map_or(&self.zero_fu, |u| &u.fu);
        self.forces.update_fr(self.live.alpha, fu, self.res.fu_unit, self.res.fa_saturation);
        let input = SampleInput {
            user: self.user.as_ref().map(|u| (&u.q[..], &self.forces.fu_n[..])),
            fr: &self.forces.fr,
            goal: if side == 0 { &self.problem.goal } else { &self.problem.start },
            sigma: self.live.sigma,
            stds: &self.stds,
            period: (self.config.uniform_period_min, self.live.period_max),
        };
        let shot = self.sampler.sample(&mut self.rng, space, &self.scale, &self.config, &input, &mut self.q_rand);
        let shot = self.contact_shot(shot);
        let (near, d_near) = self.choose_near(side);
        (shot, near, d_near)
    }

    /// The `contact` sampler: every `CONTACT_EVERY`-th shot onto the
    /// obstacles' surface, around the user or, with none, a blocked node.
    fn contact_shot(&mut self, shot: Shot) -> Shot {
        let Some(projector) = self.contact.as_mut() else { return shot };
        if !self.sampler.shots().is_multiple_of(CONTACT_EVERY) {
            return shot;
        }
        let si = &self.problem.si;
        match (shot, &self.user) {
            (Shot::Guided, Some(u)) => {
                projector.project(si, &u.q, &mut self.q_rand);
                shot
            }
            (Shot::Uniform, None) => {
                let Some(id) = ContactProjector::blocked_node(&mut self.rng, &self.tree, &self.stats) else {
                    return shot;
                };
                let centre = self.tree.state(id);
                self.sampler.gaussian_at(&mut self.rng, &si.space, &self.scale, &self.stds, centre, &mut self.q_rand);
                projector.project(si, centre, &mut self.q_rand);
                Shot::Guided
            }
            _ => shot,
        }
    }

    /// Steps 6 (its outcome) and 7, and I-RRT's step 10: the labels of
    /// `q_near`, the new node `q_new` unless the extension collided, the goal.
    pub(super) fn finish_user_step(&mut self, shot: Shot, near: u32, ext: Extension, q_new: &[f64]) -> StepOutcome {
        self.counts[ext.class as usize] += 1;
        self.stats[near as usize].record(ext.class, ext.covered);
        self.dirty.push(near);
        let mut new_node = None;
        if ext.class != ExtensionClass::Collision {
            let id = self.add_node(q_new, near, ext.class);
            new_node = Some(id);
            if self.bi.is_none() {
                self.try_goal(id, q_new);
            }
        }
        StepOutcome { shot, class: ext.class, near, new_node }
    }

    /// Step 4: the node of `side` of least `extension_cost` among the k nearest to `q_rand`.
    pub(in crate::interactive) fn choose_near(&mut self, side: usize) -> (u32, f64) {
        let space = &self.problem.si.space;
        if self.config.k <= 1 {
            return self.tree.nearest_on(side, &self.q_rand, space).unwrap_or((0, 0.0));
        }
        self.tree.k_nearest_on(side, &self.q_rand, self.config.k, space, &mut self.k_near);
        let cost = |&(id, d): &(u32, f64)| {
            extension_cost(d, self.stats[id as usize].collision_label(), self.config.collision_cost)
        };
        self.k_near.iter().copied().min_by(|a, b| cost(a).total_cmp(&cost(b))).unwrap_or((0, 0.0))
    }

    /// Step 10: the new node connects to the goal with a free motion.
    pub(super) fn try_goal(&mut self, id: u32, q_new: &[f64]) {
        let si = &self.problem.si;
        let d = si.space.distance(q_new, &self.problem.goal);
        if d <= self.problem.goal_threshold {
            self.goal_node = Some(id);
        } else if d <= self.res.range && self.motion.check_motion(si, q_new, &self.problem.goal) {
            let goal = self.problem.goal.clone(); // once, on success
            let g = self.add_node(&goal, id, ExtensionClass::Reached);
            self.goal_node = Some(g);
        }
    }

    /// Steps 5, 8, 9.
    pub(super) fn update_fa(&mut self) {
        let Some(u) = &self.user else {
            self.forces.clear();
            return;
        };
        let space = &self.problem.si.space;
        if self.user_moved {
            if let Some(bi) = &mut self.bi {
                bi.near_user(&self.tree, &u.q, self.config.p, space, &mut self.l_near);
            } else {
                self.tree.k_nearest(&u.q, self.config.p, space, &mut self.l_near);
            }
            self.user_moved = false;
        }
        self.fa_from_near_user();
    }

    /// Steps 8, 9 from `L_near` as it is.
    pub(super) fn fa_from_near_user(&mut self) {
        let Some(u) = &self.user else { return };
        let space = &self.problem.si.space;
        let (tree, stats, dist) = (&self.tree, &self.stats, &self.dist_goal);
        let goal_d = |id: u32| f64::from(dist[id as usize]);
        let lo = self.l_near.iter().map(|&(id, _)| goal_d(id)).fold(f64::INFINITY, f64::min);
        let hi = self.l_near.iter().map(|&(id, _)| goal_d(id)).fold(f64::NEG_INFINITY, f64::max);
        let neighbours = self.l_near.iter().map(|&(id, _)| {
            let w = com_weight(stats[id as usize].collision_label(), relative(goal_d(id), lo, hi));
            (tree.state(id), w)
        });
        self.forces.update_fa(space, &self.scale, &u.q, neighbours, self.config.fa_gain, self.res.fa_saturation);
    }
}
