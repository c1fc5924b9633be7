//! Typed arguments that fail as `InputError` naming the parameter: a
//! wrong-typed keyword of a config or a planner call is bad input (one
//! line, exit code 2 in the CLI), not a `TypeError` traceback. Used as
//! `#[pyo3(from_py_with = arg::<name::alpha, _>)] alpha: f64`.

use pyo3::conversion::FromPyObjectOwned;
use pyo3::prelude::*;

use crate::errors::input_error;

/// A parameter's name, as a type (`name::alpha`).
pub trait Param {
    const NAME: &'static str;
}

/// What a value of the type is, for the message.
pub trait Expected {
    fn what() -> String;
}

macro_rules! expected {
    ($($t:ty => $what:expr),* $(,)?) => {
        $(impl Expected for $t {
            fn what() -> String {
                $what.to_string()
            }
        })*
    };
}
expected!(f64 => "a number", u64 => "a non-negative integer", usize => "a non-negative integer",
          u32 => "a non-negative integer", bool => "True or False", String => "a string");

impl<T: Expected> Expected for Option<T> {
    fn what() -> String {
        format!("{} or None", T::what())
    }
}

/// `o` as a `T`, else an InputError naming `N`.
pub fn arg<'py, N: Param, T: FromPyObjectOwned<'py> + Expected>(o: &Bound<'py, PyAny>) -> PyResult<T> {
    o.extract::<T>().map_err(|_| {
        let got = o.get_type().name().map(|n| n.to_string()).unwrap_or_else(|_| "?".into());
        input_error(N::NAME, &format!("expected {}, got a {got}", T::what()))
    })
}

macro_rules! names {
    ($list:ident: $($n:ident),* $(,)?) => {
        /// These parameters' names, in order.
        pub const $list: &[&str] = &[$(stringify!($n)),*];
        names!($($n),*);
    };
    ($($n:ident),* $(,)?) => {
        $(
            #[allow(non_camel_case_types)]
            pub struct $n;
            impl super::Param for $n {
                const NAME: &'static str = stringify!($n);
            }
        )*
    };
}

/// The parameters checked this way.
#[rustfmt::skip]
pub mod name {
    // The I-RRT config's fields (`irrt_config::IrrtConfig`), in the order of its keywords.
    names!(IRRT_CONFIG: sampler, alpha, p, sigma, sigma_rotation, k, collision_cost, adaptive, range, goal_bias,
           uniform_period_min, uniform_period_max, fa_gain, fa_saturation, fu_unit, connect, authority);
    names!(seed, time_limit, max_iterations, max_nodes, simplify, max_memory_mb, tree, extend, min_valid_fraction, balance, threads,
           dynamic_domain, domain_radius, domain_alpha);
}
