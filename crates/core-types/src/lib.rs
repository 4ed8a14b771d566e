//! # graspless-core-types
//!
//! The one math vocabulary of the graspless workspace: planar poses, twists and wrenches,
//! angle helpers, the goal error every planner reports, and validated positive physical
//! quantities. Every other crate speaks these
//! types; none defines its own pose.
//!
//! Conventions (used throughout the workspace):
//! - SI units, angles in radians, counter-clockwise positive.
//! - A [`Pose2`] `(x, y, θ)` places a body frame in a parent frame: `(x, y)` is the body
//!   origin (for a part: its centre of mass) and `θ` the turn of the body axes from the
//!   parent's. [`Pose2::transform_point`] maps body coordinates to parent coordinates.
//! - A [`Twist2`] `(vx, vy, ω)` is the velocity of a body's origin and its spin; whether it is
//!   expressed in the body or the world frame is stated by each API that takes one.
//! - A [`Wrench2`] `(fx, fy, τ)` is a force and a torque about the body origin.
//! - In JSON the three are objects with named fields (`{"x", "y", "theta"}`, `{"vx", "vy",
//!   "omega"}`, `{"fx", "fy", "torque"}`); a data file may also write them as arrays
//!   `[x, y, θ]` in that order.
//!
//! ```
//! use graspless_core_types::{Pose2, angle};
//! use std::f64::consts::PI;
//!
//! let start = Pose2::new(1.0, 0.0, PI / 2.0);
//! let goal = Pose2::new(1.0, 2.0, PI);
//! // The goal expressed in the start frame, and back.
//! let rel = start.inverse().compose(&goal);
//! assert!((rel.x - 2.0).abs() < 1e-12 && rel.y.abs() < 1e-12);
//! assert!((start.compose(&rel).theta - goal.theta).abs() < 1e-12);
//! assert!((angle::wrap_pi(3.0 * PI) - PI).abs() < 1e-12);
//!
//! // Validated quantities refuse NaN and non-positive values with a typed error.
//! use graspless_core_types::{Mass, QuantityError};
//! assert!(Mass::new(1.7).is_ok());
//! assert!(matches!(Mass::new(-1.0), Err(QuantityError::NonPositive { .. })));
//! assert!(matches!(Mass::new(f64::NAN), Err(QuantityError::NonFinite { .. })));
//! ```
//!
//! Example program: `cargo run -p graspless-core-types --example poses` (poses, frames and validated quantities).

pub mod angle;
mod error;
mod goal;
pub mod noise;
mod pose;
mod quantity;
#[cfg(feature = "proptest-support")]
pub mod strategies;
mod triple;
mod twist;
mod wrench;

pub use error::{CountRefusal, QuantityError, WorkCeiling};
pub use goal::GoalError;
pub use pose::Pose2;
pub use quantity::{
    ensure_finite, ensure_length, FrictionCoefficient, Length, Mass, Positive, Speed, MAX_LENGTH,
};
pub use twist::Twist2;
pub use wrench::Wrench2;

/// Re-export of the nalgebra version the workspace's public types convert to.
pub use nalgebra;
