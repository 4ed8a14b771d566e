//! Re-planning from a previous plan on a changed support (issue 17 §2: the release
//! correction on an identified μ).

use super::{
    trust_region, GoalOrientation, Method, PlanIterate, PlanRequest, PlanStatus, PlanWork,
    ReleasePlan, ReleasePlanner, SolverOutcome,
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
/// On two platforms, [`ReleasePlanner::warm_start`] tabulates the release over the ratio of
/// the two platforms' μ ([`WarmStart::friction_nodes`]): every support of those platforms
/// is a node line's with the speeds scaled, so the re-plan interpolates the answer and
/// refines it by one Newton step where the interpolated shot misses (at most two slides, see
/// [`ReleasePlanner::replan`]; one on the thesis parts and the transfer's task). Outside the
/// table it first predicts the corrected velocity in one linear step from the final pose's
/// sensitivity to that ratio ([`WarmStart::friction_sensitivity`]).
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
    /// On two platforms: the release solved offline at Chebyshev–Lobatto nodes of the change
    /// `d` of `ln(μ₂/μ₁)` over `|d| ≤` [`FRICTION_RANGE`] (μ₁ and g held, μ₂ scaled by `eᵈ`),
    /// each with its velocity and its pose Jacobian, from [`ReleasePlanner::warm_start`]
    /// (empty: none; the re-plan then takes the linear prediction).
    #[serde(default)]
    pub friction_nodes: Vec<FrictionNode>,
}

/// One node of [`WarmStart::friction_nodes`]: the release that reaches the warm start's goal
/// on its support with the second platform's μ scaled by `eᵈ`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FrictionNode {
    /// The change `d` of `ln(μ₂/μ₁)` from the warm start's support.
    pub ratio_change: f64,
    /// The release velocity that reaches the goal there (converged at the planner's
    /// tolerance).
    pub release_velocity: Twist2,
    /// The final pose's Jacobian `∂(X, Y, θ)_f/∂(Ẋ, Ẏ, θ̇)` there (a sensitivity slide at
    /// that velocity), row-major.
    pub jacobian: [[f64; 3]; 3],
}

/// The half-width of the range of `d = Δln(μ₂/μ₁)` that [`ReleasePlanner::warm_start`]
/// tabulates: μ₁ from −22 % to +28 % with μ₂ held, twice the transfer's ±10 % friction
/// error, with room for the estimate's uncertainty. Outside it [`ReleasePlanner::replan`] takes the linear
/// prediction.
pub const FRICTION_RANGE: f64 = 0.25;

