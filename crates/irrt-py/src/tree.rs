//! `NodeBatch`: I-RRT tree nodes as numpy arrays — the final tree of
//! `plan_irrt(..., tree=True)` and a session's `nodes(since)`.

use irrt_core::interactive::publish::{NodeBatch as CoreBatch, Published};
use irrt_core::interactive::IrrtPlanner;
use irrt_core::planner::NO_PARENT;
use irrt_core::IrrtError;
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::prelude::*;

use crate::errors::IntoPyResult;
use crate::mapping::pymethods_with_mapping;

/// Every node of `planner`'s tree with its current labels (the same copy a
/// session publishes for the viewer). Cheap enough to run once at the end,
/// inside the GIL-released section.
pub(crate) fn copy_tree(planner: &IrrtPlanner) -> CoreBatch {
    let mut t = Published::default();
    t.sync(planner, &mut Vec::new());
    CoreBatch {
        start: 0,
        states: t.states,
        parents: t.parents,
        classes: t.classes,
        collision_labels: t.collision_labels,
        distance_labels: t.distance_labels,
        sides: t.sides,
    }
}

const FIELDS: &[&str] = &["start", "states", "parents", "classes", "collision_labels", "distance_labels", "sides"];

/// Nodes `start..start + len`: `states` ((rows, state_len) float64),
/// `parents` (int64, -1 for the root), `classes` (uint8: 0 collision,
/// 1 obstacle, 2 reached), `collision_labels`, `distance_labels` (float32),
/// `sides` (uint8: 0 the start's tree, 1 the goal's, I-RRT-Connect).
#[cfg_attr(feature = "stub-gen", pyo3_stub_gen::derive::gen_stub_pyclass)]
#[pyclass(module = "irrt._core", frozen)]
pub struct NodeBatch {
    #[pyo3(get)]
    start: usize,
    #[pyo3(get)]
    states: Py<PyArray2<f64>>,
    #[pyo3(get)]
    parents: Py<PyArray1<i64>>,
    #[pyo3(get)]
    classes: Py<PyArray1<u8>>,
    #[pyo3(get)]
    collision_labels: Py<PyArray1<f32>>,
    #[pyo3(get)]
    distance_labels: Py<PyArray1<f32>>,
    #[pyo3(get)]
    sides: Py<PyArray1<u8>>,
    len: usize,
}

pymethods_with_mapping!(NodeBatch, FIELDS, {
    fn __len__(&self) -> usize {
        self.len
    }
});

impl NodeBatch {
    pub(crate) fn new(py: Python<'_>, b: CoreBatch, state_len: usize) -> PyResult<Self> {
        let rows = b.parents.len();
        let states = Array2::from_shape_vec((rows, state_len), b.states)
            .map_err(|e| IrrtError::PlannerFailure(e.to_string()))
            .py_err()?;
        let parents: Vec<i64> = b.parents.iter().map(|&p| if p == NO_PARENT { -1 } else { i64::from(p) }).collect();
        Ok(NodeBatch {
            start: b.start,
            states: states.into_pyarray(py).unbind(),
            parents: parents.into_pyarray(py).unbind(),
            classes: b.classes.into_pyarray(py).unbind(),
            collision_labels: b.collision_labels.into_pyarray(py).unbind(),
            distance_labels: b.distance_labels.into_pyarray(py).unbind(),
            sides: b.sides.into_pyarray(py).unbind(),
            len: rows,
        })
    }
}
