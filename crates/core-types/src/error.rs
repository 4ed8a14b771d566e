//! Errors of validated quantities.

use thiserror::Error;

/// A value refused by a validated constructor.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
pub enum QuantityError {
    /// The value is NaN or infinite.
    #[error("{name} must be finite, got {value}")]
    NonFinite {
        /// What the value is (`"mass"`, `"pose.x"`, ...).
        name: &'static str,
        /// The value given.
        value: f64,
    },
    /// The value is zero or negative where a positive one is required.
    #[error("{name} must be positive, got {value}")]
    NonPositive {
        /// What the value is.
        name: &'static str,
        /// The value given.
        value: f64,
    },
    /// The value is negative where zero or more is required.
    #[error("{name} must be zero or positive, got {value}")]
    Negative {
        /// What the value is.
        name: &'static str,
        /// The value given.
        value: f64,
    },
    /// The value is beyond the largest the library accepts for it.
    #[error("{name} must be at most {max:e} in magnitude, got {value:e}")]
    TooLarge {
        /// What the value is.
        name: &'static str,
        /// The value given.
        value: f64,
        /// The bound.
        max: f64,
    },
}
