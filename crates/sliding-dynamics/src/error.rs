//! The crate's error type: invalid input, refused before any work is done.
//!
//! Outcomes of a plan (converged, max iterations, diverged, goal unreachable) are not errors:
//! they are recorded on [`crate::ReleasePlan::status`].

use graspless_core_types::{CountRefusal, QuantityError, WorkCeiling};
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
    /// The body's mass, inertia or radial moment is not finite and positive, or so small that
    /// `f64` holds it with reduced precision (subnormal, below 2.2e-308: a disk of 2.6 m at
    /// an areal density of 1e-320 once took minutes to plan a slide).
    #[error("invalid sliding body: {what} must be finite, positive and at least 2.2e-308 (f64's smallest normal number), got {value:e}")]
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
    /// A setting asks for more work than its documented ceiling
    /// ([`crate::SimulationSettings::MAX_STEPS`], [`crate::SimulationSettings::MAX_SAMPLES`],
    /// [`crate::MAX_PLANNER_ITERATIONS`]); below its minimum it is
    /// [`SlidingError::InvalidSetting`].
    #[error("too much work: `{what}` {}", asked(.value, .ceiling))]
    TooMuchWork {
        /// The setting (or what is counted, `"slide samples"`).
        what: &'static str,
        /// The value asked for (`None` where the count is only known to pass the ceiling:
        /// the samples of a slide stopped at the ceiling).
        value: Option<f64>,
        /// The ceiling.
        ceiling: f64,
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

fn asked(value: &Option<f64>, ceiling: &f64) -> String {
    match value {
        Some(v) => format!("is {v}, the ceiling is {ceiling}"),
        None => format!("passes the ceiling of {ceiling}"),
    }
}

impl SlidingError {
    /// The refusal of work beyond a ceiling, if `self` is one: [`SlidingError::TooMuchWork`]
    /// and a slide out of its step budget ([`SlidingError::DidNotStop`]).
    pub fn work_ceiling(&self) -> Option<WorkCeiling> {
        match self {
            Self::TooMuchWork {
                what,
                value,
                ceiling,
            } => Some(WorkCeiling {
                what,
                value: *value,
                ceiling: *ceiling,
            }),
            Self::DidNotStop { max_steps } => Some(WorkCeiling {
                what: "slide integration steps",
                value: None,
                ceiling: *max_steps as f64,
            }),
            _ => None,
        }
    }

    /// `Ok` when the count `value` of `name` lies in `min ..= ceiling`: below the minimum an
    /// [`SlidingError::InvalidSetting`], above the ceiling [`SlidingError::TooMuchWork`].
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
                value: w.value,
                ceiling: w.ceiling,
            },
        })
    }

    pub(crate) fn setting(name: &str, reason: impl Into<String>) -> Self {
        SlidingError::InvalidSetting {
            name: name.to_string(),
            reason: reason.into(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{PlannerSettings, SimulationSettings, SlideSimulator, MAX_PLANNER_ITERATIONS};
    use graspless_core_types::{Pose2, Twist2};
    use graspless_geometry::{Part, SupportModel};

    fn square() -> Part {
        Part::polygon(
            &[[-0.05, -0.05], [0.05, -0.05], [0.05, 0.05], [-0.05, 0.05]],
            10.0,
        )
        .unwrap()
    }

    /// Above a ceiling: `TooMuchWork` naming the setting; at the ceiling accepted; below the
    /// minimum still `InvalidSetting`.
    #[test]
    fn max_steps_above_its_ceiling_is_too_much_work() {
        let at = |max_steps| {
            SimulationSettings {
                max_steps,
                ..Default::default()
            }
            .validate()
        };
        assert!(at(SimulationSettings::MAX_STEPS).is_ok());
        let e = at(SimulationSettings::MAX_STEPS + 1).unwrap_err();
        assert_eq!(
            e,
            SlidingError::TooMuchWork {
                what: "max_steps",
                value: Some(1_000_001.0),
                ceiling: 1e6,
            }
        );
        assert_eq!(
            e.work_ceiling(),
            Some(WorkCeiling::asked("max_steps", 1_000_001.0, 1e6))
        );
        assert!(matches!(at(0), Err(SlidingError::InvalidSetting { .. })));
    }

    #[test]
    fn planner_iterations_above_their_ceiling_are_too_much_work() {
        let at = |max_iterations| {
            PlannerSettings {
                max_iterations,
                ..Default::default()
            }
            .validate()
        };
        assert!(at(MAX_PLANNER_ITERATIONS).is_ok());
        assert_eq!(
            at(MAX_PLANNER_ITERATIONS + 1).unwrap_err().work_ceiling(),
            Some(WorkCeiling::asked(
                "max_iterations",
                (MAX_PLANNER_ITERATIONS + 1) as f64,
                MAX_PLANNER_ITERATIONS as f64
            ))
        );
        assert!(matches!(at(0), Err(SlidingError::InvalidSetting { .. })));
    }

    #[test]
    fn samples_beyond_their_ceiling_are_too_much_work() {
        let part = square();
        let sim = SlideSimulator::new(&part, SupportModel::new(0.3, 9.8).unwrap())
            .unwrap()
            .with_settings(SimulationSettings {
                sample_interval: Some(1e-9),
                ..Default::default()
            })
            .unwrap();
        let e = sim
            .simulate(&Pose2::IDENTITY, &Twist2::new(0.1, 0.0, 0.0))
            .unwrap_err();
        assert!(
            matches!(e, SlidingError::TooMuchWork { value: None, ceiling, .. }
                if ceiling == SimulationSettings::MAX_SAMPLES as f64),
            "{e:?}"
        );
        assert!(e.work_ceiling().is_some());
    }

    /// A body whose mass is subnormal is refused before any slide: its load loses precision
    /// (the fuzz's disk of 2.56 m at 1e-320 kg/m² once planned a slide for 19 minutes).
    #[test]
    fn a_subnormal_mass_is_an_invalid_body() {
        let support = || SupportModel::new(0.3, 9.8).unwrap();
        let part = Part::disk(2.556, 1e-320).unwrap();
        match SlideSimulator::new(&part, support()) {
            Err(SlidingError::InvalidBody { what, value }) => {
                assert_eq!(what, "mass");
                assert!(value > 0.0 && !value.is_normal(), "{value}");
            }
            other => panic!("{:?}", other.map(|_| ())),
        }
        assert!(SlideSimulator::new(&Part::disk(2.556, 1e-300).unwrap(), support()).is_ok());
    }

    /// A slide out of its step budget is a work ceiling too (the budget counted, not the
    /// steps it would need).
    #[test]
    fn a_slide_out_of_its_step_budget_is_a_work_ceiling() {
        let part = square();
        let sim = SlideSimulator::new(&part, SupportModel::new(0.3, 9.8).unwrap())
            .unwrap()
            .with_settings(SimulationSettings {
                max_steps: 2,
                ..Default::default()
            })
            .unwrap();
        let e = sim
            .simulate(&Pose2::IDENTITY, &Twist2::new(0.3, 0.0, 2.0))
            .unwrap_err();
        assert_eq!(e, SlidingError::DidNotStop { max_steps: 2 });
        assert_eq!(
            e.work_ceiling(),
            Some(WorkCeiling {
                what: "slide integration steps",
                value: None,
                ceiling: 2.0
            })
        );
        assert_eq!(SlidingError::ZeroRelease.work_ceiling(), None);
    }
}
