//! Indexed triangle meshes, as handed over by the loaders, and their checks.

use crate::error::{IrrtError, Result};

/// Largest coordinate magnitude a mesh may have, and smallest nonzero one:
/// within them the products the triangle test forms (up to fourth degree in
/// coordinate differences) neither overflow nor underflow, and on exactly
/// representable input its verdicts are exact (`degenerate_tests.rs`).
/// (Meshes scaled to 4e102 or to 1e-108 had touching triangles reported free.)
/// float32 mesh files (STL, COLLADA) always fit: their smallest nonzero
/// magnitude is 1.4e-45, their largest 3.4e38.
pub const MAX_COORDINATE: f64 = 1e50;
pub const MIN_COORDINATE: f64 = 1e-50;

/// An indexed triangle soup. Zero-area and duplicate triangles are allowed:
/// the collision test treats them conservatively (see `triangle.rs`).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TriMesh {
    pub vertices: Vec<[f64; 3]>,
    pub triangles: Vec<[u32; 3]>,
}

impl TriMesh {
    pub fn new(vertices: Vec<[f64; 3]>, triangles: Vec<[u32; 3]>) -> Self {
        TriMesh { vertices, triangles }
    }

    /// Every vertex finite and within [`MAX_COORDINATE`] (nonzero ones above
    /// [`MIN_COORDINATE`]), every index in range; `name` goes into the error.
    pub fn validate(&self, name: &str) -> Result<()> {
        let invalid = |message: String| IrrtError::InvalidMesh { name: name.to_string(), message };
        if let Some((i, v)) = self.vertices.iter().enumerate().find(|(_, v)| v.iter().any(|c| !c.is_finite())) {
            return Err(invalid(format!("vertex {i} is not finite: {v:?}")));
        }
        let out_of_range = |c: &f64| *c != 0.0 && !(MIN_COORDINATE..=MAX_COORDINATE).contains(&c.abs());
        if let Some((i, v)) = self.vertices.iter().enumerate().find(|(_, v)| v.iter().any(out_of_range)) {
            return Err(invalid(format!(
                "vertex {i} has a coordinate out of range: {v:?} (nonzero coordinates must be between 1e-50 and 1e50 in magnitude; rescale the mesh)"
            )));
        }
        let n = self.vertices.len();
        // The tree numbers its 2n - 1 nodes in `u32`s, kept below 2^31 (a
        // quad's `u32::MAX` marks an unused lane).
        if self.triangles.len() > 1 << 30 {
            return Err(invalid(format!("{} triangles is too many", self.triangles.len())));
        }
        for (i, t) in self.triangles.iter().enumerate() {
            if let Some(&k) = t.iter().find(|&&k| k as usize >= n) {
                return Err(invalid(format!("triangle {i} refers to vertex {k}, but the mesh has {n} vertices")));
            }
        }
        Ok(())
    }

    /// The three corners of triangle `i` (indices must be valid).
    pub(crate) fn corners(&self, i: usize) -> [[f64; 3]; 3] {
        let t = self.triangles[i];
        [self.vertices[t[0] as usize], self.vertices[t[1] as usize], self.vertices[t[2] as usize]]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn valid_mesh_passes() {
        let m = TriMesh::new(vec![[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]], vec![[0, 1, 2], [0, 0, 0]]);
        assert_eq!(m.validate("tri"), Ok(()));
        assert_eq!(TriMesh::default().validate("empty"), Ok(()));
    }

    #[test]
    fn non_finite_vertex_is_rejected() {
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let m = TriMesh::new(vec![[0.0; 3], [1.0, bad, 0.0], [0.0, 1.0, 0.0]], vec![[0, 1, 2]]);
            match m.validate("robot") {
                Err(IrrtError::InvalidMesh { name, message }) => {
                    assert_eq!(name, "robot");
                    assert!(message.contains("vertex 1"), "{message}");
                }
                other => panic!("expected InvalidMesh, got {other:?}"),
            }
        }
    }

    #[test]
    fn out_of_range_index_is_rejected() {
        let m = TriMesh::new(vec![[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]], vec![[0, 1, 2], [1, 2, 3]]);
        match m.validate("env") {
            Err(IrrtError::InvalidMesh { name, message }) => {
                assert_eq!(name, "env");
                assert!(message.contains("triangle 1") && message.contains("vertex 3"), "{message}");
            }
            other => panic!("expected InvalidMesh, got {other:?}"),
        }
    }
}
