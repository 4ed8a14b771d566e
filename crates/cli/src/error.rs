//! The CLI's error type: every failure becomes one line on stderr and exit code 2, work
//! beyond a documented ceiling exit code 3 ([`CliError::TooMuchWork`], whichever crate
//! refused it), a plan that ran but missed its goal exit code 1 (its answer still printed).

use graspless_cooperative_control::ControlError;
use graspless_core_types::WorkCeiling;
use graspless_geometry::GeometryError;
use graspless_quasistatic_push::pusher::PushError;
use graspless_quasistatic_push::stable_push::StablePushError;
use graspless_quasistatic_push::virtual_fence::FenceError;
use graspless_sliding_dynamics::SlidingError;
use graspless_transfer::TransferError;
use thiserror::Error;

/// The exit code of [`CliError::TooMuchWork`] (`docs/cli.md`, "Work ceilings").
pub const TOO_MUCH_WORK_EXIT_CODE: i32 = 3;

/// Why a command failed, labelled by what was wrong.
#[derive(Debug, Error)]
pub enum CliError {
    /// A malformed argument (vector with the wrong count, unparsable or non-finite number, ...).
    #[error("{0}")]
    Usage(String),
    /// The input asks for more work than a documented ceiling (`docs/cli.md`, "Work
    /// ceilings"): the command line's own ceilings and every crate's typed ceiling refusal
    /// (what its error's `work_ceiling()` reports: `SlidingError::TooMuchWork` /
    /// `DidNotStop`, `PushError::Ceiling` / `StepBudget`, `FenceError::TooMuchWork` /
    /// `StepBudget`, `LimitSurfaceError::TooMuchWork`, `ControlError::TooMuchWork`, a
    /// Lyapunov order beyond its ceiling, `TransferError::TooMuchWork`, also inside another
    /// crate's error). Exit code [`TOO_MUCH_WORK_EXIT_CODE`].
    #[error("too much work: {what}: {}", asked(.value, .ceiling))]
    TooMuchWork {
        /// What is counted (`"closed-loop ticks (duration × rate)"`, `"--finger-radius (m)"`).
        what: String,
        /// How much was asked, when known (a push's integration steps are counted only up
        /// to the ceiling).
        value: Option<f64>,
        /// The ceiling.
        ceiling: f64,
    },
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
    Fence(#[source] FenceError),
    /// The quasi-static pusher refused the push.
    #[error("push: {0}")]
    Push(#[source] PushError),
    /// The cooperative-control scenario, design or closed loop was refused.
    #[error("cooperative control: {0}")]
    Control(#[source] ControlError),
    /// A scenario file that does not describe a valid scenario.
    #[error("invalid scenario file {path}: {source}")]
    ScenarioFile {
        /// The path given.
        path: String,
        /// What is wrong with it.
        source: ControlError,
    },
    /// The transfer planner refused the task (the message names the task file).
    #[error("transfer: {0}")]
    Transfer(#[source] TransferError),
    /// The sliding simulator or planner refused the task.
    #[error("sliding: {0}")]
    Sliding(#[source] SlidingError),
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

fn asked(value: &Option<f64>, ceiling: &f64) -> String {
    match value {
        Some(v) => format!("{} asked, the ceiling is {ceiling}", number(*v)),
        None => format!("more than the ceiling of {ceiling} needed"),
    }
}

/// `v` as typed: plain below a million, else in exponent form (`1e300`, not 301 digits).
fn number(v: f64) -> String {
    if v.abs() < 1e6 {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

impl CliError {
    /// The refusal of `value` above the command line's own `ceiling` for `what`.
    pub(crate) fn too_much(what: impl Into<String>, value: f64, ceiling: f64) -> Self {
        Self::TooMuchWork {
            what: what.into(),
            value: Some(value),
            ceiling,
        }
    }

    /// The [`CliError::TooMuchWork`] of a crate's ceiling refusal, if `self` is one (also
    /// inside another crate's error: each crate's `work_ceiling()`); else `self`.
    pub fn ceilings_typed(self) -> Self {
        let ceiling = match &self {
            Self::Control(e) | Self::ScenarioFile { source: e, .. } => e.work_ceiling(),
            Self::Push(e) => e.work_ceiling(),
            Self::Fence(e) => e.work_ceiling(),
            Self::Transfer(e) => e.work_ceiling(),
            Self::Sliding(e) => e.work_ceiling(),
            _ => None,
        };
        match ceiling {
            Some(WorkCeiling {
                what,
                value,
                ceiling,
            }) => Self::TooMuchWork {
                what: what.to_string(),
                value,
                ceiling,
            },
            None => self,
        }
    }
}

impl From<FenceError> for CliError {
    fn from(e: FenceError) -> Self {
        Self::Fence(e).ceilings_typed()
    }
}

impl From<PushError> for CliError {
    fn from(e: PushError) -> Self {
        Self::Push(e).ceilings_typed()
    }
}

impl From<ControlError> for CliError {
    fn from(e: ControlError) -> Self {
        Self::Control(e).ceilings_typed()
    }
}

impl From<SlidingError> for CliError {
    fn from(e: SlidingError) -> Self {
        Self::Sliding(e).ceilings_typed()
    }
}

impl From<TransferError> for CliError {
    fn from(e: TransferError) -> Self {
        Self::Transfer(e).ceilings_typed()
    }
}