/// The number of Chebyshev–Lobatto nodes over ±[`FRICTION_RANGE`] (odd: the middle one is
/// the plan itself). See [`ReleasePlanner::warm_start`] for the interpolation error against
/// the node count.
pub const FRICTION_NODES: usize = 7;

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
            friction_nodes: Vec::new(),
        }
    }

    /// `(c, d)` for a re-plan on `support`: the speed scale `c = sqrt(μ₁'g'/(μ₁g))` and the
    /// change `d` of `ln(μ₂/μ₁)`, when `support` is this warm start's with only the two
    /// platforms' μ and g changed (`None` otherwise, or on one platform).
    fn ratio_change(&self, support: &SupportModel) -> Option<(f64, f64)> {
        let (old, new) = (self.support.second_platform()?, support.second_platform()?);
        let same = self
            .support
            .with_mu(support.mu())
            .and_then(|s| s.with_gravity(support.gravity()))
            .and_then(|s| s.with_second_mu(new.mu()))
            .is_ok_and(|s| &s == support);
        if !same {
            return None;
        }
        let c = (support.deceleration() / self.support.deceleration()).sqrt();
        let d = (new.mu() / support.mu()).ln() - (old.mu() / self.support.mu()).ln();
        (c.is_finite() && d.is_finite()).then_some((c, d))
    }

    /// The tabulated release velocity and Jacobian at `d` (barycentric interpolation on
    /// the nodes, `None` outside their range or without nodes).
    fn interpolate(&self, d: f64) -> Option<(Vector3<f64>, Matrix3<f64>)> {
        let nodes = &self.friction_nodes;
        let (lo, hi) = nodes
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), n| {
                (a.min(n.ratio_change), b.max(n.ratio_change))
            });
        if nodes.len() < 2 || !(lo <= d && d <= hi) {
            return None;
        }
        let value = |n: &FrictionNode| {
            let v = n.release_velocity;
            let mut f = [
                v.vx, v.vy, v.omega, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
            ];
            for (k, x) in n.jacobian.iter().flatten().enumerate() {
                f[3 + k] = *x;
            }
            f
        };
        let d_k: Vec<f64> = nodes.iter().map(|n| n.ratio_change).collect();
        let f = barycentric(&d_k, &nodes.iter().map(value).collect::<Vec<_>>(), d)?;
        let v = Vector3::new(f[0], f[1], f[2]);
        let j = Matrix3::from_fn(|r, k| f[3 + 3 * r + k]);
        (f.iter().all(|x| x.is_finite())).then_some((v, j))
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
        let nodes_finite = self.friction_nodes.iter().all(|n| {
            let v = n.release_velocity;
            [n.ratio_change, v.vx, v.vy, v.omega]
                .iter()
                .chain(n.jacobian.iter().flatten())
                .all(|x| x.is_finite())
        });
        let mut d: Vec<f64> = self.friction_nodes.iter().map(|n| n.ratio_change).collect();
        d.sort_by(f64::total_cmp);
        if !nodes_finite || d.windows(2).any(|w| w[0] == w[1]) {
            return Err(SlidingError::setting(
                "warm_start",
                "the friction nodes must be finite, at distinct ratio changes",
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
    /// The warm start from `plan`, made by this planner from `start`. The slides it took
    /// are returned beside it. On one platform it takes none (the μ-scaled velocity is the
    /// answer, see [`WarmStart`]). On two platforms, with a converged plan of
    /// [`Method::TrustRegion`]:
    ///
    /// - [`WarmStart::friction_sensitivity`]: the final pose's sensitivity to the second
    ///   platform's μ (one plain slide at the planner's tolerance, a one-sided difference),
    ///   for the linear prediction outside the tabulated range;
    /// - [`WarmStart::friction_nodes`]: the release solved at the [`FRICTION_NODES`]
    ///   Chebyshev–Lobatto nodes `d_k = −D cos(kπ/(n−1))`, `D =` [`FRICTION_RANGE`], of the
    ///   change of `ln(μ₂/μ₁)` (μ₂ scaled by `eᵈ`, μ₁ and g held). By the speed scaling of
    ///   [`WarmStart`] every support of the same platforms with other μ₁, μ₂ and g is one of
    ///   these with the speeds scaled by `c = sqrt(μ₁'g'/(μ₁g))`: the answer on it is
    ///   `c v(d)`, `v(d)` the release on the node line, smooth in `d` while the slide
    ///   crosses the boundary transversally, so a polynomial through the nodes converges
    ///   geometrically in their number. The middle node is the plan itself; the others are
    ///   solved by continuation outwards, each from its neighbour (the linear prediction
    ///   first, then the secant extrapolation of the two nodes before it) on the
    ///   neighbour's Jacobian (Broyden updates on plain slides), and every node's Jacobian
    ///   is one sensitivity slide at its velocity, which also checks that it reaches the
    ///   goal. A node that does not converge leaves the table empty (the re-plan then takes
    ///   the linear prediction).
    ///
    /// Offline cost: about four plain slides and one sensitivity slide per node besides the
    /// middle one (7 nodes: 27–29 plain and 7 sensitivity slides on the thesis parts, about
    /// 55 plain-slide equivalents), once per plan.
    ///
    /// Interpolation error against the node count: the first shot's largest miss over the
    /// six thesis parts at μ₁ × {0.9, 0.95, 1.05, 1.1} (boundary at 0.6 of the goal's x,
    /// `warm_start_replans_on_a_changed_mu`) is 5.9e-8 with 5 nodes, 6.6e-10 with 7 and
    /// 7.5e-10 with 9: with 7 the polynomial's error is below the slides' own (the default
    /// 1e-10 slide is within τ m and 3 τ rad of a converged one) and the interpolated shot
    /// itself lands within the 1e-9 tolerance, one slide, on all 24 re-plans; with 5 each
    /// takes the Newton step, a second slide; with 3 the triangle at μ₁ × 0.9 takes a third.
    /// (Before the slide stepped onto its crossings its own error, up to 1.7e-7 rad on the
    /// transfer's two platforms, was the floor at every node count.)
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
        if self.settings.method == Method::TrustRegion {
            warm.friction_nodes = self
                .friction_nodes(start, &warm, &mut work)?
                .unwrap_or_default();
        }
        Ok((warm, work))
    }

    /// The planner on this support with the second platform's μ scaled by `eᵈ`.
    fn on_ratio_change(&self, d: f64) -> Result<Self, SlidingError> {
        let support = self.sim.support();
        let mu2 = support.second_platform().map_or(support.mu(), |s| s.mu()) * d.exp();
        let sim = SlideSimulator::new(self.sim.body(), support.with_second_mu(mu2)?)?
            .with_settings(*self.sim.settings())?;
        Ok(ReleasePlanner {
            sim,
            settings: self.settings,
        })
    }

    /// The nodes of [`WarmStart::friction_nodes`] (see [`ReleasePlanner::warm_start`];
    /// `None`: one did not converge).
    fn friction_nodes(
        &self,
        start: &Pose2,
        warm: &WarmStart,
        work: &mut PlanWork,
    ) -> Result<Option<Vec<FrictionNode>>, SlidingError> {
        let goal = warm.goal;
        let ds = lobatto_nodes(FRICTION_NODES, FRICTION_RANGE);
        let mid = FRICTION_NODES / 2;
        let v0 = warm.release_velocity;
        // A node's Jacobian by one sensitivity slide at its velocity, which must reach the
        // goal.
        let node = |planner: &Self, d: f64, v: Twist2, work: &mut PlanWork| {
            work.sensitivity(false);
            let s = planner
                .sim
                .final_pose_sensitivity(start, &v, self.settings.difference_step)?;
            let p = s.final_pose;
            let reached = (p.x - goal.x).abs() <= self.settings.position_tolerance
                && (p.y - goal.y).abs() <= self.settings.position_tolerance
                && (p.theta - goal.theta).abs() <= self.settings.angle_tolerance;
            Ok::<_, SlidingError>(reached.then_some(FrictionNode {
                ratio_change: d,
                release_velocity: v,
                jacobian: s.jacobian,
            }))
        };
        let Some(centre) = node(self, 0.0, v0, work)? else {
            return Ok(None);
        };
        let mut out = vec![centre];
        for side in [
            (mid + 1..FRICTION_NODES).collect::<Vec<_>>(),
            (0..mid).rev().collect(),
        ] {
            let mut prev = vec![centre];
            for k in side {
                let d = ds[k];
                let planner = self.on_ratio_change(d)?;
                let last = prev[prev.len() - 1];
                let guess = match prev.len() {
                    1 => warm.predict(planner.sim.support(), &goal, 1.0),
                    _ => {
                        // The secant through the two nodes before this one.
                        let before = prev[prev.len() - 2];
                        let t = (d - last.ratio_change) / (last.ratio_change - before.ratio_change);
                        let (a, b) = (last.release_velocity, before.release_velocity);
                        Some(Twist2::new(
                            a.vx + t * (a.vx - b.vx),
                            a.vy + t * (a.vy - b.vy),
                            a.omega + t * (a.omega - b.omega),
                        ))
                    }
                }
                .unwrap_or(last.release_velocity);
                let prior = Matrix3::from_fn(|r, c| last.jacobian[r][c]);
                let mut plan = planner.verify(
                    start,
                    &goal,
                    guess,
                    trust_region::solve(
                        &planner,
                        start,
                        &goal,
                        guess,
                        true,
                        Some((prior, false)),
                        true,
                    ),
                )?;
                *work += plan.work;
                if !plan.converged() {
                    plan = planner.plan_exact(start, &goal, Some(guess))?;
                    *work += plan.work;
                }
                if !plan.converged() {
                    return Ok(None);
                }
                let Some(n) = node(&planner, d, plan.release_velocity, work)? else {
                    return Ok(None);
                };
                prev.push(n);
                out.push(n);
            }
        }
        out.sort_by(|a, b| a.ratio_change.total_cmp(&b.ratio_change));
        Ok(Some(out))
    }

    /// Re-plans `request` from a previous plan on another support ([`WarmStart`]).
    ///
    /// **With [`WarmStart::friction_nodes`]** (two platforms, the support the warm start's
    /// with other μ₁, μ₂ and g, `d = Δln(μ₂/μ₁)` within the nodes' range, no caller's
    /// guess): the tabulated velocity `v(d)` and Jacobian `J(d)` by barycentric
    /// interpolation through the nodes, scaled to this support (`c v`, `J/c`, see
    /// [`WarmStart`]), plus `(J/c)⁻¹ Δgoal` for a changed goal, is shot at the planner's
    /// tolerance (1 slide); if it misses, one Newton step on `J/c` and a second slide (the
    /// interpolated Jacobian's error times the first miss, and the miss's square, are far
    /// below the tolerance). If that still misses but within `TIGHT_BELOW` (10³) goal
    /// tolerances — the slide's own step-control noise, where the slides are looser than the
    /// goal (on the transfer's long, nearly translating two-platform slide the default
    /// slide's θ was noisy by 3e-8–9e-8 rad before it stepped onto its crossings, and a
    /// Newton step made no progress under it) — up to two chord steps on `J/c` follow on
    /// slides a hundred times tighter (one costs about 2.5 plain slides; they count as plain
    /// ones in [`PlanWork`]), whose residual is smooth again: the first lands within about
    /// 1e-11. Beyond that, or if they miss, the trust region goes on from the last step on
    /// `J/c` (Broyden updates on plain slides; on slides ten times tighter when the miss is
    /// within 30 tolerances). The first shot misses by at most 6.6e-10 on the thesis parts
    /// at μ₁ ± 10 % (see [`ReleasePlanner::warm_start`]), against 2–3.4e-3 rad for the
    /// linear prediction: one slide on all of them; on the transfer's two-platform task's
    /// 1000-run Monte Carlo one on every run (a mean 2.04 and at most 5 while the slide's own
    /// error, up to 1.7e-7 rad there, was above the tolerance; at most 48 before the tighter
    /// chord steps, one of them ending `GoalUnreachable`). The tighter chord steps are kept
    /// for slides whose error is above the tolerance (a caller's looser step control).
    ///
    /// **Otherwise** the previous velocity scaled by `c = sqrt(μ'g'/(μg))` (or
    /// `request.initial_guess`, if given) is shot first (at the planner's tolerance where
    /// the scaling is exact, see [`WarmStart`], else loose), and if it misses, the trust
    /// region steps on the previous Jacobian scaled by `1/c` instead of a first sensitivity
    /// slide. On two platforms with a [`WarmStart::friction_sensitivity`] the first shot is
    /// the linear prediction instead: the scaled velocity plus `c J⁻¹ (Δgoal − S Δd)`, `Δd`
    /// the change of `ln(μ₂/μ₁)` and `S` the sensitivity (it misses by the change's second
    /// order: 2–3.4e-3 rad at μ₁ ± 10 % on the thesis parts, against 7–11e-2 rad for the
    /// scaled velocity). There, with a previous Jacobian, the solve takes no sensitivity
    /// slide (chosen when one cost about four plain slides on two platforms; 1.1–1.2 now that
    /// the straddle's pose Jacobian is exact): Broyden updates on plain
    /// slides at the planner's tolerance.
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
        let start = request.start;
        let trivial = start.x == goal.x && start.y == goal.y && start.theta == goal.theta;
        let tabulated = match request.initial_guess {
            Some(_) => None,
            None if self.settings.method != Method::TrustRegion || trivial => None,
            None => from
                .ratio_change(self.sim.support())
                .and_then(|(c, d)| from.interpolate(d).map(|(v, j)| (v * c, j / c))),
        };
        let predicted = match request.initial_guess {
            Some(_) => None,
            None => from.predict(self.sim.support(), &goal, c),
        };
        let guess = predicted.unwrap_or(guess);
        let fallback = PlanRequest {
            start,
            goal,
            initial_guess: Some(guess),
        };
        if self.settings.method != Method::TrustRegion || trivial {
            return self.plan(&fallback);
        }
        let mut plan = match tabulated {
            Some((v, j)) => self.replan_on_nodes(&start, &goal, &from.goal, v, j)?,
            None => {
                let prior = from.jacobian.map(|j| Matrix3::from_fn(|r, k| j[r][k] / c));
                self.verify(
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
                        // Two platforms: secant updates on plain slides (see the doc comment).
                        prior.is_some() && !self.sim.support().is_uniform(),
                    ),
                )?
            }
        };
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

    /// The tabulated re-plan (see [`ReleasePlanner::replan`]): `v` and `j` the interpolated
    /// velocity and pose Jacobian scaled to this support, `tabulated` the goal they reach.
    fn replan_on_nodes(
        &self,
        start: &Pose2,
        goal: &Pose2,
        tabulated: &Pose2,
        v: Vector3<f64>,
        j: Matrix3<f64>,
    ) -> Result<ReleasePlan, SlidingError> {
        let set = &self.settings;
        let lu = j.lu();
        let shift = Vector3::new(
            goal.x - tabulated.x,
            goal.y - tabulated.y,
            goal.theta - tabulated.theta,
        );
        let mut x = v + lu.solve(&shift).unwrap_or_else(Vector3::zeros);
        let initial = Twist2::new(x[0], x[1], x[2]);
        let mut work = PlanWork::default();
        let mut history = Vec::new();
        let mut miss = f64::INFINITY;
        let goal_tolerance = set.position_tolerance.max(set.angle_tolerance);
        // Two shots on this planner's slides; then, if the second still misses but within
        // `NOISE_FLOOR` goal tolerances (the slide's own step-control noise, see below), up to
        // two chord steps on slides a hundred times tighter, whose noise is below the goal
        // tolerance (the interpolated Jacobian is good to a part in 10⁴, so one chord step
        // takes the miss under the tighter slide's noise).
        let tight = self.tighter().and_then(|t| t.tighter());
        for iteration in 0..4 {
            let planner = if iteration < 2 {
                self
            } else if miss <= TIGHT_BELOW * goal_tolerance {
                match &tight {
                    Some(t) => t,
                    None => break,
                }
            } else {
                break;
            };
            let velocity = Twist2::new(x[0], x[1], x[2]);
            work.slide(false);
            let Ok((pose, time)) = planner.sim.final_pose(start, &velocity) else {
                break;
            };
            let r = Vector3::new(pose.x - goal.x, pose.y - goal.y, pose.theta - goal.theta);
            if set.record_history {
                history.push(PlanIterate {
                    iteration,
                    release_velocity: velocity,
                    travel_time: time,
                    pose,
                    residual: r.amax(),
                });
            }
            miss = r.amax();
            if r[0].abs() <= set.position_tolerance
                && r[1].abs() <= set.position_tolerance
                && r[2].abs() <= set.angle_tolerance
            {
                let outcome = SolverOutcome {
                    status: PlanStatus::Converged,
                    velocity,
                    iterations: iteration,
                    work,
                    shooting_residual: None,
                    history,
                    simulated: Some((pose, time)),
                    jacobian: Some(j),
                };
                return planner.verify(start, goal, initial, outcome);
            }
            let Some(dx) = lu.solve(&r).filter(|d| d.iter().all(|v| v.is_finite())) else {
                break;
            };
            x -= dx;
        }
        // Still off: the trust region from the last Newton step on the interpolated Jacobian.
        // A second miss within `NOISE_FLOOR` goal tolerances, left by a Newton step on a
        // Jacobian that is good to a part in 10⁴, is the slide's own step-control noise (its
        // pose is not smooth in the velocity below that level: on the transfer's long, nearly
        // translating slide about 1e-8 rad at the default 1e-10): there, as the cold planner
        // does, on slides ten times tighter.
        let guess = Twist2::new(x[0], x[1], x[2]);
        let tight = (miss <= NOISE_FLOOR * goal_tolerance)
            .then(|| self.tighter())
            .flatten();
        let planner = tight.as_ref().unwrap_or(self);
        let mut plan = planner.verify(
            start,
            goal,
            initial,
            trust_region::solve(planner, start, goal, guess, true, Some((j, false)), true),
        )?;
        work += plan.work;
        plan.work = work;
        plan.simulations = work.total();
        Ok(plan)
    }
}

