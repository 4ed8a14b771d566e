//! Re-planning from a previous plan on a changed support (issue 17 §2: the release
//! correction on an identified μ).

use super::{
    trust_region, GoalOrientation, Method, PlanRequest, PlanWork, ReleasePlan, ReleasePlanner,
};
use crate::{SlideSimulator, SlidingBody, SlidingError, SupportModel};
use graspless_core_types::{angle::wrap_pi, Pose2, Twist2};
use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

/// A previous plan to re-plan from when the support changed a little (issue 17 §2: the
/// release correction on an identified μ): its release velocity, its final pose's Jacobian
/// and the deceleration μg of the support it was planned on.
///
/// [`ReleasePlanner::replan`] shoots the previous velocity scaled by `sqrt(μ'g'/(μg))` first:
/// on a support whose friction field is scaled as a whole (one platform, or both platforms'
/// μ by the same factor; same pressure shape) a slide of μ' is the slide of μ with every
/// speed scaled so and the time by its inverse, so that shot is the answer, taken at the
/// planner's tolerance. Otherwise (one of two platforms changed, a tilt, another pressure
/// shape) the shot is loose and the scaled Jacobian `J/√(μ'g'/(μg))` stands in for the first
/// sensitivity slide.
///
/// On two platforms, [`ReleasePlanner::warm_start`] adds the final pose's sensitivity to the
/// ratio of the two platforms' μ ([`WarmStart::friction_sensitivity`]): with it the re-plan
/// first predicts the corrected velocity in one linear step (see [`ReleasePlanner::replan`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WarmStart {
    /// The previous release velocity (world frame).
    pub release_velocity: Twist2,
    /// The previous goal (its branch, with [`GoalOrientation::Modulo2Pi`]).
    pub goal: Pose2,
    /// The support the previous plan was made on.
    pub support: SupportModel,
    /// The previous plan's [`ReleasePlan::jacobian`] (`None`: the first Jacobian is computed).
    pub jacobian: Option<[[f64; 3]; 3]>,
    /// On two platforms: `∂(X, Y, θ)_f/∂ln μ₂` at the previous velocity on the previous
    /// support (μ₁ and g held), from [`ReleasePlanner::warm_start`]. A change of μ₁ alone
    /// follows from it and the Jacobian: the slide of `(s v, s²μ₁, s²μ₂)` is the slide of
    /// `(v, μ₁, μ₂)`, so `∂/∂ln μ₁ + ∂/∂ln μ₂ = −½ J v`. `None`: no prediction.
    #[serde(default)]
    pub friction_sensitivity: Option<[f64; 3]>,
}

/// The relative step in μ₂ of [`ReleasePlanner::warm_start`]'s one-sided difference: its
/// truncation error is about a thousandth of the derivative, and the slide's own error
/// (below 1e-8 at the planner's tolerance) is magnified to at most 1e-5.
const FRICTION_STEP: f64 = 1e-3;

impl WarmStart {
    /// The warm start from `plan`, planned on `support`.
    pub fn new(plan: &ReleasePlan, support: &SupportModel) -> Self {
        Self {
            release_velocity: plan.release_velocity,
            goal: plan.goal,
            support: support.clone(),
            jacobian: plan.jacobian,
            friction_sensitivity: None,
        }
    }

    /// The velocity predicted for `support` in one linear step: the previous velocity plus
    /// the change that cancels, through the Jacobian, the pose's shift from the change of the
    /// platforms' μ ratio and from the change of goal, scaled by `c` (`None` without a
    /// sensitivity, or when the supports differ otherwise).
    fn predict(&self, support: &SupportModel, goal: &Pose2, c: f64) -> Option<Twist2> {
        let s2 = self.friction_sensitivity?;
        let jv = self.jacobian?;
        let j = Matrix3::from_fn(|r, k| jv[r][k]);
        let (Some(old), Some(new)) = (self.support.second_platform(), support.second_platform())
        else {
            return None;
        };
        if old.boundary() != new.boundary() || self.support.pressure() != support.pressure() {
            return None;
        }
        // The slide on the new support is, speeds scaled by c, the slide on the old one
        // with only μ₂ changed by the change of ratio: ln(μ₂'/μ₁') − ln(μ₂/μ₁).
        let d = (new.mu() / support.mu()).ln() - (old.mu() / self.support.mu()).ln();
        let shift = Vector3::new(
            goal.x - self.goal.x - s2[0] * d,
            goal.y - self.goal.y - s2[1] * d,
            goal.theta - self.goal.theta - s2[2] * d,
        );
        let dv = j.lu().solve(&shift)?;
        let v = self.release_velocity;
        let p = Twist2::new(
            c * (v.vx + dv[0]),
            c * (v.vy + dv[1]),
            c * (v.omega + dv[2]),
        );
        (p.vx.is_finite() && p.vy.is_finite() && p.omega.is_finite()).then_some(p)
    }

    fn validate(&self) -> Result<(), SlidingError> {
        crate::body::finite_twist("warm start velocity", &self.release_velocity)?;
        self.goal.validate()?;
        let finite = self
            .jacobian
            .is_none_or(|j| j.iter().flatten().all(|v| v.is_finite()));
        if !finite {
            return Err(SlidingError::setting(
                "warm_start",
                format!("the Jacobian must be finite, got {:?}", self.jacobian),
            ));
        }
        if self
            .friction_sensitivity
            .is_some_and(|s| !s.iter().all(|v| v.is_finite()))
        {
            return Err(SlidingError::setting(
                "warm_start",
                format!(
                    "the friction sensitivity must be finite, got {:?}",
                    self.friction_sensitivity
                ),
            ));
        }
        Ok(())
    }

