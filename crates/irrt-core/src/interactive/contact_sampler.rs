//! The `contact` sampler: samples on the obstacles' surface, for insertion
//! and sliding (the contact space of I-RRT-C, Blin, Taïx, Fillatreau and
//! Fourquet, IROS 2016; the paper's §VIII asks for contact perception).
//!
//! ```text
//! centre = q_user                      (a user is present)
//!        | the most blocked of 4 nodes (no user: a tournament on the collision label, §V-C)
//! q      = MAG sample around centre    (σ, as `mag`)
//! every CONTACT_EVERY-th shot: q moves onto the surface on the ray centre → q:
//!     centre free, q in collision → bisect [centre, q]
//!     centre free, q free         → look along the ray (2×, 4× the offset,
//!                                   then −1×, −2×, −4×) for a collision, then bisect
//!     centre in collision, q free → bisect [q, centre]
//!   to the validation resolution, keeping the free end
//! the other shots: `mag+cs` (the force-dependent uniform shot included)
//! ```
//!
//! A projected sample is free and within one validation step of an
//! obstacle: its clearance lies in the contact band [0, δ] with δ the
//! longest valid segment, found with collision checks alone (no distance
//! query per sample). Successive samples around a user pressing on a
//! surface lie along it, so the extensions between them slide; and an
//! extension towards a user whose own pose collides, stopped short, goes on
//! by translation along the surface (`planner/slide.rs`). With no
//! user the centres are the nodes whose extensions collide most: the
//! sampler feeds the passages the tree is stuck at. Both the centre's
//! choice and the projection draw only from the planner's random stream
//! and the saved labels, so a resumed session continues bit for bit.

use super::labels::NodeStats;
use crate::planner::Tree;
use crate::rng::Rng;
use crate::space::{Space, StateSpace};
use crate::validity::SpaceInformation;

/// One shot in this many is moved onto the surface (the others are `mag+cs`'s).
pub const CONTACT_EVERY: u64 = 2;
/// Nodes drawn for the no-user centre; the one with the highest collision label wins.
const TOURNAMENT: usize = 4;
/// Where on the ray the surface is looked for beyond a free sample, in
/// multiples of its offset: ahead, then behind the centre (a sample drawn
/// away from the surface the user presses on).
const REACH: [f64; 5] = [2.0, 4.0, -1.0, -2.0, -4.0];

/// Scratch for projecting samples onto the surface.
pub struct ContactProjector {
    free: Vec<f64>,
    hit: Vec<f64>,
    mid: Vec<f64>,
}

impl ContactProjector {
    pub fn new(space: &Space) -> Self {
        let n = space.state_len();
        ContactProjector { free: vec![0.0; n], hit: vec![0.0; n], mid: vec![0.0; n] }
    }

    /// The centre of a no-user contact sample: of `TOURNAMENT` nodes drawn
    /// uniformly, the one with the highest collision label (ties: the first).
    pub fn blocked_node(rng: &mut Rng, tree: &Tree, stats: &[NodeStats]) -> Option<u32> {
        let n = tree.len().min(stats.len());
        if n == 0 {
            return None;
        }
        let mut best: Option<(u32, f64)> = None;
        for _ in 0..TOURNAMENT {
            let id = rng.below(n) as u32;
            let label = stats[id as usize].collision_label();
            if best.is_none_or(|(_, l)| label > l) {
                best = Some((id, label));
            }
        }
        best.map(|(id, _)| id)
    }

    /// Moves `q`, a sample around `centre`, onto the first obstacle surface
    /// on the ray from `centre` through it (module doc). False, and `q`
    /// unchanged, when there is no surface within reach or both ends collide.
    pub fn project(&mut self, si: &SpaceInformation, centre: &[f64], q: &mut [f64]) -> bool {
        let space = &si.space;
        let (centre_free, q_free) = (si.is_valid(centre), si.is_valid(q));
        match (centre_free, q_free) {
            (true, false) => {
                self.free.copy_from_slice(centre);
                self.hit.copy_from_slice(q);
            }
            (false, true) => {
                self.free.copy_from_slice(q);
                self.hit.copy_from_slice(centre);
            }
            (true, true) => {
                // Along the ray: the interpolation extrapolated past 1, then before 0.
                let found = REACH.iter().any(|&t| {
                    space.interpolate(centre, q, t, &mut self.mid);
                    space.enforce_bounds(&mut self.mid);
                    !si.is_valid(&self.mid)
                });
                if !found {
                    return false;
                }
                self.free.copy_from_slice(q);
                self.hit.copy_from_slice(&self.mid);
            }
            (false, false) => return false,
        }
        let step = si.longest_valid_segment();
        while space.distance(&self.free, &self.hit) > step {
            space.interpolate(&self.free, &self.hit, 0.5, &mut self.mid);
            if si.is_valid(&self.mid) {
                self.free.copy_from_slice(&self.mid);
            } else {
                self.hit.copy_from_slice(&self.mid);
            }
        }
        q.copy_from_slice(&self.free);
        true
    }
}

