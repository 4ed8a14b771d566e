//! The crate's error type (invalid input, unreadable task files, faults of the crates below)
//! and the typed reasons a release candidate is refused (outcomes, recorded on the candidate).

use graspless_cooperative_control::ControlError;
use graspless_core_types::{Pose2, QuantityError, WorkCeiling};
use graspless_geometry::GeometryError;
use graspless_sliding_dynamics::{PlanStatus, SlidingError};
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Why a transfer could not be planned or run.
#[derive(Debug, Error)]
pub enum TransferError {
    /// A pose, speed or physical constant is NaN, infinite or not positive.
    #[error(transparent)]
    Quantity(#[from] QuantityError),
    /// A part or support model was refused.
    #[error("geometry: {0}")]
    Geometry(#[from] GeometryError),
    /// The sliding simulator or release planner refused its input.
    #[error("sliding: {0}")]
    Sliding(#[from] SlidingError),
    /// The closed loop, its law or its force distribution refused its input.
    #[error("cooperative control: {0}")]
    Control(#[from] ControlError),
    /// A setting is out of its documented range.
    #[error("invalid setting `{name}`: {reason}")]
    Setting {
        /// The setting's field name.
        name: &'static str,
        /// What is wrong.
        reason: String,
    },
    /// The request or the settings ask for more work than a documented ceiling (the
    /// `MAX_*` constants of this crate; `docs/cli.md`, "Work ceilings").
    #[error("too much work: `{what}` is {value}, the ceiling is {ceiling}")]
    TooMuchWork {
        /// The input that sets the work (its task-file key).
        what: &'static str,
        /// The value asked for.
        value: f64,
        /// The ceiling.
        ceiling: f64,
    },
    /// The goal position is the start position (closer than
    /// [`crate::request::MIN_TRANSFER_DISTANCE`]): the transfer pushes the part along the
    /// line from the start to the goal and lets it slide on, so there is no transfer to
    /// plan (and a turn in place is not one: its orientation can only change on the way).
    #[error("the goal position is the start position ({distance:e} m apart, within {min:e} m): a transfer pushes and slides the part along the line from start to goal, there is nothing to transfer (a turn of {turn} rad in place is not a transfer)")]
    GoalAtStart {
        /// Distance from the start position to the goal position (m).
        distance: f64,
        /// The smallest transfer distance (m).
        min: f64,
        /// The goal orientation minus the start's (rad).
        turn: f64,
    },
    /// A task file could not be read.
    #[error("cannot read the task file {path}: {source}")]
    Io {
        /// The path.
        path: String,
        /// The I/O error.
        source: std::io::Error,
    },
    /// A task file is not a valid task (JSON syntax, unknown or missing keys, bad values).
    #[error("task file {path}: {source}")]
    TaskFile {
        /// The path.
        path: String,
        /// The parser's message.
        source: serde_json::Error,
    },
    /// The acceleration stage refused the candidate it was asked to execute.
    #[error("the acceleration stage refuses this candidate: {0}")]
    Refused(#[from] Refusal),
    /// No release within reach gives a slide to the goal and an acceleration the pushers can
    /// produce (every candidate's refusal, in order).
    #[error("transfer infeasible: no release candidate is feasible: {}", list(.refusals))]
    NoFeasibleRelease {
        /// Why each candidate was refused.
        refusals: Vec<Refusal>,
    },
}

fn list(refusals: &[Refusal]) -> String {
    refusals
        .iter()
        .map(|r| r.to_string())
        .collect::<Vec<_>>()
        .join("; ")
}

impl TransferError {
    /// The refusal of work beyond a ceiling, if `self` is one: [`TransferError::TooMuchWork`],
    /// no feasible release because every candidate's acceleration stage is beyond
    /// [`crate::settings::MAX_ACCELERATION_TIME`] ([`Refusal::AccelerationTooLong`]), and
    /// the ceilings of the sliding simulator and planner
    /// ([`SlidingError::work_ceiling`]) and of the closed loop
    /// ([`ControlError::work_ceiling`]) inside it.
    pub fn work_ceiling(&self) -> Option<WorkCeiling> {
        match self {
            Self::TooMuchWork {
                what,
                value,
                ceiling,
            } => Some(WorkCeiling::asked(what, *value, *ceiling)),
            Self::Sliding(e) => e.work_ceiling(),
            Self::Control(e) => e.work_ceiling(),
            Self::NoFeasibleRelease { refusals } => {
                // Refused by the acceleration stage's ceiling alone.
                let mut shortest = refusals.iter().map(|r| match r {
                    Refusal::AccelerationTooLong { shortest, ceiling } => {
                        Some((*shortest, *ceiling))
                    }
                    _ => None,
                });
                let first = shortest.next()??;
                let (value, ceiling) =
                    shortest.try_fold(first, |(v, c), r| r.map(|(s, _)| (v.min(s), c)))?;
                Some(WorkCeiling::asked(
                    "acceleration stage (s of simulated tracking)",
                    value,
                    ceiling,
                ))
            }
            _ => None,
        }
    }

    /// `Err(TooMuchWork)` when `value` exceeds `ceiling`.
    pub(crate) fn at_most(what: &'static str, value: f64, ceiling: f64) -> Result<(), Self> {
        if value > ceiling {
            Err(Self::TooMuchWork {
                what,
                value,
                ceiling,
            })
        } else {
            Ok(())
        }
    }

    pub(crate) fn setting(name: &'static str, reason: impl Into<String>) -> Self {
        Self::Setting {
            name,
            reason: reason.into(),
        }
    }
}

/// `value` if finite and strictly positive, else a [`TransferError::Setting`].
pub(crate) fn positive(name: &'static str, value: f64) -> Result<f64, TransferError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(TransferError::setting(
            name,
            format!("must be finite and positive, got {value}"),
        ))
    }
}

/// Why a release candidate was refused: an outcome of planning, not an error.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Error)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Refusal {
    /// The release lies beyond the pushers' reach.
    #[error("release distance {distance} m beyond reach {reach}")]
    BeyondReach {
        /// Release distance from the start (m).
        distance: f64,
        /// The reach (m).
        reach: f64,
    },
    /// The release is at or past the goal.
    #[error("release distance {distance} m leaves no slide to a goal {total} m away")]
    NoSlide {
        /// Release distance from the start (m).
        distance: f64,
        /// Distance from the start to the goal (m).
        total: f64,
    },
    /// The ch. 4 planner found no release velocity.
    #[error("no release velocity slides from {release:?} to the goal ({status:?})")]
    NoReleaseVelocity {
        /// The release pose.
        release: Pose2,
        /// The release planner's status.
        status: PlanStatus,
    },
    /// Every duration of the candidate's grid is beyond the acceleration stage's ceiling
    /// ([`crate::settings::MAX_ACCELERATION_TIME`]): a release so slow next to its distance
    /// (e.g. a near-pure spin) that rest-to-release would take minutes of tracking.
    #[error("the acceleration would take at least {shortest:.3} s, the ceiling is {ceiling} s")]
    AccelerationTooLong {
        /// The shortest duration of the grid (s).
        shortest: f64,
        /// The ceiling (s).
        ceiling: f64,
    },
    /// Every acceleration trajectory of the duration grid leaves the reach.
    #[error("every acceleration trajectory leaves the reach")]
    LeavesReach,
    /// The net pushing force exceeds the pre-check's share of the pushers' forces.
    #[error("the acceleration needs {needed:.3} N, the pushers may give {available:.3} N")]
    NetForce {
        /// Peak net force along the trajectory (N).
        needed: f64,
        /// The pre-check's limit (N).
        available: f64,
    },
    /// The net torque exceeds what the pushers can give at the part's radius.
    #[error("the acceleration needs {needed:.4} N·m, the pushers may give {available:.4} N·m")]
    NetTorque {
        /// Peak net torque (N·m).
        needed: f64,
        /// The limit (N·m).
        available: f64,
    },
    /// The trajectory would need the pushers to pull.
    #[error("the trajectory needs the pushers to pull ({push:.3} N backwards)")]
    Pulls {
        /// The smallest forward push (N, negative).
        push: f64,
    },
    /// No set of contacts among the boundary samples produces the acceleration in their
    /// friction cones.
    #[error("no {agents} contacts among {candidates} boundary samples produce the acceleration in their friction cones")]
    NoContacts {
        /// Pushers.
        agents: usize,
        /// Boundary samples offered.
        candidates: usize,
    },
    /// The best contacts need more than one pusher's force limit.
    #[error("the acceleration needs {needed:.3} N on one pusher, max_force is {max:.3} N")]
    PusherForce {
        /// Peak normal force of the best contacts (N).
        needed: f64,
        /// The pushers' force limit (N).
        max: f64,
    },
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::request::{MAX_REACH, MIN_TRANSFER_DISTANCE};
    use crate::{ControllerChoice, Pushers, StageChoice, TransferPlanner, TransferRequest};
    use graspless_geometry::{Part, SupportModel};

    fn request(goal: Pose2) -> TransferRequest {
        TransferRequest {
            part: Part::polygon(&[[0.0, 0.0], [0.06, 0.0], [0.06, 0.05], [0.0, 0.05]], 36.45)
                .unwrap(),
            support: SupportModel::with_friction(0.11).unwrap(),
            start: Pose2::new(0.1, -0.2, 0.3),
            goal,
            reach: 0.3,
            pushers: Pushers {
                count: 2,
                friction: 0.3,
                max_force: 2.0,
            },
            controller: ControllerChoice::Backstepping,
            stage: StageChoice::Tracking,
            monte_carlo: None,
            feedback: Default::default(),
        }
    }

    /// A goal at the start position, turned or not, is `GoalAtStart` (was a setting error
    /// about a release `distance` the user never gave), from `validate` and from `plan`.
    #[test]
    fn a_goal_at_the_start_is_refused_as_such() {
        for turn in [0.0, 1.0] {
            let r = request(Pose2::new(0.1, -0.2, 0.3 + turn));
            match r.validate() {
                Err(TransferError::GoalAtStart {
                    distance,
                    min,
                    turn: t,
                }) => {
                    assert_eq!((distance, min, t), (0.0, MIN_TRANSFER_DISTANCE, turn));
                }
                other => panic!("turn {turn}: {other:?}"),
            }
            let planned = TransferPlanner::new(Default::default()).unwrap().plan(&r);
            assert!(
                matches!(planned, Err(TransferError::GoalAtStart { .. })),
                "{planned:?}"
            );
        }
        // Just beyond the smallest distance: no longer at the start.
        let r = request(Pose2::new(0.1 + 2.0 * MIN_TRANSFER_DISTANCE, -0.2, 0.3));
        assert!(r.validate().is_ok());
        assert_eq!(
            request(Pose2::new(0.1, -0.2, 0.3))
                .validate()
                .unwrap_err()
                .work_ceiling(),
            None
        );
    }

    /// The transfer's own ceilings and the crates' below it are work ceilings.
    #[test]
    fn ceilings_inside_a_transfer_error_are_work_ceilings() {
        let r = TransferRequest {
            reach: 2.0 * MAX_REACH,
            ..request(Pose2::new(0.5, 0.1, 0.6))
        };
        let e = r.validate().unwrap_err();
        assert_eq!(
            e.work_ceiling(),
            Some(WorkCeiling::asked("reach", 2.0 * MAX_REACH, MAX_REACH))
        );
        let too_long = |shortest| Refusal::AccelerationTooLong {
            shortest,
            ceiling: 10.0,
        };
        let all = TransferError::NoFeasibleRelease {
            refusals: vec![too_long(30.0), too_long(12.0)],
        };
        assert_eq!(
            all.work_ceiling(),
            Some(WorkCeiling::asked(
                "acceleration stage (s of simulated tracking)",
                12.0,
                10.0
            ))
        );
        let mixed = TransferError::NoFeasibleRelease {
            refusals: vec![too_long(30.0), Refusal::LeavesReach],
        };
        assert_eq!(mixed.work_ceiling(), None);
        let none = TransferError::NoFeasibleRelease { refusals: vec![] };
        assert_eq!(none.work_ceiling(), None);
        let s = TransferError::from(SlidingError::DidNotStop { max_steps: 5 });
        assert_eq!(s.work_ceiling().map(|w| w.ceiling), Some(5.0));
        let c = TransferError::from(ControlError::TooMuchWork {
            what: "ticks",
            asked: 2e5,
            limit: 100_000,
        });
        assert_eq!(
            c.work_ceiling(),
            Some(WorkCeiling::asked("ticks", 2e5, 1e5))
        );
    }
}
