//! numpy arrays in and out of the core's flat vectors: meshes, rows of
//! states, one state, flag arrays; and a path defect as `(index, kind)`.

use irrt_core::collision::TriMesh;
use irrt_core::path::PathDefect;
use irrt_core::IrrtError;
use numpy::{PyArray1, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;

/// One flag per state, as a numpy bool array (a type of its own only so the
/// stub generator, which has no numpy bool, can name it).
pub struct BoolArray<'py>(pub(crate) Bound<'py, PyArray1<bool>>);

impl<'py> IntoPyObject<'py> for BoolArray<'py> {
    type Target = PyArray1<bool>;
    type Output = Bound<'py, PyArray1<bool>>;
    type Error = std::convert::Infallible;
    fn into_pyobject(self, _py: Python<'py>) -> Result<Self::Output, Self::Error> {
        Ok(self.0)
    }
}

#[cfg(feature = "stub-gen")]
impl pyo3_stub_gen::PyStubType for BoolArray<'_> {
    fn type_output() -> pyo3_stub_gen::TypeInfo {
        pyo3_stub_gen::TypeInfo {
            name: "numpy.typing.NDArray[numpy.bool_]".into(),
            source_module: None,
            import: ["numpy".into(), "numpy.typing".into()].into_iter().collect(),
            type_refs: Default::default(),
        }
    }
}

pub(crate) fn mesh_from(
    vertices: &PyReadonlyArray2<'_, f64>,
    triangles: &PyReadonlyArray2<'_, i64>,
    name: &str,
) -> Result<TriMesh, IrrtError> {
    let v = vertices.as_array();
    let t = triangles.as_array();
    if v.ncols() != 3 || t.ncols() != 3 {
        return Err(IrrtError::InvalidMesh {
            name: name.into(),
            message: "vertices and triangles must have 3 columns".into(),
        });
    }
    let nv = v.nrows() as i64;
    let verts = v.rows().into_iter().map(|r| [r[0], r[1], r[2]]).collect();
    let mut tris = Vec::with_capacity(t.nrows());
    for (i, r) in t.rows().into_iter().enumerate() {
        if r.iter().any(|&k| k < 0 || k >= nv) {
            return Err(IrrtError::InvalidMesh {
                name: name.into(),
                message: format!("triangle {i} has a vertex index out of range"),
            });
        }
        tris.push([r[0] as u32, r[1] as u32, r[2] as u32]);
    }
    Ok(TriMesh::new(verts, tris))
}

/// Rows of a (n, state_len) array as one flat Vec, checking the width.
pub(crate) fn flat_states(
    states: &PyReadonlyArray2<'_, f64>,
    state_len: usize,
    field: &str,
) -> Result<Vec<f64>, IrrtError> {
    if states.shape()[1] != state_len {
        return Err(IrrtError::input(field, format!("expected {state_len} columns, got {}", states.shape()[1])));
    }
    Ok(states.as_array().iter().copied().collect())
}

/// A path defect as `(index, kind)`: kind is "out_of_bounds", "collision"
/// (state `index`) or "motion" (from `index` to `index + 1`).
pub(crate) fn defect(d: &PathDefect) -> (usize, &'static str) {
    match *d {
        PathDefect::State { index, out_of_bounds: true } => (index, "out_of_bounds"),
        PathDefect::State { index, .. } => (index, "collision"),
        PathDefect::Motion { index } => (index, "motion"),
    }
}

pub(crate) fn one_state(s: &PyReadonlyArray1<'_, f64>, state_len: usize, field: &str) -> Result<Vec<f64>, IrrtError> {
    let v: Vec<f64> = s.as_array().iter().copied().collect();
    if v.len() != state_len {
        return Err(IrrtError::input(field, format!("expected {state_len} values, got {}", v.len())));
    }
    Ok(v)
}
