//! The thesis's shooting methods on s = (Ẋ, Ẏ, θ̇, T_f): Algorithms 1–3 of §4.2.
//!
//! `G(s)` is eq. (4.31): the pose at the fixed time T_f (the rescaled system (4.25)
//! integrated over τ ∈ [0, 1] is the original one over [0, T_f]) minus the goal, and
//! `v_f(T_f) − ε` with `v_f = sqrt(Ẋ² + Ẏ² + θ̇²)` (4.20). Finite differences follow (4.37)
//! with `Δσ_j = h max(|σ_j|, floor_j)`.
//!
//! Algorithm 3 leaves the step-length rule open when α = 1 fails the sufficient-decrease
//! condition (4.56) ("else" with an empty body); we backtrack by safeguarded quadratic
//! interpolation down to α = 10⁻³, and if no step length gives a sufficient decrease we refresh
//! the Broyden matrix by finite differences once before declaring a stationary point.

use super::{
    broyden_update, Method, PlanIterate, PlanStatus, PlanWork, ReleasePlanner, SolverOutcome,
};
use crate::SlidingBody;
use graspless_core_types::{Pose2, Twist2};
use nalgebra::{Matrix4, Vector4};

/// Largest release speed (m/s), spin (rad/s) and travel time (s) before an iterate counts
/// as diverged.
const MAX_SPEED: f64 = 100.0;
const MAX_SPIN: f64 = 1e4;
const MAX_TIME: f64 = 1e4;
/// Angle condition δ of (4.54) and sufficient-decrease constant c₁ of (4.56).
const DELTA: f64 = 1e-3;
const C1: f64 = 1e-4;
/// Smallest step length of the line search: below it the direction is given up as useless
/// (the Broyden matrix is refreshed by finite differences).
const MIN_STEP: f64 = 1e-3;

struct Shooter<'p, 'a, B: SlidingBody + ?Sized> {
    planner: &'p ReleasePlanner<'a, B>,
    start: Pose2,
    goal: Pose2,
    work: PlanWork,
    history: Vec<PlanIterate>,
}

impl<B: SlidingBody + ?Sized> Shooter<'_, '_, B> {
    fn velocity(s: &Vector4<f64>) -> Twist2 {
        Twist2::new(s[0], s[1], s[2])
    }

    /// G(s), eq. (4.31), with the pose at T_f.
    fn g(&mut self, s: &Vector4<f64>) -> Option<(Vector4<f64>, Pose2)> {
        if !(s.iter().all(|v| v.is_finite())
            && s[0].hypot(s[1]) <= MAX_SPEED
            && s[2].abs() <= MAX_SPIN
            && s[3].abs() <= MAX_TIME)
        {
            return None;
        }
        self.work.slide(false);
        let st = self
            .planner
            .simulator()
            .state_at(&self.start, &Self::velocity(s), s[3])
            .ok()?;
        let v = st.velocity;
        // Past the stop, v_f continues through zero with the final deceleration (a smooth
        // continuation): a fixed-time shot past the stop would otherwise freeze G₄ at −ε and
        // make the Jacobian singular.
        let vf = if st.overrun > 0.0 {
            let o = st.overrun_velocity;
            -(o.vx * o.vx + o.vy * o.vy + o.omega * o.omega).sqrt()
        } else {
            (v.vx * v.vx + v.vy * v.vy + v.omega * v.omega).sqrt()
        };
        let g = Vector4::new(
            st.pose.x - self.goal.x,
            st.pose.y - self.goal.y,
            st.pose.theta - self.goal.theta,
            vf - self.planner.settings().epsilon,
        );
        g.iter().all(|v| v.is_finite()).then_some((g, st.pose))
    }

