//! The CLI's error type: every failure becomes one line on stderr and exit code 2 (a plan
//! that ran but missed its goal: exit code 1, with its answer still printed).

use graspless_geometry::GeometryError;
use graspless_quasistatic_push::stable_push::StablePushError;
use graspless_sliding_dynamics::SlidingError;
use thiserror::Error;

/// Why a command failed, labelled by what was wrong.
#[derive(Debug, Error)]
pub enum CliError {
    /// A malformed argument (vector with the wrong count, unparsable or non-finite number, ...).
    #[error("{0}")]
    Usage(String),
    /// A file could not be read.
    #[error("cannot read {path}: {source}")]
    Io {
        /// The file, named by its kind and the path given (`part file parts/x.json`).
        path: String,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The part file is malformed or describes an invalid part.
    #[error("invalid part file {path}: {source}")]
    Part {
        /// The path given.
        path: String,
        /// What is wrong with it.
        source: GeometryError,
    },
    /// A flag's value was refused by the geometry's validation (`--spacing`, `--mu`, `--g`).
    #[error("{flag}: {source}")]
    Argument {
        /// The flag (`"--spacing"`).
        flag: &'static str,
        /// What is wrong with its value.
        source: GeometryError,
    },
    /// The stable-push planner refused the task.
    #[error("stable push: {0}")]
    StablePush(#[from] StablePushError),
    /// The virtual-fence planner or referee refused the task.
    #[error("virtual fence: {0}")]
    Fence(#[from] graspless_quasistatic_push::virtual_fence::FenceError),
    /// The quasi-static pusher refused the push.
    #[error("push: {0}")]
    Push(#[from] graspless_quasistatic_push::pusher::PushError),
    /// The cooperative-control scenario, design or closed loop was refused.
    #[error("cooperative control: {0}")]
    Control(#[from] graspless_cooperative_control::ControlError),
    /// A scenario file that does not describe a valid scenario.
    #[error("invalid scenario file {path}: {source}")]
    ScenarioFile {
        /// The path given.
        path: String,
        /// What is wrong with it.
        source: graspless_cooperative_control::ControlError,
    },
    /// The transfer planner refused the task (the message names the task file).
    #[error("transfer: {0}")]
    Transfer(#[from] graspless_transfer::TransferError),
    /// The sliding simulator or planner refused the task.
    #[error("sliding: {0}")]
    Sliding(#[from] SlidingError),
    /// The answer would contain a non-finite number: the inputs are beyond what `f64` can
    /// resolve for this command.
    #[error("the inputs are out of range: the answer's `{field}` is not finite")]
    NonFinite {
        /// Where in the answer (`"wrench.fx"`).
        field: String,
    },
    /// The answer could not be serialised.
    #[error("cannot serialise the answer: {0}")]
    Serialise(#[from] serde_json::Error),
    /// A planner ran but its plan does not reach the goal: `output` is still printed.
    #[error("{message}")]
    NotReached {
        /// The command's JSON answer.
        output: serde_json::Value,
        /// Why the goal was not reached.
        message: String,
    },
}
