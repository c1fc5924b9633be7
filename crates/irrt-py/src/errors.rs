//! irrt's exceptions, defined here once and re-exported by `irrt.errors`,
//! and the one mapping from core errors onto them: each `IrrtError` variant
//! raises the class of the same meaning, so Python code catches one
//! hierarchy whatever layer raised.
//!
//! ```text
//! IrrtError(Exception)
//! ├── InputError(IrrtError, ValueError)   file, field, message
//! │   ├── MeshError
//! │   ├── InvalidStateError
//! │   └── SessionFileError                 + kind
//! └── PlannerError(IrrtError, RuntimeError)
//! ```
//!
//! `IrrtError` is a plain `create_exception!`; the others have two bases or
//! keyword arguments, which that macro cannot give, so they are built once
//! with `type(name, bases, namespace)` and an `__init__` written here.

use irrt_core::IrrtError as CoreError;
use pyo3::exceptions::{PyBaseException, PyException, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyDict, PyString, PyTuple, PyType};

pyo3::create_exception!(irrt.errors, IrrtError, PyException, "Base class of irrt's errors.");

const INPUT_DOC: &str = "Bad input: ``file`` and ``field`` say where, ``message`` what.";
const SESSION_FILE_DOC: &str = "A saved session (docs/session-format.md) that cannot be used; ``file`` names it.

``kind`` says why: ``\"io\"`` (cannot be read or written), ``\"format\"`` (not a session file),
``\"version\"`` (a newer format), ``\"corrupt\"`` (truncated or damaged), ``\"problem\"`` (saved for
another problem).";

/// The exception classes built at import, by name.
struct Classes {
    input: Py<PyType>,
    mesh: Py<PyType>,
    invalid_state: Py<PyType>,
    session_file: Py<PyType>,
    planner: Py<PyType>,
}

static CLASSES: PyOnceLock<Classes> = PyOnceLock::new();

/// `text` with control characters escaped (`\n`, `\x00`, `\x1b`), as
/// Python's `repr` escapes them: an error stays one line, and a crafted
/// file name cannot send terminal escapes.
#[cfg_attr(feature = "stub-gen", pyo3_stub_gen::derive::gen_stub_pyfunction)]
#[pyfunction]
pub fn printable(text: &Bound<'_, PyString>) -> PyResult<String> {
    let s = text.to_str()?;
    if text.call_method0("isprintable")?.extract::<bool>()? {
        return Ok(s.to_string());
    }
    let py = text.py();
    let mut out = String::with_capacity(s.len() + 8);
    for c in s.chars() {
        let one = PyString::new(py, c.encode_utf8(&mut [0; 4]));
        if one.call_method0("isprintable")?.extract::<bool>()? {
            out.push(c);
        } else {
            let r: String = one.repr()?.extract()?;
            out.push_str(&r[1..r.len() - 1]);
        }
    }
    Ok(out)
}

/// `InputError.__init__`: the attributes, and one printable line
/// `file: field: message` as the exception's text.
fn init_input(
    slf: &Bound<'_, PyAny>,
    message: &Bound<'_, PyAny>,
    file: Option<&Bound<'_, PyAny>>,
    field: Option<&Bound<'_, PyAny>>,
) -> PyResult<()> {
    let py = slf.py();
    slf.setattr("file", file)?;
    slf.setattr("field", field)?;
    slf.setattr("message", message)?;
    let mut parts = Vec::new();
    for p in [file, field].into_iter().flatten() {
        if p.is_truthy()? {
            parts.push(p.str()?.to_string());
        }
    }
    let text = message.str()?.to_string();
    let line = if parts.is_empty() { text } else { format!("{}: {text}", parts.join(": ")) };
    let line = printable(&PyString::new(py, &line))?;
    py.get_type::<PyBaseException>().getattr("__init__")?.call1((slf, line))?;
    Ok(())
}

#[pyfunction]
#[pyo3(signature = (slf, /, message, *, file=None, field=None), text_signature = "(self, /, message, *, file=None, field=None)")]
fn input_error_init(
    slf: &Bound<'_, PyAny>,
    message: &Bound<'_, PyAny>,
    file: Option<&Bound<'_, PyAny>>,
    field: Option<&Bound<'_, PyAny>>,
) -> PyResult<()> {
    init_input(slf, message, file, field)
}

#[pyfunction]
#[pyo3(
    signature = (slf, /, message, *, file=None, field=None, kind="corrupt"),
    text_signature = "(self, /, message, *, file=None, field=None, kind='corrupt')"
)]
fn session_file_error_init(
    slf: &Bound<'_, PyAny>,
    message: &Bound<'_, PyAny>,
    file: Option<&Bound<'_, PyAny>>,
    field: Option<&Bound<'_, PyAny>>,
    kind: &str,
) -> PyResult<()> {
    init_input(slf, message, file, field)?;
    slf.setattr("kind", kind)
}

