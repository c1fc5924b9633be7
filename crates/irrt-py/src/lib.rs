//! `irrt._core`: the PyO3 layer over irrt-core, and nothing else. Every
//! call that may take long (planning, batched validity) releases the GIL.

mod errors;
mod plan;
mod problem;

use pyo3::prelude::*;

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<problem::NativeProblem>()?;
    m.add_function(wrap_pyfunction!(plan::plan, m)?)?;
    Ok(())
}
