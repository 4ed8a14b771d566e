//! The settings of the force distribution: objective (5.20) or (6.32), force limit, smoothing
//! weight, infeasibility policy and tolerance.

use crate::error::ControlError;
use serde::{Deserialize, Serialize};

/// What the distribution minimises.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Objective {
    /// (5.20): `½ uᵀ Q u` with `Q = diag(weights)`; empty weights = identity.
    Quadratic {
        /// Diagonal of Q (2N positive entries) or empty for I.
        #[serde(default)]
        weights: Vec<f64>,
    },
    /// (6.32): the largest normal force.
    MinMax,
}

/// What to do when the wrench cannot be produced.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum InfeasiblePolicy {
    /// Return [`ControlError::Infeasible`].
    Error,
    /// Return the least-violation forces with the violation reported.
    LeastViolation,
}

/// Settings of the force distribution. Every field has a documented default.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct DistributionSettings {
    /// The objective. Default [`Objective::MinMax`].
    pub objective: Objective,
    /// Per-agent normal-force limit F_max (N), or none. Default `None`.
    pub force_limit: Option<f64>,
    /// Weight w (1/N for the LP's objective in N; dimensionless for the QP) of the force-change
    /// penalty `½ w ‖u − u_prev‖²`. Default 0 (none).
    pub smoothing: f64,
    /// Behaviour on an infeasible wrench. Default [`InfeasiblePolicy::Error`].
    pub infeasible: InfeasiblePolicy,
    /// Relative tolerance of the wrench equality and of the cone check. Default `1e-7`.
    pub tolerance: f64,
}

impl Default for DistributionSettings {
    fn default() -> Self {
        Self {
            objective: Objective::MinMax,
            force_limit: None,
            smoothing: 0.0,
            infeasible: InfeasiblePolicy::Error,
            tolerance: 1e-7,
        }
    }
}

impl DistributionSettings {
    /// The settings if every field is in range, else the first offending field. The
    /// number of quadratic weights is checked against the contacts by
    /// [`crate::ForceDistributor::new`].
    pub fn validate(&self) -> Result<Self, ControlError> {
        if let Objective::Quadratic { weights } = &self.objective {
            if weights.iter().any(|w| !(w.is_finite() && *w > 0.0)) {
                return Err(ControlError::setting(
                    "objective.weights",
                    "must be finite and positive",
                ));
            }
        }
        if let Some(l) = self.force_limit {
            if !(l.is_finite() && l > 0.0) {
                return Err(ControlError::setting(
                    "force_limit",
                    format!("must be finite and positive, got {l}"),
                ));
            }
        }
        if !(self.smoothing.is_finite() && self.smoothing >= 0.0) {
            return Err(ControlError::setting(
                "smoothing",
                format!("must be finite and >= 0, got {}", self.smoothing),
            ));
        }
        if !(self.tolerance > 0.0 && self.tolerance <= 1e-2) {
            return Err(ControlError::setting(
                "tolerance",
                format!("must be in (0, 1e-2], got {}", self.tolerance),
            ));
        }
        Ok(self.clone())
    }
}