/// An `__init__` and the attributes it sets, with their class-level defaults.
type Init<'a, 'py> = Option<(Bound<'py, PyAny>, &'a [(&'a str, Option<&'a str>)])>;

/// `type(name, bases, {...})` in `irrt.errors`, with `__init__` bound as a
/// method (`functools.partialmethod`: a native function does not bind) and
/// the attributes it sets declared on the class (`attrs`, their defaults).
fn class<'py>(
    py: Python<'py>,
    name: &str,
    bases: Bound<'py, PyTuple>,
    doc: &str,
    init: Init<'_, 'py>,
) -> PyResult<Py<PyType>> {
    let ns = PyDict::new(py);
    ns.set_item("__module__", "irrt.errors")?;
    ns.set_item("__doc__", doc)?;
    if let Some((f, attrs)) = init {
        ns.set_item("__init__", py.import("functools")?.getattr("partialmethod")?.call1((f,))?)?;
        for (attr, default) in attrs {
            ns.set_item(attr, default)?;
        }
    }
    let t = py.get_type::<PyType>().call1((name, bases, ns))?;
    Ok(t.cast_into::<PyType>()?.unbind())
}

fn classes(py: Python<'_>) -> PyResult<&Classes> {
    CLASSES.get_or_try_init(py, || {
        let base = py.get_type::<IrrtError>();
        let input_init = wrap_pyfunction!(input_error_init, py)?.into_any();
        let input = class(
            py,
            "InputError",
            PyTuple::new(py, [base.clone(), py.get_type::<PyValueError>()])?,
            INPUT_DOC,
            Some((input_init, &[("file", None), ("field", None), ("message", Some(""))])),
        )?;
        let sub = |name: &str, doc: &str, init: Init<'_, '_>| {
            class(py, name, PyTuple::new(py, [input.bind(py).clone()])?, doc, init)
        };
        let session_init = wrap_pyfunction!(session_file_error_init, py)?.into_any();
        Ok(Classes {
            mesh: sub("MeshError", "A mesh file that cannot be read or used.", None)?,
            invalid_state: sub("InvalidStateError", "A start or goal state outside the bounds or in collision.", None)?,
            session_file: sub(
                "SessionFileError",
                SESSION_FILE_DOC,
                Some((session_init, &[("kind", Some("corrupt"))])),
            )?,
            planner: class(
                py,
                "PlannerError",
                PyTuple::new(py, [base, py.get_type::<PyRuntimeError>()])?,
                "The planner failed (e.g. its native thread panicked).",
                None,
            )?,
            input,
        })
    })
}

/// Adds the classes and `printable` to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    let c = classes(py)?;
    m.add("IrrtError", py.get_type::<IrrtError>())?;
    m.add("InputError", c.input.bind(py))?;
    m.add("MeshError", c.mesh.bind(py))?;
    m.add("InvalidStateError", c.invalid_state.bind(py))?;
    m.add("SessionFileError", c.session_file.bind(py))?;
    m.add("PlannerError", c.planner.bind(py))?;
    m.add_function(wrap_pyfunction!(printable, m)?)?;
    Ok(())
}

/// `class(message, **kwargs)` as a Python exception.
fn raise(py: Python<'_>, class: impl Fn(&Classes) -> &Py<PyType>, message: String, kwargs: &[(&str, &str)]) -> PyErr {
    let built = (|| -> PyResult<PyErr> {
        let cls = class(classes(py)?).bind(py);
        let kw = PyDict::new(py);
        for (k, v) in kwargs {
            kw.set_item(k, v)?;
        }
        Ok(PyErr::from_value(cls.call((message.clone(),), Some(&kw))?))
    })();
    built.unwrap_or_else(|e| e)
}

pub fn to_py(err: CoreError) -> PyErr {
    Python::attach(|py| match &err {
        CoreError::InvalidInput { field, message } => raise(py, |c| &c.input, message.clone(), &[("field", field)]),
        CoreError::InvalidMesh { .. } => raise(py, |c| &c.mesh, err.to_string(), &[]),
        CoreError::InvalidState { which, .. } => raise(py, |c| &c.invalid_state, err.to_string(), &[("field", which)]),
        CoreError::PlannerFailure(_) => raise(py, |c| &c.planner, err.to_string(), &[]),
        CoreError::SessionFile { path, issue, message } => {
            raise(py, |c| &c.session_file, message.clone(), &[("file", path), ("kind", issue.name())])
        }
    })
}

/// An `InputError` naming `field` (for checks made in this layer).
pub(crate) fn input_error(field: &str, message: &str) -> PyErr {
    to_py(CoreError::input(field, message.to_string()))
}

pub trait IntoPyResult<T> {
    fn py_err(self) -> PyResult<T>;
}

impl<T> IntoPyResult<T> for Result<T, CoreError> {
    fn py_err(self) -> PyResult<T> {
        self.map_err(to_py)
    }
}
