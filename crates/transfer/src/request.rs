//! What a transfer is asked to do ([`TransferRequest`]): the part on its nominal support, the
//! start and goal, the pushers' reach and limits, the controller and the acceleration stage,
//! and an optional Monte Carlo under friction error.

use crate::error::{positive, TransferError};
use crate::monte_carlo::MAX_RUNS;
use crate::sensors::SensorSettings;
use crate::stage3::TiltSettings;
use graspless_core_types::Pose2;
use graspless_geometry::{Part, SupportModel};
use serde::{Deserialize, Serialize};

/// The pushing agents: how many, their contact friction and their force limit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Pushers {
    /// Number of pushers (≥ 1; the tracking stage drives 2 or 3).
    pub count: usize,
    /// Pusher–part friction coefficient (≥ 0).
    pub friction: f64,
    /// Largest normal force of one pusher (N, > 0).
    pub max_force: f64,
}

impl Pushers {
    /// Checks every field.
    pub fn validate(&self) -> Result<Self, TransferError> {
        if self.count == 0 {
            return Err(TransferError::setting("pushers.count", "must be ≥ 1"));
        }
        if !(self.friction.is_finite() && self.friction >= 0.0) {
            return Err(TransferError::setting(
                "pushers.friction",
                "must be finite and ≥ 0",
            ));
        }
        positive("pushers.max_force", self.max_force)?;
        Ok(*self)
    }
}

/// The controller that tracks the acceleration trajectory.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ControllerChoice {
    /// Backstepping with QP force distribution (ch. 5).
    Backstepping,
    /// H-infinity with min-max LP force distribution (ch. 6).
    HInfinity,
}

/// What delivers the part to the release.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum StageChoice {
    /// Cooperative pushers track the trajectory on the plant (default).
    #[default]
    Tracking,
    /// The planned release state is handed over exactly (the slide stage alone).
    IdealRelease,
}

/// What the transfer senses and corrects (issue 17; task key `feedback`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum Feedback {
    /// Open loop (`"none"`, the default): plan on the nominal support, execute.
    #[default]
    #[serde(rename = "none")]
    None,
    /// Identify the first platform's μ while pushing and correct the release with it
    /// (`"identify"`; [`crate::correction`]).
    #[serde(rename = "identify")]
    Identify,
    /// Identify the first platform's μ while pushing as [`Feedback::Identify`] (the release
    /// is not re-planned unless [`crate::RunMode::correct_before_tilt`]: the tilt fixes the
    /// position), then steer the slide on the second platform by its tilt under camera
    /// feedback (`"identify+tilt"`; [`crate::stage3`]).
    #[serde(rename = "identify+tilt")]
    IdentifyTilt,
}

impl Feedback {
    /// The task-file name.
    pub fn name(&self) -> &'static str {
        match self {
            Feedback::None => "none",
            Feedback::Identify => "identify",
            Feedback::IdentifyTilt => "identify+tilt",
        }
    }

    /// Whether stage 3 steers the slide by the second platform's tilt.
    pub fn tilts(&self) -> bool {
        *self == Feedback::IdentifyTilt
    }

    /// Whether the acceleration stage senses (and corrects).
    pub fn identifies(&self) -> bool {
        *self != Feedback::None
    }
}

/// The feedback of a request: the mode, the sensors and the stage-3 controller.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FeedbackRequest {
    /// The mode.
    pub mode: Feedback,
    /// The sensors (default [`SensorSettings::default`]).
    pub sensors: SensorSettings,
    /// The stage-3 controller's settings, its tilt limits from the task's `platform2`
    /// (default [`TiltSettings::default`]; used with [`Feedback::IdentifyTilt`]).
    pub tilt: TiltSettings,
}

/// Monte Carlo request: `runs` seeded runs with friction off by up to ±`friction_error`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MonteCarloRequest {
    /// Largest relative friction error (in [0, 1), e.g. 0.1).
    pub friction_error: f64,
    /// Number of runs (1 to [`MAX_RUNS`]).
    pub runs: usize,
    /// Seed.
    pub seed: u64,
}

/// The longest reach a request may give (m; beyond it [`TransferError::TooMuchWork`]). The
/// planner's work grows with it (longer pushes to track, longer slides to plan), and the
/// thesis's pushers reach 0.3 m; the acceleration stage's own duration is bounded by
/// [`crate::settings::MAX_ACCELERATION_TIME`].
pub const MAX_REACH: f64 = 1.0;

/// The shortest distance (m) from the start position to the goal position a request may
/// ask for; closer, the goal is at the start ([`TransferError::GoalAtStart`]). A nanometre:
/// far below the transfer's accuracy (1 mm), yet above f64's resolution of positions up to
/// kilometres, so that the line from the start to the goal has a direction.
pub const MIN_TRANSFER_DISTANCE: f64 = 1e-9;

/// What to transfer: the part on its nominal support from rest at `start` to `goal`, with
/// the pushers, their controller and the acceleration stage, and optionally a Monte Carlo
/// under friction error.
#[derive(Debug, Clone)]
pub struct TransferRequest {
    /// The part.
    pub part: Part,
    /// The nominal support (what the planner and the law's model assume).
    pub support: SupportModel,
    /// Start pose (at rest).
    pub start: Pose2,
    /// Goal pose.
    pub goal: Pose2,
    /// How far from its start the pushers may carry the part (m, in (0, [`MAX_REACH`]]).
    pub reach: f64,
    /// The pushers.
    pub pushers: Pushers,
    /// The tracking controller.
    pub controller: ControllerChoice,
    /// What delivers the part to the release.
    pub stage: StageChoice,
    /// The Monte Carlo, if any.
    pub monte_carlo: Option<MonteCarloRequest>,
    /// Sensing and release correction (default: open loop).
    pub feedback: FeedbackRequest,
}

impl TransferRequest {
    /// Checks every field (the part and support were validated when built).
    pub fn validate(&self) -> Result<(), TransferError> {
        self.start.validate()?;
        self.goal.validate()?;
        let distance = self.start.distance(&self.goal);
        if !(distance >= MIN_TRANSFER_DISTANCE) {
            return Err(TransferError::GoalAtStart {
                distance,
                min: MIN_TRANSFER_DISTANCE,
                turn: self.goal.theta - self.start.theta,
            });
        }
        positive("reach", self.reach)?;
        TransferError::at_most("reach", self.reach, MAX_REACH)?;
        self.pushers.validate()?;
        self.feedback.sensors.validate()?;
        self.feedback.tilt.validate()?;
        if self.feedback.mode.tilts() && self.support.second_platform().is_none() {
            return Err(TransferError::setting(
                "feedback",
                "\"identify+tilt\" needs a second platform (`platform2`)",
            ));
        }
        if let Some(s) = self.support.second_platform() {
            if !s.contains(self.goal.position()) {
                return Err(TransferError::setting(
                    "platform2",
                    "the goal must lie beyond the boundary line, on platform 2",
                ));
            }
            if s.contains(self.start.position()) {
                return Err(TransferError::setting(
                    "platform2",
                    "the start must lie on platform 1",
                ));
            }
        }
        if let Some(mc) = &self.monte_carlo {
            if !(mc.friction_error.is_finite() && (0.0..1.0).contains(&mc.friction_error)) {
                return Err(TransferError::setting(
                    "friction_error",
                    "must be in [0, 1)",
                ));
            }
            if mc.runs == 0 {
                return Err(TransferError::setting("runs", "must be ≥ 1"));
            }
            TransferError::at_most("runs", mc.runs as f64, MAX_RUNS as f64)?;
        }
        Ok(())
    }
}
