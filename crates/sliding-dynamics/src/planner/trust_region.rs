//! Ours: a dogleg trust region on three unknowns with stop-event travel times.
//!
//! Unknown `w = q|q|`, `q = (Ẋ, Ẏ, kθ̇)`; residual `r(w) = S (p_f(w) − p_goal)` with
//! `S = diag(1, 1, k)` so that every component is a length. The Jacobian is
//! `J = S · ∂p_f/∂v · ∂v/∂q · ∂q/∂w` with `∂q/∂w = |w|^{-1/2} (I − ½ ŵŵᵀ)` and `∂p_f/∂v` from
//! the simulator's frozen-step sensitivity (four slides). Between refreshes the Jacobian is
//! kept up to date by Broyden's secant update, so an iteration usually costs one slide; it is
//! recomputed whenever a step disappoints (ratio of actual to predicted decrease below ¼) or
//! was long (more than a fifth of |w|, where the secant model is least trustworthy).
//! Each iteration is one trial step chosen by Powell's dogleg inside the trust radius.
//!
//! Inexact Newton: a shot is simulated at a step-control tolerance loose enough for the
//! residual it is expected to leave (its error a hundredth of that residual, the loosest
//! 1e-5), so the first Jacobian and the first steps cost a fraction of a slide; the
//! convergence test accepts only shots at the planner's own tolerance, and the plan's
//! verification reuses the last of them. A caller's guess is shot first at the planner's
//! tolerance (a warm start that is already the answer costs one slide); a re-plan
//! ([`super::ReleasePlanner::replan`]) brings the previous plan's Jacobian, which stands in
//! for the first sensitivity slide (its warm shot loose where the scaled velocity is not
//! expected to be the answer; on two platforms the re-plan outside its warm start's table
//! runs on secant updates and plain slides only, chosen when a sensitivity slide cost about
//! four plain ones there — 1.1–1.2 since the straddle's pose Jacobian is exact). A trial whose
//! chord step (on the fresh Jacobian it was stepped with, Broyden-updated) is predicted to
//! reach the goal is a plain slide, not a sensitivity (1.15–1.27 slides at the planner's
//! tolerance): on the Table 4.1 goals this takes 0.3–0.5 slides off a plan.
//! Within `NOISE_FLOOR` (30) goal tolerances, two trials at the planner's tolerance, stepped
//! on a fresh Jacobian, that still disappoint meet the slide's own step-control noise: the
//! solve stops as unreachable there and the planner retries warm on tighter slides.

use super::guess::{from_w, to_w};
use super::{broyden_update, PlanIterate, PlanStatus, PlanWork, ReleasePlanner, SolverOutcome};
use crate::SlidingBody;
use graspless_core_types::{Pose2, Twist2};
use nalgebra::{Matrix3, Vector3};

struct Point {
    x: Vector3<f64>,
    r: Vector3<f64>,
    pose: Pose2,
    time: f64,
    /// Simulated at the planner's own tolerance (else at a looser one).
    full: bool,
}

