//! The quasi-static pusher simulator: a part on its support pushed by round fingers.
//!
//! One or more round fingers (radius, friction coefficient μ_f) at fixed offsets in a rigid
//! agent frame move along a polyline at unit speed ([`Pusher`]); a single pusher is a frame
//! with one finger. The part rests until a finger reaches it (a shape cast on the exact
//! outline); while fingers touch, its twist is the quasi-static one (Mason's minimum-power
//! principle, eq. (2.1)'s setting): the support's friction load `F(ξ)` from a
//! [`LimitSurface`] balances the contact forces, each touching contact sticking, sliding
//! left, sliding right or separating, the mode solved exactly at every step (active-set
//! Newton on the square KKT system of each mode, see `solver`). The motion is integrated
//! with Heun's method on SE(2) (exact constant-twist steps of at most
//! [`PushSettings::max_step`] of travel and [`PushSettings::max_turn_step`] of turn),
//! projected back onto the carrying contacts after each step; a finger that would
//! penetrate ends the step at its contact (bisection), a contact whose force would be
//! negative is released by the mode choice, and a part carried by two or more fingers
//! without turning translates rigidly to the end of the straight segment.
//!
//! Quasi-static motion depends on the *shape* of the limit surface only, not on μ or the
//! total normal load: those scale every force together.
//!
//! ```
//! use graspless_core_types::Pose2;
//! use graspless_geometry::limit_surface::ExactLimitSurface;
//! use graspless_geometry::{Part, SupportModel};
//! use graspless_quasistatic_push::pusher::{
//!     ContactMode, Finger, PushSettings, PushSimulator, Pusher,
//! };
//! use nalgebra::Vector2;
//!
//! // A disk of radius 5 cm pushed through its centre by a 5 mm finger with μ_f = 0.25.
//! let part = Part::disk(0.05, 10.0).unwrap();
//! let surface = ExactLimitSurface::new(&part, &SupportModel::new(0.3, 9.8).unwrap()).unwrap();
//! let sim = PushSimulator::new(part, surface, PushSettings::default())?;
//! let finger = Finger::new(0.005, 0.25)?;
//! let pusher = Pusher::single(finger, vec![Vector2::new(-0.1, 0.0), Vector2::new(0.0, 0.0)])?;
//! let run = sim.simulate(Pose2::IDENTITY, &pusher)?;
//! // First contact after 4.5 cm of travel; the disk then translates with the finger.
//! assert!((run.first_contact.unwrap() - 0.045).abs() < 1e-8);
//! assert!((run.final_pose.x - 0.055).abs() < 1e-8 && run.final_pose.y.abs() < 1e-9);
//! assert_eq!(run.samples.last().unwrap().modes, [ContactMode::Stick]);
//! # Ok::<(), graspless_quasistatic_push::pusher::PushError>(())
//! ```

mod error;
mod fingers;
mod settings;
mod simulator;
pub(crate) mod solver;
mod trajectory;

pub use error::PushError;
pub use fingers::{Finger, Pusher};
pub use graspless_geometry::limit_surface::{
    EllipsoidLimitSurface, ExactLimitSurface, LimitSurface, TabulatedLimitSurface,
};
pub use settings::PushSettings;
pub use simulator::PushSimulator;
pub use trajectory::{ContactEvent, ContactMode, PushSample, PushTrajectory};
