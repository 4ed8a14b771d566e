//! The transfer's sensors (issue 17): force sensors on the pushers and a camera over both
//! platforms, with seeded noise models (`graspless_core_types::noise`).
//!
//! - **Force sensors.** Each pusher measures the normal and the tangential component of its
//!   contact force every control tick, each with an independent Gaussian error of
//!   `force_noise.relative × |reading| + force_noise.absolute` (default 2 % + 0.05 N). White
//!   noise: a calibration error (a gain off by a fixed share for a whole run) is not
//!   modelled; it would bias the identified μ by about that share of the push over the
//!   weight, `(a/g + μ)` times the gain error.
//! - **Camera.** The part's pose at `camera_rate` (default 100 Hz), each coordinate with an
//!   independent Gaussian error of `pose_noise` (default 0.3 mm and 0.003 rad). A frame is
//!   taken at the first control tick at or after its time.

use crate::error::{positive, TransferError};
use graspless_core_types::noise::{PoseNoise, ReadingNoise};
use serde::{Deserialize, Serialize};

/// The most camera frames per second (a ceiling on the estimator's work).
pub const MAX_CAMERA_RATE: f64 = 10_000.0;

/// The sensors' noise models and the camera's rate. Every field has a documented default.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SensorSettings {
    /// Force-sensor noise per component of each pusher's contact force (default 2 % of the
    /// reading + 0.05 N).
    pub force_noise: ReadingNoise,
    /// Camera noise (default 0.3 mm on x and y, 0.003 rad on θ).
    pub pose_noise: PoseNoise,
    /// Camera frames per second (Hz, default 100, at most [`MAX_CAMERA_RATE`]).
    pub camera_rate: f64,
}

impl Default for SensorSettings {
    fn default() -> Self {
        Self {
            force_noise: ReadingNoise {
                relative: 0.02,
                absolute: 0.05,
            },
            pose_noise: PoseNoise {
                position: 3e-4,
                orientation: 3e-3,
            },
            camera_rate: 100.0,
        }
    }
}

impl SensorSettings {
    /// Noise-free sensors at the default camera rate (for the nominal run's baselines).
    pub fn ideal() -> Self {
        Self {
            force_noise: ReadingNoise::NONE,
            pose_noise: PoseNoise::NONE,
            ..Self::default()
        }
    }

    /// Checks every field.
    pub fn validate(&self) -> Result<Self, TransferError> {
        self.force_noise.validate()?;
        self.pose_noise.validate()?;
        positive("sensors.camera_rate", self.camera_rate)?;
        TransferError::at_most("sensors.camera_rate", self.camera_rate, MAX_CAMERA_RATE)?;
        Ok(*self)
    }
}