/// The loosest step-control tolerance of an early shot.
const LOOSEST: f64 = 1e-5;
/// The step-control tolerance of a cold start's first sensitivity slide, at the default guess.
/// The slide is within about τ m and 3 τ rad of a converged one at every τ (see the
/// simulator), and the point-model guess is within about 1e-4 m and 1e-3 rad of the Table
/// 4.1 goals: at 1e-4 the loose slide's error is a few per cent of the residual, as the loose
/// Jacobian's (`LOOSE_JACOBIAN`). Since the slide stepped onto its crossings a loose slide
/// costs more than it did (a sensitivity slide at 1e-5 is 0.46–0.74 of a plain one, at 1e-4
/// 0.34–0.55): callgrind, plan ÷ slide on the Table 4.1 goals / the `random 40` average,
/// triangle, rectangle, pentagon, curved, step, slope — at 1e-5 3.00, 2.85, 3.08, 2.55, 2.88,
/// 2.91 / 3.21, 3.13, 2.97, 2.74, 3.25, 2.97; at 5e-5 2.78, 2.74, 2.96, 2.55, 2.75, 2.80 /
/// 3.17, 3.04, 2.86, 2.67, 3.13, 2.86; at 1e-4 2.80, 2.70, 2.89, 2.43, 2.77, 2.74 / 3.37,
/// 3.01, 2.90, 2.74, 3.12, 2.86 (the triangle's drawn goals with large turns take a Newton
/// step more from the looser slide).
const GUESS_TOLERANCE: f64 = 1e-4;
/// The prior on the quadratic rate `c` of the Newton steps (`|r₊| ≈ c |r|²`, r in m and
/// rad), relative to the task's span: `c = CURVATURE_PRIOR / span` until a step measures it.
/// On the thesis's parts the first step measures `c · span` between 0.002 and 0.18; the prior
/// sits just above that range, so the first trial's tolerance errs loose (a too-small prior
/// would shoot the first trial tight where the goal is still two steps away). It decides the
/// first trial's tolerance (and whether the chord rule applies to it): with the earlier
/// prior 1 the first trial was always loose, and the four parts whose chord step from it
/// would have finished paid a fourth slide (callgrind, plan ÷ slide: triangle 3.09 → 2.43,
/// step 2.90 → 2.67, slope 3.04 → 2.73; curved 2.73 → 3.12, whose second step's rate is 1.4).
const CURVATURE_PRIOR: f64 = 0.2;
/// The relative error of a Jacobian from a sensitivity slide at [`LOOSEST`]: its Newton step
/// leaves this fraction of the residual however close the point (the first trial from the
/// default guess lands 0.05–3 % of the guess's residual away on the thesis's parts, 1.4–2.9 %
/// on the three that the linear model alone predicts within 1e-7). With a guess a few
/// millimetres off the quadratic rate dominates; with the point-model guess (within
/// 0.1 mm and 1e-3 rad on most goals) this does, and without it the chord rule takes the
/// first trial for the last and pays a slide more. Cold starts only (see its use).
const LOOSE_JACOBIAN: f64 = 0.03;
/// Residuals (in goal tolerances) below which a disappointing exact step is taken for the
/// slide's own noise floor.
const NOISE_FLOOR: f64 = 30.0;

