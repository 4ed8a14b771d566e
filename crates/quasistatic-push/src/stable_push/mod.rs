//! Time-optimal stable pushing by a robot with two primitives (thesis ch. 2).
//!
//! - [`model`]: the switched system (2.52) — the R and P primitives, their exact flows and
//!   trajectories for a given switching sequence.
//! - [`planner`]: the closed-form RPR/PRP candidates (§2.3.3, generalised to any r, ω, v)
//!   and the fastest of them: [`StablePushPlanner`] (`new(settings)?.plan(&request)`; the
//!   free [`plan`] is a thin wrapper).
//! - [`stability`]: whether R and P really are stable pushes for a given part, pusher edge
//!   and friction (Lynch and Mason's condition that the thesis assumes in §2.1).

mod error;
pub mod model;
pub mod planner;
mod sequence;
mod settings;
pub mod stability;

pub use error::StablePushError;
pub use model::{Motion, PushPrimitives, Segment, SwitchedTrajectory};
pub use planner::{
    plan, plan_family, Candidate, Family, StablePushPlan, StablePushPlanner, StablePushStatus,
    ANGLE_TOLERANCE, GOAL_TOLERANCE, RELATIVE_LENGTH_TOLERANCE,
};
pub use sequence::Sequence;
pub use settings::{StablePushRequest, StablePushSettings};
pub use stability::*;
