//! Typed errors of the core. The Python layer maps each variant to one
//! exception class (see `irrt-py/src/errors.rs`).

use thiserror::Error;

#[derive(Debug, Error, Clone, PartialEq)]
pub enum IrrtError {
    /// A value given by the caller is unusable; `field` names it.
    #[error("{field}: {message}")]
    InvalidInput { field: String, message: String },
    /// A mesh that cannot be used for collision checking.
    #[error("mesh {name}: {message}")]
    InvalidMesh { name: String, message: String },
    /// Start or goal is outside the bounds or in collision.
    #[error("{which} state is invalid: {reason}")]
    InvalidState { which: String, reason: String },
    /// The planner thread failed.
    #[error("planner failed: {0}")]
    PlannerFailure(String),
    /// A saved session that cannot be written, read or resumed; `path` names the file.
    #[error("{path}: {message}")]
    SessionFile { path: String, issue: SessionFileIssue, message: String },
}

/// Why a saved session file was refused.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SessionFileIssue {
    /// It cannot be opened, read or written.
    Io,
    /// It is not an irrt session file.
    NotASession,
    /// It was written in a format version this irrt does not read.
    Version,
    /// It is truncated or damaged.
    Corrupt,
    /// It was saved for another problem.
    OtherProblem,
}

impl SessionFileIssue {
    pub fn name(self) -> &'static str {
        match self {
            SessionFileIssue::Io => "io",
            SessionFileIssue::NotASession => "format",
            SessionFileIssue::Version => "version",
            SessionFileIssue::Corrupt => "corrupt",
            SessionFileIssue::OtherProblem => "problem",
        }
    }
}

impl IrrtError {
    pub fn input(field: impl Into<String>, message: impl Into<String>) -> Self {
        IrrtError::InvalidInput { field: field.into(), message: message.into() }
    }
}

pub type Result<T> = std::result::Result<T, IrrtError>;
