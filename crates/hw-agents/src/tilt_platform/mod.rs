//! The second platform's two tilt actuators (Fig. 1.2 stage 3, §1.1, §7.2): one turns the
//! platform by α about the world x direction, the other by β about the world y direction,
//! both axes through the platform's pivot (the
//! [`Tilt`](graspless_geometry::support::Tilt) convention of geometry's `support::platform`;
//! the pivot is `SecondPlatform::pivot`, by default the midpoint of the boundary's two points).
//! A run's [`TiltRun::motion_at`] gives the platform's motion (tilt, rates, accelerations)
//! whose rotating-frame terms the sliding plant takes.
//!
//! - [`agent`]: the [`TiltLimits`] (angle, rate and acceleration of each actuator — the one
//!   actuator model, transfer's `stage3::actuators` — and the control tick), and the [`TiltPlatformAgent`] that turns a controller's tilt set-points into a
//!   command stream. The agent **clamps** a set-point beyond the angle limit to the limit
//!   (each axis on its own) and says which commands it clamped.
//! - [`simulator`]: the back end. It **refuses** a stream whose set-point lies beyond the
//!   angle limit or is not finite (a typed error before anything moves), and otherwise
//!   drives each actuator towards its latest set-point tick by tick with the rate and the
//!   acceleration held (a rest-to-rest profile that brakes in time), reporting the tilt it
//!   actually reached at every tick, when each set-point was reached, and the largest angle,
//!   rate and acceleration it used.
//!
//! ```
//! use graspless_core_types::Pose2;
//! use graspless_geometry::support::Tilt;
//! use graspless_hw_agents::backend::Backend;
//! use graspless_hw_agents::tilt_platform::{TiltLimits, TiltPlatformAgent, TiltPlatformSimulator};
//!
//! let limits = TiltLimits::default(); // 5°, 0.2 rad/s, 10 rad/s², 1 ms
//! let agent = TiltPlatformAgent::new(limits)?;
//! // 3° about x at once, then 10° about y (clamped to 5°) after half a second.
//! let plan = agent.stream(
//!     &[(0.0, Tilt { alpha: 0.0524, beta: 0.0 }), (0.5, Tilt { alpha: 0.0524, beta: 0.1745 })],
//!     Pose2::IDENTITY,
//!     Pose2::IDENTITY,
//! )?;
//! assert_eq!(plan.clamped, vec![1]);
//! let mut platform = TiltPlatformSimulator::new(limits)?;
//! let run = platform.execute(&plan.stream)?;
//! let a = limits.actuators;
//! assert!(run.max_rate <= a.max_tilt_rate + 1e-12 && run.max_angle <= a.max_tilt + 1e-12);
//! let end = run.final_tilt();
//! assert!((end.alpha - 0.0524).abs() < 1e-9 && (end.beta - a.max_tilt).abs() < 1e-9);
//! # Ok::<(), graspless_hw_agents::AgentError>(())
//! ```

pub mod agent;
pub mod simulator;

pub use agent::{ActuatorLimits, TiltCommand, TiltLimits, TiltPlan, TiltPlatformAgent};
pub use simulator::{TiltPlatformSimulator, TiltRun, TiltSample};
