//! The crate's error type: invalid input, refused before any work is done.
//!
//! Outcomes of a plan (converged, max iterations, diverged, goal unreachable) are not errors:
//! they are recorded on [`crate::ReleasePlan::status`].

use graspless_core_types::QuantityError;
use graspless_geometry::GeometryError;
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Why a simulation or plan was refused.
#[derive(Debug, Clone, PartialEq, Error, Serialize, Deserialize)]
pub enum SlidingError {
    /// A pose, velocity or physical constant is NaN, infinite, or not positive.
    #[error("{0}")]
    Quantity(String),
    /// A part, support model or contact refused by geometry.
    #[error(transparent)]
    #[serde(skip)]
    Geometry(#[from] GeometryError),
    /// The body's mass or inertia is not finite and positive.
    #[error("invalid sliding body: {0}")]
    InvalidBody(String),
    /// A setting is out of its documented range.
    #[error("invalid setting `{name}`: {reason}")]
    InvalidSetting {
        /// The setting's field name.
        name: String,
        /// What is wrong.
        reason: String,
    },
    /// The support load returned by the body is not finite.
    #[error("the support load is not finite for body twist ({vx}, {vy}, {omega})")]
    NonFiniteLoad {
        /// Body-frame twist x (m/s, unit-scaled direction).
        vx: f64,
        /// Body-frame twist y.
        vy: f64,
        /// Body-frame spin (rad/s).
        omega: f64,
    },
    /// The motion did not stop within the step budget (the support load does not dissipate
    /// energy, or the settings are far too tight).
    #[error("the slide did not stop within {max_steps} integration steps")]
    DidNotStop {
        /// The step budget.
        max_steps: usize,
    },
    /// An unknown planning-method name.
    #[error("unknown planning method {0:?} (expected one of: trust-region, basic-shooting, broyden, line-search)")]
    UnknownMethod(String),
}

impl From<QuantityError> for SlidingError {
    fn from(e: QuantityError) -> Self {
        SlidingError::Quantity(e.to_string())
    }
}

impl SlidingError {
    pub(crate) fn setting(name: &str, reason: impl Into<String>) -> Self {
        SlidingError::InvalidSetting {
            name: name.to_string(),
            reason: reason.into(),
        }
    }
}
