//! Extension by ε steps, classified as in §V-D.
//!
//! From `q_near` towards `q_rand`, at most `range` far, in steps of ε = the
//! space's validation resolution; every step state is checked, so the walk
//! validates the motion as the motion validator would, and it can stop at
//! the last free state:
//! - **Collision**: not even the first step is free; no node is added;
//!   (a zero-length extension moves nothing and is Reached, not Collision);
//! - **Obstacle**: stopped short by a collision; the node is the last free step;
//! - **Reached**: the whole extension is free — it reached `q_rand`, or the
//!   point `range` away towards it (RRT's step), whichever is nearer.

use crate::space::StateSpace;
use crate::validity::SpaceInformation;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
pub enum ExtensionClass {
    Collision = 0,
    Obstacle = 1,
    Reached = 2,
}

impl ExtensionClass {
    pub fn name(self) -> &'static str {
        match self {
            ExtensionClass::Collision => "collision",
            ExtensionClass::Obstacle => "obstacle",
            ExtensionClass::Reached => "reached",
        }
    }
}

/// The outcome: class, fraction of the attempted length covered, and (in
/// `out`) the new node's state unless the class is Collision.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Extension {
    pub class: ExtensionClass,
    pub covered: f64,
}

/// Reusable scratch for extensions.
pub struct Extender {
    target: Vec<f64>,
    step: Vec<f64>,
}

impl Extender {
    pub fn new(si: &SpaceInformation) -> Self {
        let n = si.space.state_len();
        Extender { target: vec![0.0; n], step: vec![0.0; n] }
    }

    pub fn extend(
        &mut self,
        si: &SpaceInformation,
        from: &[f64],
        to: &[f64],
        range: f64,
        out: &mut [f64],
    ) -> Extension {
        let space = &si.space;
        let d = space.distance(from, to);
        if d == 0.0 {
            // Nothing to move: not a collision (it would count against the node).
            out.copy_from_slice(from);
            return Extension { class: ExtensionClass::Reached, covered: 1.0 };
        }
        if d > range {
            space.interpolate(from, to, range / d, &mut self.target);
        } else {
            self.target.copy_from_slice(to);
        }
        let steps = si.segment_count(from, &self.target);
        let mut free = 0;
        for i in 1..=steps {
            space.interpolate(from, &self.target, i as f64 / steps as f64, &mut self.step);
            if !si.is_valid_uncounted(&self.step) {
                break;
            }
            free = i;
            out.copy_from_slice(&self.step);
        }
        // Counted once per extension, as motions are, so that the loop above does not write
        // the count that two planner threads share at every state.
        si.count_checks((free + 1).min(steps) as u64);
        let covered = free as f64 / steps as f64;
        let class = match free {
            0 => ExtensionClass::Collision,
            f if f == steps => ExtensionClass::Reached,
            _ => ExtensionClass::Obstacle,
        };
        if class == ExtensionClass::Reached {
            out.copy_from_slice(&self.target); // exact end point, not the last interpolation
        }
        Extension { class, covered }
    }
}
