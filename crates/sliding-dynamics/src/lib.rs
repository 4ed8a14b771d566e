//! # graspless-sliding-dynamics
//!
//! The planar dynamics of a part on its support — free sliding under Coulomb friction, the
//! pushed-body plant with external agent wrenches ([`plant`], eq. (5.1)) — and
//! release-velocity planning (thesis ch. 4).
//!
//! ## The model
//!
//! A rigid part with areal density ρ(x, y) slides flat on a horizontal support with Coulomb
//! friction μ under gravity g. Every element is braked by `dF = −μ g ρ v̂_A dA` (4.1)–(4.9), so
//! the support exerts the load (4.13)–(4.17)
//!
//! ```text
//! F = −μ g ∫∫ ρ v̂_A dA,   T = −μ g ∫∫ ρ r × v̂_A dA,   v_A = v + ω × r,
//! ```
//!
//! computed once for the workspace by geometry's [`SupportModel::load`]. The motion
//! (4.18) is `m Ẍ = F_X`, `m Ÿ = F_Y`, `I₀ θ̈ = T` with the state (X, Y, θ, Ẋ, Ẏ, θ̇) in the
//! world frame (ERRATA 11). The part stops in finite time; [`SlideSimulator`] integrates the
//! motion in a dissipation time in which the stop is approached smoothly and closes it as an
//! event (ERRATA 13), whatever the final motion (translation or rotation, Goyal et al.).
//!
//! ## The planning problem
//!
//! Given the release pose and a goal pose, find the release velocity (Ẋ, Ẏ, θ̇) for which the
//! part comes to rest at the goal: the free boundary value problem (4.22), which the thesis
//! turns into the two-point problem (4.25)–(4.31) on s = (Ẋ, Ẏ, θ̇, T_f) and solves by
//! shooting (Algorithms 1–3). [`ReleasePlanner`] offers those three and, by default, a
//! trust-region Newton method on three unknowns whose travel time is the stop event
//! (see [`planner`]).
//!
//! ```
//! use graspless_core_types::{Pose2, Twist2};
//! use graspless_geometry::Part;
//! use graspless_sliding_dynamics::{PlanRequest, PlanStatus, PlannerSettings, ReleasePlanner,
//!     SlideSimulator, SupportModel};
//!
//! // An aluminium plate 8 cm × 5 cm × 1 cm on a support with μ = 0.11.
//! let part = Part::from_json_str(
//!     r#"{"polygon": [[0,0],[0.08,0],[0.08,0.05],[0,0.05]], "areal_density": 27.0}"#,
//! ).unwrap();
//! let support = SupportModel::new(0.11, 9.8).unwrap();
//!
//! // Simulate: the slide stops in finite time. Spinning while sliding lasts longer than the
//! // pure translation's |v|/(μg) (§4.2), and the last sample is at rest.
//! let sim = SlideSimulator::new(&part, support.clone()).unwrap();
//! let slide = sim.simulate(&Pose2::IDENTITY, &Twist2::new(0.6, 0.35, 4.0)).unwrap();
//! let translation_time = 0.6f64.hypot(0.35) / (0.11 * 9.8);
//! assert!(slide.travel_time > translation_time && slide.travel_time < 2.0 * translation_time);
//! assert_eq!(slide.trajectory.last().unwrap().kinetic_energy, 0.0);
//!
//! // Plan: the release velocity that reaches that pose again, checked by simulation.
//! let planner = ReleasePlanner::new(&part, support, PlannerSettings::default()).unwrap();
//! let plan = planner.plan(&PlanRequest::from_origin(slide.final_pose)).unwrap();
//! assert_eq!(plan.status, PlanStatus::Converged);
//! let check = sim.simulate(&Pose2::IDENTITY, &plan.release_velocity).unwrap();
//! assert!(check.final_pose.distance(&slide.final_pose) < 1e-6);
//! assert!((plan.release_velocity.omega - 4.0).abs() < 1e-4);
//! ```
//!
//! Example program: `cargo run -p graspless-sliding-dynamics --example slide_and_plan` (a slide to rest and a planned release velocity).

#![warn(missing_docs)]

mod body;
mod error;
mod ode;
pub mod planner;
pub mod plant;
pub mod simulator;

pub use body::{BodyScales, SlidingBody};
pub use error::SlidingError;
pub use graspless_geometry::support::{SupportModel, DEFAULT_GRAVITY};
pub use planner::{
    FrictionNode, GoalOrientation, Method, PlanIterate, PlanRequest, PlanStatus, PlanWork,
    PlannerSettings, ReleasePlan, ReleasePlanner, VelocityBounds, WarmStart, FRICTION_NODES,
    FRICTION_RANGE, MAX_ITERATIONS as MAX_PLANNER_ITERATIONS,
};
pub use simulator::{
    FinalMotion, FinalMotionKind, IntegrationStats, SimulationSettings, Slide, SlideSample,
    SlideSensitivity, SlideSimulator, SlideState,
};
