//! Mesh-against-mesh collision checking: a rigid robot triangle mesh at a
//! pose against a static environment mesh, boolean answer.
//!
//! The verdict is FCL's default `collide()` on two `BVHModel<OBBRSS>`
//! (Pan, Chitta, Manocha, "FCL: a general purpose library for collision and
//! proximity queries", ICRA 2012): collision iff some robot triangle, moved
//! to its pose, and some environment triangle intersect, touching included;
//! no continuous checking. The method is RAPID's (Gottschalk, Lin, Manocha,
//! "OBBTree", SIGGRAPH 1996):
//! - `obb`: oriented boxes, their fit and the 15-axis overlap test;
//! - `fit`, `bvh`: one flat OBB tree per mesh, one triangle per leaf;
//! - `traversal` (with `scratch`, `pose`): the simultaneous descent of both
//!   trees, stopping at the first touching triangle pair (the thread's last
//!   touching pair is tried before it);
//! - `quad`: the boxes two levels below a node, tested four at a time in
//!   `f32` lanes (undecided ones in `f64`), for the descent;
//! - `triangle`: the separating-axis triangle test of RAPID / FCL, with the
//!   same arithmetic, completed for zero-area triangles.
//!
//! The only verdicts that can differ from FCL's are pairs involving a
//! zero-area triangle that FCL's 17 axes cannot separate although they do
//! not touch (e.g. a segment beside a triangle in its plane): FCL reports
//! them as touching when their boxes overlap, here they are free. Given the
//! same vertices and pose, proper triangle pairs get FCL's verdict to the
//! last bit.
//!
//! ```text
//! let robot = Bvh::build(&robot_mesh, "robot")?;   // once per mesh
//! let env = Bvh::build(&env_mesh, "environment")?;
//! let hit = collide(&robot, &rotation, &translation, &env); // per state
//! ```

mod bvh;
pub mod distance;
mod fit;
mod obb;
mod pose;
mod quad;
mod scratch;
mod traversal;
mod triangle;
mod trimesh;

#[cfg(test)]
mod degenerate_tests;
#[cfg(test)]
mod exact;
#[cfg(test)]
mod testmesh;
#[cfg(test)]
mod tests;

pub use bvh::Bvh;
pub use traversal::collide;
pub use triangle::triangles_intersect;
pub use trimesh::{TriMesh, MAX_COORDINATE, MIN_COORDINATE};

use nalgebra::{Matrix3, Vector3};

/// Reference for the tests: every robot triangle against every environment
/// triangle, no tree, same triangle test and pose arithmetic as [`collide`].
/// The meshes must be valid ([`TriMesh::validate`]; an index out of range
/// panics). Unlike [`collide`], a non-finite pose is not special-cased.
pub fn collide_brute_force(
    robot: &TriMesh,
    rotation: &Matrix3<f64>,
    translation: &Vector3<f64>,
    env: &TriMesh,
) -> bool {
    let pose = pose::Pose::new(rotation, translation);
    let env_tris: Vec<[Vector3<f64>; 3]> =
        (0..env.triangles.len()).map(|i| pose.env_tri_to_robot(&env.corners(i).map(Vector3::from))).collect();
    (0..robot.triangles.len()).any(|i| {
        let p = robot.corners(i).map(Vector3::from);
        env_tris.iter().any(|q| triangle::intersect(&p, q))
    })
}
