//! `irrt._core`: the PyO3 layer over irrt-core, and nothing else. Every
//! call that may take long (planning, batched validity) releases the GIL.

mod errors;
mod irrt_config;
mod plan;
mod problem;
mod session;
mod session_file;
mod simplify;
mod stop;
mod tree;

use pyo3::prelude::*;

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<problem::NativeProblem>()?;
    m.add_class::<irrt_config::NativeIrrtConfig>()?;
    m.add_class::<irrt_config::NativeUserPath>()?;
    m.add_class::<irrt_config::NativeUserTrace>()?;
    m.add_class::<session::NativeSession>()?;
    m.add_class::<session_file::NativeSavedSession>()?;
    m.add_class::<stop::StopFlag>()?;
    m.add_function(wrap_pyfunction!(plan::plan, m)?)?;
    m.add_function(wrap_pyfunction!(plan::plan_irrt, m)?)?;
    m.add_function(wrap_pyfunction!(plan::memory_node_budget, m)?)?;
    m.add_function(wrap_pyfunction!(simplify::simplify, m)?)?;
    Ok(())
}
