//! # graspless-hw-agents
//!
//! The machines of the thesis's experiments as agents that turn plans into timed commands,
//! simulated back ends that execute them, and a trait a user implements to drive real
//! hardware (thesis §1.1, §2.4, §4.3.2).
//!
//! - [`backend`]: [`backend::CommandStream`] (serde, replayable JSON), the
//!   [`backend::Backend`] trait that separates planning from execution, a recorder and a
//!   replay back end.
//! - [`mobile_robot`]: the two-mode robot of §1.1/§2.4 — one wheel at constant speed, the
//!   other at full or half speed — its R radius, angular and push speeds, a ch. 2 plan
//!   scheduled as wheel commands, and its differential-drive simulator.
//! - [`pushers`]: force-controlled pushers: per-tick force commands with saturation and rate
//!   limits, and the command stream of a transfer's tracked acceleration stage
//!   (`graspless-transfer` plans the transfer; this crate only turns it into commands).
//! - [`thrower`]: the 1-DoF fence thrower of §4.3.2 — actuator speed ω, stopper position L
//!   (4.67)–(4.68), release angle θ₂ (4.69) and swing θ₁ from a planned release velocity,
//!   and its simulator (PD loop, 2000-count encoder, swing, release, ch. 4 slide).
//! - [`tilt_platform`]: the second platform's two tilt actuators (stage 3 of Fig. 1.2) with
//!   angle, rate and acceleration limits, a set-point command stream and its simulator.
//! - [`camera`]: the camera that measures the sliding part's pose at a rate with seeded
//!   Gaussian noise, and its back end over a true trajectory.
//!
//! ```
//! use graspless_core_types::Pose2;
//! use graspless_geometry::{Part, SupportModel};
//! use graspless_hw_agents::backend::Backend;
//! use graspless_hw_agents::mobile_robot::{
//!     MobileRobotAgent, Mounting, RobotSimSettings, RobotSimulator, TwoModeRobot,
//! };
//! use graspless_quasistatic_push::stable_push::{plan, PushPrimitives, PusherEdge};
//! use nalgebra::Vector2;
//!
//! // A 6 cm square block pushed on its whole −y side by the thesis's robot (R = 15 cm).
//! let part = Part::polygon(&[[-0.03, -0.03], [0.03, -0.03], [0.03, 0.03], [-0.03, 0.03]], 2.0)?;
//! let edge = PusherEdge::new(&part, Vector2::new(-0.03, -0.03), Vector2::new(0.03, -0.03), 0.8)?;
//! let support = SupportModel::new(0.3, 9.8)?;
//! let agent = MobileRobotAgent::new(TwoModeRobot::default(), part, edge, Mounting::default(), support)?;
//! let robot = agent.robot();
//! assert!((robot.r_radius() - 0.15).abs() < 1e-12 && (robot.angular_speed() - 0.5).abs() < 1e-12);
//!
//! // §2.4's first example in units of 15 cm, for the robot's frame: PRP.
//! let units = plan(&Pose2::IDENTITY, &Pose2::new(5.0, 0.0, 1.5 * std::f64::consts::PI), &PushPrimitives::UNIT)?;
//! let schedule = agent.schedule(&units, 0.15)?;
//! let mut sim = RobotSimulator::new(*robot, agent.part_in_robot(), RobotSimSettings::default())?;
//! let run = sim.execute(&schedule.stream)?;
//! assert!(run.position_error < 1e-9 && run.orientation_error < 1e-9);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! Example program: `cargo run -p graspless-hw-agents --example thrower` (a fence throw of the Table 4.1 parts).

#![warn(missing_docs)]

pub mod backend;
pub mod camera;
mod error;
pub mod gripper;
pub mod mobile_robot;
pub mod pushers;
pub mod thrower;
pub mod tilt_platform;

pub use error::AgentError;
