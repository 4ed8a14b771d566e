//! Release-velocity planning: the free boundary value problem of §4.1.2 and its solvers.
//!
//! Find the release velocity (Ẋ, Ẏ, θ̇) at a start pose such that the part, sliding freely
//! under (4.19), comes to rest at a goal pose. The travel time T_f is free.
//!
//! - **The thesis's formulation** (eqs. 4.23–4.31): rescale time by T_f (t = τ T_f), append
//!   T_f as a fourth unknown, and solve the two-point boundary value problem by shooting on
//!   `G(s) = (X(T_f) − X_f, Y(T_f) − Y_f, θ(T_f) − θ_f, v_f(T_f) − ε)`, s = (Ẋ, Ẏ, θ̇, T_f), with
//!   [`Method::BasicShooting`] (Algorithm 1: finite-difference Jacobian each iteration),
//!   [`Method::Broyden`] (Algorithm 2: one finite-difference Jacobian, then Broyden updates
//!   (4.48)) or [`Method::LineSearch`] (Algorithm 3: Broyden Jacobian, the modified Newton
//!   direction (4.55) under the angle condition (4.54), Armijo–Wolfe backtracking (4.56)).
//! - **Ours** ([`Method::TrustRegion`], the default): three unknowns only, since the travel
//!   time is the simulator's stop event (no ε). The unknown is `w = q |q|` with
//!   `q = (Ẋ, Ẏ, k θ̇)`, in which the stopping displacement is nearly linear (exactly so for
//!   a translation, where Δp = w/(2μg)); the Jacobian comes from the simulator's internal
//!   numerical differentiation on frozen steps ([`crate::SlideSimulator::final_pose_sensitivity`]);
//!   the step is Powell's dogleg in a trust region; the initial guess is the
//!   energy-balance estimate `w₀ = 2μg (ΔX, ΔY, r̄ Δθ)` built from the bounds (4.63)–(4.64)
//!   (with ERRATA 9).
//!
//! Every method reports the pose at rest found by simulating its release velocity to the
//! stop, so the thesis's methods are judged by the same referee as ours.

mod guess;
mod shooting;
mod trust_region;
mod warm;

pub use guess::VelocityBounds;
pub use warm::WarmStart;

use crate::simulator::SimulationSettings;
use crate::{SlideSimulator, SlidingBody, SlidingError, SupportModel};
use graspless_core_types::{angle::wrap_pi, GoalError, Pose2, Twist2};
use serde::{Deserialize, Serialize};
use std::f64::consts::TAU;
use std::str::FromStr;

/// A release-velocity planning method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Method {
    /// Ours: three unknowns, stop-event travel time, frozen-step Jacobians, dogleg trust
    /// region in the `w = q|q|` variables.
    #[default]
    TrustRegion,
    /// Algorithm 1: basic shooting with finite-difference Jacobians (4.36)–(4.42).
    BasicShooting,
    /// Algorithm 2: shooting with the Broyden update (4.43)–(4.48).
    Broyden,
    /// Algorithm 3: Broyden shooting with a line search (4.49)–(4.62).
    LineSearch,
}

impl Method {
    /// All methods, ours first.
    pub const ALL: [Method; 4] = [
        Method::TrustRegion,
        Method::BasicShooting,
        Method::Broyden,
        Method::LineSearch,
    ];

    /// The method's command-line name.
    pub fn name(&self) -> &'static str {
        match self {
            Method::TrustRegion => "trust-region",
            Method::BasicShooting => "basic-shooting",
            Method::Broyden => "broyden",
            Method::LineSearch => "line-search",
        }
    }

    /// The thesis's algorithm number, if it is one of the thesis's methods.
    pub fn thesis_algorithm(&self) -> Option<u8> {
        match self {
            Method::TrustRegion => None,
            Method::BasicShooting => Some(1),
            Method::Broyden => Some(2),
            Method::LineSearch => Some(3),
        }
    }
}

impl std::fmt::Display for Method {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Method {
    type Err = SlidingError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim().to_ascii_lowercase().replace('_', "-").as_str() {
            "trust-region" | "default" | "ours" => Ok(Method::TrustRegion),
            "basic-shooting" | "basic" | "alg1" | "algorithm-1" | "newton" => {
                Ok(Method::BasicShooting)
            }
            "broyden" | "alg2" | "algorithm-2" => Ok(Method::Broyden),
            "line-search" | "linesearch" | "alg3" | "algorithm-3" => Ok(Method::LineSearch),
            _ => Err(SlidingError::UnknownMethod(s.to_string())),
        }
    }
}

/// How the goal orientation is read.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum GoalOrientation {
    /// θ_f exactly as given (turns count): the boundary condition (4.30).
    #[default]
    Exact,
    /// θ_f modulo 2π: the two branches nearest to the start orientation (one turning each
    /// way) are planned and the one with the least release kinetic energy is returned
    /// (the non-uniqueness noted at the end of §4.2).
    Modulo2Pi,
}

