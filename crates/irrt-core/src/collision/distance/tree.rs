//! An RSS tree over a mesh: the collision module's tree (same nodes, same
//! leaves, same triangles) with a rectangle swept sphere per node, kept in
//! an array of its own so that the collision tree's layout stays its own.

use nalgebra::Vector3;

use super::super::bvh::Bvh;
use super::rss::Rss;

#[derive(Clone, Copy, Debug)]
pub(crate) struct Node {
    pub rss: Rss,
    /// First of the two adjacent children; 0 marks a leaf.
    pub child: u32,
    /// For a leaf: its triangle's index in `DistanceTree::tris`.
    pub tri: u32,
}

impl Node {
    #[inline(always)]
    pub fn is_leaf(&self) -> bool {
        self.child == 0
    }
}

/// The distance tree of one mesh, in the mesh's frame; immutable, shareable.
#[derive(Clone, Debug)]
pub struct DistanceTree {
    pub(crate) nodes: Vec<Node>,
    pub(crate) tris: Vec<[Vector3<f64>; 3]>,
}

impl DistanceTree {
    /// The RSS tree with `bvh`'s structure, each node's RSS in its OBB's frame.
    pub fn from_bvh(bvh: &Bvh) -> DistanceTree {
        let mut nodes: Vec<Node> = bvh
            .nodes
            .iter()
            .map(|n| Node {
                rss: Rss { axes: [Vector3::zeros(); 3], center: Vector3::zeros(), half: [0.0; 2], radius: 0.0 },
                child: n.child,
                tri: n.tri,
            })
            .collect();
        // Children come after their parent: fit bottom up, the points of
        // each node gathered from its leaves.
        let mut under: Vec<Vec<u32>> = vec![Vec::new(); nodes.len()];
        for i in (0..nodes.len()).rev() {
            let n = nodes[i];
            let tris: Vec<u32> = if n.is_leaf() {
                vec![n.tri]
            } else {
                let (c, d) = (n.child as usize, n.child as usize + 1);
                let mut v = std::mem::take(&mut under[c]);
                v.extend(std::mem::take(&mut under[d]));
                v
            };
            let points: Vec<Vector3<f64>> = tris.iter().flat_map(|&t| bvh.tris[t as usize]).collect();
            nodes[i].rss = Rss::fit(&bvh.nodes[i].obb.axes, &points);
            under[i] = tris;
        }
        DistanceTree { nodes, tris: bvh.tris.clone() }
    }

    pub fn is_empty(&self) -> bool {
        self.tris.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::super::super::testmesh;
    use super::*;

    /// Every node's RSS holds every vertex below it.
    #[test]
    fn every_rss_bounds_its_subtree() {
        let m = testmesh::ring(1.0, 3.0, 0.4, 24, 8, 4, 1);
        let bvh = Bvh::build(&m, "ring").unwrap_or_else(|e| panic!("{e}"));
        let t = DistanceTree::from_bvh(&bvh);
        fn check(t: &DistanceTree, i: usize) -> Vec<Vector3<f64>> {
            let n = t.nodes[i];
            let pts = if n.is_leaf() {
                t.tris[n.tri as usize].to_vec()
            } else {
                let mut v = check(t, n.child as usize);
                v.extend(check(t, n.child as usize + 1));
                v
            };
            for p in &pts {
                let r = &n.rss;
                let d = p - r.center;
                let s = d.dot(&r.axes[0]).clamp(-r.half[0], r.half[0]);
                let u = d.dot(&r.axes[1]).clamp(-r.half[1], r.half[1]);
                let e = (r.center + r.axes[0] * s + r.axes[1] * u - p).norm();
                assert!(e <= r.radius + 1e-12, "node {i}: {e} > {}", r.radius);
            }
            pts
        }
        assert_eq!(check(&t, 0).len(), 3 * m.triangles.len());
    }
}
