//! What a simulated push reports: the trajectory, contact modes over time and events.

use graspless_core_types::Pose2;
use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

/// How a finger meets the part.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ContactMode {
    /// Not touching, or touching without force (the part moves away from it).
    Separate,
    /// Touching and pushing without slip.
    Stick,
    /// Pushing while the part's contact point slips to the finger's left (seen from the
    /// finger looking into the part: along `+t`, the inward normal turned +90°).
    SlideLeft,
    /// Pushing while it slips to the right (along `−t`).
    SlideRight,
}

/// One sample of a push.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PushSample {
    /// Travel of the pusher (m).
    pub travel: f64,
    /// The part's pose (world).
    pub pose: Pose2,
    /// Which fingers touched the part during the step ending here (gap within the contact
    /// tolerance at its start).
    pub touching: Vec<bool>,
    /// Each finger's mode during that step.
    pub modes: Vec<ContactMode>,
    /// Each finger's contact force on the part during that step (world axes, N; zero when
    /// separate). It scales with the support's μ N; its direction does not.
    pub forces: Vec<Vector2<f64>>,
}

/// A contact made or broken during a push.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ContactEvent {
    /// Travel at the event (m).
    pub travel: f64,
    /// The finger's index.
    pub finger: usize,
    /// `true` when the contact is made, `false` when it breaks.
    pub made: bool,
}

/// A simulated push.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PushTrajectory {
    /// The part's pose before the push.
    pub start_pose: Pose2,
    /// The part's pose after it.
    pub final_pose: Pose2,
    /// Travel at the first contact, if any (m).
    pub first_contact: Option<f64>,
    /// The trajectory (every step, or only segment ends: `PushSettings::record_samples`).
    pub samples: Vec<PushSample>,
    /// Contacts made and broken, in order.
    pub events: Vec<ContactEvent>,
    /// Which fingers touch at the end.
    pub touching_at_end: Vec<bool>,
    /// Travel at which two or more fingers carried the part without turning it, so that
    /// the rest of a straight segment was one rigid translation (m), if that happened.
    pub settled_at: Option<f64>,
    /// Largest scaled residual of the quasi-static solves.
    pub max_residual: f64,
    /// Largest finger normal force during the push (N).
    pub peak_normal_force: f64,
    /// Integration steps.
    pub steps: usize,
}