/// The largest iteration budget [`PlannerSettings::validate`] accepts: an iteration costs one
/// to a few slides (milliseconds each), so the ceiling is seconds to a minute of work.
pub const MAX_ITERATIONS: usize = 10_000;

/// Planner settings. Every field has a documented default.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct PlannerSettings {
    /// The method. Default [`Method::TrustRegion`].
    pub method: Method,
    /// Iteration budget (an iteration is one update of the unknowns; the thesis needs up to
    /// 184). Default `300`, at most [`MAX_ITERATIONS`].
    pub max_iterations: usize,
    /// Position tolerance on the pose at rest (m). Default `1e-9`.
    pub position_tolerance: f64,
    /// Orientation tolerance on the pose at rest (rad). Default `1e-9`.
    pub angle_tolerance: f64,
    /// The thesis's stop threshold ε on v_f (4.21), mixed units (m/s and rad/s). Used by the
    /// thesis's methods only. Default `1e-5`.
    pub epsilon: f64,
    /// Relative finite-difference step (Δσ_j of (4.37) relative to the unknown's scale, and
    /// the frozen-step perturbation of ours). Default `1e-7`.
    pub difference_step: f64,
    /// Exact or modulo-2π goal orientation. Default [`GoalOrientation::Exact`].
    pub orientation: GoalOrientation,
    /// The simulator's settings for every shot. Default [`SimulationSettings::default`].
    pub simulation: SimulationSettings,
    /// Record every iterate in [`ReleasePlan::history`]. Default `true`.
    pub record_history: bool,
}

impl Default for PlannerSettings {
    fn default() -> Self {
        Self {
            method: Method::default(),
            max_iterations: 300,
            position_tolerance: 1e-9,
            angle_tolerance: 1e-9,
            epsilon: 1e-5,
            difference_step: 1e-7,
            orientation: GoalOrientation::default(),
            simulation: SimulationSettings::default(),
            record_history: true,
        }
    }
}

impl PlannerSettings {
    /// The default settings with another method.
    pub fn with_method(method: Method) -> Self {
        Self {
            method,
            ..Self::default()
        }
    }

    /// Checks every field against its documented range.
    pub fn validate(&self) -> Result<Self, SlidingError> {
        let pos = |name: &str, v: f64, hi: f64| {
            if v.is_finite() && v > 0.0 && v <= hi {
                Ok(())
            } else {
                Err(SlidingError::setting(
                    name,
                    format!("must be in (0, {hi}], got {v}"),
                ))
            }
        };
        SlidingError::count("max_iterations", self.max_iterations, 1, MAX_ITERATIONS)?;
        pos("position_tolerance", self.position_tolerance, 1.0)?;
        pos("angle_tolerance", self.angle_tolerance, 1.0)?;
        pos("epsilon", self.epsilon, 1.0)?;
        pos("difference_step", self.difference_step, 1e-2)?;
        self.simulation.validate()?;
        Ok(*self)
    }
}

/// What to plan: a start pose, a goal pose and optionally an initial guess.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PlanRequest {
    /// The release pose (COM position, orientation; world frame).
    pub start: Pose2,
    /// The goal pose at rest.
    pub goal: Pose2,
    /// The initial guess of the release velocity (world frame). `None`: the default guess
    /// ([`ReleasePlanner::default_guess`]).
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
/// the final pose's Jacobian (by forward sensitivities on a part: about 1.4–1.6 plain slides
/// of work at the same tolerance, see the crate's `sliding` bench; by internal differentiation
/// on a body without load Jacobians: about 4). A slide at a looser step-control tolerance than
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
    /// The goal actually targeted (with [`GoalOrientation::Modulo2Pi`], the branch chosen).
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
    /// [`WarmStart`] carries to the next plan.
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

/// Plans release velocities for one body on one support.
///
/// ```
/// # use graspless_sliding_dynamics::{ReleasePlanner, PlannerSettings, PlanRequest, SupportModel, PlanStatus};
/// # use graspless_geometry::Part;
/// # use graspless_core_types::Pose2;
/// let part = Part::from_json_str(
///     r#"{"polygon": [[0,0],[0.08,0],[0.08,0.05],[0,0.05]], "areal_density": 27.0}"#,
/// ).unwrap();
/// let planner = ReleasePlanner::new(&part, SupportModel::new(0.11, 9.8).unwrap(),
///     PlannerSettings::default()).unwrap();
/// let plan = planner.plan(&PlanRequest::from_origin(Pose2::new(0.228, 0.131, 1.786))).unwrap();
/// assert_eq!(plan.status, PlanStatus::Converged);
/// assert!(plan.position_error() < 1e-6 && plan.angle_error() < 1e-6);
/// ```
#[derive(Debug, Clone)]
pub struct ReleasePlanner<'a, B: SlidingBody + ?Sized> {
    sim: SlideSimulator<'a, B>,
    settings: PlannerSettings,
}

