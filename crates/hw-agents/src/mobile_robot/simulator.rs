//! The robot's simulated back end: its own differential-drive kinematics, integrated by
//! fixed-step RK4 from the commanded wheel speeds (optionally perturbed by seeded noise),
//! carrying the part rigidly (the stable push the agent checked before scheduling).
//!
//! It never calls the ch. 2 planner or its closed-form flows: the wheel speeds are all it
//! reads of the schedule.

use super::agent::{WheelCommand, AGENT};
use super::TwoModeRobot;
use crate::backend::{Backend, CommandStream};
use crate::error::positive;
use crate::AgentError;
use graspless_core_types::noise::GaussianNoise;
use graspless_core_types::{angle::wrap_pi, Pose2};
use serde::{Deserialize, Serialize};

/// Wheel-speed noise: each wheel's speed is multiplied by `1 + σ ξ` with ξ ~ N(0, 1) drawn
/// anew every `interval` seconds.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WheelNoise {
    /// Relative standard deviation σ (≥ 0, e.g. 0.02 for 2 %).
    pub relative_std: f64,
    /// How long one draw holds (s, > 0).
    pub interval: f64,
    /// The seed.
    pub seed: u64,
}

/// Settings of the simulated robot.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct RobotSimSettings {
    /// Integration step (s, default 1e-3).
    pub step: f64,
    /// Wheel-speed noise (default none).
    pub noise: Option<WheelNoise>,
    /// Record a sample every this many seconds (default 0.05; 0 records none).
    pub sample_interval: f64,
}

impl Default for RobotSimSettings {
    fn default() -> Self {
        Self {
            step: 1e-3,
            noise: None,
            sample_interval: 0.05,
        }
    }
}

impl RobotSimSettings {
    /// The most integration steps one stream may take (its duration over
    /// [`RobotSimSettings::step`], and the noise draws): about a second of one core; a stream
    /// that needs more is refused before any step.
    pub const MAX_STEPS: usize = 10_000_000;

    /// Checks every field.
    pub fn validate(&self) -> Result<Self, AgentError> {
        positive("step", self.step)?;
        if !(self.sample_interval.is_finite() && self.sample_interval >= 0.0) {
            return Err(AgentError::setting(
                "sample_interval",
                "must be finite and ≥ 0",
            ));
        }
        if let Some(n) = &self.noise {
            if !(n.relative_std.is_finite() && n.relative_std >= 0.0) {
                return Err(AgentError::setting(
                    "noise.relative_std",
                    "must be finite and ≥ 0",
                ));
            }
            positive("noise.interval", n.interval)?;
        }
        Ok(*self)
    }
}

/// One recorded instant.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RobotSample {
    /// Time (s).
    pub t: f64,
    /// The robot's pose.
    pub robot: Pose2,
    /// The part's pose.
    pub part: Pose2,
}

/// What an execution did.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RobotRun {
    /// The part's final pose.
    pub final_pose: Pose2,
    /// The goal from the stream.
    pub goal: Pose2,
    /// |final − goal| position (m).
    pub position_error: f64,
    /// |final θ − goal θ| wrapped to [0, π] (rad).
    pub orientation_error: f64,
    /// Time executed (s).
    pub duration: f64,
    /// Integration steps.
    pub steps: usize,
    /// Samples (part and robot poses).
    pub samples: Vec<RobotSample>,
}

/// The simulated two-mode robot carrying a part at a fixed pose in its frame.
#[derive(Debug, Clone)]
pub struct RobotSimulator {
    robot: TwoModeRobot,
    part_in_robot: Pose2,
    settings: RobotSimSettings,
}

impl RobotSimulator {
    /// The simulator of `robot` carrying the part at `part_in_robot` (from
    /// [`super::MobileRobotAgent::part_in_robot`]).
    pub fn new(
        robot: TwoModeRobot,
        part_in_robot: Pose2,
        settings: RobotSimSettings,
    ) -> Result<Self, AgentError> {
        Ok(Self {
            robot: robot.validate()?,
            part_in_robot: part_in_robot.validate()?,
            settings: settings.validate()?,
        })
    }
}

/// `q̇` of the differential drive at heading θ for rim speeds (left, right):
/// `(−v sin θ, v cos θ, Ω)`, `v = (v_l + v_r)/2`, `Ω = (v_r − v_l)/b`.
fn rate(q: [f64; 3], vl: f64, vr: f64, b: f64) -> [f64; 3] {
    let v = 0.5 * (vl + vr);
    [-v * q[2].sin(), v * q[2].cos(), (vr - vl) / b]
}

fn rk4(q: [f64; 3], h: f64, vl: f64, vr: f64, b: f64) -> [f64; 3] {
    let add =
        |q: [f64; 3], k: [f64; 3], s: f64| [q[0] + s * k[0], q[1] + s * k[1], q[2] + s * k[2]];
    let k1 = rate(q, vl, vr, b);
    let k2 = rate(add(q, k1, 0.5 * h), vl, vr, b);
    let k3 = rate(add(q, k2, 0.5 * h), vl, vr, b);
    let k4 = rate(add(q, k3, h), vl, vr, b);
    [
        q[0] + h / 6.0 * (k1[0] + 2.0 * k2[0] + 2.0 * k3[0] + k4[0]),
        q[1] + h / 6.0 * (k1[1] + 2.0 * k2[1] + 2.0 * k3[1] + k4[1]),
        q[2] + h / 6.0 * (k1[2] + 2.0 * k2[2] + 2.0 * k3[2] + k4[2]),
    ]
}

