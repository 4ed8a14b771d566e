//! The CLI's error type: every failure becomes one line on stderr and exit code 2.

use thiserror::Error;

/// Why a command failed.
#[derive(Debug, Error)]
pub enum CliError {
    /// A malformed argument (vector with the wrong count, unparsable number, ...).
    #[error("{0}")]
    Usage(String),
    /// A file could not be read.
    #[error("cannot read {path}: {source}")]
    Io {
        /// The path given.
        path: String,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The part file is malformed or describes an invalid part.
    #[error("invalid part: {0}")]
    Part(#[from] graspless_geometry::GeometryError),
    /// A planner or simulator refused the task or failed.
    #[error("{0}")]
    Method(String),
    /// A planner ran but its plan does not reach the goal: `output` is still printed.
    #[error("{message}")]
    NotReached {
        /// The command's JSON answer.
        output: serde_json::Value,
        /// Why the goal was not reached.
        message: String,
    },
}