impl<'a, B: SlidingBody + ?Sized> ReleasePlanner<'a, B> {
    /// A planner for `body` on `support`.
    pub fn new(
        body: &'a B,
        support: SupportModel,
        settings: PlannerSettings,
    ) -> Result<Self, SlidingError> {
        let settings = settings.validate()?;
        let sim = SlideSimulator::new(body, support)?.with_settings(settings.simulation)?;
        Ok(Self { sim, settings })
    }

    /// The simulator every shot uses.
    pub fn simulator(&self) -> &SlideSimulator<'a, B> {
        &self.sim
    }

    /// The settings.
    pub fn settings(&self) -> &PlannerSettings {
        &self.settings
    }

    /// The same planner with another method.
    #[must_use]
    pub fn with_method(mut self, method: Method) -> Self {
        self.settings.method = method;
        self
    }

    /// The bounds (4.63)–(4.65) on the release velocity for a displacement from `start` to
    /// `goal` (with the pure-rotation bound corrected by ERRATA 9).
    pub fn bounds(&self, start: &Pose2, goal: &Pose2) -> VelocityBounds {
        VelocityBounds::new(self.sim.mass_properties(), self.sim.support(), start, goal)
    }

    /// The default initial guess: a straight slide `v = sqrt(2μg d)` towards the goal with the
    /// spin that the small-spin asymptotics of (4.15)–(4.17) predict for the goal's turn
    /// (exact for a pure translation); when that spin would not be small, the energy-balance
    /// estimate [`ReleasePlanner::energy_guess`]. Both stay inside the box (4.65).
    pub fn default_guess(&self, start: &Pose2, goal: &Pose2) -> Twist2 {
        guess::default_guess(self.sim.mass_properties(), self.sim.support(), start, goal)
    }

    /// The energy-balance guess `w₀ = 2μg (ΔX, ΔY, r̄ Δθ)`, `q = w/sqrt|w|` (`w = q|q|`,
    /// `q = (Ẋ, Ẏ, kθ̇)`): the translation and spin-in-place work budgets of (4.63)–(4.64)
    /// combined in quadrature. Exact for a pure translation and for a spin in place of a
    /// rotationally symmetric part.
    pub fn energy_guess(&self, start: &Pose2, goal: &Pose2) -> Twist2 {
        guess::energy_guess(self.sim.mass_properties(), self.sim.support(), start, goal)
    }

    /// Plans the release velocity for `request` with the configured method.
    pub fn plan(&self, request: &PlanRequest) -> Result<ReleasePlan, SlidingError> {
        let t0 = std::time::Instant::now();
        request.start.validate()?;
        request.goal.validate()?;
        if let Some(g) = &request.initial_guess {
            crate::body::finite_twist("initial guess", g)?;
        }
        let goals: Vec<Pose2> = match self.settings.orientation {
            GoalOrientation::Exact => vec![request.goal],
            GoalOrientation::Modulo2Pi => {
                let d = wrap_pi(request.goal.theta - request.start.theta);
                let other = if d > 0.0 { d - TAU } else { d + TAU };
                [d, other]
                    .iter()
                    .map(|dt| Pose2::new(request.goal.x, request.goal.y, request.start.theta + dt))
                    .collect()
            }
        };
        let mut best: Option<ReleasePlan> = None;
        let mut work = PlanWork::default();
        for goal in goals {
            let plan = self.plan_exact(&request.start, &goal, request.initial_guess)?;
            work += plan.work;
            let better = match &best {
                None => true,
                Some(b) => match (plan.converged(), b.converged()) {
                    (true, false) => true,
                    (false, true) => false,
                    (true, true) => {
                        self.sim.kinetic_energy(&plan.release_velocity)
                            < self.sim.kinetic_energy(&b.release_velocity)
                    }
                    (false, false) => {
                        plan.goal_error.max_component() < b.goal_error.max_component()
                    }
                },
            };
            if better {
                best = Some(plan);
            }
        }
        let mut plan =
            best.ok_or_else(|| SlidingError::setting("orientation", "no goal branch"))?;
        plan.work = work;
        plan.simulations = work.total();
        plan.solve_time = t0.elapsed().as_secs_f64();
        Ok(plan)
    }

    fn plan_exact(
        &self,
        start: &Pose2,
        goal: &Pose2,
        guess: Option<Twist2>,
    ) -> Result<ReleasePlan, SlidingError> {
        if start.x == goal.x && start.y == goal.y && start.theta == goal.theta {
            let outcome = SolverOutcome {
                status: PlanStatus::Converged,
                velocity: Twist2::ZERO,
                iterations: 0,
                work: PlanWork::default(),
                shooting_residual: None,
                history: Vec::new(),
                simulated: None,
                jacobian: None,
            };
            return self.verify(start, goal, guess.unwrap_or(Twist2::ZERO), outcome);
        }
        let solve = |g: Twist2, warm: bool| match self.settings.method {
            Method::TrustRegion => trust_region::solve(self, start, goal, g, warm, None),
            m => shooting::solve(self, m, start, goal, g),
        };
        if let Some(g) = guess {
            return self.verify(start, goal, g, solve(g, true));
        }
        // Without a caller's guess, the default guess first; if the solver stalls there (a
        // stationary point of ½|G|² away from the goal, e.g. for slender parts whose spin and
        // slide couple strongly), the energy-balance guess and half the bound box's corner.
        let mut plan: Option<ReleasePlan> = None;
        let mut work = PlanWork::default();
        for g in self.restart_guesses(start, goal) {
            let p = self.verify(start, goal, g, solve(g, false))?;
            work += p.work;
            let done = p.converged();
            // Stalled within a few tolerances of the goal: the slide's noise floor, which the
            // tighter slides below resolve (another guess would only find the same floor).
            let near = p.goal_error.max_component()
                <= 100.0
                    * self
                        .settings
                        .position_tolerance
                        .max(self.settings.angle_tolerance);
            if plan
                .as_ref()
                .is_none_or(|b| p.goal_error.max_component() < b.goal_error.max_component())
            {
                plan = Some(p);
            }
            if done || near || self.settings.method != Method::TrustRegion {
                break;
            }
        }
        let mut plan = plan.ok_or_else(|| SlidingError::setting("initial_guess", "no guess"))?;
        if !plan.converged() && self.settings.method == Method::TrustRegion {
            // Within a few tolerances of the goal the slide's own step-control error can stall
            // the last Newton steps (a thin ellipse spinning fast): once more from the best
            // velocity, warm, on slides ten times tighter.
            let tolerance = self.settings.simulation.tolerance / 10.0;
            if let Ok(sim) = self.sim.with_tolerance(tolerance) {
                let mut settings = self.settings;
                settings.simulation.tolerance = tolerance;
                let tight = ReleasePlanner { sim, settings };
                let v = plan.release_velocity;
                let p = tight.verify(
                    start,
                    goal,
                    v,
                    trust_region::solve(&tight, start, goal, v, true, None),
                )?;
                work += p.work;
                if p.converged() {
                    plan = p;
                }
            }
        }
        plan.work = work;
        plan.simulations = work.total();
        Ok(plan)
    }

    /// The guesses tried in order when the caller gives none: the default, the energy
    /// balance, half the corner of the box (4.65).
    fn restart_guesses(&self, start: &Pose2, goal: &Pose2) -> [Twist2; 3] {
        [
            self.default_guess(start, goal),
            self.energy_guess(start, goal),
            self.bounds(start, goal).corner(start, goal, 0.5),
        ]
    }

    /// Simulates the solver's velocity to rest and assembles the plan (the referee's word).
    fn verify(
        &self,
        start: &Pose2,
        goal: &Pose2,
        initial_guess: Twist2,
        o: SolverOutcome,
    ) -> Result<ReleasePlan, SlidingError> {
        let simulated = match o.simulated {
            Some(done) => Ok(done),
            None => self.sim.final_pose(start, &o.velocity),
        };
        let (final_pose, travel_time, status) = match simulated {
            Ok((p, t)) => (p, t, o.status),
            Err(_) => (*start, f64::NAN, PlanStatus::Diverged),
        };
        Ok(ReleasePlan {
            method: self.settings.method,
            status,
            release_velocity: o.velocity,
            travel_time,
            final_pose,
            goal_error: GoalError::exact(&final_pose, goal),
            goal: *goal,
            iterations: o.iterations,
            simulations: o.work.total(),
            work: o.work,
            initial_guess,
            shooting_residual: o.shooting_residual,
            history: o.history,
            jacobian: o
                .jacobian
                .map(|j| [0, 1, 2].map(|r| [j[(r, 0)], j[(r, 1)], j[(r, 2)]])),
            solve_time: 0.0,
        })
    }
}

/// Broyden's rank-one secant update (4.48), `B += (y − B d) dᵀ / (dᵀ d)`, shared by the
/// thesis's Algorithms 2–3 and our trust region; a zero or non-finite step leaves `B` as is.
pub(crate) fn broyden_update<const N: usize>(
    b: &mut nalgebra::SMatrix<f64, N, N>,
    d: &nalgebra::SVector<f64, N>,
    y: &nalgebra::SVector<f64, N>,
) {
    let dd = d.norm_squared();
    if dd > 0.0 && dd.is_finite() {
        let u = (y - *b * d) / dd;
        *b += u * d.transpose();
    }
}