    /// The forward-difference Jacobian ΔG(s), eqs. (4.36)–(4.37).
    fn fd_jacobian(&mut self, s: &Vector4<f64>, g0: &Vector4<f64>) -> Option<Matrix4<f64>> {
        let set = self.planner.settings();
        let h = set.difference_step.max(set.simulation.tolerance.sqrt());
        let floors = [1e-3, 1e-3, 1e-2, 1e-3];
        let mut j = Matrix4::zeros();
        for c in 0..4 {
            let d = h * s[c].abs().max(floors[c]);
            let mut sp = *s;
            sp[c] += d;
            let (gp, _) = self.g(&sp)?;
            j.set_column(c, &((gp - g0) / d));
        }
        Some(j)
    }

    fn converged(&self, g: &Vector4<f64>) -> bool {
        let set = self.planner.settings();
        g[0].abs() <= set.position_tolerance
            && g[1].abs() <= set.position_tolerance
            && g[2].abs() <= set.angle_tolerance
            && g[3].abs() <= set.position_tolerance
    }

    fn record(&mut self, iteration: usize, s: &Vector4<f64>, g: &Vector4<f64>, pose: Pose2) {
        if self.planner.settings().record_history {
            self.history.push(PlanIterate {
                iteration,
                release_velocity: Self::velocity(s),
                travel_time: s[3],
                pose,
                residual: g[0].abs().max(g[1].abs()).max(g[2].abs()),
            });
        }
    }

    fn finish(
        self,
        status: PlanStatus,
        s: &Vector4<f64>,
        g: Option<&Vector4<f64>>,
        it: usize,
    ) -> SolverOutcome {
        SolverOutcome {
            status,
            velocity: Self::velocity(s),
            iterations: it,
            work: self.work,
            shooting_residual: g.map(|g| [g[0], g[1], g[2], g[3]]),
            history: self.history,
            simulated: None,
            jacobian: None,
        }
    }
}

fn merit(g: &Vector4<f64>) -> f64 {
    0.5 * g.norm_squared()
}

