//! Dynamic domains for RRT (Yershova, Jaillet, Siméon & LaValle,
//! "Dynamic-Domain RRTs", ICRA 2005), with the radii tuned as the tree
//! grows (Jaillet, Yershova, LaValle & Siméon, "Adaptive Tuning of the
//! Sampling Domain for Dynamic-Domain RRTs", IROS 2005).
//!
//! RRT's Voronoi bias sends most samples of a bug trap to the nodes on the
//! trap's wall, whose extensions fail at their first step. Here every node
//! has a radius, infinite until an extension from it adds nothing: it is
//! then set to `radius` (a "boundary node"), and a sample farther than its
//! nearest node's radius is rejected before any collision check. Each later
//! extension from a boundary node scales its radius by `1 + alpha` when it
//! adds a node and by `1 - alpha` (down to `MIN_RADIUS_FRACTION` of
//! `radius`) when it does not, so a radius that is too small for the
//! problem grows back.
//!
//! The domains only decide which samples are extended; the extensions are
//! RRT's own (`grow`), in either extension mode. They win on bug traps and
//! lose on some open problems (`benchmarks/dynamic_domain.py`;
//! docs/benchmarks.md, "irrt's DD-RRT"), so they are a planner of their
//! own (`ddrrt`), not RRT's default.

use super::extend::Extension;
use super::grow::{GrowTrees, PlainTree};
use crate::error::{IrrtError, Result};

/// A boundary node's radius never shrinks below this fraction of the initial one.
pub const MIN_RADIUS_FRACTION: f64 = 0.1;

/// The dynamic-domain parameters of an RRT.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DynamicDomain {
    /// A boundary node's first radius; `None`: the planner's range.
    pub radius: Option<f64>,
    /// The factor by which each later extension from a boundary node
    /// grows (success) or shrinks (failure) its radius; 0: fixed radii, as
    /// in the first dynamic-domain RRT.
    pub alpha: f64,
}

impl Default for DynamicDomain {
    fn default() -> Self {
        DynamicDomain { radius: None, alpha: 0.1 }
    }
}

impl DynamicDomain {
    pub fn validate(&self) -> Result<()> {
        if let Some(r) = self.radius {
            if !(r.is_finite() && r > 0.0) {
                return Err(IrrtError::input("domain_radius", "must be a positive number"));
            }
        }
        if !(0.0..1.0).contains(&self.alpha) {
            return Err(IrrtError::input("domain_alpha", "must be in [0, 1)"));
        }
        Ok(())
    }
}

/// A tree whose nodes have sampling domains: `GrowTrees` for `grow`, which
/// treats a rejected sample as a trapped step (no node, no check).
pub struct DomainTree<'a> {
    pub plain: PlainTree<'a>,
    /// One radius a node, by id (`f32`: 4 bytes a node, `memory::Storage::DynamicDomainRrt`).
    radii: &'a mut Vec<f32>,
    radius: f64,
    alpha: f64,
}

impl<'a> DomainTree<'a> {
    /// `radii` holds the radii of the nodes of an earlier solve, if any; the
    /// nodes it lacks (the root) get an infinite one. `range` stands for an
    /// unset radius.
    pub fn new(plain: PlainTree<'a>, radii: &'a mut Vec<f32>, domain: &DynamicDomain, range: f64) -> Self {
        radii.resize(plain.0.len(), f32::INFINITY);
        DomainTree { plain, radii, radius: domain.radius.unwrap_or(range), alpha: domain.alpha }
    }

    /// Node `id`'s radius (infinite until an extension from it failed).
    pub fn radius(&self, id: u32) -> f64 {
        f64::from(self.radii[id as usize])
    }
}

