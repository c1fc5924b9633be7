//! `StopFlag`: stops a running `plan()` / `plan_irrt()` from another thread
//! or a signal handler. Planning runs without the GIL, so the flag is a
//! native atomic the planner reads at every iteration; setting it takes no
//! lock and never waits.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use pyo3::prelude::*;

#[cfg_attr(feature = "stub-gen", pyo3_stub_gen::derive::gen_stub_pyclass)]
#[pyclass(module = "irrt._core", frozen)]
#[derive(Default)]
pub struct StopFlag {
    pub(crate) flag: Arc<AtomicBool>,
}

#[cfg_attr(feature = "stub-gen", pyo3_stub_gen::derive::gen_stub_pymethods)]
#[pymethods]
impl StopFlag {
    #[new]
    fn new() -> Self {
        Self::default()
    }

    /// Asks every planner running with this flag to return (status "stopped").
    fn set(&self) {
        self.flag.store(true, Ordering::Relaxed);
    }

    fn clear(&self) {
        self.flag.store(false, Ordering::Relaxed);
    }

    #[getter]
    fn is_set(&self) -> bool {
        self.flag.load(Ordering::Relaxed)
    }

    fn __repr__(&self) -> String {
        format!("StopFlag(is_set={})", if self.is_set() { "True" } else { "False" })
    }
}
