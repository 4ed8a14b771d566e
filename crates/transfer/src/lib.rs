//! # graspless-transfer
//!
//! The whole nonprehensile parts transfer of the thesis's Fig. 1.2 as one method:
//! accelerate the part from rest with cooperative pushers, release it within their reach,
//! let it slide to the goal.
//!
//! 1. **Release choice** ([`planner`], [`candidate`]): candidates on the straight line from
//!    the start to the goal at fractions of the reach, released at the start's or the goal's
//!    orientation; for each, the ch. 4 release velocity (`graspless-sliding-dynamics`'
//!    [`ReleasePlanner`](graspless_sliding_dynamics::ReleasePlanner)) and a quintic
//!    acceleration trajectory ([`trajectory`]) whose net wrench — the pushed plant's inverse
//!    dynamics, eq. (5.1) solved for the input — the pushers can give.
//! 2. **Tracked acceleration** ([`tracking`]): contacts chosen on the boundary
//!    (`cooperative_control::placement`), the ch. 5 backstepping or ch. 6 H∞ law with its force
//!    distribution, run by the one closed loop of `graspless-cooperative-control` with the
//!    nominal model for the law and the true support as the plant; the commanded release is
//!    corrected on the nominal model by shooting.
//! 3. **Slide** ([`mod@monte_carlo`]): from whatever the tracking delivered, the ch. 4 simulator
//!    slides the part to rest on the true support. The Monte Carlo repeats 2–3 under seeded
//!    support-friction errors, in parallel.
//! 4. **Stage 3** ([`stage3`], feedback `"identify+tilt"`, issue 17): with a second platform
//!    beyond a boundary line, the slide onto it is steered by its tilt under camera feedback
//!    (μ₂ identified on the way) on the pushed-body plant of the true support: the release
//!    makes the orientation right, the tilt fixes the position.
//!
//! ```
//! use graspless_core_types::Pose2;
//! use graspless_geometry::{Part, SupportModel};
//! use graspless_transfer::{
//!     ControllerChoice, Pushers, StageChoice, TransferPlanner, TransferRequest,
//!     TransferSettings, TransferStatus,
//! };
//!
//! // A 6 × 5 cm aluminium plate, 1.35 cm thick, on μ = 0.11, pushed by two pushers.
//! let part = Part::polygon(&[[0.0, 0.0], [0.06, 0.0], [0.06, 0.05], [0.0, 0.05]], 2700.0 * 0.0135)?;
//! let request = TransferRequest {
//!     part,
//!     support: SupportModel::with_friction(0.11)?,
//!     start: Pose2::IDENTITY,
//!     goal: Pose2::new(0.5, 0.1, 0.6),
//!     reach: 0.3,
//!     pushers: Pushers { count: 2, friction: 0.3, max_force: 2.0 },
//!     controller: ControllerChoice::Backstepping,
//!     stage: StageChoice::Tracking,
//!     monte_carlo: None,
//!     feedback: Default::default(),
//! };
//! let out = TransferPlanner::new(TransferSettings::default())?.plan(&request)?;
//! assert_eq!(out.status, TransferStatus::Reached);
//! // The final pose is the forward-simulated slide from what the pushers delivered.
//! assert!(out.nominal.final_pose.distance(&request.goal) < 1e-3);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! Example program: `cargo run -p graspless-transfer --example transfer` (the example task,
//! nominal and under friction error).

#![warn(missing_docs)]

pub mod candidate;
pub mod correction;
mod error;
pub mod identify;
pub mod monte_carlo;
pub mod planner;
pub mod request;
pub mod sensors;
pub mod settings;
pub mod stage;
pub mod stage3;
pub mod task;
pub mod tracking;
pub mod trajectory;

pub use candidate::{Planned, ReleaseOrientation, TransferCandidate};
pub use error::{Refusal, TransferError};
pub use monte_carlo::{
    correction_warm_start, execute, execute_prepared, execute_warm, execute_with, friction_of_run,
    monte_carlo, monte_carlo_prepared, monte_carlo_with, sensor_seed, support_of_run, MonteCarlo,
    RunMode, Spread, TransferRun, MAX_RUNS,
};
pub use planner::{
    CandidateStatus, CandidateSummary, TransferOutcome, TransferPlanner, TransferStatus,
    ORIENTATION_TOLERANCE, POSITION_TOLERANCE,
};
pub use request::{
    ControllerChoice, Feedback, FeedbackRequest, MonteCarloRequest, Pushers, StageChoice,
    TransferRequest, MAX_REACH, MIN_TRANSFER_DISTANCE,
};
pub use settings::{
    TrackingSettings, TransferSettings, MAX_ACCELERATION_TIME, MAX_CHECK_SAMPLES,
    MAX_CONTACT_CANDIDATES, MAX_CORRECTIONS, MAX_PLACEMENT_SAMPLES, MAX_RELEASE_FRACTIONS,
};
pub use stage::{AccelerationStage, Delivered, IdealRelease, Prepared, PreparedStage};
pub use stage3::{TiltController, TiltLimits, TiltRequest, TiltRun, TiltSettings, TiltStatus};
pub use task::{LoadedTask, PartSource, Platform2, TransferTask};
pub use tracking::{PreparedTracking, ReleaseMiss, TrackedRelease, TrackedRun};
pub use trajectory::AccelerationTrajectory;
