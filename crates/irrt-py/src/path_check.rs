//! `PathCheck`: the outcome of validating a path (`NativeProblem.validate_path`).

use pyo3::prelude::*;

/// `valid`, else the first bad `index` and its `kind`: `"out_of_bounds"`
/// or `"collision"` for state `index`, or `"motion"` for the motion from
/// state `index` to `index + 1`.
#[cfg_attr(feature = "stub-gen", pyo3_stub_gen::derive::gen_stub_pyclass)]
#[pyclass(module = "irrt._core", frozen, eq)]
#[derive(Clone, PartialEq)]
pub struct PathCheck {
    #[pyo3(get)]
    valid: bool,
    #[pyo3(get)]
    index: Option<usize>,
    #[pyo3(get)]
    kind: Option<String>,
}

#[cfg_attr(feature = "stub-gen", pyo3_stub_gen::derive::gen_stub_pymethods)]
#[pymethods]
impl PathCheck {
    #[new]
    #[pyo3(signature = (valid, index=None, kind=None))]
    fn new(valid: bool, index: Option<usize>, kind: Option<String>) -> Self {
        PathCheck { valid, index, kind }
    }

    /// One line: "valid", "state 3 is in collision", "motion 2 -> 3 collides", ...
    fn describe(&self) -> String {
        match (self.valid, self.index, self.kind.as_deref()) {
            (true, ..) => "valid".to_string(),
            (false, Some(i), Some("motion")) => format!("motion {i} -> {} collides", i + 1),
            (false, i, kind) => {
                let what = if kind == Some("out_of_bounds") { "is out of bounds" } else { "is in collision" };
                let i = i.map_or("?".to_string(), |i| i.to_string());
                format!("state {i} {what}")
            }
        }
    }

    fn __repr__(&self) -> String {
        let kind = self.kind.as_ref().map_or("None".to_string(), |k| format!("'{k}'"));
        let index = self.index.map_or("None".to_string(), |i| i.to_string());
        let valid = if self.valid { "True" } else { "False" };
        format!("PathCheck(valid={valid}, index={index}, kind={kind})")
    }
}

impl PathCheck {
    pub(crate) fn of(defect: Option<(usize, &str)>) -> Self {
        match defect {
            None => PathCheck { valid: true, index: None, kind: None },
            Some((i, kind)) => PathCheck { valid: false, index: Some(i), kind: Some(kind.to_string()) },
        }
    }
}
