//! The crate's error type: invalid input and problems that have no answer.
//!
//! Outcomes of a closed-loop run (tracked, saturated, lost contact) are not errors: they are
//! recorded on [`crate::ClosedLoopRun::status`].

use crate::riccati::RiccatiError;
use graspless_core_types::QuantityError;
use graspless_geometry::GeometryError;
use graspless_sliding_dynamics::SlidingError;
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Why a design, a force distribution or a closed-loop run was refused.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ControlError {
    /// A value is NaN, infinite or not positive.
    #[error(transparent)]
    Quantity(#[from] QuantityError),
    /// A part or contact was refused by the geometry layer.
    #[error(transparent)]
    Geometry(#[from] GeometryError),
    /// The plant refused a step.
    #[error(transparent)]
    Sliding(#[from] SlidingError),
    /// The Riccati or Lyapunov design equation has no acceptable solution.
    #[error(transparent)]
    Riccati(#[from] RiccatiError),
    /// A setting or gain is out of its documented range.
    #[error("invalid setting `{name}`: {reason}")]
    InvalidSetting {
        /// The setting's name.
        name: &'static str,
        /// What is wrong.
        reason: String,
    },
    /// The H∞ weights violate R_c ⪯ γ² I (6.27).
    #[error("R_c exceeds gamma^2 I (6.27): largest eigenvalue of R_c - gamma^2 I is {excess}")]
    WeightAboveGamma {
        /// λ_max(R_c − γ² I) > 0.
        excess: f64,
    },
    /// The required wrench is outside the contacts' wrench cone (with the force limits).
    #[error("the required body wrench ({fx:.4}, {fy:.4}, {tau:.5}) cannot be produced by the contacts within their friction cones and force limits")]
    Infeasible {
        /// Required body-frame force x (N).
        fx: f64,
        /// Required body-frame force y (N).
        fy: f64,
        /// Required torque about the COM (N·m).
        tau: f64,
    },
    /// The QP/LP solver stopped without a solution or an infeasibility certificate.
    #[error("the force-distribution solver stopped with status {0}")]
    Solver(SolverOutcome),
    /// The control rate is too low for the design's sampled closed loop to be stable.
    #[error("a {rate} Hz zero-order-hold loop cannot hold this design (sampled spectral radius {spectral_radius:.4}); the lowest stable rate is {lowest_stable_rate:.1} Hz")]
    RateTooLow {
        /// The requested rate (Hz).
        rate: f64,
        /// Spectral radius of the sampled nominal error dynamics at that rate (≥ 1).
        spectral_radius: f64,
        /// The lowest rate (Hz) at which the sampled loop is stable.
        lowest_stable_rate: f64,
    },
    /// The settings ask for more work than the documented ceiling.
    #[error("{what}: {asked} asked, the ceiling is {limit}")]
    TooMuchWork {
        /// What is counted.
        what: &'static str,
        /// How much was asked.
        asked: f64,
        /// The ceiling.
        limit: usize,
    },
    /// A scenario file that cannot be read or parsed.
    #[error("scenario: {0}")]
    Scenario(String),
}

/// A clarabel status that is neither a solution nor an infeasibility certificate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum SolverOutcome {
    /// Iteration limit.
    MaxIterations,
    /// Time limit.
    MaxTime,
    /// Numerical error or insufficient progress.
    Numerical,
    /// The problem is unbounded (cannot happen for a bounded distribution problem).
    DualInfeasible,
    /// Anything else.
    Other,
}

impl std::fmt::Display for SolverOutcome {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{self:?}")
    }
}

impl ControlError {
    pub(crate) fn setting(name: &'static str, reason: impl Into<String>) -> Self {
        ControlError::InvalidSetting {
            name,
            reason: reason.into(),
        }
    }
}