pub(super) fn solve<B: SlidingBody + ?Sized>(
    planner: &ReleasePlanner<'_, B>,
    start: &Pose2,
    goal: &Pose2,
    guess: Twist2,
    warm: bool,
    prior: Option<(Matrix3<f64>, bool)>,
    secant: bool,
) -> SolverOutcome {
    let set = planner.settings();
    let sim = planner.simulator();
    let base = set.simulation.tolerance;
    // Forward sensitivities make a Jacobian cost 1.15–1.27 slides on one platform: exact
    // Newton steps and loose early shots pay. Without them (internal differentiation, 4 slides
    // a Jacobian), or with `secant` (a re-plan on two platforms outside its warm start's
    // table, chosen when the straddle made a sensitivity slide 3.7–4.7 plain ones; 1.1–1.2
    // with its exact pose Jacobian), every shot is at
    // `base` and the Jacobian is kept up to date by Broyden's update.
    let forward = sim.has_forward_sensitivities() && !secant;
    let goal_tolerance = set.position_tolerance.min(set.angle_tolerance);
    let k = sim.mass_properties().gyration_radius;
    let velocity_of = |x: &Vector3<f64>| {
        let q = from_w(&[x[0], x[1], x[2]]);
        Twist2::new(q[0], q[1], q[2] / k)
    };
    let residual = |p: &Pose2| Vector3::new(p.x - goal.x, p.y - goal.y, k * (p.theta - goal.theta));
    let resid_max = |r: &Vector3<f64>| r[0].abs().max(r[1].abs()).max((r[2] / k).abs());
    // Inexact Newton: a shot expected to leave a residual r (m and rad) is simulated at a
    // tolerance whose error is about a hundredth of r (the thesis parts' slides at
    // tolerance τ miss their pose by up to 0.3 τ m and 3 τ rad); the last shots, and every
    // one the convergence test accepts, at the planner's own.
    let span = (goal.position() - start.position())
        .norm()
        .max(k * (goal.theta - start.theta).abs())
        .max(1e-3);
    let tolerance_for = |r: f64| {
        let mut tol = LOOSEST;
        while tol > base && tol > 3e-3 * r {
            tol /= 10.0;
        }
        // Five divisions of 1e-5 by ten give 1.0000000000000003e-10, not the default 1e-10: a
        // decade within rounding of the planner's tolerance is the planner's tolerance (else
        // its shot counts as loose, and the convergence test would not accept it).
        if tol < base * (1.0 + 1e-9) {
            base
        } else {
            tol
        }
    };
    let at = |tol: f64| {
        if tol <= base {
            Some(sim.with_tolerance(base).ok()?)
        } else {
            sim.with_tolerance(tol).ok()
        }
    };
    let mut simulations = PlanWork::default();
    // One slide: the residual at x.
    let shoot = |x: &Vector3<f64>, tol: f64, sims: &mut PlanWork| -> Option<Point> {
        sims.slide(tol > base);
        let (pose, time) = at(tol)?.final_pose(start, &velocity_of(x)).ok()?;
        let r = residual(&pose);
        r.iter().all(|v| v.is_finite()).then_some(Point {
            x: *x,
            r,
            pose,
            time,
            full: tol <= base,
        })
    };
    // The residual and its Jacobian at x (forward sensitivities: 1.15–1.27 slides; internal
    // differentiation: 4).
    let jacobian =
        |x: &Vector3<f64>, tol: f64, sims: &mut PlanWork| -> Option<(Point, Matrix3<f64>)> {
            sims.sensitivity(tol > base);
            let s = at(tol)?
                .final_pose_sensitivity(start, &velocity_of(x), set.difference_step)
                .ok()?;
            let j = to_w_jacobian(&Matrix3::from_fn(|i, j| s.jacobian[i][j]), x, k);
            let r = residual(&s.final_pose);
            (r.iter().all(|v| v.is_finite()) && j.iter().all(|v| v.is_finite())).then_some((
                Point {
                    x: *x,
                    r,
                    pose: s.final_pose,
                    time: s.travel_time,
                    full: tol <= base,
                },
                j,
            ))
        };
    let converged = |r: &Vector3<f64>| {
        r[0].abs() <= set.position_tolerance
            && r[1].abs() <= set.position_tolerance
            && r[2].abs() <= k * set.angle_tolerance
    };
    let mut history = Vec::new();
    let record = |it: usize, p: &Point, history: &mut Vec<PlanIterate>| {
        if set.record_history {
            history.push(PlanIterate {
                iteration: it,
                release_velocity: velocity_of(&p.x),
                travel_time: p.time,
                pose: p.pose,
                residual: resid_max(&p.r),
            });
        }
    };
    let finish = |status, p: &Point, j: Option<&Matrix3<f64>>, iterations, simulations, history| {
        SolverOutcome {
            status,
            velocity: velocity_of(&p.x),
            iterations,
            work: simulations,
            shooting_residual: None,
            history,
            simulated: p.full.then_some((p.pose, p.time)),
            jacobian: j
                .map(|j| from_w_jacobian(j, &p.x, k))
                .filter(|j| j.iter().all(|v| v.is_finite())),
        }
    };
    let diverged = |x: &Vector3<f64>, iterations, simulations, history| SolverOutcome {
        status: PlanStatus::Diverged,
        velocity: velocity_of(x),
        iterations,
        work: simulations,
        shooting_residual: None,
        history,
        simulated: None,
        jacobian: None,
    };

    let q0 = [guess.vx, guess.vy, k * guess.omega];
    let mut x0 = Vector3::from(to_w(&q0));
    if x0.norm() == 0.0 || !x0.iter().all(|v| v.is_finite()) {
        x0 = Vector3::new(1e-6, 0.0, 0.0);
    }
    // A caller's guess may already be the answer (a warm start): one shot at the planner's
    // tolerance first. A default guess is some millimetres off: its Jacobian at once, loose.
    // A previous plan's Jacobian (scaled to this support) stands in for the first one: the
    // warm shot and a Newton step on it, no sensitivity slide. Where the scaled velocity is
    // not expected to be the answer (`exact` false), the warm shot is loose: it only has to
    // tell the first Newton step where to go.
    let (prior, exact) = match prior {
        Some((jv, exact)) => (
            Some(to_w_jacobian(&jv, &x0, k)).filter(|j| j.iter().all(|v| v.is_finite())),
            exact,
        ),
        None => (None, true),
    };
    let warm_tolerance = if prior.is_some() && !exact && forward {
        LOOSEST.max(base)
    } else {
        base
    };
    let mut start_point = None;
    let first = if warm {
        let Some(p) = shoot(&x0, warm_tolerance, &mut simulations) else {
            return diverged(&x0, 0, simulations, history);
        };
        if converged(&p.r) && p.full {
            record(0, &p, &mut history);
            return finish(
                PlanStatus::Converged,
                &p,
                prior.as_ref(),
                0,
                simulations,
                history,
            );
        }
        let tol = if forward {
            tolerance_for(resid_max(&p.r))
        } else {
            base
        };
        if let Some(j) = prior {
            start_point = Some((p, j));
        }
        tol
    } else if forward {
        GUESS_TOLERANCE.max(base)
    } else {
        base
    };
    // Whether `j` came from a sensitivity slide looser than the planner's tolerance (a
    // previous plan's Jacobian does not).
    let mut loose_jacobian = start_point.is_none() && first > base;
    let (mut cur, mut j) = match start_point {
        Some(pj) => pj,
        None => match jacobian(&x0, first, &mut simulations) {
            Some(pj) => pj,
            None => return diverged(&x0, 0, simulations, history),
        },
    };
    let mut fresh = true;
    record(0, &cur, &mut history);
    let mut radius = cur.x.norm();
    let mut failures = 0;
    let mut floor_hits = 0;
    let mut curvature = CURVATURE_PRIOR / span;
    for it in 1..=set.max_iterations {
        if converged(&cur.r) {
            if cur.full {
                return finish(
                    PlanStatus::Converged,
                    &cur,
                    Some(&j),
                    it - 1,
                    simulations,
                    history,
                );
            }
            // Accepted only at the planner's own tolerance.
            match shoot(&cur.x, base, &mut simulations) {
                Some(p) => cur = p,
                None => return diverged(&cur.x, it - 1, simulations, history),
            }
            if converged(&cur.r) {
                return finish(
                    PlanStatus::Converged,
                    &cur,
                    Some(&j),
                    it - 1,
                    simulations,
                    history,
                );
            }
        }
        let g = j.transpose() * cur.r;
        // A step that promises descent, with the decrease the linear model predicts.
        let step = dogleg(&j, &cur.r, &g, radius).and_then(|p| {
            let predicted = 0.5 * cur.r.norm_squared() - 0.5 * (cur.r + j * p).norm_squared();
            (predicted > 1e-30 * cur.r.norm_squared()).then_some((p, predicted))
        });
        let Some((p, predicted)) = step else {
            // No descent left: refresh a stale Jacobian once, else the goal is unreachable
            // from here.
            if !fresh {
                if let Some((pt, jn)) = jacobian(&cur.x, base, &mut simulations) {
                    (cur, j, fresh) = (pt, jn, true);
                    loose_jacobian = false;
                    continue;
                }
            }
            return finish(
                PlanStatus::GoalUnreachable,
                &cur,
                Some(&j),
                it - 1,
                simulations,
                history,
            );
        };
        // The residual the trial should leave: what the linear model predicts, or (a Newton
        // step predicts zero) the quadratic rate observed so far, at first |r|²/span.
        let now = resid_max(&cur.r);
        // A Jacobian from a loose slide is itself off by up to LOOSE_JACOBIAN (relative): its
        // Newton step leaves at least that fraction of the residual. Counted on cold starts
        // (the default guess and the restarts) only: a caller's guess keeps the rule it had
        // (Table 4.2's eight guesses take the same slides as before).
        let jacobian_error = if loose_jacobian && !warm {
            LOOSE_JACOBIAN * now
        } else {
            0.0
        };
        let expected = resid_max(&(cur.r + j * p))
            .max(curvature * now * now)
            .max(jacobian_error);
        let x_trial = cur.x + p;
        // With forward sensitivities every trial that is not expected to be the last brings
        // its own Jacobian (exact Newton steps, quadratic convergence), at the tolerance its
        // residual needs; the others, and every shot without them, are plain slides.
        // Its residual's error is the floor of the step after it: a hundredth of what that
        // step should leave, `curvature × expected²` (or of the goal tolerance).
        let next = (curvature * expected * expected).max(goal_tolerance);
        // A chord step from the trial on this Jacobian (fresh here, Broyden-updated by the
        // trial) leaves about `2 curvature × |r here| × expected`: the Jacobian's error over
        // the step times the step. When that already reaches the goal, the trial's own
        // Jacobian would be wasted: a plain slide at the planner's tolerance will do.
        let chord_finishes = fresh && 2.0 * curvature * now * expected <= goal_tolerance;
        let (trial, trial_j) = if forward && expected > 0.1 * goal_tolerance && !chord_finishes {
            match jacobian(&x_trial, tolerance_for(next), &mut simulations) {
                Some((t, jn)) => (Some(t), Some(jn)),
                None => (None, None),
            }
        } else {
            (shoot(&x_trial, base, &mut simulations), None)
        };
        let rho = match &trial {
            Some(t) => (0.5 * cur.r.norm_squared() - 0.5 * t.r.norm_squared()) / predicted,
            None => {
                failures += 1;
                if failures > 20 {
                    return diverged(&cur.x, it, simulations, history);
                }
                -1.0
            }
        };
        // Within a few tolerances of the goal, a trial at the planner's tolerance stepped on a
        // fresh Jacobian that still disappoints meets the slide's own step-control error (its
        // pose is not smooth in the velocity below that level), not the model's: after two,
        // stop (the planner retries on tighter slides) rather than shrink the radius away.
        if rho < 0.25
            && fresh
            && trial.as_ref().is_some_and(|t| t.full)
            && now <= NOISE_FLOOR * goal_tolerance
        {
            floor_hits += 1;
            if floor_hits >= 2 {
                return finish(
                    PlanStatus::GoalUnreachable,
                    &cur,
                    Some(&j),
                    it,
                    simulations,
                    history,
                );
            }
        }
        let pn = p.norm();
        if rho < 0.25 {
            radius = 0.25 * pn;
        } else if rho > 0.75 && pn >= 0.99 * radius {
            radius *= 2.0;
        }
        let accepted = rho > 1e-4;
        if let Some(t) = trial {
            match (accepted, trial_j) {
                (true, Some(jn)) => {
                    (j, fresh) = (jn, true);
                    loose_jacobian = !t.full;
                }
                _ => {
                    // Broyden's secant update (as in (4.48)), on every trial that gave a value.
                    broyden_update(&mut j, &p, &(t.r - cur.r));
                    fresh = false;
                }
            }
            if accepted {
                if now > 0.0 && t.full == cur.full {
                    curvature = (resid_max(&t.r) / (now * now)).clamp(1e-3 / span, 1e3 / span);
                }
                cur = t;
                record(it, &cur, &mut history);
            }
        }
        if converged(&cur.r) && cur.full {
            return finish(
                PlanStatus::Converged,
                &cur,
                Some(&j),
                it,
                simulations,
                history,
            );
        }
        if (rho < 0.25 || pn > 0.2 * cur.x.norm()) && !fresh {
            // The model disappointed, or the step was long: recompute the Jacobian here.
            let tol = if forward {
                tolerance_for(resid_max(&cur.r))
            } else {
                base
            };
            match jacobian(&cur.x, tol, &mut simulations) {
                Some((pt, jn)) => {
                    loose_jacobian = !pt.full;
                    (cur, j, fresh) = (pt, jn, true);
                }
                None => return diverged(&cur.x, it, simulations, history),
            }
        }
        if radius < 1e-13 * cur.x.norm().max(1e-30) {
            return finish(
                PlanStatus::GoalUnreachable,
                &cur,
                Some(&j),
                it,
                simulations,
                history,
            );
        }
    }
    finish(
        PlanStatus::MaxIterations,
        &cur,
        Some(&j),
        set.max_iterations,
        simulations,
        history,
    )
}

