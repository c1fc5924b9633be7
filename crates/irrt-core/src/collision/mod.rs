//! Mesh-against-mesh collision checking: a rigid robot triangle mesh at a
//! pose against a static environment mesh, boolean answer.
//!
//! The verdict is FCL's default `collide()` on two `BVHModel<OBBRSS>`
//! (Pan, Chitta, Manocha, "FCL: a general purpose library for collision and
//! proximity queries", ICRA 2012): collision iff some robot triangle, moved
//! to its pose, and some environment triangle intersect, touching included;
//! no continuous checking. The method is RAPID's (Gottschalk, Lin, Manocha,
//! "OBBTree", SIGGRAPH 1996): an OBB tree per mesh (`bvh`, `obb`), a
//! simultaneous descent of both (`traversal`) and a separating-axis triangle
//! test (`triangle`), which is exact for zero-area triangles too.
//!
//! ```text
//! let robot = Bvh::build(&robot_mesh, "robot")?;   // once per mesh
//! let env = Bvh::build(&env_mesh, "environment")?;
//! let hit = collide(&robot, &rotation, &translation, &env); // per state
//! ```

mod bvh;
mod obb;
mod pose;
mod traversal;
mod triangle;
mod trimesh;

#[cfg(test)]
mod testmesh;
#[cfg(test)]
mod tests;

pub use bvh::Bvh;
pub use traversal::collide;
pub use triangle::triangles_intersect;
pub use trimesh::TriMesh;

use nalgebra::{Matrix3, Vector3};

/// Reference for the tests: every robot triangle against every environment
/// triangle, no tree, same triangle test and pose arithmetic as [`collide`].
/// The meshes must be valid ([`TriMesh::validate`]).
pub fn collide_brute_force(robot: &TriMesh, rotation: &Matrix3<f64>, translation: &Vector3<f64>, env: &TriMesh) -> bool {
    let pose = pose::Pose::new(rotation, translation);
    let env_tris: Vec<[Vector3<f64>; 3]> =
        (0..env.triangles.len()).map(|i| pose.env_tri_to_robot(&env.corners(i).map(Vector3::from))).collect();
    (0..robot.triangles.len()).any(|i| {
        let p = robot.corners(i).map(Vector3::from);
        env_tris.iter().any(|q| triangle::intersect(&p, q))
    })
}
