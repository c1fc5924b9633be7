//! `simplify()`: shortcut a valid path on a `NativeProblem` without the GIL
//! (irrt_core::planner::simplify, the simplifier of `plan(..., simplify=True)`).

use irrt_core::path::validate_path;
use irrt_core::planner::simplify::simplify as shortcut;
use irrt_core::IrrtError;
use numpy::{IntoPyArray, PyArray2, PyReadonlyArray2};
use pyo3::prelude::*;

use crate::arrays::{defect, flat_states};
use crate::errors::IntoPyResult;
use crate::problem::NativeProblem;

/// A path (n, state_len) as one flat Vec: float64, the problem's width, finite.
fn path_states(path: &Bound<'_, PyAny>, state_len: usize) -> Result<Vec<f64>, IrrtError> {
    let arr: PyReadonlyArray2<'_, f64> = path
        .extract()
        .map_err(|_| IrrtError::input("path", format!("expected a 2-D float64 array of rows of {state_len} values")))?;
    let flat = flat_states(&arr, state_len, "path")?;
    if flat.iter().any(|v| !v.is_finite()) {
        return Err(IrrtError::input("path", "contains NaN or infinity"));
    }
    Ok(flat)
}

/// A valid path shortened by shortcutting (same end points, never longer),
/// re-validated as a whole; the input itself when nothing shorter is valid.
/// A path that is not valid to begin with raises InputError naming its
/// first defect.
#[cfg_attr(feature = "stub-gen", pyo3_stub_gen::derive::gen_stub_pyfunction)]
#[pyfunction]
#[pyo3(signature = (problem, path, seed=0))]
pub fn simplify<'py>(
    py: Python<'py>,
    problem: &NativeProblem,
    path: &Bound<'py, PyAny>,
    seed: u64,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let n = problem.problem.state_len();
    let flat = path_states(path, n).py_err()?;
    let si = &problem.problem.si;
    let out = py
        .detach(|| -> Result<Vec<f64>, IrrtError> {
            if let Err(d) = validate_path(si, &flat) {
                let why = match defect(&d) {
                    (i, "motion") => format!("motion {i} -> {} collides", i + 1),
                    (i, "out_of_bounds") => format!("state {i} is out of bounds"),
                    (i, _) => format!("state {i} is in collision"),
                };
                return Err(IrrtError::input(
                    "path",
                    format!("not a valid path ({why}); only a valid path can be simplified"),
                ));
            }
            Ok(shortcut(si, &flat, seed))
        })
        .py_err()?;
    let rows = out.len() / n;
    let arr = numpy::ndarray::Array2::from_shape_vec((rows, n), out)
        .map_err(|e| IrrtError::PlannerFailure(e.to_string()))
        .py_err()?;
    Ok(arr.into_pyarray(py))
}
