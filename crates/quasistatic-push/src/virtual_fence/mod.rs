//! Two-agent cooperative pushing with a virtual fence (thesis ch. 3).
//!
//! Two point fingers, `A₁` at the origin of the agent frame and `A₂` at `(x_a2, y_a2)` in it,
//! translate together along the agent frame's +Y. A part caught between them slides into an
//! *equilibrium orientation* (a local minimum of the depth function, §3.2.2); the line between
//! the contacts is its *virtual edge* and the fingers act as a *virtual fence*.
//!
//! - [`model`]: push primitives of a virtual edge — basin (θ₋, θ₊) (3.11), first contact,
//!   M_n, net motions (3.12)–(3.26).
//! - [`FenceReferee`]: the quasi-static simulator that judges plans (minimum power, active-set
//!   Newton on the support load; it never calls the depth function).
//! - [`FencePlanner`]: equilibria, basins and M_n per part; plans (3.27)–(3.57) with a
//!   documented cost and a bounded search over sequences.

pub mod error;
pub mod model;
pub mod plan;
pub mod planner;
pub mod referee;
pub mod settings;

pub use error::FenceError;
pub use graspless_geometry::support::{SupportModel, DEFAULT_GRAVITY};
pub use model::{FirstContact, MinPushTable, PushFamily, PushStart, VirtualEdge};
pub use plan::{
    FencePlan, FencePush, FenceRequest, FenceStatus, MinPushSource, PushKind, SequenceKind, Turn,
};
pub use planner::precompute::{choose_spacing, spacing_candidates};
pub use planner::FencePlanner;
pub use referee::{ContactEvent, FenceReferee, Finger, PushRun, RefereeRun, RefereeSample};
pub use settings::{FenceSettings, RefereeSettings, SearchSettings, SingleFingerSettings};
