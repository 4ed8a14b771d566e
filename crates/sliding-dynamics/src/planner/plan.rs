//! What a plan is asked for and what it hands back: the request, the status, the iterates,
//! the work by kind of slide and the plan itself.

use super::Method;
use graspless_core_types::{GoalError, Pose2, Twist2};
use serde::{Deserialize, Serialize};

/// What to plan: a start pose, a goal pose and optionally an initial guess.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PlanRequest {
    /// The release pose (COM position, orientation; world frame).
    pub start: Pose2,
    /// The goal pose at rest.
    pub goal: Pose2,
    /// The initial guess of the release velocity (world frame). `None`: the default guess
    /// ([`ReleasePlanner::default_guess`](super::ReleasePlanner::default_guess)).
    pub initial_guess: Option<Twist2>,
}

impl PlanRequest {
    /// A request from the origin pose (0, 0, 0), as in the thesis's tables.
    pub fn from_origin(goal: Pose2) -> Self {
        Self {
            start: Pose2::IDENTITY,
            goal,
            initial_guess: None,
        }
    }

    /// The same request with an initial guess.
    #[must_use]
    pub fn with_guess(mut self, guess: Twist2) -> Self {
        self.initial_guess = Some(guess);
        self
    }
}

/// How a plan ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PlanStatus {
    /// The pose at rest is within the tolerances of the goal.
    Converged,
    /// The iteration budget ran out first.
    MaxIterations,
    /// The iterates left the physical range (non-finite values, runaway speed or travel
    /// time, a singular Jacobian or a failed simulation).
    Diverged,
    /// The iterates settled at a non-zero residual where no descent is left (a stationary
    /// point of ½|G|²): no release velocity near them reaches the goal.
    GoalUnreachable,
}

/// One iterate, for convergence plots (Fig. 4.3).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PlanIterate {
    /// Iteration number (0 = the initial guess).
    pub iteration: usize,
    /// The release velocity of this iterate.
    pub release_velocity: Twist2,
    /// Its travel time (ours: to the stop; the thesis's methods: the unknown T_f).
    pub travel_time: f64,
    /// The pose the method sees for it (ours: at rest; thesis: at T_f).
    pub pose: Pose2,
    /// Largest absolute goal-residual component (m and rad mixed).
    pub residual: f64,
}

/// The work a plan took, by kind of slide: what tests assert about a planner's cost
/// (deterministic, unlike its time).
///
/// A plain slide integrates the release to its stop; a sensitivity slide integrates it with
/// the final pose's Jacobian (by forward sensitivities on a part: 1.15–1.27 plain slides of
/// work at the same tolerance on one platform, 1.11–1.21 on two platforms of different μ
/// with the straddle's exact pose Jacobian; callgrind, `examples/sensitivity_cost.rs`; by
/// internal differentiation on a body without load Jacobians: about 4). A slide at a looser step-control tolerance than
/// the planner's own (an early shot of an inexact Newton step) takes fewer steps: `loose`
/// counts those among both kinds. The thesis's methods count every shot of G(s) (4.31) and
/// the T_f guess as plain slides.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct PlanWork {
    /// Plain slides (the pose at rest, or at a fixed time, of one release velocity).
    pub slides: usize,
    /// Slides with the final pose's Jacobian (one each).
    pub sensitivity_slides: usize,
    /// How many of the above ran at a looser tolerance than the planner's own.
    pub loose: usize,
}

impl PlanWork {
    /// All slides of either kind (what [`ReleasePlan::simulations`] reports).
    pub fn total(&self) -> usize {
        self.slides + self.sensitivity_slides
    }

    /// One plain slide, `loose` if at a looser tolerance than the planner's.
    pub(crate) fn slide(&mut self, loose: bool) {
        self.slides += 1;
        self.loose += usize::from(loose);
    }

    /// One sensitivity slide, `loose` if at a looser tolerance than the planner's.
    pub(crate) fn sensitivity(&mut self, loose: bool) {
        self.sensitivity_slides += 1;
        self.loose += usize::from(loose);
    }
}

impl std::ops::AddAssign for PlanWork {
    fn add_assign(&mut self, o: Self) {
        self.slides += o.slides;
        self.sensitivity_slides += o.sensitivity_slides;
        self.loose += o.loose;
    }
}

/// A planned release velocity and how it was found.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ReleasePlan {
    /// The method used.
    pub method: Method,
    /// How the plan ended.
    pub status: PlanStatus,
    /// The release velocity (COM velocity in the world frame, m/s; spin, rad/s).
    pub release_velocity: Twist2,
    /// Travel time to rest with this velocity (s), by the simulator.
    pub travel_time: f64,
    /// The pose at rest with this velocity, by the simulator.
    pub final_pose: Pose2,
    /// How far `final_pose` is from `goal` (orientation compared exactly: turns count).
    pub goal_error: GoalError,
    /// The goal actually targeted (with [`GoalOrientation::Modulo2Pi`](super::GoalOrientation::Modulo2Pi), the branch chosen).
    pub goal: Pose2,
    /// Iterations (updates of the unknowns).
    pub iterations: usize,
    /// Slides simulated, `work.total()` (a Jacobian by forward sensitivities or internal
    /// differentiation counts as one; the verification reuses the solver's last slide when it
    /// can).
    pub simulations: usize,
    /// The slides by kind (plain, with sensitivities, loose), over every guess and goal
    /// branch tried.
    #[serde(default)]
    pub work: PlanWork,
    /// The initial guess.
    pub initial_guess: Twist2,
    /// For the thesis's methods, the last shooting residual G(s) of (4.31).
    pub shooting_residual: Option<[f64; 4]>,
    /// Iterates, starting with the initial guess (empty unless recorded).
    pub history: Vec<PlanIterate>,
    /// Ours only: the final pose's Jacobian `∂(X, Y, θ)_f/∂(Ẋ, Ẏ, θ̇)` at the release
    /// velocity as the solver last knew it (its last sensitivity slide, Broyden-updated by the
    /// steps after it: accurate to the last step's size), row-major. What a
    /// [`WarmStart`](super::WarmStart) carries to the next plan.
    #[serde(default)]
    pub jacobian: Option<[[f64; 3]; 3]>,
    /// Wall-clock time of the solve (s).
    pub solve_time: f64,
}

impl ReleasePlan {
    /// Distance of the pose at rest from the goal position (m).
    pub fn position_error(&self) -> f64 {
        self.goal_error.position
    }

    /// Orientation error |Δθ| at rest (rad, exact: turns count).
    pub fn angle_error(&self) -> f64 {
        self.goal_error.orientation
    }

    /// Whether the plan converged.
    pub fn converged(&self) -> bool {
        self.status == PlanStatus::Converged
    }
}

/// What a solver hands back before the common verification.
pub(crate) struct SolverOutcome {
    pub status: PlanStatus,
    pub velocity: Twist2,
    pub iterations: usize,
    pub work: PlanWork,
    pub shooting_residual: Option<[f64; 4]>,
    pub history: Vec<PlanIterate>,
    /// The pose at rest and travel time of `velocity` if the solver already simulated it
    /// with the planner's simulator (the verification then reuses it).
    pub simulated: Option<(Pose2, f64)>,
    /// The pose's Jacobian at `velocity` as the solver last knew it (ours only).
    pub jacobian: Option<nalgebra::Matrix3<f64>>,
}
