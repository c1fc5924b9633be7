//! irrt-core: the native engine of irrt (no Python here).
//!
//! Layers, bottom up (see ARCHITECTURE.md): random numbers, errors, content
//! hashes and binary files (`rng`, `error`, `hash`, `binio`); configuration
//! spaces (`space`); mesh collision checking (`collision`); nearest
//! neighbours (`nn`); validity and motion checking (`validity`, `motion`,
//! `path`, `batch`); the query (`problem`, built from meshes by
//! `rigid_body`); planners (`planner`, `interactive`).

pub mod batch;
pub mod binio;
pub mod clearance;
pub mod collision;
pub mod contact;
mod cpu;
pub mod error;
pub mod hash;
pub mod interactive;
pub mod motion;
pub mod nn;
pub mod path;
pub mod planner;
pub mod problem;
pub mod rigid_body;
pub mod rng;
pub mod space;
mod sync;
pub mod validity;

pub use error::{IrrtError, Result};
pub use problem::Problem;
