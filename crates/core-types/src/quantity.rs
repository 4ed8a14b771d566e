//! Validated positive physical quantities.
//!
//! Each type wraps an `f64` that is finite and strictly positive; constructors return a
//! [`QuantityError`] otherwise. They deserialize through the same check.

use crate::QuantityError;
use serde::{Deserialize, Serialize};

/// The largest length (m) a part, a spacing or a pose coordinate may have: 1000 km. Squares
/// and products of lengths (areas, second moments, casts) stay far inside f64's range.
pub const MAX_LENGTH: f64 = 1.0e6;

/// Checks that `value` is finite and `|value| ≤ MAX_LENGTH`; `name` labels the error.
pub fn ensure_length(name: &'static str, value: f64) -> Result<f64, QuantityError> {
    let v = ensure_finite(name, value)?;
    if v.abs() <= MAX_LENGTH {
        Ok(v)
    } else {
        Err(QuantityError::TooLarge {
            name,
            value,
            max: MAX_LENGTH,
        })
    }
}

/// Checks that `value` is finite; `name` labels the error.
pub fn ensure_finite(name: &'static str, value: f64) -> Result<f64, QuantityError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(QuantityError::NonFinite { name, value })
    }
}

/// A finite, strictly positive `f64`.
#[derive(Debug, Clone, Copy, PartialEq, PartialOrd, Serialize, Deserialize)]
#[serde(try_from = "f64", into = "f64")]
pub struct Positive(f64);

impl Positive {
    /// Validates `value` under the label `name`.
    pub fn named(name: &'static str, value: f64) -> Result<Self, QuantityError> {
        let v = ensure_finite(name, value)?;
        if v > 0.0 {
            Ok(Self(v))
        } else {
            Err(QuantityError::NonPositive { name, value })
        }
    }

    /// The wrapped value.
    pub fn get(self) -> f64 {
        self.0
    }
}

impl TryFrom<f64> for Positive {
    type Error = QuantityError;
    fn try_from(v: f64) -> Result<Self, Self::Error> {
        Self::named("value", v)
    }
}

impl From<Positive> for f64 {
    fn from(p: Positive) -> f64 {
        p.0
    }
}

macro_rules! positive_quantity {
    ($(#[$doc:meta])* $name:ident, $label:literal) => {
        $(#[$doc])*
        #[derive(Debug, Clone, Copy, PartialEq, PartialOrd, Serialize, Deserialize)]
        #[serde(try_from = "f64", into = "f64")]
        pub struct $name(f64);

        impl $name {
            /// Validates a finite, strictly positive value.
            pub fn new(value: f64) -> Result<Self, QuantityError> {
                Positive::named($label, value).map(|p| Self(p.get()))
            }

            /// The wrapped value in SI units.
            pub fn get(self) -> f64 {
                self.0
            }
        }

        impl TryFrom<f64> for $name {
            type Error = QuantityError;
            fn try_from(v: f64) -> Result<Self, Self::Error> {
                Self::new(v)
            }
        }

        impl From<$name> for f64 {
            fn from(q: $name) -> f64 {
                q.0
            }
        }
    };
}

positive_quantity!(
    /// A mass in kilograms.
    Mass,
    "mass"
);
positive_quantity!(
    /// A Coulomb friction coefficient (dimensionless).
    FrictionCoefficient,
    "friction coefficient"
);
positive_quantity!(
    /// A speed in m/s (or rad/s for an angular speed).
    Speed,
    "speed"
);
positive_quantity!(
    /// A length in metres.
    Length,
    "length"
);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn refuses_bad_values() {
        for bad in [0.0, -1.0, -0.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            assert!(Mass::new(bad).is_err(), "{bad}");
            assert!(FrictionCoefficient::new(bad).is_err());
            assert!(Speed::new(bad).is_err());
            assert!(Length::new(bad).is_err());
        }
        assert_eq!(Length::new(0.5).unwrap().get(), 0.5);
    }

    #[test]
    fn serde_validates() {
        let m: Mass = serde_json::from_str("1.5").unwrap();
        assert_eq!(m.get(), 1.5);
        assert!(serde_json::from_str::<Mass>("-1.5").is_err());
        assert_eq!(serde_json::to_string(&m).unwrap(), "1.5");
    }
}