/// The residual (in goal tolerances) below which a tabulated re-plan's second miss is taken
/// for the slide's noise floor (as the trust region's own).
const NOISE_FLOOR: f64 = 30.0;

/// The residual (in goal tolerances) below which a tabulated re-plan's second miss is shot
/// again on slides a hundred times tighter: a Newton step on a Jacobian good to a part in
/// 10⁴ leaves far less than this unless the slide's step-control noise is in the way (on the
/// transfer's two-platform task the second miss is 3e-8–9e-8 rad at the default 1e-10, the
/// first 3e-8–9e-8 too: no progress, the noise).
const TIGHT_BELOW: f64 = 1e3;

/// `n` Chebyshev–Lobatto points over `[−half, half]`, ascending (`−half cos(kπ/(n−1))`;
/// the middle one of an odd count exactly 0).
fn lobatto_nodes(n: usize, half: f64) -> Vec<f64> {
    (0..n)
        .map(|k| {
            if 2 * k + 1 == n {
                0.0
            } else {
                -half * (std::f64::consts::PI * k as f64 / (n - 1) as f64).cos()
            }
        })
        .collect()
}

/// The polynomial through `(x_k, f_k)` at `t`, by the barycentric formula of the second kind
/// (weights `w_k = 1/∏_{j≠k}(x_k − x_j)`; stable on Chebyshev points), componentwise.
fn barycentric<const N: usize>(x: &[f64], f: &[[f64; N]], t: f64) -> Option<[f64; N]> {
    if let Some(k) = x.iter().position(|&xk| xk == t) {
        return Some(f[k]);
    }
    let mut num = [0.0; N];
    let mut den = 0.0;
    for (k, (xk, fk)) in x.iter().zip(f).enumerate() {
        let w: f64 = x
            .iter()
            .enumerate()
            .filter(|&(i, _)| i != k)
            .map(|(_, xi)| 1.0 / (xk - xi))
            .product();
        let a = w / (t - xk);
        den += a;
        for (n, v) in num.iter_mut().zip(fk) {
            *n += a * v;
        }
    }
    let out = num.map(|n| n / den);
    out.iter().all(|v| v.is_finite()).then_some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn barycentric_interpolation_is_exact_on_polynomials() {
        let x = lobatto_nodes(5, 0.25);
        assert_eq!(x[2], 0.0);
        assert!((x[0] + 0.25).abs() < 1e-15 && (x[4] - 0.25).abs() < 1e-15);
        let p = |t: f64| [1.0 + 2.0 * t - 3.0 * t * t + 0.5 * t.powi(4), t.powi(3)];
        let f: Vec<[f64; 2]> = x.iter().map(|&t| p(t)).collect();
        for t in [-0.2, -0.01, 0.0, 0.13, 0.25] {
            let g = barycentric(&x, &f, t).unwrap();
            let e = p(t);
            assert!(
                (g[0] - e[0]).abs() < 1e-14 && (g[1] - e[1]).abs() < 1e-14,
                "{t}"
            );
        }
    }
}
