//! A flat OBB tree over a triangle mesh, one triangle per leaf.
//!
//! Built top down as RAPID and FCL build theirs (`BVHModel<OBBRSS>`, default
//! mean split): bound the node's triangles by an OBB, split them in two,
//! recurse until a node holds one triangle. How boxes are fitted and where
//! nodes are split is in `fit.rs` (FCL's rules, with tighter choices).
//!
//! The nodes live in one `Vec`, the two children of a node side by side, so a
//! node needs a single child index and a traversal touches contiguous memory;
//! the leaves' triangles are copied out in leaf order for the same reason.

use std::sync::OnceLock;

use nalgebra::{Matrix3, Vector3};

use super::fit::{fit_node, split, Fit};
use super::obb::Obb;
use super::quad::Quad;
use super::triangle::Prepared;
use super::trimesh::TriMesh;
use crate::error::Result;

/// One tree node: 128 bytes, two cache lines.
#[derive(Clone, Copy, Debug)]
#[repr(C, align(64))]
pub(crate) struct Node {
    pub obb: Obb,
    /// Index of the first of the two adjacent children; 0 marks a leaf (the
    /// root, index 0, is nobody's child).
    pub child: u32,
    /// For a leaf: its triangle's index in `Bvh::tris`. For an inner node at
    /// even depth: its index in `Bvh::quads` (other inner nodes: 0, unused).
    pub tri: u32,
}

impl Node {
    #[inline]
    pub fn is_leaf(&self) -> bool {
        self.child == 0
    }

    const PLACEHOLDER: Node = Node {
        obb: Obb {
            axes: Matrix3::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
            center: Vector3::new(0.0, 0.0, 0.0),
            half: Vector3::new(0.0, 0.0, 0.0),
        },
        child: 0,
        tri: 0,
    };
}

/// The bounding-volume tree of one mesh, in the mesh's own frame. Immutable
/// once built, so it can be shared between threads.
#[derive(Clone, Debug)]
pub struct Bvh {
    pub(crate) nodes: Vec<Node>,
    /// Triangle corners in leaf order (`Node::tri` indexes this).
    pub(crate) tris: Vec<[Vector3<f64>; 3]>,
    /// For each entry of `tris`, the triangle's index in the source mesh.
    pub(crate) source_ids: Vec<u32>,
    /// Number of nodes on the longest root-to-leaf path (0 when empty).
    pub(crate) depth: usize,
    /// The boxes two levels below each inner node of even depth, for the
    /// traversal's 4-wide tests (`quad.rs`).
    pub(crate) quads: Vec<Quad>,
    /// `tris` prepared as the first triangle of a triangle test, made on the
    /// first query that moves this tree (an environment's are never needed).
    prepared: OnceLock<Vec<Prepared>>,
    /// Every box has its third axis on `+z` and its others in the x y plane
    /// ([`Bvh::build_z_aligned`]).
    pub(crate) z_aligned: bool,
}

impl Bvh {
    /// Validates `mesh` (errors name it `name`) and builds its tree.
    pub fn build(mesh: &TriMesh, name: &str) -> Result<Bvh> {
        Self::build_with(mesh, name, Fit::Free)
    }

    /// [`Bvh::build`] with every box's third axis on `+z`: for a robot that
    /// only moves in the x y plane and turns about z, and its environment.
    /// Queries between two such trees at such a pose test boxes on 5 axes
    /// instead of 15; the verdicts are those of [`Bvh::build`]'s trees (the
    /// boxes only prune, the triangle tests decide).
    pub fn build_z_aligned(mesh: &TriMesh, name: &str) -> Result<Bvh> {
        Self::build_with(mesh, name, Fit::ZAligned)
    }

    fn build_with(mesh: &TriMesh, name: &str, fit: Fit) -> Result<Bvh> {
        mesh.validate(name)?;
        let corners: Vec<[Vector3<f64>; 3]> =
            (0..mesh.triangles.len()).map(|i| mesh.corners(i).map(Vector3::from)).collect();
        Ok(Self::from_corners(&corners, fit))
    }

    pub fn triangle_count(&self) -> usize {
        self.tris.len()
    }

    pub fn is_empty(&self) -> bool {
        self.tris.is_empty()
    }

    /// Each of `tris` prepared as the robot's triangle of a triangle test.
    pub(crate) fn prepared(&self) -> &[Prepared] {
        self.prepared.get_or_init(|| self.tris.iter().map(Prepared::new).collect())
    }