/// The residual's Jacobian in `w` (see the module docs) from the pose's Jacobian
/// `∂(X, Y, θ)_f/∂(Ẋ, Ẏ, θ̇)` at `x`: `S · J_v · ∂v/∂q · ∂q/∂w`.
fn to_w_jacobian(jv: &Matrix3<f64>, x: &Vector3<f64>, k: f64) -> Matrix3<f64> {
    let sm = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, k));
    let dv_dq = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, 1.0 / k));
    let n = x.norm();
    let wh = x / n;
    let dq_dw = (Matrix3::identity() - 0.5 * wh * wh.transpose()) / n.sqrt();
    sm * jv * dv_dq * dq_dw
}

/// The inverse of [`to_w_jacobian`]: `(I − ½ŵŵᵀ)⁻¹ = I + ŵŵᵀ`.
fn from_w_jacobian(jw: &Matrix3<f64>, x: &Vector3<f64>, k: f64) -> Matrix3<f64> {
    let s_inv = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, 1.0 / k));
    let dq_dv = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, k));
    let n = x.norm();
    let wh = x / n;
    let dw_dq = (Matrix3::identity() + wh * wh.transpose()) * n.sqrt();
    s_inv * jw * dw_dq * dq_dv
}

/// Powell's dogleg step for min |r + J p| subject to |p| ≤ radius (`None`: no descent).
fn dogleg(
    j: &Matrix3<f64>,
    r: &Vector3<f64>,
    g: &Vector3<f64>,
    radius: f64,
) -> Option<Vector3<f64>> {
    let gn = j
        .lu()
        .solve(&(-r))
        .filter(|p| p.iter().all(|v| v.is_finite()));
    if let Some(p) = gn {
        if p.norm() <= radius {
            return Some(p);
        }
    }
    let jg = j * g;
    let gg = g.norm_squared();
    if !(gg > 0.0) || !(jg.norm_squared() > 0.0) {
        return None;
    }
    let cauchy = -(gg / jg.norm_squared()) * g;
    if cauchy.norm() >= radius {
        return Some(-radius / g.norm() * g);
    }
    let Some(p) = gn else {
        return Some(cauchy);
    };
    // Point where the segment cauchy → p crosses the trust radius.
    let d = p - cauchy;
    let a = d.norm_squared();
    let b = 2.0 * cauchy.dot(&d);
    let c = cauchy.norm_squared() - radius * radius;
    let t = (-b + (b * b - 4.0 * a * c).max(0.0).sqrt()) / (2.0 * a);
    Some(cauchy + t.clamp(0.0, 1.0) * d)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dogleg_takes_the_newton_step_inside_the_region() {
        let j = Matrix3::new(2.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.5);
        let r = Vector3::new(1.0, -1.0, 0.5);
        let g = j.transpose() * r;
        let p = dogleg(&j, &r, &g, 10.0).unwrap();
        assert!((j * p + r).norm() < 1e-14);
        // A small radius: the step stays on the boundary and still descends.
        let p = dogleg(&j, &r, &g, 0.1).unwrap();
        assert!((p.norm() - 0.1).abs() < 1e-12);
        assert!((r + j * p).norm() < r.norm());
    }

    /// A residual orthogonal to the range of a singular Jacobian has no descent direction:
    /// the planner reports the goal as unreachable (a stationary point of ½|r|²).
    #[test]
    fn no_descent_is_detected() {
        let j = Matrix3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0);
        let r = Vector3::new(0.0, 0.0, 1.0);
        let g = j.transpose() * r;
        assert!(dogleg(&j, &r, &g, 1.0).is_none());
    }
}
