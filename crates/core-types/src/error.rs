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

/// A refusal of work beyond a documented ceiling, in the same words in every crate: what is
/// counted, how much was asked (when known: a step budget is counted only up to its
/// ceiling) and the ceiling. Each crate's error reports its own ceiling refusals, and those
/// of the errors it wraps, through its `work_ceiling()`; the command line turns every one
/// into exit code 3.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WorkCeiling {
    /// What is counted (the setting's name, or `"slide integration steps"`).
    pub what: &'static str,
    /// How much was asked, when known.
    pub value: Option<f64>,
    /// The ceiling.
    pub ceiling: f64,
}

impl WorkCeiling {
    /// The refusal of `value` above `ceiling` for `what`.
    pub fn asked(what: &'static str, value: f64, ceiling: f64) -> Self {
        Self {
            what,
            value: Some(value),
            ceiling,
        }
    }

    /// `Ok` when the count `value` of `what` lies in `min ..= ceiling` (the one check each
    /// crate's `count` maps into its own error: below the minimum a setting error, above the
    /// ceiling too much work).
    pub fn check_count(
        what: &'static str,
        value: usize,
        min: usize,
        ceiling: usize,
    ) -> Result<(), CountRefusal> {
        if value < min {
            Err(CountRefusal::BelowMinimum(format!(
                "must be at least {min}, got {value}"
            )))
        } else if value > ceiling {
            Err(CountRefusal::AboveCeiling(Self::asked(
                what,
                value as f64,
                ceiling as f64,
            )))
        } else {
            Ok(())
        }
    }
}

/// Why [`WorkCeiling::check_count`] refused a count.
#[derive(Debug, Clone, PartialEq)]
pub enum CountRefusal {
    /// Below the minimum: the reason, for the crate's setting error.
    BelowMinimum(String),
    /// Above the ceiling.
    AboveCeiling(WorkCeiling),
}