    fn from_corners(corners: &[[Vector3<f64>; 3]], fit: Fit) -> Bvh {
        let n = corners.len();
        let mut bvh = Bvh {
            nodes: Vec::with_capacity((2 * n).saturating_sub(1)),
            tris: Vec::with_capacity(n),
            source_ids: Vec::with_capacity(n),
            depth: 0,
            quads: Vec::new(),
            prepared: OnceLock::new(),
            z_aligned: fit == Fit::ZAligned,
        };
        if n == 0 {
            return bvh;
        }
        let centroids: Vec<Vector3<f64>> = corners.iter().map(|t| (t[0] + t[1] + t[2]) / 3.0).collect();
        // `Bvh::build` validated the count, so every id fits a u32.
        let mut ids: Vec<u32> = (0..n as u32).collect();
        bvh.nodes.push(Node::PLACEHOLDER);
        // Explicit work list: a mean split can make deep trees on odd meshes.
        // Items: (node, first id, end id, depth, the fit of those triangles).
        let mut work = vec![(0usize, 0usize, n, 1usize, fit_node(&ids, corners, fit))];
        while let Some((node, first, end, depth, fitted)) = work.pop() {
            bvh.depth = bvh.depth.max(depth);
            let part = &mut ids[first..end];
            if let [t] = *part {
                bvh.nodes[node] = Node { obb: fitted.obb, child: 0, tri: bvh.tris.len() as u32 };
                bvh.tris.push(corners[t as usize]);
                bvh.source_ids.push(t);
                continue;
            }
            let (left, left_fit, right_fit) = split(part, &centroids, corners, &fitted.covariance, fit);
            let child = bvh.nodes.len();
            bvh.nodes.push(Node::PLACEHOLDER);
            bvh.nodes.push(Node::PLACEHOLDER);
            bvh.nodes[node] = Node { obb: fitted.obb, child: child as u32, tri: 0 };
            // Right pushed first so the left subtree is laid out first.
            work.push((child + 1, first + left, end, depth + 1, right_fit));
            work.push((child, first, first + left, depth + 1, left_fit));
        }
        bvh.quads = Quad::build(&mut bvh.nodes);
        bvh
    }
}

#[cfg(test)]
mod tests {
    use super::super::quad::NO_ENTRY;
    use super::super::testmesh;
    use super::*;
    use crate::error::IrrtError;

    /// Checks the structural invariants; returns the source triangles under `node`.
    fn check_subtree(bvh: &Bvh, mesh: &TriMesh, node: usize, depth: usize, seen: &mut [u32]) -> Vec<u32> {
        assert!(depth <= bvh.depth, "depth {depth} beyond recorded {}", bvh.depth);
        let n = &bvh.nodes[node];
        let tris = if n.is_leaf() {
            let k = n.tri as usize;
            let id = bvh.source_ids[k];
            seen[id as usize] += 1;
            // The stored corners are the mesh's.
            let c = mesh.corners(id as usize).map(Vector3::from);
            assert_eq!(bvh.tris[k], c);
            vec![id]
        } else {
            let c = n.child as usize;
            assert!(c > node && c + 1 < bvh.nodes.len());
            let mut v = check_subtree(bvh, mesh, c, depth + 1, seen);
            v.extend(check_subtree(bvh, mesh, c + 1, depth + 1, seen));
            v
        };
        for &t in &tris {
            for p in mesh.corners(t as usize) {
                assert!(n.obb.contains(&Vector3::from(p), 1e-9), "node {node} misses a vertex of {t}");
            }
        }
        tris
    }

    fn check_invariants(mesh: &TriMesh) {
        let bvh = Bvh::build(mesh, "m").unwrap_or_else(|e| panic!("{e}"));
        let n = mesh.triangles.len();
        assert_eq!(bvh.triangle_count(), n);
        assert_eq!(bvh.is_empty(), n == 0);
        if n == 0 {
            assert!(bvh.nodes.is_empty());
            return;
        }
        // A binary tree with one triangle per leaf has 2n - 1 nodes.
        assert_eq!(bvh.nodes.len(), 2 * n - 1);
        let mut seen = vec![0u32; n];
        let under_root = check_subtree(&bvh, mesh, 0, 1, &mut seen);
        assert_eq!(under_root.len(), n);
        assert!(seen.iter().all(|&c| c == 1), "every triangle in exactly one leaf");
        // Leaves and nodes partition: every node is reached exactly once.
        let leaves = bvh.nodes.iter().filter(|x| x.is_leaf()).count();
        assert_eq!(leaves, n);
        check_quads(&bvh);
    }

