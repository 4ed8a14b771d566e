//! Force-controlled pushers (ch. 5–6): per-tick normal-force commands with saturation and
//! rate limits, as a command stream.
//!
//! A controller asks for contact forces every tick; a real pusher can neither exceed its
//! force limit, pull (a push is ≥ 0), nor change its force faster than its actuator allows.
//! [`ForceShaper`] turns the desired forces into what the pushers are commanded, and says
//! which limit bit. [`transfer_stream`] turns the recorded nominal run of a transfer's
//! tracked acceleration stage (planned by `graspless-transfer`) into the pushers' force
//! schedule, ending with the release.
//!
//! ```
//! use graspless_hw_agents::pushers::{ForceLimits, ForceShaper};
//! let limits = ForceLimits { max_force: 5.0, max_rate: 100.0, tick: 0.01 };
//! let mut shaper = ForceShaper::new(limits, 2)?;
//! // A step to 4 N is rate-limited to 1 N per tick; a pull is clipped to 0.
//! let s = shaper.shape(&[4.0, -1.0])?;
//! assert_eq!(s.forces, vec![1.0, 0.0]);
//! assert!(s.rate_limited && s.saturated);
//! # Ok::<(), graspless_hw_agents::AgentError>(())
//! ```

use crate::backend::{CommandStream, Timed};
use crate::error::positive;
use crate::AgentError;
use graspless_core_types::Pose2;
use graspless_transfer::TrackedRun;
use serde::{Deserialize, Serialize};

/// The agent name in command streams.
pub const AGENT: &str = "force-pushers";

/// Limits of one force-controlled pusher.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ForceLimits {
    /// Largest normal force (N, > 0).
    pub max_force: f64,
    /// Largest rate of change of the force (N/s, > 0).
    pub max_rate: f64,
    /// Control tick (s, > 0).
    pub tick: f64,
}

impl ForceLimits {
    /// Checks every field.
    pub fn validate(&self) -> Result<Self, AgentError> {
        positive("max_force", self.max_force)?;
        positive("max_rate", self.max_rate)?;
        positive("tick", self.tick)?;
        Ok(*self)
    }
}

/// The normal forces commanded to the pushers at one tick (N, one per pusher).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ForceCommand {
    /// Normal force of each pusher (N, in [0, max_force]).
    pub forces: Vec<f64>,
}

/// One shaped tick.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Shaped {
    /// The commanded forces.
    pub forces: Vec<f64>,
    /// Some force was clipped to [0, max_force].
    pub saturated: bool,
    /// Some force was held back by the rate limit.
    pub rate_limited: bool,
}

/// Saturates and rate-limits desired pusher forces tick by tick (starting from zero force).
#[derive(Debug, Clone)]
pub struct ForceShaper {
    limits: ForceLimits,
    last: Vec<f64>,
}

impl ForceShaper {
    /// A shaper for `count` pushers, all starting at zero force.
    pub fn new(limits: ForceLimits, count: usize) -> Result<Self, AgentError> {
        if count == 0 {
            return Err(AgentError::setting("count", "must be ≥ 1"));
        }
        Ok(Self {
            limits: limits.validate()?,
            last: vec![0.0; count],
        })
    }

    /// The forces last commanded.
    pub fn last(&self) -> &[f64] {
        &self.last
    }

    /// Shapes one tick of desired forces (one per pusher, finite).
    pub fn shape(&mut self, desired: &[f64]) -> Result<Shaped, AgentError> {
        if desired.len() != self.last.len() {
            return Err(AgentError::setting(
                "desired",
                format!("{} forces for {} pushers", desired.len(), self.last.len()),
            ));
        }
        let step = self.limits.max_rate * self.limits.tick;
        let (mut saturated, mut rate_limited) = (false, false);
        for (i, &f) in desired.iter().enumerate() {
            let f = crate::error::finite("desired force", f)?;
            let clipped = f.clamp(0.0, self.limits.max_force);
            saturated |= clipped != f;
            let prev = self.last[i];
            let limited = clipped.clamp(prev - step, prev + step);
            rate_limited |= limited != clipped;
            self.last[i] = limited;
        }
        Ok(Shaped {
            forces: self.last.clone(),
            saturated,
            rate_limited,
        })
    }

    /// Shapes a whole schedule of desired forces (tick k at `k × tick`) into a command stream
    /// for a part starting at `start` and expected at `goal`.
    pub fn stream(
        &mut self,
        start: Pose2,
        goal: Pose2,
        desired: &[Vec<f64>],
    ) -> Result<CommandStream<ForceCommand>, AgentError> {
        let mut commands = Vec::with_capacity(desired.len());
        for (k, d) in desired.iter().enumerate() {
            let s = self.shape(d)?;
            commands.push(Timed::new(
                k as f64 * self.limits.tick,
                ForceCommand { forces: s.forces },
            ));
        }
        CommandStream::new(AGENT, start, goal, commands)
    }
}

/// The normal-force schedule of a transfer's tracked acceleration stage, for `limits`'
/// pushers: the forces the closed loop held over each recorded tick of `run` (recorded with
/// every tick, `PreparedTracking::track(.., true)`), shaped by the limits, then zero force
/// (the release) at the end of the trajectory. The stream's start is the run's first pose
/// and its goal the transfer's goal.
pub fn transfer_stream(
    run: &TrackedRun,
    limits: ForceLimits,
    goal: Pose2,
) -> Result<CommandStream<ForceCommand>, AgentError> {
    let samples = &run.run.samples;
    let Some(first) = samples.first() else {
        return Err(AgentError::setting(
            "run",
            "the tracked run holds no recorded ticks (track it with `record`)",
        ));
    };
    let n = run.contacts.len();
    let mut shaper = ForceShaper::new(limits, n)?;
    let mut commands = Vec::with_capacity(samples.len() + 1);
    for s in samples {
        let desired: Vec<f64> = (0..n).map(|i| s.forces.agent(i).0).collect();
        commands.push(Timed::new(
            s.t,
            ForceCommand {
                forces: shaper.shape(&desired)?.forces,
            },
        ));
    }
    commands.push(Timed::new(
        run.run.duration,
        ForceCommand {
            forces: vec![0.0; n],
        },
    ));
    CommandStream::new(AGENT, first.pose, goal, commands)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn limits_hold_on_any_schedule() {
        let limits = ForceLimits {
            max_force: 3.0,
            max_rate: 50.0,
            tick: 0.01,
        };
        let mut s = ForceShaper::new(limits, 3).unwrap();
        let desired: Vec<Vec<f64>> = (0..200)
            .map(|k| {
                let t = k as f64 * 0.01;
                vec![10.0 * (7.0 * t).sin(), 2.0, -5.0 + 10.0 * t]
            })
            .collect();
        let st = s
            .stream(Pose2::IDENTITY, Pose2::IDENTITY, &desired)
            .unwrap();
        let mut prev = vec![0.0; 3];
        for c in &st.commands {
            for (f, p) in c.command.forces.iter().zip(&prev) {
                assert!(*f >= 0.0 && *f <= 3.0);
                assert!((f - p).abs() <= 0.5 + 1e-12);
            }
            prev = c.command.forces.clone();
        }
        // A constant feasible demand is met once the ramp is done.
        assert_eq!(st.commands.last().unwrap().command.forces[1], 2.0);
        assert!(s.shape(&[f64::NAN, 0.0, 0.0]).is_err());
        assert!(s.shape(&[1.0]).is_err());
        assert!(ForceShaper::new(
            ForceLimits {
                tick: 0.0,
                ..limits
            },
            1
        )
        .is_err());
    }
}
