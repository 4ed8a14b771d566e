//! The virtual-fence error type: refused inputs and failed computations, never outcomes.
//!
//! A goal that the chosen push sequences cannot reach is not an error: the plan's status says
//! so ([`super::FenceStatus::Infeasible`]).

use graspless_core_types::{CountRefusal, QuantityError, WorkCeiling};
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
    /// A setting asks for more work than its documented ceiling (the search sizes of
    /// [`super::SearchSettings`], the capture scan of [`super::SingleFingerSettings`]); below
    /// its minimum it is [`FenceError::InvalidSetting`].
    #[error("too much work: `{what}` is {value}, the ceiling is {ceiling}")]
    TooMuchWork {
        /// The setting's field name (or what is counted).
        what: &'static str,
        /// The value asked for.
        value: f64,
        /// The ceiling.
        ceiling: f64,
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
    /// The refusal of work beyond a ceiling, if `self` is one: [`FenceError::TooMuchWork`],
    /// the referee's step budget ([`FenceError::StepBudget`]) and the pusher's ceilings
    /// ([`crate::pusher::PushError::work_ceiling`]).
    pub fn work_ceiling(&self) -> Option<WorkCeiling> {
        match self {
            Self::TooMuchWork {
                what,
                value,
                ceiling,
            } => Some(WorkCeiling::asked(what, *value, *ceiling)),
            Self::StepBudget { max_steps } => Some(WorkCeiling {
                what: "referee push integration steps",
                value: None,
                ceiling: *max_steps as f64,
            }),
            Self::Push(e) => e.work_ceiling(),
            _ => None,
        }
    }

    /// `Ok` when the count `value` of `name` lies in `min ..= ceiling`: below the minimum an
    /// [`FenceError::InvalidSetting`], above the ceiling [`FenceError::TooMuchWork`].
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
                value: value as f64,
                ceiling: w.ceiling,
            },
        })
    }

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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pusher::PushError;
    use crate::virtual_fence::{SearchSettings, SingleFingerSettings};

    /// The capture scan's two ceilings are `TooMuchWork`; below the minimum, `InvalidSetting`.
    #[test]
    fn capture_scan_ceilings_are_too_much_work() {
        let cells = |lateral_cells| {
            SingleFingerSettings {
                lateral_cells,
                ..Default::default()
            }
            .validate()
        };
        assert!(cells(64).is_ok());
        assert_eq!(
            cells(65).unwrap_err(),
            FenceError::TooMuchWork {
                what: "single_finger.lateral_cells",
                value: 65.0,
                ceiling: 64.0,
            }
        );
        assert!(matches!(cells(2), Err(FenceError::InvalidSetting { .. })));
        let scan = SingleFingerSettings {
            scan_step: 1e-3,
            max_turn: 2.0,
            ..Default::default()
        };
        match scan.validate() {
            Err(e @ FenceError::TooMuchWork { value, ceiling, .. }) => {
                assert_eq!((value, ceiling), (2000.0, 1000.0));
                assert!(e.work_ceiling().is_some());
            }
            other => panic!("expected TooMuchWork, got {other:?}"),
        }
        assert!(SingleFingerSettings {
            scan_step: 2.5e-3,
            ..scan
        }
        .validate()
        .is_ok());
    }

    /// A search size below its minimum stays a setting error (the ceilings are in
    /// `tests/virtual_fence_planner.rs`).
    #[test]
    fn search_sizes_below_their_minimum_are_setting_errors() {
        let e = SearchSettings {
            angle_grid: 1,
            ..Default::default()
        }
        .validate()
        .unwrap_err();
        assert!(matches!(e, FenceError::InvalidSetting { .. }), "{e:?}");
        assert_eq!(e.work_ceiling(), None);
    }

    /// The referee's step budget and the pusher's ceilings inside a fence error are work
    /// ceilings too.
    #[test]
    fn budgets_inside_a_fence_error_are_work_ceilings() {
        let e = FenceError::from(PushError::StepBudget { max_steps: 7 });
        assert_eq!(e, FenceError::StepBudget { max_steps: 7 });
        assert_eq!(
            e.work_ceiling().map(|w| (w.value, w.ceiling)),
            Some((None, 7.0))
        );
        let c = FenceError::from(PushError::Ceiling {
            what: "fingers",
            max: 4,
            got: 5,
        });
        assert_eq!(
            c.work_ceiling(),
            Some(WorkCeiling::asked("fingers", 5.0, 4.0))
        );
    }
}
