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
mod plan;
mod settings;
mod shooting;
mod trust_region;
mod warm;

pub(crate) use guess::four_point_rule;
pub use guess::VelocityBounds;
pub(crate) use plan::SolverOutcome;
pub use plan::{PlanIterate, PlanRequest, PlanStatus, PlanWork, ReleasePlan};
pub use settings::{GoalOrientation, Method, PlannerSettings, MAX_ITERATIONS};
pub use warm::{FrictionNode, WarmStart, FRICTION_NODES, FRICTION_RANGE};

use crate::{SlideSimulator, SlidingBody, SlidingError, SupportModel};
use graspless_core_types::{angle::wrap_pi, GoalError, Pose2, Twist2};
use std::f64::consts::TAU;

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

    /// The default initial guess: the release velocity that brings a four-point stand-in for
    /// the body (its moments to order three, [`crate::BodyScales::mass_points`]) to rest at the
    /// goal, one Newton step on that model from a straight slide `v = sqrt(2μg d)` towards
    /// the goal with the spin that the small-spin asymptotics of (4.15)–(4.17) predict for the
    /// goal's turn (exact for a pure translation); that start is the energy-balance estimate
    /// [`ReleasePlanner::energy_guess`] when the spin would not be small.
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
            Method::TrustRegion => trust_region::solve(self, start, goal, g, warm, None, false),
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
            if let Some(tight) = self.tighter() {
                let v = plan.release_velocity;
                let p = tight.verify(
                    start,
                    goal,
                    v,
                    trust_region::solve(&tight, start, goal, v, true, None, false),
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
    /// The same planner on slides ten times tighter (the last retry of a plan, or of a
    /// re-plan, stalled at the slide's step-control noise).
    pub(super) fn tighter(&self) -> Option<Self> {
        let tolerance = self.settings.simulation.tolerance / 10.0;
        let sim = self.sim.with_tolerance(tolerance).ok()?;
        let mut settings = self.settings;
        settings.simulation.tolerance = tolerance;
        Some(ReleasePlanner { sim, settings })
    }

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
