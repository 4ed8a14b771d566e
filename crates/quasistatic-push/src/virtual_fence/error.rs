//! The virtual-fence error type: refused inputs and failed computations, never outcomes.
//!
//! A goal that the chosen push sequences cannot reach is not an error: the plan's status says
//! so ([`super::FenceStatus::Infeasible`]).

use graspless_core_types::QuantityError;
use graspless_geometry::GeometryError;
use thiserror::Error;

/// Why a virtual-fence model, referee run or plan was refused.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum FenceError {
    /// A pose, distance or physical constant is NaN or infinite.
    #[error(transparent)]
    Quantity(#[from] QuantityError),
    /// The part, spacing or support is invalid.
    #[error(transparent)]
    Geometry(#[from] GeometryError),
    /// A setting is out of its documented range.
    #[error("invalid setting `{name}`: {reason}")]
    InvalidSetting {
        /// The setting's field name.
        name: &'static str,
        /// What is wrong.
        reason: String,
    },
    /// The goal (or start) pose has a NaN or infinite component.
    #[error("{which} pose is not finite: ({x}, {y}, {theta})")]
    NonFinitePose {
        /// `"start"` or `"goal"`.
        which: &'static str,
        /// x given.
        x: f64,
        /// y given.
        y: f64,
        /// θ given.
        theta: f64,
    },
    /// The part has no equilibrium orientation at this spacing (no local minimum of the
    /// depth function over complete pushes, §3.2.2).
    #[error("the part has no equilibrium orientation at spacing ({x_a2}, {y_a2})")]
    NoEquilibrium {
        /// x of finger A₂ (m).
        x_a2: f64,
        /// y of finger A₂ (m).
        y_a2: f64,
    },
    /// The spacing cannot capture the part: no two-point contact exists (the fingers are
    /// farther apart than the part is wide), or no equilibrium has a basin of non-equilibrium
    /// pushes in both directions.
    #[error("spacing ({x_a2}, {y_a2}) cannot capture the part: {reason}")]
    CannotCapture {
        /// x of finger A₂ (m).
        x_a2: f64,
        /// y of finger A₂ (m).
        y_a2: f64,
        /// Why.
        reason: &'static str,
    },
    /// The referee's quasi-static twist problem had no consistent contact mode or its Newton
    /// iteration did not converge.
    #[error("quasi-static solve failed at finger travel {travel} m: {reason}")]
    QuasiStatic {
        /// Finger travel where it failed (m).
        travel: f64,
        /// What failed.
        reason: &'static str,
    },
    /// The pusher simulator refused the push (a ceiling or a limit surface).
    #[error(transparent)]
    Push(crate::pusher::PushError),
    /// The referee ran out of integration steps.
    #[error("the referee push did not finish within {max_steps} steps")]
    StepBudget {
        /// The step budget.
        max_steps: usize,
    },
    /// The minimum push distance could not be found with the referee (the push from the edge
    /// of the basin does not settle at the equilibrium).
    #[error("minimum push distance: {reason}")]
    MinimumPush {
        /// What went wrong.
        reason: &'static str,
    },
    /// The LP solver (clarabel) failed on the equilibrium-push problem.
    #[error("equilibrium-push LP: solver status {status}")]
    Lp {
        /// Clarabel's status, as it prints it.
        status: String,
    },
}

impl FenceError {
    pub(crate) fn setting(name: &'static str, reason: impl Into<String>) -> Self {
        FenceError::InvalidSetting {
            name,
            reason: reason.into(),
        }
    }
}

/// Checks that a pose is finite, naming it in the error.
pub(crate) fn finite_pose(
    which: &'static str,
    p: &graspless_core_types::Pose2,
) -> Result<(), FenceError> {
    if p.x.is_finite() && p.y.is_finite() && p.theta.is_finite() {
        Ok(())
    } else {
        Err(FenceError::NonFinitePose {
            which,
            x: p.x,
            y: p.y,
            theta: p.theta,
        })
    }
}