    /// Every inner node at even depth has its quad: its children, a leaf
    /// child standing for itself and an inner one for its two children.
    fn check_quads(bvh: &Bvh) {
        let mut used = vec![false; bvh.quads.len()];
        let mut work = vec![(0usize, 0usize)];
        while let Some((node, depth)) = work.pop() {
            let n = bvh.nodes[node];
            if n.is_leaf() {
                continue;
            }
            let c = n.child;
            work.extend([(c as usize, depth + 1), (c as usize + 1, depth + 1)]);
            if depth % 2 == 1 {
                continue;
            }
            let q = &bvh.quads[n.tri as usize];
            assert!(!std::mem::replace(&mut used[n.tri as usize], true), "quad {} shared", n.tri);
            let mut want: Vec<u32> = Vec::new();
            for child in [c, c + 1] {
                let g = bvh.nodes[child as usize].child;
                want.extend(if g == 0 { vec![child] } else { vec![g, g + 1] });
            }
            want.resize(4, NO_ENTRY);
            assert_eq!(q.entry.to_vec(), want, "node {node}");
        }
        assert!(used.iter().all(|&u| u), "every quad belongs to a node");
    }

    #[test]
    fn invariants_on_generated_meshes() {
        check_invariants(&testmesh::ring(1.0, 3.0, 0.4, 48, 12, 8, 1));
        check_invariants(&testmesh::key(2.5, 0.2, 6, 2));
        check_invariants(&testmesh::soup(500, 3));
        check_invariants(&TriMesh::default());
        let one = TriMesh::new(vec![[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]], vec![[0, 1, 2]]);
        check_invariants(&one);
        // Many identical triangles: every split falls back to halving.
        let same = TriMesh::new(one.vertices.clone(), vec![[0, 1, 2]; 37]);
        check_invariants(&same);
    }

    /// Every box of a z-aligned tree has the exact frame the planar test
    /// needs, and bounds its triangles; on walls extruded from a plan its
    /// boxes are no larger in total than the free fit's.
    #[test]
    fn z_aligned_boxes_have_an_exact_z_axis() {
        for mesh in
            [testmesh::walls(30, 4.0, 1.0, 5), testmesh::ring(1.0, 3.0, 0.4, 24, 8, 6, 2), testmesh::soup(200, 4)]
        {
            let bvh = Bvh::build_z_aligned(&mesh, "m").unwrap_or_else(|e| panic!("{e}"));
            assert!(bvh.z_aligned);
            for n in &bvh.nodes {
                let a = &n.obb.axes;
                assert_eq!(a.column(2).into_owned(), Vector3::z());
                assert_eq!((a[(2, 0)], a[(2, 1)]), (0.0, 0.0));
                assert!((a.determinant() - 1.0).abs() < 1e-12);
            }
            let mut seen = vec![0u32; mesh.triangles.len()];
            check_subtree(&bvh, &mesh, 0, 1, &mut seen);
            check_quads(&bvh);
        }
        let walls = testmesh::walls(60, 4.0, 1.0, 6);
        let volume = |b: &Bvh| b.nodes.iter().map(|n| n.obb.cost()).sum::<f64>();
        let z = Bvh::build_z_aligned(&walls, "m").unwrap_or_else(|e| panic!("{e}"));
        let free = Bvh::build(&walls, "m").unwrap_or_else(|e| panic!("{e}"));
        assert!(!free.z_aligned);
        assert!(volume(&z) <= volume(&free), "{} vs {}", volume(&z), volume(&free));
    }

    #[test]
    fn tree_is_shallow_on_a_regular_mesh() {
        let m = testmesh::ring(1.0, 3.0, 0.4, 64, 16, 0, 4);
        let bvh = Bvh::build(&m, "ring").unwrap_or_else(|e| panic!("{e}"));
        let n = m.triangles.len() as f64;
        assert!((bvh.depth as f64) < 3.0 * n.log2(), "depth {} for {n} triangles", bvh.depth);
    }

    #[test]
    fn build_rejects_invalid_meshes() {
        let bad = TriMesh::new(vec![[0.0; 3], [f64::NAN, 0.0, 0.0], [0.0, 1.0, 0.0]], vec![[0, 1, 2]]);
        assert!(matches!(Bvh::build(&bad, "robot"), Err(IrrtError::InvalidMesh { name, .. }) if name == "robot"));
        let bad = TriMesh::new(vec![[0.0; 3]], vec![[0, 0, 1]]);
        assert!(matches!(Bvh::build(&bad, "env"), Err(IrrtError::InvalidMesh { name, .. }) if name == "env"));
    }

    #[test]
    fn bvh_is_send_sync_clone() {
        fn assert_traits<T: Send + Sync + Clone>() {}
        assert_traits::<Bvh>();
        assert_eq!(std::mem::size_of::<Node>(), 128);
    }
}
