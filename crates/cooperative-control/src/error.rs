//! The crate's error type: invalid input and problems that have no answer.
//!
//! Outcomes of a closed-loop run (tracked, saturated, lost contact) are not errors: they are
//! recorded on [`crate::ClosedLoopRun::status`].

use crate::riccati::{RiccatiError, MAX_LYAPUNOV_ORDER};
use graspless_core_types::{CountRefusal, QuantityError, WorkCeiling};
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
    /// The refusal of work beyond a ceiling, if `self` is one: [`ControlError::TooMuchWork`],
    /// a Lyapunov order above [`MAX_LYAPUNOV_ORDER`] ([`RiccatiError::TooLarge`]) and the
    /// plant's ceilings ([`SlidingError::work_ceiling`]).
    pub fn work_ceiling(&self) -> Option<WorkCeiling> {
        match self {
            Self::TooMuchWork { what, asked, limit } => {
                Some(WorkCeiling::asked(what, *asked, *limit as f64))
            }
            Self::Riccati(RiccatiError::TooLarge(n)) => Some(WorkCeiling::asked(
                "Lyapunov equation order",
                *n as f64,
                MAX_LYAPUNOV_ORDER as f64,
            )),
            Self::Sliding(e) => e.work_ceiling(),
            _ => None,
        }
    }

    /// `Ok` when the count `value` of `name` lies in `min ..= ceiling`: below the minimum an
    /// [`ControlError::InvalidSetting`], above the ceiling [`ControlError::TooMuchWork`].
    pub(crate) fn count(
        name: &'static str,
        value: usize,
        min: usize,
        ceiling: usize,
    ) -> Result<(), Self> {
        WorkCeiling::check_count(name, value, min, ceiling).map_err(|r| match r {
            CountRefusal::BelowMinimum(reason) => Self::setting(name, reason),
            CountRefusal::AboveCeiling(w) => Self::TooMuchWork {
                what: w.what,
                asked: value as f64,
                limit: ceiling,
            },
        })
    }

    pub(crate) fn setting(name: &'static str, reason: impl Into<String>) -> Self {
        ControlError::InvalidSetting {
            name,
            reason: reason.into(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::placement::{
        PlacementSettings, MAX_PLACEMENT_SAMPLES, MAX_REFINED_SUBSETS, MAX_REFINE_EVALUATIONS,
    };
    use crate::riccati::solve_lyapunov;
    use nalgebra::DMatrix;

    /// Each placement ceiling: accepted at it, `TooMuchWork` naming the field above it.
    #[test]
    fn placement_ceilings_are_too_much_work() {
        let base = PlacementSettings::default();
        let over = [
            (
                PlacementSettings {
                    samples: MAX_PLACEMENT_SAMPLES + 1,
                    ..base
                },
                "samples",
                MAX_PLACEMENT_SAMPLES,
            ),
            (
                PlacementSettings {
                    refine_subsets: MAX_REFINED_SUBSETS + 1,
                    ..base
                },
                "refine_subsets",
                MAX_REFINED_SUBSETS,
            ),
            (
                PlacementSettings {
                    refine_evaluations: MAX_REFINE_EVALUATIONS + 1,
                    ..base
                },
                "refine_evaluations",
                MAX_REFINE_EVALUATIONS,
            ),
        ];
        for (s, field, limit) in over {
            let e = s.validate().unwrap_err();
            assert_eq!(
                e,
                ControlError::TooMuchWork {
                    what: field,
                    asked: (limit + 1) as f64,
                    limit,
                }
            );
            assert_eq!(
                e.work_ceiling(),
                Some(WorkCeiling::asked(field, (limit + 1) as f64, limit as f64))
            );
        }
        let at = PlacementSettings {
            samples: MAX_PLACEMENT_SAMPLES,
            refine_subsets: MAX_REFINED_SUBSETS,
            refine_evaluations: MAX_REFINE_EVALUATIONS,
            ..base
        };
        assert!(at.validate().is_ok());
        let none = PlacementSettings { samples: 0, ..base }
            .validate()
            .unwrap_err();
        assert!(
            matches!(none, ControlError::InvalidSetting { .. }),
            "{none:?}"
        );
        assert_eq!(none.work_ceiling(), None);
    }

    /// A Lyapunov equation above the solver's order is refused before the n² × n² system is
    /// built, and counts as a work ceiling.
    #[test]
    fn lyapunov_order_above_its_ceiling_is_a_work_ceiling() {
        let n = MAX_LYAPUNOV_ORDER + 1;
        let a = -DMatrix::<f64>::identity(n, n);
        let e = ControlError::from(solve_lyapunov(&a, &DMatrix::identity(n, n)).unwrap_err());
        assert_eq!(e, ControlError::Riccati(RiccatiError::TooLarge(n)));
        assert_eq!(
            e.work_ceiling(),
            Some(WorkCeiling::asked(
                "Lyapunov equation order",
                n as f64,
                MAX_LYAPUNOV_ORDER as f64
            ))
        );
        let a = -DMatrix::<f64>::identity(3, 3);
        assert!(solve_lyapunov(&a, &DMatrix::identity(3, 3)).is_ok());
    }

    /// The plant's step budget inside a control error is a work ceiling.
    #[test]
    fn the_plants_ceilings_pass_through() {
        let e = ControlError::from(SlidingError::DidNotStop { max_steps: 9 });
        assert_eq!(e.work_ceiling().map(|w| w.ceiling), Some(9.0));
    }
}
