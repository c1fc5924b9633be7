//! `NativeProblem`'s proximity queries (issue 14), batched with the GIL
//! released: the arrays they return, built here so `problem.rs` only
//! declares the methods.

use irrt_core::clearance::{check_clearance, rigid_body, with_min_clearance};
use irrt_core::contact::ContactModel;
use irrt_core::{IrrtError, Problem};
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::prelude::*;

use crate::errors::IntoPyResult;

/// (n,) distances, (n, 3) robot points, (n, 3) environment points.
pub type SeparationArrays<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray2<f64>>, Bound<'py, PyArray2<f64>>);

fn rows<'py>(py: Python<'py>, flat: Vec<f64>, field: &str) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let n = flat.len() / 3;
    let arr = numpy::ndarray::Array2::from_shape_vec((n, 3), flat)
        .map_err(|e| IrrtError::input(field, e.to_string()))
        .py_err()?;
    Ok(arr.into_pyarray(py))
}

/// Minimum distance and witness points per state; a touching or intersecting
/// state has distance 0 and NaN points, an empty mesh infinity and NaN.
pub fn separations<'py>(
    py: Python<'py>,
    problem: &Problem,
    flat: &[f64],
    threads: Option<usize>,
) -> PyResult<SeparationArrays<'py>> {
    let checker = rigid_body(problem).py_err()?;
    let n = problem.state_len();
    let out = py.detach(|| checker.separations(flat, n, threads));
    let (mut d, mut p, mut q) = (Vec::with_capacity(out.len()), Vec::new(), Vec::new());
    for s in out {
        match s {
            Some(s) if s.distance > 0.0 => {
                d.push(s.distance);
                p.extend(s.robot_point.iter());
                q.extend(s.env_point.iter());
            }
            other => {
                d.push(if other.is_some() { 0.0 } else { f64::INFINITY });
                p.extend([f64::NAN; 3]);
                q.extend([f64::NAN; 3]);
            }
        }
    }
    Ok((d.into_pyarray(py), rows(py, p, "robot points")?, rows(py, q, "environment points")?))
}

/// Clearance at least `d` per state.
pub fn clearances_ok(
    py: Python<'_>,
    problem: &Problem,
    flat: &[f64],
    d: f64,
    threads: Option<usize>,
) -> PyResult<Vec<bool>> {
    let d = check_clearance("clearance", d).py_err()?;
    let checker = rigid_body(problem).py_err()?;
    let n = problem.state_len();
    Ok(py.detach(|| checker.clearances_ok(flat, n, d, threads)))
}

/// (n,) depths and (n, 3) directions.
pub type PenetrationArrays<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray2<f64>>);

/// (n,) depths and (n, 3) directions; NaN for a free state.
pub fn penetrations<'py>(
    py: Python<'py>,
    problem: &Problem,
    flat: &[f64],
    threads: Option<usize>,
) -> PyResult<PenetrationArrays<'py>> {
    let checker = rigid_body(problem).py_err()?;
    let n = problem.state_len();
    let out = py.detach(|| checker.penetrations(flat, n, threads));
    let (mut depth, mut dir) = (Vec::with_capacity(out.len()), Vec::new());
    for p in out {
        match p {
            Some(p) => {
                depth.push(p.depth);
                dir.extend(p.direction.iter());
            }
            None => {
                depth.push(f64::NAN);
                dir.extend([f64::NAN; 3]);
            }
        }
    }
    Ok((depth.into_pyarray(py), rows(py, dir, "directions")?))
}

/// (n, 3) forces and (n,) signed distances (infinity beyond the band).
pub fn contact_forces<'py>(
    py: Python<'py>,
    problem: &Problem,
    flat: &[f64],
    model: [f64; 3],
) -> PyResult<PenetrationArrays<'py>> {
    let model = ContactModel::new(model[0], model[1], model[2]).py_err()?;
    let checker = rigid_body(problem).py_err()?;
    let n = problem.state_len();
    checker.prepare_distance();
    let out: Vec<_> = py.detach(|| flat.chunks_exact(n).map(|s| model.force(checker, s)).collect());
    let signed: Vec<f64> = out.iter().map(|f| f.signed_distance).collect();
    let force: Vec<f64> = out.iter().flat_map(|f| f.force.iter().copied()).collect();
    Ok((signed.into_pyarray(py), rows(py, force, "forces")?))
}

/// The problem with states valid only at clearance ≥ `d`.
pub fn with_clearance(problem: &Problem, d: f64) -> PyResult<Problem> {
    with_min_clearance(problem, d).py_err()
}

/// The problem's minimum clearance (0 for a plain one).
pub fn min_clearance(problem: &Problem) -> f64 {
    rigid_body(problem).map(|c| c.min_clearance()).unwrap_or(0.0)
}