impl Backend<WheelCommand> for RobotSimulator {
    type Report = RobotRun;

    fn agent(&self) -> &str {
        AGENT
    }

    fn execute(&mut self, stream: &CommandStream<WheelCommand>) -> Result<RobotRun, AgentError> {
        stream.validate()?;
        stream.expect_agent(AGENT)?;
        for (index, c) in stream.commands.iter().enumerate() {
            let w = &c.command;
            if !(w.left.is_finite() && w.right.is_finite()) {
                return Err(AgentError::Stream {
                    index,
                    reason: "wheel speeds must be finite".into(),
                });
            }
        }
        let s = self.settings;
        if let (Some(first), Some(last)) = (stream.commands.first(), stream.commands.last()) {
            let asked = (last.t - first.t) / s.step;
            if !(asked <= RobotSimSettings::MAX_STEPS as f64) {
                return Err(AgentError::setting(
                    "step",
                    format!(
                        "the stream needs {asked:.3e} steps, the ceiling is {}",
                        RobotSimSettings::MAX_STEPS
                    ),
                ));
            }
        }
        let rho = self.robot.wheel_radius;
        let b = self.robot.wheel_base;
        let mut noise = s.noise.map(|n| (n, GaussianNoise::new(n.seed)));
        let mut factors = (1.0, 1.0);
        let mut next_draw = 0.0;
        let start = stream.start.compose(&self.part_in_robot.inverse());
        let mut q = [start.x, start.y, start.theta];
        let pose = |q: &[f64; 3]| Pose2::new(q[0], q[1], q[2]);
        let mut samples = Vec::new();
        let mut next_sample = 0.0;
        let mut steps = 0usize;
        let mut t = 0.0f64;
        let record = |t: f64, q: &[f64; 3], samples: &mut Vec<RobotSample>| {
            let robot = pose(q);
            samples.push(RobotSample {
                t,
                robot,
                part: robot.compose(&self.part_in_robot),
            });
        };
        let n = stream.commands.len();
        for k in 0..n {
            let cmd = stream.commands[k].command;
            let t_end = if k + 1 < n {
                stream.commands[k + 1].t
            } else {
                stream.commands[k].t
            };
            t = t.max(stream.commands[k].t);
            while t < t_end {
                if let Some((cfg, rng)) = noise.as_mut() {
                    if t >= next_draw - 1e-12 {
                        factors = (
                            1.0 + cfg.relative_std * rng.standard(),
                            1.0 + cfg.relative_std * rng.standard(),
                        );
                        next_draw = (((t + 1e-12) / cfg.interval).floor() + 1.0) * cfg.interval;
                    }
                }
                if s.sample_interval > 0.0 && t >= next_sample {
                    record(t, &q, &mut samples);
                    next_sample += s.sample_interval;
                }
                let mut h = s.step.min(t_end - t);
                if noise.is_some() {
                    h = h.min(next_draw - t);
                }
                let (vl, vr) = (cmd.left * rho * factors.0, cmd.right * rho * factors.1);
                q = rk4(q, h, vl, vr, b);
                t += h;
                steps += 1;
                if steps > RobotSimSettings::MAX_STEPS {
                    return Err(AgentError::setting(
                        "step",
                        format!("more than {} steps", RobotSimSettings::MAX_STEPS),
                    ));
                }
            }
        }
        if s.sample_interval > 0.0 {
            record(t, &q, &mut samples);
        }
        let final_pose = pose(&q).compose(&self.part_in_robot);
        Ok(RobotRun {
            final_pose,
            goal: stream.goal,
            position_error: (final_pose.position() - stream.goal.position()).norm(),
            orientation_error: wrap_pi(final_pose.theta - stream.goal.theta).abs(),
            duration: t,
            steps,
            samples,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::backend::Timed;
    use crate::mobile_robot::WheelCommand;

    fn stream(duration: f64) -> CommandStream<WheelCommand> {
        let go = |t, v| Timed {
            t,
            command: WheelCommand {
                mode: None,
                left: v,
                right: v,
            },
        };
        CommandStream::new(
            AGENT,
            Pose2::IDENTITY,
            Pose2::IDENTITY,
            vec![go(0.0, 1.0), go(duration, 0.0)],
        )
        .unwrap()
    }

    /// A stream longer than the step ceiling is refused at once, one within it runs.
    #[test]
    fn streams_beyond_the_step_ceiling_are_refused() {
        let settings = RobotSimSettings {
            sample_interval: 0.0,
            ..RobotSimSettings::default()
        };
        let mut sim =
            RobotSimulator::new(TwoModeRobot::default(), Pose2::IDENTITY, settings).unwrap();
        let ceiling = RobotSimSettings::MAX_STEPS as f64 * settings.step;
        let started = std::time::Instant::now();
        match sim.execute(&stream(ceiling * 1.01)) {
            Err(AgentError::Setting { name, reason }) => {
                assert_eq!(name, "step");
                assert!(reason.contains("the ceiling is"), "{reason}");
            }
            other => panic!("{other:?}"),
        }
        assert!(started.elapsed().as_secs_f64() < 0.5);
        let run = sim.execute(&stream(1.0)).unwrap();
        assert!(run.steps >= 1000 && run.steps <= 1001, "{}", run.steps);
    }
}
