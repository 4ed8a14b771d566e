//! The pusher simulator's error type: refused inputs, solver faults and work ceilings.

use graspless_core_types::{QuantityError, WorkCeiling};
use graspless_geometry::limit_surface::LimitSurfaceError;
use graspless_geometry::GeometryError;
use thiserror::Error;

/// Why a push simulation was refused or failed.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum PushError {
    /// A pose that is not finite.
    #[error("{which} pose is not finite: {source}")]
    NonFinitePose {
        /// Which pose.
        which: &'static str,
        /// Why.
        source: QuantityError,
    },
    /// A setting, finger or path outside its documented range.
    #[error("invalid {name}: {reason}")]
    InvalidSetting {
        /// The field.
        name: &'static str,
        /// Why.
        reason: String,
    },
    /// More fingers or path points than the documented ceilings.
    #[error("{what}: {got} exceeds the ceiling of {max}")]
    Ceiling {
        /// What was counted.
        what: &'static str,
        /// The ceiling.
        max: usize,
        /// Given.
        got: usize,
    },
    /// The push needs more integration steps than the budget.
    #[error("the push needs more than {max_steps} integration steps")]
    StepBudget {
        /// The budget.
        max_steps: usize,
    },
    /// No contact mode satisfies the quasi-static conditions (a solver fault).
    #[error("quasi-static solve failed at travel {travel} m: {reason}")]
    QuasiStatic {
        /// Finger travel (m).
        travel: f64,
        /// Why.
        reason: &'static str,
    },
    /// The limit surface was refused.
    #[error(transparent)]
    LimitSurface(#[from] LimitSurfaceError),
    /// A geometric input was refused.
    #[error(transparent)]
    Geometry(#[from] GeometryError),
}

impl PushError {
    /// The refusal of work beyond a ceiling, if `self` is one: [`PushError::Ceiling`],
    /// [`PushError::StepBudget`] and a limit-surface table beyond its resolution ceiling.
    pub fn work_ceiling(&self) -> Option<WorkCeiling> {
        match self {
            Self::Ceiling { what, max, got } => {
                Some(WorkCeiling::asked(what, *got as f64, *max as f64))
            }
            Self::StepBudget { max_steps } => Some(WorkCeiling {
                what: "push integration steps",
                value: None,
                ceiling: *max_steps as f64,
            }),
            Self::LimitSurface(e) => e.work_ceiling(),
            _ => None,
        }
    }

    pub(crate) fn setting(name: &'static str, reason: String) -> Self {
        Self::InvalidSetting { name, reason }
    }
}

pub(crate) fn finite_pose(
    which: &'static str,
    p: &graspless_core_types::Pose2,
) -> Result<(), PushError> {
    p.validate()
        .map(|_| ())
        .map_err(|source| PushError::NonFinitePose { which, source })
}
