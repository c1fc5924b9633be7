//! I-RRT trees as Python dicts of numpy arrays: the final tree of
//! `plan_irrt(..., tree=True)` and a session's `nodes(since)`.

use irrt_core::interactive::publish::{NodeBatch, Published};
use irrt_core::interactive::IrrtPlanner;
use irrt_core::planner::NO_PARENT;
use irrt_core::IrrtError;
use numpy::ndarray::Array2;
use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::IntoPyResult;

/// Every node of `planner`'s tree with its current labels (the same copy a
/// session publishes for the viewer). Cheap enough to run once at the end,
/// inside the GIL-released section.
pub(crate) fn copy_tree(planner: &IrrtPlanner) -> NodeBatch {
    let mut t = Published::default();
    t.sync(planner, &mut Vec::new());
    NodeBatch {
        start: 0,
        states: t.states,
        parents: t.parents,
        classes: t.classes,
        collision_labels: t.collision_labels,
        distance_labels: t.distance_labels,
    }
}

/// `start`, `states` ((rows, state_len) float64), `parents` (int64, -1 for
/// the root), `classes` (uint8: 0 collision, 1 obstacle, 2 reached),
/// `collision_labels`, `distance_labels` (float32).
pub(crate) fn nodes_dict<'py>(py: Python<'py>, b: NodeBatch, state_len: usize) -> PyResult<Bound<'py, PyDict>> {
    let rows = b.parents.len();
    let states = Array2::from_shape_vec((rows, state_len), b.states)
        .map_err(|e| IrrtError::PlannerFailure(e.to_string()))
        .py_err()?;
    let parents: Vec<i64> = b.parents.iter().map(|&p| if p == NO_PARENT { -1 } else { i64::from(p) }).collect();
    let d = PyDict::new(py);
    d.set_item("start", b.start)?;
    d.set_item("states", states.into_pyarray(py))?;
    d.set_item("parents", parents.into_pyarray(py))?;
    d.set_item("classes", b.classes.into_pyarray(py))?;
    d.set_item("collision_labels", b.collision_labels.into_pyarray(py))?;
    d.set_item("distance_labels", b.distance_labels.into_pyarray(py))?;
    Ok(d)
}
