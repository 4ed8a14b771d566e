//! The camera that measures the sliding part's pose for the stage-3 controller (issue 17):
//! frames at a fixed rate, each the true pose plus seeded Gaussian errors of core-types'
//! [`PoseNoise`] (default 0.3 mm on x and y, 0.003 rad on θ, 100 Hz).
//!
//! - [`Camera`]: the sensor model — its [`CameraSettings`] and [`Camera::frame`], one
//!   measured frame of a true pose.
//! - [`simulator`]: the back end. It plays a `Start`/`Stop` [`CameraCommand`] stream
//!   against a true trajectory (time-stamped poses, e.g. a plant's samples), taking a frame
//!   every `1/rate` s while recording; between samples the true pose is interpolated
//!   linearly, and after the last one the part is where it came to rest (held).
//!
//! ```
//! use graspless_core_types::Pose2;
//! use graspless_hw_agents::backend::{Backend, CommandStream, Timed};
//! use graspless_hw_agents::camera::{CameraCommand, CameraSettings, CameraSimulator, AGENT};
//!
//! // A part moving at 0.1 m/s along x for one second, seen at 100 Hz.
//! let truth = vec![(0.0, Pose2::IDENTITY), (1.0, Pose2::new(0.1, 0.0, 0.0))];
//! let mut cam = CameraSimulator::new(CameraSettings::default(), truth)?;
//! let stream = CommandStream::new(AGENT, Pose2::IDENTITY, Pose2::new(0.1, 0.0, 0.0), vec![
//!     Timed::new(0.0, CameraCommand::Start),
//!     Timed::new(0.5, CameraCommand::Stop),
//! ])?;
//! let run = cam.execute(&stream)?;
//! assert_eq!(run.frames.len(), 50); // 0, 0.01, …, 0.49 s
//! let f = run.frames[20];
//! assert!((f.pose.x - 0.1 * f.t).abs() < 5.0 * 3e-4); // within 5 σ
//! # Ok::<(), graspless_hw_agents::AgentError>(())
//! ```

pub mod simulator;

pub use simulator::{CameraCommand, CameraRun, CameraSimulator, AGENT};

use crate::error::positive;
use crate::AgentError;
use graspless_core_types::noise::{GaussianNoise, PoseNoise};
use graspless_core_types::Pose2;
use serde::{Deserialize, Serialize};

/// The camera's frame rate, noise and seed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CameraSettings {
    /// Frames per second (Hz, > 0, ≤ 10 000; default 100).
    pub rate: f64,
    /// The pose noise (default 0.3 mm, 0.003 rad).
    pub noise: PoseNoise,
    /// Seed of the noise (default 0): the same seed gives the same frames.
    pub seed: u64,
}

impl Default for CameraSettings {
    fn default() -> Self {
        Self {
            rate: 100.0,
            noise: PoseNoise {
                position: 3e-4,
                orientation: 3e-3,
            },
            seed: 0,
        }
    }
}

impl CameraSettings {
    /// Checks every field.
    pub fn validate(&self) -> Result<Self, AgentError> {
        positive("rate", self.rate)?;
        if self.rate > 1e4 {
            return Err(AgentError::setting(
                "rate",
                format!("must be ≤ 10 000 Hz, got {}", self.rate),
            ));
        }
        self.noise.validate()?;
        Ok(*self)
    }

    /// The time between frames (s).
    pub fn period(&self) -> f64 {
        1.0 / self.rate
    }
}

/// One measured frame.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Frame {
    /// When it was taken (s).
    pub t: f64,
    /// The measured pose (true pose plus noise).
    pub pose: Pose2,
}

/// The camera: settings and its seeded noise source.
#[derive(Debug)]
pub struct Camera {
    settings: CameraSettings,
    noise: GaussianNoise,
}

impl Camera {
    /// A camera (settings validated), its noise seeded with `settings.seed`.
    pub fn new(settings: CameraSettings) -> Result<Self, AgentError> {
        let settings = settings.validate()?;
        Ok(Self {
            noise: GaussianNoise::new(settings.seed),
            settings,
        })
    }

    /// The settings.
    pub fn settings(&self) -> &CameraSettings {
        &self.settings
    }

    /// One frame at time `t` of the true pose `truth` (both finite).
    pub fn frame(&mut self, t: f64, truth: &Pose2) -> Result<Frame, AgentError> {
        crate::error::finite("frame time", t)?;
        truth.validate()?;
        Ok(Frame {
            t,
            pose: self.settings.noise.measure(truth, &mut self.noise),
        })
    }
}
