//! The support model the virtual fence uses: Coulomb friction of the support under the part's
//! weight, through geometry's `Part::support_load` (eqs. (4.13)–(4.17)).
//!
//! This is a thin stand-in with the contract's name and signature until geometry's one
//! `SupportModel` lands (issue-7); it computes nothing itself.

use super::FenceError;
use graspless_core_types::{ensure_finite, Twist2, Wrench2};
use graspless_geometry::Part;
use serde::{Deserialize, Serialize};

/// Gravity the workspace uses (m/s²).
pub const DEFAULT_GRAVITY: f64 = 9.8;

/// Uniform Coulomb support friction μ under the part's weight (pressure ρ g).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SupportModel {
    mu: f64,
    gravity: f64,
}

impl SupportModel {
    /// μ > 0 and g > 0, finite.
    pub fn new(mu: f64, gravity: f64) -> Result<Self, FenceError> {
        for (name, v) in [("support mu", mu), ("gravity", gravity)] {
            ensure_finite(name, v)?;
            if v <= 0.0 {
                return Err(FenceError::setting(name, format!("must be > 0, got {v}")));
            }
        }
        Ok(Self { mu, gravity })
    }

    /// The friction coefficient μ.
    pub fn mu(&self) -> f64 {
        self.mu
    }

    /// Gravity g (m/s²).
    pub fn gravity(&self) -> f64 {
        self.gravity
    }

    /// Body-frame friction wrench about the COM for a body-frame twist of the COM.
    pub fn load(&self, part: &Part, body_twist: &Twist2) -> Wrench2 {
        part.support_load(body_twist, self.mu, self.gravity)
    }
}