#[cfg(test)]
mod tests {
    use std::sync::Arc;

    use super::*;
    use crate::interactive::config::{IrrtConfig, SamplerKind};
    use crate::interactive::planner::{IrrtPlanner, UserSource};
    use crate::planner::Termination;
    use crate::problem::Problem;
    use crate::validity::StateValidityChecker;

    /// A wall `x ∈ [4, 5]` with a gap `|y| < 0.3`.
    struct Wall;

    impl StateValidityChecker for Wall {
        fn is_collision_free(&self, s: &[f64]) -> bool {
            !((4.0..=5.0).contains(&s[0]) && s[1].abs() >= 0.3)
        }
    }

    fn problem() -> Problem {
        let space = Space::se2([-10.0, -10.0], [10.0, 10.0]).unwrap();
        let si = Arc::new(SpaceInformation::new(space, Arc::new(Wall), 0.005));
        Problem::new(si, vec![-8.0, 2.0, 0.0], vec![8.0, 2.0, 0.0], 1e-6).unwrap()
    }

    #[test]
    fn a_sample_moves_onto_the_surface_from_either_side_and_beyond() {
        let p = problem();
        let (si, step) = (&p.si, p.si.longest_valid_segment());
        let mut pr = ContactProjector::new(&si.space);
        let near_face = |q: &[f64], face: f64| si.is_valid(q) && (q[0] - face).abs() <= step + 1e-12;
        let mut q = vec![4.5, 2.0, 0.0]; // into the wall from a free centre
        assert!(pr.project(si, &[3.0, 2.0, 0.0], &mut q) && near_face(&q, 4.0), "{q:?}");
        let mut q = vec![3.5, 2.0, 0.0]; // short of it: the surface is found beyond
        assert!(pr.project(si, &[3.0, 2.0, 0.0], &mut q) && near_face(&q, 4.0), "{q:?}");
        let mut q = vec![6.0, 2.0, 0.0]; // out of the wall from a penetrating centre
        assert!(pr.project(si, &[4.5, 2.0, 0.0], &mut q) && near_face(&q, 5.0), "{q:?}");
        let mut q = vec![2.5, 2.0, 0.0]; // drawn away from the wall: found behind the centre
        assert!(pr.project(si, &[3.0, 2.0, 0.0], &mut q) && near_face(&q, 4.0), "{q:?}");
        let mut q = vec![-2.0, 2.0, 0.0]; // far from the wall: nothing within reach
        assert!(!pr.project(si, &[-1.0, 2.0, 0.0], &mut q) && q == vec![-2.0, 2.0, 0.0]);
    }

    /// A user pressing on the wall: half the samples lie on its face, and the
    /// tree grows along it; with no user the sampler still solves, and a
    /// seed repeats.
    #[test]
    fn contact_samples_lie_on_the_face_the_user_presses() {
        let p = problem();
        let config =
            IrrtConfig { sampler: SamplerKind::Contact, sigma: Some(0.5), goal_bias: 0.0, ..IrrtConfig::default() };
        let mut planner = IrrtPlanner::new(p.clone(), config.clone()).unwrap();
        planner.user = Some(crate::interactive::user::UserInput { q: vec![3.8, 2.0, 0.0], fu: vec![1.0, 0.0, 0.0] });
        let step = p.si.longest_valid_segment();
        let mut on_face = 0;
        for _ in 0..400 {
            planner.prepare_user_step();
            let q = &planner.q_rand;
            on_face += usize::from(p.si.is_valid(q) && (q[0] - 4.0).abs() <= step && q[0] < 4.0);
        }
        assert!((150..=230).contains(&on_face), "{on_face} of 400 samples on the face");
        let run = || {
            let mut planner = IrrtPlanner::new(p.clone(), IrrtConfig { seed: 3, ..config.clone() }).unwrap();
            planner.solve(&Termination::new().with_max_iterations(60_000), &mut UserSource::None)
        };
        let (a, b) = (run(), run());
        assert!(a.solved(), "{:?}", a.status);
        assert!(crate::path::validate_path(&p.si, &a.path).is_ok());
        assert_eq!((a.iterations, &a.path), (b.iterations, &b.path));
    }
}
