//! Proximity queries between the robot mesh at a pose and the environment
//! mesh (issue 14): the minimum separation distance with witness points,
//! the tolerance query "closer than d?" with an early exit, and for an
//! intersecting pose a penetration estimate.
//!
//! - `segment`, `tri_distance`: exact segment–segment and triangle–triangle
//!   distances with closest points;
//! - `rss`: rectangle swept spheres and a lower bound on their distance;
//! - `tree`: an RSS per node of the collision module's OBB tree (the pair is
//!   FCL's OBBRSS: boxes for overlap, RSSs for distance);
//! - `query`: branch and bound over node pairs, closer pair first;
//! - `penetration`: the sampled translational penetration depth.
//!
//! Distances agree with FCL's `distance()` on `BVHModel<OBBRSS>` for
//! separated poses (tests/test_distance_fcl.py, to 1e-9 relative); for
//! intersecting ones FCL reports no depth, this module reports 0 and
//! `penetration` estimates one.

mod penetration;
mod query;
mod rect_gjk;
mod rss;
mod segment;
mod tree;
mod tri_distance;

#[cfg(test)]
mod tests;

pub use penetration::{penetration, Penetration};
pub use query::{closer_than, distance, distance_below, Separation};
pub use tree::DistanceTree;
