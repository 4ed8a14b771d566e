//! The crate's error type: commands an agent refuses and inputs it cannot use.
//!
//! A refusal is raised before anything moves; outcomes of an execution (how far from the goal
//! the part stopped, whether a contact slipped) are recorded on the back end's report, not
//! raised.

use graspless_core_types::QuantityError;
use graspless_quasistatic_push::stable_push::{Motion, StablePushError};
use graspless_sliding_dynamics::SlidingError;
use thiserror::Error;

/// Why an agent refused a plan, a command stream or a setting.
#[derive(Debug, Error)]
pub enum AgentError {
    /// A pose, speed or physical constant is NaN, infinite or not positive.
    #[error(transparent)]
    Quantity(#[from] QuantityError),
    /// A setting is out of its documented range.
    #[error("invalid setting `{name}`: {reason}")]
    Setting {
        /// The setting's field name.
        name: &'static str,
        /// What is wrong.
        reason: String,
    },
    /// An input asks for more work than a documented ceiling (e.g. a gripper move longer
    /// than [`crate::gripper::MAX_SWEEP_SAMPLES`] clearance samples).
    #[error("{what}: {asked} asked, the ceiling is {limit}")]
    TooMuchWork {
        /// What is counted.
        what: &'static str,
        /// How much was asked.
        asked: f64,
        /// The ceiling.
        limit: usize,
    },
    /// The stable-push planner or stability check refused its input.
    #[error("stable push: {0}")]
    StablePush(#[from] StablePushError),
    /// A part or support model could not be built or read.
    #[error("geometry: {0}")]
    Geometry(#[from] graspless_geometry::GeometryError),
    /// A task file could not be read.
    #[error("cannot read {path}: {source}")]
    Io {
        /// The path.
        path: String,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The sliding simulator or planner refused its input.
    #[error("sliding: {0}")]
    Sliding(#[from] SlidingError),
    /// A command stream could not be read or written as JSON.
    #[error("command stream JSON: {0}")]
    Json(#[from] serde_json::Error),
    /// A command stream is malformed (times not finite and non-decreasing, a command with
    /// invalid values).
    #[error("command {index}: {reason}")]
    Stream {
        /// Index of the offending command.
        index: usize,
        /// What is wrong.
        reason: String,
    },
    /// A stream addressed to another agent.
    #[error("the stream is for agent `{got}`, this back end drives `{expected}`")]
    WrongAgent {
        /// The agent this back end drives.
        expected: String,
        /// The agent named in the stream.
        got: String,
    },
    /// A replayed execution asked for something the recording does not hold.
    #[error("replay: {0}")]
    Replay(String),
    /// The plan's R radius (scaled to metres) is not the robot's.
    #[error("the plan turns on a {plan} m radius, the robot can only turn on {robot} m")]
    RadiusMismatch {
        /// The plan's R radius times the scale (m).
        plan: f64,
        /// The robot's R radius (m).
        robot: f64,
    },
    /// The plan's own segments do not end at its goal.
    #[error("the plan misses its goal by {position} m and {orientation} rad")]
    PlanMissesGoal {
        /// Position miss (m, in the plan's units times the scale).
        position: f64,
        /// Orientation miss (rad).
        orientation: f64,
    },
    /// A primitive is not a stable push for this part, contact and support: the part would
    /// slip or roll off the pusher.
    #[error(
        "the {motion} motion is not a stable push for this part and contact (margin {margin})"
    )]
    UnstablePrimitive {
        /// The unstable primitive.
        motion: Motion,
        /// The stability margin found (≤ 0).
        margin: f64,
    },
    /// The fence thrower cannot give a release velocity without spin: v = ω l (4.67) needs
    /// ω ≠ 0.
    #[error("the release spin {omega} rad/s is too small for the fence (|ω| must exceed {min})")]
    NoSpin {
        /// The planned spin (rad/s).
        omega: f64,
        /// The smallest spin the thrower accepts (rad/s).
        min: f64,
    },
    /// The stopper would sit beyond the fence's end, or the part would overhang it.
    #[error("the stopper at L = {stopper} m (part reaching {reach} m) does not fit on the {fence} m fence")]
    StopperBeyondFence {
        /// Stopper position L (m), eq. (4.68).
        stopper: f64,
        /// How far along the fence the part reaches (m).
        reach: f64,
        /// Fence length (m).
        fence: f64,
    },
    /// The part's centre of mass would have to sit closer to the axis than its own offset
    /// from the fence (l < oA): the release speed is too low for the spin.
    #[error(
        "the lever l = {lever} m is shorter than the part's offset oA = {offset} m from the fence"
    )]
    LeverTooShort {
        /// l = v/|ω| (m), eq. (4.67).
        lever: f64,
        /// oA (m).
        offset: f64,
    },
    /// The fence would overlap the part's inner end: the part reaches behind the axis.
    #[error("the part reaches {inner} m behind the actuator axis along the fence")]
    PartBehindAxis {
        /// How far behind the axis (m).
        inner: f64,
    },
    /// The actuator speed exceeds its limit.
    #[error("actuator speed {speed} rad/s exceeds the limit {max} rad/s")]
    SpeedLimit {
        /// Required speed (rad/s).
        speed: f64,
        /// The limit (rad/s).
        max: f64,
    },
    /// The actuator torque needed exceeds its limit.
    #[error("actuator torque {torque} N·m exceeds the limit {max} N·m")]
    TorqueLimit {
        /// Required torque (N·m).
        torque: f64,
        /// The limit (N·m).
        max: f64,
    },
    /// The swing is too short to reach the release speed and settle.
    #[error(
        "swing θ₁ = {swing} rad is shorter than the {needed} rad needed to reach speed and settle"
    )]
    SwingTooShort {
        /// Requested swing (rad).
        swing: f64,
        /// Needed (rad).
        needed: f64,
    },
    /// The part's seat on the fence could not be resolved (the fixed point of the fence angle
    /// did not converge).
    #[error("the part's seat on the fence did not converge")]
    SeatNotConverged,
    /// The transfer planner refused its input.
    #[error(transparent)]
    Transfer(#[from] graspless_transfer::TransferError),
    /// The finger spacing is outside the gripper's travel.
    #[error("finger spacing {spacing} m outside the gripper's travel [{min}, {max}] m")]
    FingerTravel {
        /// |A₁A₂| asked for (m).
        spacing: f64,
        /// Smallest (m).
        min: f64,
        /// Largest (m).
        max: f64,
    },
    /// A waypoint puts a finger out of the arm's reach.
    #[error("a finger would be {distance} m from the arm base, beyond its {reach} m reach")]
    OutOfReach {
        /// Distance (m).
        distance: f64,
        /// Reach (m).
        reach: f64,
    },
    /// No approach to a push keeps the fingers off the part.
    #[error("every approach to push {push} sweeps a finger through the part")]
    ApproachBlocked {
        /// Index of the push.
        push: usize,
    },
    /// The virtual-fence planner or referee refused its input.
    #[error("virtual fence: {0}")]
    Fence(#[from] graspless_quasistatic_push::virtual_fence::FenceError),
    /// The cooperative-control law, force distribution or closed loop refused its input.
    #[error("cooperative control: {0}")]
    Control(#[from] graspless_cooperative_control::ControlError),
    /// A tilt set-point beyond the platform's angle limit.
    #[error("tilt {axis} = {angle} rad (command {index:?}) beyond the platform's limit {max} rad")]
    TiltLimit {
        /// The command's index (`None`: the platform's start).
        index: Option<usize>,
        /// `"alpha"` or `"beta"`.
        axis: &'static str,
        /// The angle asked for (rad).
        angle: f64,
        /// The limit (rad).
        max: f64,
    },
    /// The release-velocity plan did not converge, so there is nothing to throw.
    #[error("the release-velocity plan did not converge ({status})")]
    ReleasePlan {
        /// The planner's status.
        status: String,
    },
}

impl AgentError {
    pub(crate) fn setting(name: &'static str, reason: impl Into<String>) -> Self {
        AgentError::Setting {
            name,
            reason: reason.into(),
        }
    }
}

/// Checks that `value` is finite and positive, naming it in the error.
pub(crate) fn positive(name: &'static str, value: f64) -> Result<f64, AgentError> {
    Ok(graspless_core_types::Positive::named(name, value)?.get())
}

/// Checks that `value` is finite, naming it in the error.
pub(crate) fn finite(name: &'static str, value: f64) -> Result<f64, AgentError> {
    Ok(graspless_core_types::ensure_finite(name, value)?)
}
