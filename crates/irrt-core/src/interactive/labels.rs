//! Node labels (§V-E) and the weights of the centre of mass (§V-C).
//!
//! Each node keeps what its extensions taught: how often it was chosen as
//! `q_near` and extended (`extensions`), how often that extension failed
//! to reach its target — Collision or Obstacle, both count as a collision
//! of `q_near` (`collisions`) — and the summed *blockage* of those
//! extensions, `Σ (1 − covered / attempted)` (0 for a free extension, 1 for
//! one that could not move at all).
//!
//! - **collision label** `Lc = (collisions + blockage) / (2 (extensions + 1))`:
//!   the share of failed extensions averaged with the share of distance not
//!   covered, with one free prior extension so a fresh node starts at 0 and
//!   `Lc < 1` always; in [0, 1).
//! - **distance label** `Ld = min(1, d(q, goal) / d(start, goal))`, in
//!   [0, 1]: the share of the way still to go (shown on the nodes).
//! - **weight** in the centre of mass of the `p` nodes near the user:
//!   `(1 − Lc) (1 − DISTANCE_WEIGHT · r) + 1e-3`, with `r` the node's
//!   distance to the goal *relative among the p nodes* (0 for the nearest
//!   to the goal, 1 for the farthest): the p nodes lie close together, so
//!   a label over the whole scene would differ between them by a few per
//!   cent and not weigh at all; relative, the free node nearest the goal
//!   weighs ten times the farthest. The floor keeps the weights summable
//!   when every neighbour is blocked.
//! - **cost** of extending a node towards `q_rand` (the choice of `q_near`
//!   among the k nearest, §IV "the most interesting nodes"):
//!   `d(q, q_rand) (1 + collision_cost · Lc)`: a node whose extensions keep
//!   failing is passed over for a free one a little farther away.
//!
//! A node created by an Obstacle extension starts with one collision and
//! full blockage (it lies against the obstacle that stopped the extension).

use super::extend::ExtensionClass;

/// Floor of the centre-of-mass weights.
pub const WEIGHT_FLOOR: f64 = 1e-3;
/// How much the relative distance to the goal lowers a node's weight.
pub const DISTANCE_WEIGHT: f64 = 0.9;

#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct NodeStats {
    pub extensions: u32,
    pub collisions: u32,
    pub blockage: f32,
}

impl NodeStats {
    /// Stats of a node just created by an extension of class `class`.
    pub fn new_node(class: ExtensionClass) -> Self {
        match class {
            ExtensionClass::Obstacle => NodeStats { extensions: 1, collisions: 1, blockage: 1.0 },
            _ => NodeStats::default(),
        }
    }

    /// Records one extension from this node that covered `covered` ∈ [0, 1] of its length.
    pub fn record(&mut self, class: ExtensionClass, covered: f64) {
        self.extensions = self.extensions.saturating_add(1);
        if class != ExtensionClass::Reached {
            self.collisions = self.collisions.saturating_add(1);
        }
        self.blockage += (1.0 - covered.clamp(0.0, 1.0)) as f32;
    }

    pub fn collision_label(&self) -> f64 {
        (f64::from(self.collisions) + f64::from(self.blockage)) / (2.0 * (f64::from(self.extensions) + 1.0))
    }
}

/// The share of the way to the goal still to go.
pub fn distance_label(distance_to_goal: f64, start_goal_distance: f64) -> f64 {
    if start_goal_distance > 0.0 {
        (distance_to_goal / start_goal_distance).clamp(0.0, 1.0)
    } else {
        0.0
    }
}

/// The centre-of-mass weight of a node with collision label `lc` whose
/// distance to the goal is `relative` ∈ [0, 1] among its p neighbours.
pub fn com_weight(lc: f64, relative: f64) -> f64 {
    (1.0 - lc) * (1.0 - DISTANCE_WEIGHT * relative.clamp(0.0, 1.0)) + WEIGHT_FLOOR
}

/// `d` relative to the range `[lo, hi]` (0 when the range is empty).
pub fn relative(d: f64, lo: f64, hi: f64) -> f64 {
    if hi > lo {
        ((d - lo) / (hi - lo)).clamp(0.0, 1.0)
    } else {
        0.0
    }
}

/// The cost of extending a node at distance `d` from `q_rand`.
pub fn extension_cost(d: f64, lc: f64, collision_cost: f64) -> f64 {
    d * (1.0 + collision_cost * lc)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fresh_nodes_are_free_and_labels_stay_in_unit_interval() {
        let mut s = NodeStats::new_node(ExtensionClass::Reached);
        assert_eq!(s.collision_label(), 0.0);
        for _ in 0..1000 {
            s.record(ExtensionClass::Collision, 0.0);
            let l = s.collision_label();
            assert!((0.0..1.0).contains(&l));
        }
        assert!(s.collision_label() > 0.99);
    }

    #[test]
    fn label_grows_with_collisions_and_short_coverage() {
        let mut free = NodeStats::default();
        let mut partial = NodeStats::default();
        let mut blocked = NodeStats::default();
        for _ in 0..4 {
            free.record(ExtensionClass::Reached, 1.0);
            partial.record(ExtensionClass::Obstacle, 0.7);
            blocked.record(ExtensionClass::Obstacle, 0.1);
        }
        assert_eq!(free.collision_label(), 0.0);
        assert!(partial.collision_label() > 0.0);
        assert!(blocked.collision_label() > partial.collision_label());
        // 4 failures, blockage 4 × 0.3, over 2 × 5: (4 + 1.2) / 10
        assert!((partial.collision_label() - 0.52).abs() < 1e-6);
        let obstacle_node = NodeStats::new_node(ExtensionClass::Obstacle);
        assert!((obstacle_node.collision_label() - 0.5).abs() < 1e-12);
    }

    #[test]
    fn weights_prefer_free_nodes_near_the_goal() {
        assert!(com_weight(0.0, 0.1) > com_weight(0.0, 0.5));
        assert!(com_weight(0.1, 0.2) > com_weight(0.6, 0.2));
        assert!(com_weight(1.0, 1.0) > 0.0);
        // Relative among the p nodes, the goal-side one weighs ~10× the far one.
        let (near, far) = (com_weight(0.0, relative(4.0, 4.0, 4.1)), com_weight(0.0, relative(4.1, 4.0, 4.1)));
        assert!(near / far > 9.0, "{near} {far}");
        assert_eq!(relative(3.0, 3.0, 3.0), 0.0);
        assert_eq!(distance_label(5.0, 10.0), 0.5);
        assert_eq!(distance_label(50.0, 10.0), 1.0);
        assert!(extension_cost(1.0, 0.9, 1.0) > extension_cost(1.5, 0.0, 1.0));
        assert_eq!(extension_cost(2.0, 0.7, 0.0), 2.0);
    }
}
