//! `irrt._core`: the PyO3 layer over irrt-core, and nothing else. Every
//! call that may take long (planning, batched validity) releases the GIL.

mod args;
mod arrays;
mod clearance;
mod errors;
mod feedback;
mod irrt_config;
mod mapping;
mod path_check;
mod plan;
mod planner_config;
mod problem;
mod result;
mod session;
mod session_file;
mod simplify;
mod stop;
#[cfg(feature = "stub-gen")]
mod stubs;
mod tree;
mod user;

use irrt_core::interactive::config::MAX_K;
use irrt_core::interactive::session::FU_HORIZON_SECONDS;
use irrt_core::interactive::{SamplerKind, UserClock};
use pyo3::prelude::*;
use pyo3::types::PyTuple;

/// The core's names and limits, for Python's own checks and choices (so
/// the readers' errors name the file and key, and argparse lists choices).
fn constants(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("SAMPLERS", PyTuple::new(m.py(), SamplerKind::NAMES)?)?;
    m.add("CLOCKS", PyTuple::new(m.py(), UserClock::NAMES)?)?;
    m.add("MAX_K", MAX_K)?;
    m.add("FU_HORIZON_SECONDS", FU_HORIZON_SECONDS)?;
    // Motion validation below this resolution (a fraction of the extent) would overflow its check count.
    m.add("MIN_RESOLUTION", irrt_core::space::MIN_RESOLUTION)?;
    // Mesh coordinates (nonzero ones) within which the collision test neither overflows nor underflows.
    m.add("MAX_COORDINATE", irrt_core::collision::MAX_COORDINATE)?;
    m.add("MIN_COORDINATE", irrt_core::collision::MIN_COORDINATE)?;
    Ok(())
}

/// What `irrt._core` declares, for the stub generator (`src/bin/stub_gen.rs`).
#[cfg(feature = "stub-gen")]
pub fn stub_info() -> pyo3_stub_gen::Result<pyo3_stub_gen::StubInfo> {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    pyo3_stub_gen::StubInfo::from_pyproject_toml(root.join("pyproject.toml"))
}

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    errors::register(m)?;
    constants(m)?;
    m.add_class::<problem::NativeProblem>()?;
    m.add_class::<irrt_config::IrrtConfig>()?;
    m.add_class::<planner_config::RrtConfig>()?;
    m.add_class::<planner_config::RrtConnectConfig>()?;
    m.add_class::<result::PlanResult>()?;
    m.add_class::<feedback::Feedback>()?;
    m.add_class::<feedback::Adapted>()?;
    m.add_class::<tree::NodeBatch>()?;
    m.add_class::<path_check::PathCheck>()?;
    m.add_class::<user::NativeUserPath>()?;
    m.add_class::<user::NativeUserTrace>()?;
    m.add_class::<session::NativeSession>()?;
    m.add_class::<session_file::NativeSavedSession>()?;
    m.add_class::<stop::StopFlag>()?;
    m.add_function(wrap_pyfunction!(plan::plan, m)?)?;
    m.add_function(wrap_pyfunction!(plan::plan_irrt, m)?)?;
    m.add_function(wrap_pyfunction!(plan::memory_node_budget, m)?)?;
    m.add_function(wrap_pyfunction!(simplify::simplify, m)?)?;
    Ok(())
}