impl GrowTrees for DomainTree<'_> {
    fn nearest(&mut self, side: usize, q: &[f64], out: &mut [f64]) -> Option<(u32, f64)> {
        let (near, d) = self.plain.nearest(side, q, out)?;
        (d <= self.radius(near)).then_some((near, d))
    }

    fn node(&mut self, id: u32, out: &mut [f64]) -> usize {
        self.plain.node(id, out)
    }

    fn extended(&mut self, near: u32, ext: &Extension, q_new: Option<&[f64]>) -> Option<u32> {
        let r = self.radius(near);
        let grown = match (r.is_finite(), q_new.is_some()) {
            (false, true) => r,
            (false, false) => self.radius,
            (true, true) => r * (1.0 + self.alpha),
            (true, false) => (r * (1.0 - self.alpha)).max(MIN_RADIUS_FRACTION * self.radius),
        };
        self.radii[near as usize] = grown as f32;
        let id = self.plain.extended(near, ext, q_new)?;
        self.radii.push(f32::INFINITY);
        Some(id)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planner::grow::{ExtendMode, Grow, Grower};
    use crate::planner::{Tree, NO_PARENT};
    use crate::space::Space;
    use crate::validity::{SpaceInformation, StateValidityChecker};
    use std::sync::Arc;

    /// A wall at `x = 1`.
    struct WallAtOne;
    impl StateValidityChecker for WallAtOne {
        fn is_collision_free(&self, s: &[f64]) -> bool {
            s[0] < 1.0
        }
    }

    /// An SE(2) space, the wall, and a tree of one node just before it.
    fn one_node_by_the_wall() -> (Space, SpaceInformation, Tree) {
        let space = Space::se2([-10.0, -10.0], [10.0, 10.0]).unwrap();
        let si = SpaceInformation::new(space.clone(), Arc::new(WallAtOne), 0.01);
        let mut tree = Tree::new(&space, 16);
        tree.add(&[0.99, 0.0, 0.0], NO_PARENT, &space);
        (space, si, tree)
    }

    #[test]
    fn a_failed_extension_sets_the_radius_and_a_sample_outside_it_is_rejected_unchecked() {
        let (space, si, mut tree) = one_node_by_the_wall();
        let mut radii = Vec::new();
        let domain = DynamicDomain { radius: Some(2.0), alpha: 0.5 };
        let mut t = DomainTree::new(PlainTree(&mut tree, &space), &mut radii, &domain, 5.0);
        let mut g = Grower::new(&si, ExtendMode::ToObstacle, 5.0, 0.0);
        assert_eq!(t.radius(0), f64::INFINITY);
        // Into the wall: nothing added, the node becomes a boundary node.
        let checks = si.checks();
        assert_eq!(g.grow(&si, &mut t, 0, &[4.0, 0.0, 0.0]).0, Grow::Trapped);
        assert!(si.checks() > checks);
        assert_eq!(t.radius(0), 2.0);
        // Farther than the radius: rejected before any check.
        let checks = si.checks();
        assert_eq!(g.grow(&si, &mut t, 0, &[-3.0, 0.0, 0.0]).0, Grow::Trapped);
        assert_eq!(si.checks(), checks);
        assert_eq!(t.radius(0), 2.0, "a rejected sample does not count as a failure");
        // Within it, away from the wall: a node is added; the radius grows by 1 + alpha.
        let (grow, id) = g.grow(&si, &mut t, 0, &[-0.5, 0.0, 0.0]);
        assert_eq!(grow, Grow::Reached);
        assert_eq!((t.radius(0), t.radius(id)), (3.0, f64::INFINITY));
        // Failures shrink it by 1 - alpha, down to MIN_RADIUS_FRACTION of the first radius.
        for _ in 0..20 {
            g.grow(&si, &mut t, 0, &[1.1, 0.0, 0.0]);
        }
        assert_eq!(t.radius(0), f64::from((MIN_RADIUS_FRACTION * 2.0) as f32));
    }

    #[test]
    fn the_range_stands_for_an_unset_radius_and_bad_parameters_name_their_field() {
        let (space, si, mut tree) = one_node_by_the_wall();
        let mut radii = Vec::new();
        let mut t = DomainTree::new(PlainTree(&mut tree, &space), &mut radii, &DynamicDomain::default(), 5.0);
        Grower::new(&si, ExtendMode::Ompl, 5.0, 0.0).grow(&si, &mut t, 0, &[4.0, 0.0, 0.0]);
        assert_eq!(t.radius(0), 5.0);
        let field = |d: DynamicDomain| match d.validate() {
            Err(IrrtError::InvalidInput { field, .. }) => field,
            other => panic!("{other:?}"),
        };
        assert_eq!(field(DynamicDomain { radius: Some(0.0), alpha: 0.1 }), "domain_radius");
        assert_eq!(field(DynamicDomain { radius: None, alpha: 1.0 }), "domain_alpha");
    }
}
