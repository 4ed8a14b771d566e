//! # graspless-cooperative-control
//!
//! Cooperative dynamic pushing (thesis ch. 5 and 6): N agents in point contact push a part
//! along a desired trajectory. Work in progress.
//!
//! Example program: `cargo run -p graspless-cooperative-control --example thesis_scenarios` (the thesis's closed-loop scenarios).

#![warn(missing_docs)]

pub mod closed_loop;
pub mod distribution;
mod error;
pub mod law;
pub mod placement;
pub mod riccati;
mod rng;
pub mod sampling;
pub mod scenario;
pub mod thesis;
pub mod trajectory;

pub use closed_loop::{
    ClosedLoop, ClosedLoopRun, ClosedLoopSample, ClosedLoopSettings, ClosedLoopStatus, Tick,
};
pub use distribution::{
    ContactForces, DistributionSettings, ForceDistributor, InfeasiblePolicy, Objective,
};
pub use error::{ControlError, SolverOutcome};
pub use law::{Controller, DesignedLaw, HInfinityDesign};
pub use scenario::{BuiltScenario, Scenario, SCENARIOS};
pub use trajectory::{DesiredState, Harmonic, Polynomial, Trajectory, TrajectorySpec};

pub use graspless_geometry::contact::{wrench_matrix, PointContact};
pub use graspless_geometry::SupportModel;
pub use graspless_sliding_dynamics::plant::{PlantState, PushedPlant};

/// A contact at a body-frame point on the part's boundary, inward normal from the boundary.
pub fn contact_on_boundary(
    part: &graspless_geometry::Part,
    point: nalgebra::Vector2<f64>,
    mu: f64,
) -> Result<PointContact, ControlError> {
    Ok(PointContact::at_point(part, point, mu)?)
}
