//! # graspless-cooperative-control
//!
//! Cooperative dynamic pushing (thesis ch. 5 and 6): N agents in point contact push a part
//! along a desired trajectory: the backstepping law with the coordination QP (5.20) (ch. 5),
//! the H∞ law (6.21) with the min-max LP (6.32) (ch. 6), a Riccati solver, and the sampled
//! closed loop on `sliding_dynamics::plant::PushedPlant`. See `docs/cooperative-control.md`.
//!
//! ```
//! use graspless_cooperative_control::riccati::solve_care;
//! use nalgebra::DMatrix;
//! // A published case: A = [[-3, 2], [1, 1]], B = [0, 1]ᵀ, Q = CᵀC with C = [1, -1], R = 3.
//! let a = DMatrix::from_row_slice(2, 2, &[-3.0, 2.0, 1.0, 1.0]);
//! let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
//! let c = DMatrix::from_row_slice(1, 2, &[1.0, -1.0]);
//! let r = DMatrix::from_element(1, 1, 3.0);
//! let x = solve_care(&a, &b, &(c.transpose() * &c), &r).unwrap().x;
//! assert!((x[(0, 0)] - 0.5895).abs() < 1e-4 && (x[(1, 1)] - 8.8188).abs() < 1e-4);
//! ```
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
pub mod sampled;
pub mod sampling;
pub mod scenario;
pub mod thesis;
pub mod trajectory;

pub use closed_loop::{
    ClosedLoop, ClosedLoopRun, ClosedLoopSample, ClosedLoopSettings, ClosedLoopStatus, Tick,
    TickObservation, TickRule, MAX_TICKS,
};
pub use distribution::{
    ContactForces, DistributionSettings, ForceDistributor, InfeasiblePolicy, Objective,
};
pub use error::{ControlError, SolverOutcome};
pub use law::{Controller, DesignedLaw, HInfinityDesign};
pub use sampled::{run_sampled, HeldInput, SampledController, SampledEnd};
pub use scenario::{BuiltScenario, Scenario, SCENARIOS};
pub use trajectory::{DesiredState, Harmonic, Polynomial, Trajectory, TrajectorySpec};

pub use graspless_geometry::contact::{wrench_matrix, PointContact};
pub use graspless_geometry::SupportModel;
pub use graspless_sliding_dynamics::plant::{PlantState, PushedPlant};
