//! The one mapping from core errors to Python exceptions: each `IrrtError`
//! variant raises the class of the same meaning from `irrt.errors`, so
//! Python code catches one hierarchy whatever layer raised.

use irrt_core::IrrtError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// `irrt.errors.<class>(message, **kwargs)` as a Python exception.
fn raise(py: Python<'_>, class: &str, message: String, kwargs: &[(&str, &str)]) -> PyErr {
    let built = (|| -> PyResult<PyErr> {
        let module = py.import("irrt.errors")?;
        let cls = module.getattr(class)?;
        let kw = PyDict::new(py);
        for (k, v) in kwargs {
            kw.set_item(k, v)?;
        }
        let exc = cls.call((message.clone(),), Some(&kw))?;
        Ok(PyErr::from_value(exc))
    })();
    built.unwrap_or_else(|e| e)
}

pub fn to_py(err: IrrtError) -> PyErr {
    Python::attach(|py| match &err {
        IrrtError::InvalidInput { field, message } => raise(py, "InputError", message.clone(), &[("field", field)]),
        IrrtError::InvalidMesh { .. } => raise(py, "MeshError", err.to_string(), &[]),
        IrrtError::InvalidState { which, .. } => raise(py, "InvalidStateError", err.to_string(), &[("field", which)]),
        IrrtError::PlannerFailure(_) => raise(py, "PlannerError", err.to_string(), &[]),
        IrrtError::SessionFile { path, issue, message } => {
            raise(py, "SessionFileError", message.clone(), &[("file", path), ("kind", issue.name())])
        }
    })
}

pub trait IntoPyResult<T> {
    fn py_err(self) -> PyResult<T>;
}

impl<T> IntoPyResult<T> for Result<T, IrrtError> {
    fn py_err(self) -> PyResult<T> {
        self.map_err(to_py)
    }
}
