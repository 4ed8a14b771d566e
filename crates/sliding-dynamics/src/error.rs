//! The crate's error type: invalid input, refused before any work is done.
//!
//! Outcomes of a plan (converged, max iterations, diverged, goal unreachable) are not errors:
//! they are recorded on [`crate::ReleasePlan::status`].

use graspless_core_types::QuantityError;
use graspless_geometry::GeometryError;
use thiserror::Error;

/// Why a simulation or plan was refused.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SlidingError {
    /// A pose, velocity or physical constant is NaN, infinite, or not positive.
    #[error(transparent)]
    Quantity(#[from] QuantityError),
    /// A part, support model or contact refused by geometry.
    #[error(transparent)]
    Geometry(#[from] GeometryError),
    /// The body's mass, inertia or radial moment is not finite and positive.
    #[error("invalid sliding body: {what} must be finite and positive, got {value}")]
    InvalidBody {
        /// Which property (`"mass"`, `"inertia"`, `"radial moment"`).
        what: &'static str,
        /// Its value.
        value: f64,
    },
    /// The body's second moments of area are not finite (or negative on the diagonal).
    #[error("invalid sliding body: second moments must be finite, got {0:?}")]
    SecondMoments([f64; 3]),
    /// A release speed beyond what the scaled integration can represent.
    #[error("release speed must be at most {max} m/s, got {speed}")]
    SpeedTooLarge {
        /// The scaled release speed |(Ẋ, Ẏ, kθ̇)| (m/s).
        speed: f64,
        /// The largest accepted.
        max: f64,
    },
    /// A sensitivity was asked of a slide released at rest.
    #[error("the sensitivity of a slide needs a nonzero release velocity")]
    ZeroRelease,
    /// The finite-difference Jacobian of a slide is not finite.
    #[error("the slide's Jacobian is not finite")]
    NonFiniteJacobian,
    /// The simulated final pose is not finite.
    #[error("the final pose is not finite: {0}")]
    NonFinitePose(QuantityError),
    /// An external (agents') wrench that is not finite.
    #[error("the external wrench is not finite at t = {t}: ({fx}, {fy}, {torque})")]
    NonFiniteWrench {
        /// Time (s).
        t: f64,
        /// Force x (N).
        fx: f64,
        /// Force y (N).
        fy: f64,
        /// Torque (N·m).
        torque: f64,
    },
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

impl SlidingError {
    pub(crate) fn setting(name: &str, reason: impl Into<String>) -> Self {
        SlidingError::InvalidSetting {
            name: name.to_string(),
            reason: reason.into(),
        }
    }
}
