//! Read-only mapping access for the typed results (`fb["nodes"]`,
//! `"adapted" in fb`, `fb.get("com")`, `to_dict()`): the viewer, the trace
//! recorder and the tests index feedback and node batches by key, as they
//! did when these were dicts. Attribute access is the typed way; the keys
//! are exactly the attribute names, listed once per class.

use pyo3::exceptions::PyKeyError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// `obj.<key>` when `key` is one of `fields`, else KeyError.
pub(crate) fn item<'py>(obj: &Bound<'py, PyAny>, fields: &[&str], key: &str) -> PyResult<Bound<'py, PyAny>> {
    if fields.contains(&key) {
        obj.getattr(key)
    } else {
        Err(PyKeyError::new_err(key.to_string()))
    }
}

/// Every field as a dict (`to_dict()`, and the base of `replace`).
pub(crate) fn to_dict<'py>(obj: &Bound<'py, PyAny>, fields: &[&str]) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(obj.py());
    for f in fields {
        d.set_item(f, obj.getattr(*f)?)?;
    }
    Ok(d)
}

/// A copy of `obj` with some fields changed, built by its own constructor
/// (so the copy is checked as a new value is); unknown names are an InputError.
pub(crate) fn replace<'py>(
    obj: &Bound<'py, PyAny>,
    fields: &[&str],
    changes: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyAny>> {
    let d = to_dict(obj, fields)?;
    if let Some(c) = changes {
        for (k, v) in c.iter() {
            let name: String = k.extract()?;
            if !fields.contains(&name.as_str()) {
                let known = fields.join(", ");
                return Err(crate::errors::input_error(&name, &format!("not a field (known: {known})")));
            }
            d.set_item(k, v)?;
        }
    }
    obj.get_type().call((), Some(&d))
}

/// `Type(a=1, b=2)` from the fields' reprs.
pub(crate) fn repr(obj: &Bound<'_, PyAny>, name: &str, fields: &[&str]) -> PyResult<String> {
    let mut parts = Vec::with_capacity(fields.len());
    for f in fields {
        parts.push(format!("{f}={}", obj.getattr(*f)?.repr()?));
    }
    Ok(format!("{name}({})", parts.join(", ")))
}

/// The `#[pymethods]` block of a typed result whose field names are
/// `$fields`: the class's own methods (`$body`) plus `__getitem__`, `get`,
/// `__contains__`, `keys`, `values`, `items` and `to_dict` (pyo3 takes one block per class, so
/// the mapping methods are added to it here).
macro_rules! pymethods_with_mapping {
    ($ty:ty, $fields:expr, { $($body:tt)* }) => {
        #[cfg_attr(feature = "stub-gen", pyo3_stub_gen::derive::gen_stub_pymethods)]
        #[pymethods]
        impl $ty {
            $($body)*

            fn __getitem__<'py>(slf: &Bound<'py, Self>, key: &str) -> PyResult<Bound<'py, PyAny>> {
                crate::mapping::item(slf.as_any(), $fields, key)
            }
            #[pyo3(signature = (key, default=None))]
            fn get<'py>(
                slf: &Bound<'py, Self>,
                key: &str,
                default: Option<Bound<'py, PyAny>>,
            ) -> PyResult<Option<Bound<'py, PyAny>>> {
                if $fields.contains(&key) {
                    Ok(Some(slf.as_any().getattr(key)?))
                } else {
                    Ok(default)
                }
            }
            fn __contains__(&self, key: &str) -> bool {
                $fields.contains(&key)
            }
            fn keys(&self) -> Vec<&'static str> {
                $fields.to_vec()
            }
            fn values<'py>(slf: &Bound<'py, Self>) -> PyResult<Vec<Bound<'py, PyAny>>> {
                $fields.iter().map(|f| slf.as_any().getattr(*f)).collect()
            }
            fn items<'py>(slf: &Bound<'py, Self>) -> PyResult<Vec<(&'static str, Bound<'py, PyAny>)>> {
                $fields.iter().map(|f| Ok((*f, slf.as_any().getattr(*f)?))).collect()
            }
            fn to_dict<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, pyo3::types::PyDict>> {
                crate::mapping::to_dict(slf.as_any(), $fields)
            }
            fn __repr__(slf: &Bound<'_, Self>) -> PyResult<String> {
                crate::mapping::repr(slf.as_any(), stringify!($ty), $fields)
            }
        }
    };
}
pub(crate) use pymethods_with_mapping;

/// The `#[pymethods]` block of a frozen value built from keywords (the
/// configs, `Result`): the class's own methods (`$body`) plus
/// `replace(**changes)` (as `dataclasses.replace`, checked by the
/// constructor), `to_dict()`, pickling by keywords and a `Name(a=1, ...)`
/// repr, for the fields `$fields`.
macro_rules! pymethods_with_value {
    ($ty:ty, $name:literal, $fields:expr, { $($body:tt)* }) => {
        #[cfg_attr(feature = "stub-gen", pyo3_stub_gen::derive::gen_stub_pymethods)]
        #[pymethods]
        impl $ty {
            $($body)*

            /// A copy with some fields changed (checked as a new value is).
            #[pyo3(signature = (**changes))]
            fn replace<'py>(
                slf: &Bound<'py, Self>,
                changes: Option<&Bound<'py, pyo3::types::PyDict>>,
            ) -> PyResult<Bound<'py, PyAny>> {
                crate::mapping::replace(slf.as_any(), $fields, changes)
            }
            /// The fields by name (the keywords that build this value again).
            fn to_dict<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, pyo3::types::PyDict>> {
                crate::mapping::to_dict(slf.as_any(), $fields)
            }
            fn __getnewargs_ex__<'py>(
                slf: &Bound<'py, Self>,
            ) -> PyResult<(Bound<'py, pyo3::types::PyTuple>, Bound<'py, pyo3::types::PyDict>)> {
                Ok((pyo3::types::PyTuple::empty(slf.py()), crate::mapping::to_dict(slf.as_any(), $fields)?))
            }
            fn __repr__(slf: &Bound<'_, Self>) -> PyResult<String> {
                crate::mapping::repr(slf.as_any(), $name, $fields)
            }
        }
    };
}
pub(crate) use pymethods_with_value;
