//! The stable-push planner's settings and requests.

use super::{PushPrimitives, StablePushError};
use graspless_core_types::Pose2;
use serde::{Deserialize, Serialize};

/// Settings of [`super::StablePushPlanner`].
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct StablePushSettings {
    /// The robot's two primitives (default: the thesis's `r = ω = v = 1`).
    pub primitives: PushPrimitives,
}

impl StablePushSettings {
    /// Settings with `primitives`.
    pub fn new(primitives: PushPrimitives) -> Self {
        Self { primitives }
    }

    /// Checks the primitives; returns the checked copy.
    pub fn validate(&self) -> Result<Self, StablePushError> {
        Ok(Self {
            primitives: self.primitives.validate()?,
        })
    }
}

/// A planning request: move the part from `start` to `goal`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StablePushRequest {
    /// Start pose of the part.
    pub start: Pose2,
    /// Goal pose.
    pub goal: Pose2,
}

impl StablePushRequest {
    /// From `start` to `goal`.
    pub fn new(start: Pose2, goal: Pose2) -> Self {
        Self { start, goal }
    }
}
