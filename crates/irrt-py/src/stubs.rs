//! What the stub generator cannot see in `#[pyclass]`es and
//! `#[pyfunction]`s: the module's constants, and the exception classes that
//! `errors.rs` builds with `type()` (two bases, keyword `__init__`), declared
//! here for `python/irrt/_core.pyi` only (feature `stub-gen`).

use std::any::TypeId;

use pyo3_stub_gen::derive::gen_methods_from_python;
use pyo3_stub_gen::type_info::{MemberInfo, PyClassInfo, PyVariableInfo};
use pyo3_stub_gen::{inventory, PyStubType, TypeInfo};

fn local(name: &str) -> TypeInfo {
    TypeInfo::locally_defined(name, "irrt._core".into())
}

fn builtin(name: &str) -> TypeInfo {
    TypeInfo::builtin(name)
}

fn str_tuple() -> TypeInfo {
    TypeInfo { name: "builtins.tuple[builtins.str, ...]".into(), ..builtin("tuple") }
}

macro_rules! variable {
    ($name:literal, $ty:expr) => {
        inventory::submit! { PyVariableInfo { name: $name, module: "irrt._core", r#type: $ty, default: None } }
    };
}
variable!("__version__", <String as PyStubType>::type_output);
pyo3_stub_gen::export_verbatim!("irrt._core", "__version__");
variable!("SAMPLERS", str_tuple);
variable!("CLOCKS", str_tuple);
variable!("MAX_K", <usize as PyStubType>::type_output);
variable!("FU_HORIZON_SECONDS", <f64 as PyStubType>::type_output);
variable!("MIN_RESOLUTION", <f64 as PyStubType>::type_output);
variable!("MAX_COORDINATE", <f64 as PyStubType>::type_output);
variable!("MIN_COORDINATE", <f64 as PyStubType>::type_output);

fn opt_str() -> TypeInfo {
    <Option<String> as PyStubType>::type_output()
}
fn str_type() -> TypeInfo {
    <String as PyStubType>::type_output()
}

const INPUT_ATTRS: &[MemberInfo] = &[
    MemberInfo { name: "file", r#type: opt_str, doc: "", default: None, deprecated: None },
    MemberInfo { name: "field", r#type: opt_str, doc: "", default: None, deprecated: None },
    MemberInfo { name: "message", r#type: str_type, doc: "", default: None, deprecated: None },
];
const KIND_ATTRS: &[MemberInfo] =
    &[MemberInfo { name: "kind", r#type: str_type, doc: "", default: None, deprecated: None }];

macro_rules! exception {
    ($ty:ident, $doc:expr, $getters:expr, [$($base:expr),*]) => {
        pub struct $ty;
        inventory::submit! {
            PyClassInfo {
                pyclass_name: stringify!($ty),
                struct_id: TypeId::of::<$ty>,
                getters: $getters,
                setters: &[],
                module: Some("irrt._core"),
                doc: $doc,
                bases: &[$($base),*],
                has_eq: false,
                has_ord: false,
                has_hash: false,
                has_str: false,
                subclass: true,
            }
        }
    };
}

exception!(IrrtError, "Base class of irrt's errors.", &[], [|| builtin("Exception")]);
exception!(
    InputError,
    "Bad input: ``file`` and ``field`` say where, ``message`` what.",
    INPUT_ATTRS,
    [|| local("IrrtError"), || builtin("ValueError")]
);
exception!(MeshError, "A mesh file that cannot be read or used.", &[], [|| local("InputError")]);
exception!(
    InvalidStateError,
    "A start or goal state outside the bounds or in collision.",
    &[],
    [|| local("InputError")]
);
exception!(
    SessionFileError,
    "A saved session that cannot be used; ``file`` names it, ``kind`` says why.",
    KIND_ATTRS,
    [|| local("InputError")]
);
exception!(
    PlannerError,
    "The planner failed (e.g. its native thread panicked).",
    &[],
    [|| local("IrrtError"), || builtin("RuntimeError")]
);

inventory::submit! {
    gen_methods_from_python! {
        r#"
        class InputError:
            def __init__(self, message: str, *, file: str | None = None, field: str | None = None) -> None: ...
        "#
    }
}

inventory::submit! {
    gen_methods_from_python! {
        r#"
        class SessionFileError:
            def __init__(self, message: str, *, file: str | None = None, field: str | None = None, kind: str = "corrupt") -> None: ...
        "#
    }
}