pub(super) fn solve<B: SlidingBody + ?Sized>(
    planner: &ReleasePlanner<'_, B>,
    method: Method,
    start: &Pose2,
    goal: &Pose2,
    guess: Twist2,
) -> SolverOutcome {
    let mut sh = Shooter {
        planner,
        start: *start,
        goal: *goal,
        work: PlanWork::default(),
        history: Vec::new(),
    };
    let max_it = planner.settings().max_iterations;
    // T_f guess: simulate the guessed velocity until v_f = ε (§4.2, after (4.65)).
    sh.work.slide(false);
    let t_guess = planner
        .simulator()
        .time_to_speed(start, &guess, planner.settings().epsilon)
        .unwrap_or(0.0);
    let mut s = Vector4::new(guess.vx, guess.vy, guess.omega, t_guess);
    let Some((mut g, pose)) = sh.g(&s) else {
        return sh.finish(PlanStatus::Diverged, &s, None, 0);
    };
    sh.record(0, &s, &g, pose);
    let mut b = match method {
        Method::BasicShooting => Matrix4::zeros(),
        _ => match sh.fd_jacobian(&s, &g) {
            Some(j) => j,
            None => return sh.finish(PlanStatus::Diverged, &s, Some(&g), 0),
        },
    };
    let mut fresh = true;
    for it in 1..=max_it {
        if sh.converged(&g) {
            return sh.finish(PlanStatus::Converged, &s, Some(&g), it - 1);
        }
        let (s_new, g_new, pose) = match method {
            Method::BasicShooting => {
                // Algorithm 1: a new finite-difference Jacobian every iteration.
                let Some(j) = sh.fd_jacobian(&s, &g) else {
                    return sh.finish(PlanStatus::Diverged, &s, Some(&g), it - 1);
                };
                let Some(d) = j.lu().solve(&(-g)) else {
                    return sh.finish(PlanStatus::Diverged, &s, Some(&g), it - 1);
                };
                let s_new = s + d;
                let Some((g_new, pose)) = sh.g(&s_new) else {
                    return sh.finish(PlanStatus::Diverged, &s_new, Some(&g), it);
                };
                (s_new, g_new, pose)
            }
            Method::Broyden => {
                // Algorithm 2: Newton step on the Broyden matrix, then (4.47)–(4.48).
                let Some(d) = b.lu().solve(&(-g)) else {
                    return sh.finish(PlanStatus::Diverged, &s, Some(&g), it - 1);
                };
                let s_new = s + d;
                let Some((g_new, pose)) = sh.g(&s_new) else {
                    return sh.finish(PlanStatus::Diverged, &s_new, Some(&g), it);
                };
                broyden_update(&mut b, &d, &(g_new - g));
                (s_new, g_new, pose)
            }
            Method::LineSearch | Method::TrustRegion => {
                // Algorithm 3: modified Newton direction and sufficient decrease.
                let grad = b.transpose() * g;
                let h = b.transpose() * b;
                let Some(p) = descent_direction(&h, &grad) else {
                    return sh.finish(PlanStatus::GoalUnreachable, &s, Some(&g), it - 1);
                };
                let f0 = merit(&g);
                let slope = grad.dot(&p);
                let mut alpha = 1.0;
                let mut accepted = None;
                while alpha >= MIN_STEP {
                    let st = s + alpha * p;
                    match sh.g(&st) {
                        Some((gt, pose)) if merit(&gt) <= f0 + C1 * alpha * slope => {
                            accepted = Some((st, gt, pose));
                            break;
                        }
                        Some((gt, _)) => {
                            let ft = merit(&gt);
                            let quad = -slope * alpha * alpha / (2.0 * (ft - f0 - slope * alpha));
                            alpha = quad.clamp(0.1 * alpha, 0.5 * alpha);
                        }
                        None => alpha *= 0.25,
                    }
                }
                match accepted {
                    Some((st, gt, pose)) => {
                        broyden_update(&mut b, &(st - s), &(gt - g));
                        fresh = false;
                        (st, gt, pose)
                    }
                    None if !fresh => {
                        match sh.fd_jacobian(&s, &g) {
                            Some(j) => b = j,
                            None => return sh.finish(PlanStatus::Diverged, &s, Some(&g), it),
                        }
                        fresh = true;
                        continue;
                    }
                    None => {
                        return sh.finish(PlanStatus::GoalUnreachable, &s, Some(&g), it);
                    }
                }
            }
        };
        s = s_new;
        g = g_new;
        sh.record(it, &s, &g, pose);
    }
    if sh.converged(&g) {
        return sh.finish(PlanStatus::Converged, &s, Some(&g), max_it);
    }
    sh.finish(PlanStatus::MaxIterations, &s, Some(&g), max_it)
}

/// The Newton direction (4.53) if it satisfies the angle condition (4.54), else the
/// modified direction (4.55) with the smallest γ = 10^k γ₀ that does (Cholesky of H + γI).
fn descent_direction(h: &Matrix4<f64>, grad: &Vector4<f64>) -> Option<Vector4<f64>> {
    let gn = grad.norm();
    if !(gn > 0.0 && gn.is_finite()) {
        return None;
    }
    let ok = |p: &Vector4<f64>| {
        let c = -p.dot(grad) / (p.norm() * gn);
        c.is_finite() && c >= DELTA
    };
    if let Some(p) = h.cholesky().map(|c| c.solve(&(-grad))) {
        if ok(&p) {
            return Some(p);
        }
    }
    let scale = h.diagonal().abs().max().max(f64::MIN_POSITIVE);
    let mut gamma = 1e-10 * scale;
    for _ in 0..40 {
        let m = h + Matrix4::identity() * gamma;
        if let Some(p) = m.cholesky().map(|c| c.solve(&(-grad))) {
            if ok(&p) {
                return Some(p);
            }
        }
        gamma *= 10.0;
    }
    Some(-grad)
}
