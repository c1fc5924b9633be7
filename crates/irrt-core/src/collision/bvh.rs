//! A flat OBB tree over a triangle mesh, one triangle per leaf.
//!
//! Built top down as RAPID and FCL build theirs (`BVHModel<OBBRSS>` with the
//! default `SPLIT_METHOD_MEAN`): fit an OBB to the node's triangles, split them
//! at the mean of their centroids projected on the box's principal axis
//! (FCL's `computeSplitValue_mean`; an empty side falls back to halving, as in
//! FCL), recurse until a node holds one triangle.
//!
//! The nodes live in one `Vec`, the two children of a node side by side, so a
//! node needs a single child index and a traversal touches contiguous memory;
//! the leaves' triangles are copied out in leaf order for the same reason.

use nalgebra::{Matrix3, Vector3};

use super::obb::{covariance_axes, principal_axes, Obb};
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
    /// For a leaf: its triangle's index in `Bvh::tris`.
    pub tri: u32,
}

impl Node {
    #[inline]
    pub fn is_leaf(&self) -> bool {
        self.child == 0
    }

    const PLACEHOLDER: Node = Node {
        obb: Obb { axes: Matrix3::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0), center: Vector3::new(0.0, 0.0, 0.0), half: Vector3::new(0.0, 0.0, 0.0) },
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
}

impl Bvh {
    /// Validates `mesh` (errors name it `name`) and builds its tree.
    pub fn build(mesh: &TriMesh, name: &str) -> Result<Bvh> {
        mesh.validate(name)?;
        let corners: Vec<[Vector3<f64>; 3]> =
            (0..mesh.triangles.len()).map(|i| mesh.corners(i).map(Vector3::from)).collect();
        Ok(Self::from_corners(&corners))
    }

    pub fn triangle_count(&self) -> usize {
        self.tris.len()
    }

    pub fn is_empty(&self) -> bool {
        self.tris.is_empty()
    }

    fn from_corners(corners: &[[Vector3<f64>; 3]]) -> Bvh {
        let n = corners.len();
        let mut bvh = Bvh {
            nodes: Vec::with_capacity((2 * n).saturating_sub(1)),
            tris: Vec::with_capacity(n),
            source_ids: Vec::with_capacity(n),
            depth: 0,
        };
        if n == 0 {
            return bvh;
        }
        let centroids: Vec<Vector3<f64>> = corners.iter().map(|t| (t[0] + t[1] + t[2]) / 3.0).collect();
        // `Bvh::build` validated the count, so every id fits a u32.
        let mut ids: Vec<u32> = (0..n as u32).collect();
        bvh.nodes.push(Node::PLACEHOLDER);
        // Explicit work list: a mean split can make deep trees on odd meshes.
        let mut work = vec![(0usize, 0usize, n, 1usize)]; // (node, first id, end id, depth)
        while let Some((node, first, end, depth)) = work.pop() {
            bvh.depth = bvh.depth.max(depth);
            let part = &mut ids[first..end];
            let (obb, split_axis) = fit_node(part, corners);
            if part.len() == 1 {
                let t = part[0];
                bvh.nodes[node] = Node { obb, child: 0, tri: bvh.tris.len() as u32 };
                bvh.tris.push(corners[t as usize]);
                bvh.source_ids.push(t);
                continue;
            }
            let left = if SPLIT_CHOICE {
                best_split(part, &centroids, corners, &obb, &split_axis)
            } else {
                split_at_mean(part, &centroids, &split_axis)
            };
            let child = bvh.nodes.len();
            bvh.nodes.push(Node::PLACEHOLDER);
            bvh.nodes.push(Node::PLACEHOLDER);
            bvh.nodes[node] = Node { obb, child: child as u32, tri: 0 };
            // Right pushed first so the left subtree is laid out first.
            work.push((child + 1, first + left, end, depth + 1));
            work.push((child, first, first + left, depth + 1));
        }
        bvh
    }
}

const TRY_AREA: bool = true;
const SPLIT_CHOICE: bool = true;
const SPLIT_COST: u32 = 1;
const SPLIT_POSITIONS: usize = 1;
const SAH: bool = false;

fn split_at_quantile(ids: &mut [u32], centroids: &[Vector3<f64>], axis: &Vector3<f64>, q: f64) -> usize {
    let k = ((ids.len() as f64 * q) as usize).clamp(1, ids.len() - 1);
    ids.select_nth_unstable_by(k, |&a, &b| axis.dot(&centroids[a as usize]).total_cmp(&axis.dot(&centroids[b as usize])));
    k
}

