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

use super::guess::{from_w, to_w};
use super::{broyden_update, PlanIterate, PlanStatus, ReleasePlanner, SolverOutcome};
use crate::SlidingBody;
use graspless_core_types::{Pose2, Twist2};
use nalgebra::{Matrix3, Vector3};

struct Point {
    x: Vector3<f64>,
    r: Vector3<f64>,
    pose: Pose2,
    time: f64,
}

pub(super) fn solve<B: SlidingBody + ?Sized>(
    planner: &ReleasePlanner<'_, B>,
    start: &Pose2,
    goal: &Pose2,
    guess: Twist2,
) -> SolverOutcome {
    let set = planner.settings();
    let sim = planner.simulator();
    let k = sim.mass_properties().gyration_radius;
    let velocity_of = |x: &Vector3<f64>| {
        let q = from_w(&[x[0], x[1], x[2]]);
        Twist2::new(q[0], q[1], q[2] / k)
    };
    let residual = |p: &Pose2| Vector3::new(p.x - goal.x, p.y - goal.y, k * (p.theta - goal.theta));
    let mut simulations = 0;
    // One slide: the residual at x.
    let shoot = |x: &Vector3<f64>, sims: &mut usize| -> Option<Point> {
        *sims += 1;
        let (pose, time) = sim.final_pose(start, &velocity_of(x)).ok()?;
        let r = residual(&pose);
        r.iter().all(|v| v.is_finite()).then_some(Point {
            x: *x,
            r,
            pose,
            time,
        })
    };
    // Four slides: the residual and its Jacobian at x.
    let jacobian = |x: &Vector3<f64>, sims: &mut usize| -> Option<(Point, Matrix3<f64>)> {
        *sims += 4;
        let s = sim
            .final_pose_sensitivity(start, &velocity_of(x), set.difference_step)
            .ok()?;
        let jp = Matrix3::from_fn(|i, j| s.jacobian[i][j]);
        let sm = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, k));
        let dv_dq = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, 1.0 / k));
        let n = x.norm();
        let wh = x / n;
        let dq_dw = (Matrix3::identity() - 0.5 * wh * wh.transpose()) / n.sqrt();
        let j = sm * jp * dv_dq * dq_dw;
        let r = residual(&s.final_pose);
        (r.iter().all(|v| v.is_finite()) && j.iter().all(|v| v.is_finite())).then_some((
            Point {
                x: *x,
                r,
                pose: s.final_pose,
                time: s.travel_time,
            },
            j,
        ))
    };
    let converged = |r: &Vector3<f64>| {
        r[0].abs() <= set.position_tolerance
            && r[1].abs() <= set.position_tolerance
            && r[2].abs() <= k * set.angle_tolerance
    };
    let resid_max = |r: &Vector3<f64>| r[0].abs().max(r[1].abs()).max((r[2] / k).abs());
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
    let finish = |status, x: &Vector3<f64>, iterations, simulations, history| SolverOutcome {
        status,
        velocity: velocity_of(x),
        iterations,
        simulations,
        shooting_residual: None,
        history,
    };

    let q0 = [guess.vx, guess.vy, k * guess.omega];
    let mut x0 = Vector3::from(to_w(&q0));
    if x0.norm() == 0.0 || !x0.iter().all(|v| v.is_finite()) {
        x0 = Vector3::new(1e-6, 0.0, 0.0);
    }
    let Some((mut cur, mut j)) = jacobian(&x0, &mut simulations) else {
        return finish(PlanStatus::Diverged, &x0, 0, simulations, history);
    };
    let mut fresh = true;
    record(0, &cur, &mut history);
    let mut radius = cur.x.norm();
    let mut failures = 0;
    for it in 1..=set.max_iterations {
        if converged(&cur.r) {
            return finish(PlanStatus::Converged, &cur.x, it - 1, simulations, history);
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
                if let Some((pt, jn)) = jacobian(&cur.x, &mut simulations) {
                    (cur, j, fresh) = (pt, jn, true);
                    continue;
                }
            }
            return finish(
                PlanStatus::GoalUnreachable,
                &cur.x,
                it - 1,
                simulations,
                history,
            );
        };
        let trial = shoot(&(cur.x + p), &mut simulations);
        let rho = match &trial {
            Some(t) => (0.5 * cur.r.norm_squared() - 0.5 * t.r.norm_squared()) / predicted,
            None => {
                failures += 1;
                if failures > 20 {
                    return finish(PlanStatus::Diverged, &cur.x, it, simulations, history);
                }
                -1.0
            }
        };
        let pn = p.norm();
        if rho < 0.25 {
            radius = 0.25 * pn;
        } else if rho > 0.75 && pn >= 0.99 * radius {
            radius *= 2.0;
        }
        let accepted = rho > 1e-4;
        if let Some(t) = trial {
            // Broyden's secant update (as in (4.48)), on every trial that gave a value.
            broyden_update(&mut j, &p, &(t.r - cur.r));
            fresh = false;
            if accepted {
                cur = t;
                record(it, &cur, &mut history);
            }
        }
        if converged(&cur.r) {
            return finish(PlanStatus::Converged, &cur.x, it, simulations, history);
        }
        if (rho < 0.25 || pn > 0.2 * cur.x.norm()) && !fresh {
            // The model disappointed, or the step was long: recompute the Jacobian here.
            match jacobian(&cur.x, &mut simulations) {
                Some((pt, jn)) => (cur, j, fresh) = (pt, jn, true),
                None => return finish(PlanStatus::Diverged, &cur.x, it, simulations, history),
            }
        }
        if radius < 1e-13 * cur.x.norm().max(1e-30) {
            return finish(
                PlanStatus::GoalUnreachable,
                &cur.x,
                it,
                simulations,
                history,
            );
        }
    }
    finish(
        PlanStatus::MaxIterations,
        &cur.x,
        set.max_iterations,
        simulations,
        history,
    )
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
