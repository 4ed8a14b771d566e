//! The tilt platform's limits and its agent: tilt set-points as a command stream.

use crate::backend::{CommandStream, Timed};
use crate::error::{finite, positive};
use crate::AgentError;
use graspless_core_types::Pose2;
use graspless_geometry::support::Tilt;
pub use graspless_transfer::stage3::TiltLimits as ActuatorLimits;
use serde::{Deserialize, Serialize};

/// The agent name in command streams.
pub const AGENT: &str = "tilt-platform";

/// Limits of the two tilt actuators (the same for both axes: the one model of
/// [`graspless_transfer::stage3::actuators`], whose profile the simulator runs) and the
/// control tick.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TiltLimits {
    /// Angle, rate and acceleration limits (default [`ActuatorLimits::default`]: 5° =
    /// 0.0873 rad, issue 17's bound; 0.2 rad/s, the rate geometry's `support::platform`
    /// measures its platform-motion terms at; 10 rad/s², a servo-driven platform).
    pub actuators: ActuatorLimits,
    /// Control tick of the actuators (s, > 0; default 1 ms).
    pub tick: f64,
}

impl Default for TiltLimits {
    fn default() -> Self {
        Self {
            actuators: ActuatorLimits::default(),
            tick: 1e-3,
        }
    }
}

impl TiltLimits {
    /// Checks every field (the actuators' limits with their ceilings).
    pub fn validate(&self) -> Result<Self, AgentError> {
        self.actuators.validate()?;
        positive("tick", self.tick)?;
        Ok(*self)
    }

    /// Largest |α| and |β| (rad).
    pub fn max_tilt(&self) -> f64 {
        self.actuators.max_tilt
    }
}

/// A tilt set-point: both actuators head for `(alpha, beta)` from the command's time on.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TiltCommand {
    /// Turn about the world x axis (rad).
    pub alpha: f64,
    /// Turn about the world y axis (rad).
    pub beta: f64,
}

impl From<Tilt> for TiltCommand {
    fn from(t: Tilt) -> Self {
        Self {
            alpha: t.alpha,
            beta: t.beta,
        }
    }
}

impl TiltCommand {
    /// The set-point as geometry's tilt.
    pub fn tilt(&self) -> Tilt {
        Tilt {
            alpha: self.alpha,
            beta: self.beta,
        }
    }
}

/// A tilt command stream and what the agent changed to make it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TiltPlan {
    /// The stream for the platform.
    pub stream: CommandStream<TiltCommand>,
    /// Indices of the set-points clamped to the angle limit (on either axis).
    pub clamped: Vec<usize>,
}

/// Turns tilt set-points (a controller's output) into tilt platform command streams.
#[derive(Debug, Clone)]
pub struct TiltPlatformAgent {
    limits: TiltLimits,
}

impl TiltPlatformAgent {
    /// The agent (limits validated).
    pub fn new(limits: TiltLimits) -> Result<Self, AgentError> {
        Ok(Self {
            limits: limits.validate()?,
        })
    }

    /// The limits.
    pub fn limits(&self) -> &TiltLimits {
        &self.limits
    }

    /// The stream for `setpoints` (time from the start in s, finite and non-decreasing, and
    /// the tilt to head for), for a part starting at `start` and expected at `goal`. A
    /// set-point beyond the angle limit is clamped to it, axis by axis, and listed in
    /// [`TiltPlan::clamped`]; a non-finite one is refused.
    pub fn stream(
        &self,
        setpoints: &[(f64, Tilt)],
        start: Pose2,
        goal: Pose2,
    ) -> Result<TiltPlan, AgentError> {
        let m = self.limits.max_tilt();
        let mut clamped = Vec::new();
        let mut commands = Vec::with_capacity(setpoints.len());
        for (index, (t, tilt)) in setpoints.iter().enumerate() {
            let a = finite("tilt alpha", tilt.alpha)?;
            let b = finite("tilt beta", tilt.beta)?;
            let (ca, cb) = (a.clamp(-m, m), b.clamp(-m, m));
            if ca != a || cb != b {
                clamped.push(index);
            }
            commands.push(Timed::new(
                *t,
                TiltCommand {
                    alpha: ca,
                    beta: cb,
                },
            ));
        }
        Ok(TiltPlan {
            stream: CommandStream::new(AGENT, start, goal, commands)?,
            clamped,
        })
    }
}