/// Mean split along each of the three covariance axes; keeps the one whose
/// children's boxes cost least.
fn best_split(ids: &mut [u32], centroids: &[Vector3<f64>], corners: &[[Vector3<f64>; 3]], _obb: &Obb, principal: &Vector3<f64>) -> usize {
    let points = || ids.iter().flat_map(|&t| corners[t as usize].iter().copied());
    let cov = covariance_axes(&points);
    let _ = principal;
    let mut best: Option<(f64, Vec<u32>, usize)> = None;
    for k in 0..3 * SPLIT_POSITIONS {
        let mut trial = ids.to_vec();
        let axis = cov.column(k % 3).into_owned();
        let left = if k < 3 { split_at_mean(&mut trial, centroids, &axis) } else { split_at_quantile(&mut trial, centroids, &axis, (k / 3) as f64 / SPLIT_POSITIONS as f64) };
        let (l, r) = trial.split_at(left);
        let c = |b: Obb| -> f64 { let h = b.half; match SPLIT_COST { 0 => b.cost(), 1 => h[0]*h[1]+h[1]*h[2]+h[2]*h[0], _ => h[0]+h[1]+h[2] } };
        let cost = if SAH { c(fit_node(l, corners).0) * l.len() as f64 + c(fit_node(r, corners).0) * r.len() as f64 } else { c(fit_node(l, corners).0) + c(fit_node(r, corners).0) };
        if best.as_ref().is_none_or(|b| cost < b.0) {
            best = Some((cost, trial, left));
        }
    }
    match best {
        Some((_, trial, left)) => {
            ids.copy_from_slice(&trial);
            left
        }
        None => split_at_mean(ids, centroids, principal),
    }
}
const TRY_AABB: bool = false;
const TRY_EDGES: bool = true;

/// The box of a node and the axis to split it along. The split axis is
/// FCL's (principal axis of the vertex covariance); the box is the smallest
/// (`Obb::cost`) of a few orientations: that covariance frame (FCL's box),
/// the area-weighted covariance frame of the triangles (Gottschalk's
/// continuous fit, insensitive to uneven tessellation), the world axes
/// (architecture is mostly axis-aligned) and, for a single triangle, the
/// three frames along its edges (the smallest rectangle around a triangle
/// has a side on one of them).
fn fit_node(ids: &[u32], corners: &[[Vector3<f64>; 3]]) -> (Obb, Vector3<f64>) {
    let points = || ids.iter().flat_map(|&t| corners[t as usize].iter().copied());
    let cov = covariance_axes(&points);
    let split_axis = if SPLIT_CHOICE { cov.column(0).into_owned() } else { cov.column(0).into_owned() };
    let mut best = Obb::with_axes(cov, points);
    let mut consider = |axes: Matrix3<f64>| {
        let b = Obb::with_axes(axes, points);
        if b.cost() < best.cost() {
            best = b;
        }
    };
    if TRY_AREA {
        if let Some(axes) = area_covariance_axes(ids, corners) {
            consider(axes);
        }
    }
    if TRY_AABB {
        consider(Matrix3::identity());
    }
    if TRY_EDGES && ids.len() == 1 {
        let t = &corners[ids[0] as usize];
        if let Some(n) = (t[1] - t[0]).cross(&(t[2] - t[0])).try_normalize(0.0) {
            for k in 0..3 {
                if let Some(e) = (t[(k + 1) % 3] - t[k]).try_normalize(0.0) {
                    consider(Matrix3::from_columns(&[e, n.cross(&e), n]));
                }
            }
        }
    }
    (best, split_axis)
}

/// Principal axes of the triangles as surfaces (area-weighted second
/// moments, Gottschalk 2000); `None` when they have no area.
fn area_covariance_axes(ids: &[u32], corners: &[[Vector3<f64>; 3]]) -> Option<Matrix3<f64>> {
    let mut area = 0.0;
    let mut first = Vector3::zeros();
    for &i in ids {
        let t = &corners[i as usize];
        let a = 0.5 * (t[1] - t[0]).cross(&(t[2] - t[0])).norm();
        area += a;
        first += (t[0] + t[1] + t[2]) * (a / 3.0);
    }
    if !(area > 0.0) {
        return None;
    }
    let mean = first / area;
    let mut second = Matrix3::zeros();
    for &i in ids {
        let t = &corners[i as usize];
        let a = 0.5 * (t[1] - t[0]).cross(&(t[2] - t[0])).norm();
        let (p, q, r) = (t[0] - mean, t[1] - mean, t[2] - mean);
        let m = p + q + r;
        // Second moment of a triangle about `mean`: A/12 (m m' + p p' + q q' + r r').
        second += (m * m.transpose() + p * p.transpose() + q * q.transpose() + r * r.transpose()) * (a / 12.0);
    }
    Some(principal_axes(&(second / area)))
}

/// Reorders `ids` so that the triangles whose centroid projects on `axis` at
/// or below the mean projection come first; returns how many they are
/// (never 0 nor all: then half, as FCL does).
fn split_at_mean(ids: &mut [u32], centroids: &[Vector3<f64>], axis: &Vector3<f64>) -> usize {
    let mean = ids.iter().map(|&t| axis.dot(&centroids[t as usize])).sum::<f64>() / ids.len() as f64;
    let mut left = 0;
    for i in 0..ids.len() {
        if axis.dot(&centroids[ids[i] as usize]) <= mean {
            ids.swap(i, left);
            left += 1;
        }
    }
    if left == 0 || left == ids.len() {
        ids.len() / 2
    } else {
        left
    }
}

#[cfg(test)]
mod tests {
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
