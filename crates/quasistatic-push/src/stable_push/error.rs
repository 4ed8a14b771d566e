//! The stable-push module's error type: refused inputs, never outcomes.

use graspless_core_types::QuantityError;
use graspless_geometry::GeometryError;
use thiserror::Error;

/// Why a stable-push planning or stability query was refused.
///
/// Only invalid input is an error; every valid start/goal pair has a plan (Theorem 2.1), and a
/// stability check that fails is an answer ([`super::StabilityReport`]), not an error.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum StablePushError {
    /// A component of the start pose is NaN or infinite.
    #[error("start pose: {0}")]
    Start(QuantityError),
    /// A component of the goal pose is NaN or infinite.
    #[error("goal pose: {0}")]
    Goal(QuantityError),
    /// The radius r, angular speed ω or push speed v is not finite and positive.
    #[error("push primitives: {0}")]
    Primitives(QuantityError),
    /// A segment of a switched trajectory has a negative or non-finite duration.
    #[error("segment {index}: duration must be finite and non-negative, got {duration}")]
    Duration {
        /// Index of the segment.
        index: usize,
        /// The duration given.
        duration: f64,
    },
    /// The plan's times or poses overflow `f64` (positions near `f64::MAX`, or speeds so
    /// small that a duration is infinite).
    #[error("the plan is not representable in f64: {0}")]
    Overflow(&'static str),
    /// A pusher contact point that is not finite or not on the part's boundary.
    #[error("pusher contact: {name}: {source}")]
    ContactPoint {
        /// Which point (`"contact end a"`, `"contact midpoint"`, ...).
        name: &'static str,
        /// Why it was refused.
        source: GeometryError,
    },
    /// The pusher–part friction coefficient is not finite and non-negative.
    #[error("pusher friction must be finite and non-negative, got {0}")]
    PusherFriction(f64),
    /// The contact line passes through the centre of mass: no inward normal.
    #[error("the pusher contact line passes through the centre of mass")]
    ContactThroughCentre,
    /// A radius range for the stability scan that is empty or not finite and positive.
    #[error("invalid radius range: need 0 < r_min < r_max, finite; got [{r_min}, {r_max}]")]
    RadiusRange {
        /// Smallest radius asked for (m).
        r_min: f64,
        /// Largest radius asked for (m).
        r_max: f64,
    },
    /// The support model or another geometric input was refused.
    #[error(transparent)]
    Geometry(#[from] GeometryError),
}
