//! Re-planning from a previous plan on a changed support (issue 17 §2: the release
//! correction on an identified μ).

use super::{trust_region, GoalOrientation, Method, PlanRequest, ReleasePlan, ReleasePlanner};
use crate::{SlidingBody, SlidingError, SupportModel};
use graspless_core_types::{angle::wrap_pi, Pose2, Twist2};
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
}

impl WarmStart {
    /// The warm start from `plan`, planned on `support`.
    pub fn new(plan: &ReleasePlan, support: &SupportModel) -> Self {
        Self {
            release_velocity: plan.release_velocity,
            goal: plan.goal,
            support: support.clone(),
            jacobian: plan.jacobian,
        }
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
    /// Re-plans `request` from a previous plan on another support ([`WarmStart`]): the
    /// previous velocity scaled by `c = sqrt(μ'g'/(μg))` (or `request.initial_guess`, if
    /// given) is shot first (at the planner's tolerance where the scaling is exact, see
    /// [`WarmStart`], else loose), and if it misses, the trust region steps on the previous
    /// Jacobian scaled by `1/c` instead of a first sensitivity slide. With
    /// [`GoalOrientation::Modulo2Pi`] the goal's turn is the one nearest to the previous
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