    /// Whether the slides on `support` are this support's slides with the speeds scaled
    /// (one level platform each, the same pressure shape: only μ and g differ).
    fn scales_exactly_to(&self, support: &SupportModel) -> bool {
        self.support.is_uniform()
            && support.is_uniform()
            && self
                .support
                .with_mu(support.mu())
                .and_then(|s| s.with_gravity(support.gravity()))
                .is_ok_and(|s| &s == support)
    }
}

impl<B: SlidingBody + ?Sized> ReleasePlanner<'_, B> {
    /// The warm start from `plan`, made by this planner from `start`, with the final pose's
    /// sensitivity to the second platform's μ on a support of two platforms (one plain slide
    /// at the planner's tolerance, a one-sided difference; on one platform none is needed and
    /// none is taken). The slides it took are returned beside it.
    pub fn warm_start(
        &self,
        start: &Pose2,
        plan: &ReleasePlan,
    ) -> Result<(WarmStart, PlanWork), SlidingError> {
        start.validate()?;
        let support = self.sim.support();
        let mut warm = WarmStart::new(plan, support);
        let mut work = PlanWork::default();
        let (Some(second), Some(_)) = (support.second_platform(), plan.jacobian) else {
            return Ok((warm, work));
        };
        if !plan.converged() {
            return Ok((warm, work));
        }
        let h = FRICTION_STEP;
        let shifted = support.with_second_mu(second.mu() * h.exp())?;
        let sim =
            SlideSimulator::new(self.sim.body(), shifted)?.with_settings(*self.sim.settings())?;
        work.slide(false);
        let (p, _) = sim.final_pose(start, &plan.release_velocity)?;
        let f = plan.final_pose;
        let s = [(p.x - f.x) / h, (p.y - f.y) / h, (p.theta - f.theta) / h];
        warm.friction_sensitivity = s.iter().all(|v| v.is_finite()).then_some(s);
        Ok((warm, work))
    }

    /// Re-plans `request` from a previous plan on another support ([`WarmStart`]): the
    /// previous velocity scaled by `c = sqrt(μ'g'/(μg))` (or `request.initial_guess`, if
    /// given) is shot first (at the planner's tolerance where the scaling is exact, see
    /// [`WarmStart`], else loose), and if it misses, the trust region steps on the previous
    /// Jacobian scaled by `1/c` instead of a first sensitivity slide.
    ///
    /// On two platforms with a [`WarmStart::friction_sensitivity`] the first shot is the
    /// linear prediction instead: the scaled velocity plus `c J⁻¹ (Δgoal − S Δd)`, `Δd` the
    /// change of `ln(μ₂/μ₁)` and `S` the sensitivity (it misses by the change's second order:
    /// 2–3.4e-3 rad at μ₁ ± 10 % on the thesis parts, against 7–11e-2 rad for the scaled
    /// velocity). There, with a previous Jacobian, the solve takes no sensitivity slide (one
    /// costs about four plain slides on two platforms): Broyden updates on plain slides at
    /// the planner's tolerance.
    ///
    /// With [`GoalOrientation::Modulo2Pi`] the goal's turn is the one nearest to the previous
    /// goal's. A solve that does not converge so falls back to a cold plan from the default
    /// guesses (its slides are added to the plan's). The thesis's methods plan from the
    /// scaled velocity.
    pub fn replan(
        &self,
        request: &PlanRequest,
        from: &WarmStart,
    ) -> Result<ReleasePlan, SlidingError> {
        let t0 = std::time::Instant::now();
        request.start.validate()?;
        request.goal.validate()?;
        from.validate()?;
        let c = (self.sim.support().deceleration() / from.support.deceleration()).sqrt();
        let v = from.release_velocity;
        let guess = match request.initial_guess {
            Some(g) => {
                crate::body::finite_twist("initial guess", &g)?;
                g
            }
            None => Twist2::new(c * v.vx, c * v.vy, c * v.omega),
        };
        let mut goal = request.goal;
        if self.settings.orientation == GoalOrientation::Modulo2Pi {
            goal.theta = from.goal.theta + wrap_pi(goal.theta - from.goal.theta);
        }
        let predicted = match request.initial_guess {
            Some(_) => None,
            None => from.predict(self.sim.support(), &goal, c),
        };
        let guess = predicted.unwrap_or(guess);
        let fallback = PlanRequest {
            start: request.start,
            goal,
            initial_guess: Some(guess),
        };
        if self.settings.method != Method::TrustRegion
            || (request.start.x == goal.x
                && request.start.y == goal.y
                && request.start.theta == goal.theta)
        {
            return self.plan(&fallback);
        }
        let prior = from
            .jacobian
            .map(|j| nalgebra::Matrix3::from_fn(|r, k| j[r][k] / c));
        let start = request.start;
        let mut plan = self.verify(
            &start,
            &goal,
            guess,
            trust_region::solve(
                self,
                &start,
                &goal,
                guess,
                true,
                prior.map(|j| (j, from.scales_exactly_to(self.sim.support()))),
                // Two platforms: a sensitivity slide costs about four plain ones there.
                prior.is_some() && !self.sim.support().is_uniform(),
            ),
        )?;
        if !plan.converged() {
            let retry = self.plan_exact(&start, &goal, None)?;
            let work = {
                let mut w = plan.work;
                w += retry.work;
                w
            };
            plan = retry;
            plan.work = work;
            plan.simulations = work.total();
        }
        plan.solve_time = t0.elapsed().as_secs_f64();
        Ok(plan)
    }
}
