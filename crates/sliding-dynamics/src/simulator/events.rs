//! Events on a slide from the integrator's dense output: the state at a fixed time
//! (eq. 4.27) and the time at which the thesis's stop measure falls to ε (eq. 4.21).

use super::{SlideSimulator, LN_S, TIME};
use crate::ode::Dense;
use crate::{SlideState, SlidingBody, SlidingError};
use graspless_core_types::{ensure_finite, Pose2, Twist2};

impl<B: SlidingBody + ?Sized> SlideSimulator<'_, B> {
    /// The state `time` seconds after release (the fixed-duration initial value problem
    /// (4.27)–(4.28) of the thesis's shooting methods). After the stop the part stays put.
    pub fn state_at(
        &self,
        start: &Pose2,
        velocity: &Twist2,
        time: f64,
    ) -> Result<SlideState, SlidingError> {
        let time = ensure_finite("time", time)?;
        let (sc, y0) = self.prepare(start, velocity)?;
        let Some(sc) = sc else {
            return Ok(SlideState {
                time,
                pose: *start,
                velocity: Twist2::ZERO,
                stopped: true,
                overrun: time.max(0.0),
                overrun_velocity: Twist2::ZERO,
            });
        };
        if time <= 0.0 {
            return Ok(SlideState {
                time,
                pose: *start,
                velocity: *velocity,
                stopped: false,
                overrun: 0.0,
                overrun_velocity: Twist2::ZERO,
            });
        }
        let target = time / sc.time;
        let mut hit = None;
        let end = self.run(&sc, y0, |_, y_new, dense| {
            if y_new[TIME] >= target {
                let th = solve_dense(dense, |z| z[TIME] - target);
                hit = Some(dense.eval(th));
                true
            } else {
                false
            }
        })?;
        if let Some(z) = hit {
            let s = self.sample(&sc, &z);
            return Ok(SlideState {
                time,
                pose: s.pose,
                velocity: s.velocity,
                stopped: false,
                overrun: 0.0,
                overrun_velocity: Twist2::ZERO,
            });
        }
        // Inside the analytic closing (or after the stop): constant deceleration.
        let (pose_f, t_f) = self.close(&sc, &end.y, &end.f);
        let c = self.sample(&sc, &end.y);
        let remaining = (t_f - c.time).max(0.0);
        if time >= t_f || remaining == 0.0 {
            let back = if remaining > 0.0 {
                (t_f - time) / remaining
            } else {
                0.0
            };
            return Ok(SlideState {
                time,
                pose: pose_f,
                velocity: Twist2::ZERO,
                stopped: true,
                overrun: (time - t_f).max(0.0),
                overrun_velocity: Twist2::new(
                    c.velocity.vx * back,
                    c.velocity.vy * back,
                    c.velocity.omega * back,
                ),
            });
        }
        let left = (t_f - time) / remaining; // fraction of the closing speed left
        let travelled = 1.0 - left * left; // fraction of the closing displacement done
        let lerp = |a: f64, b: f64| a + (b - a) * travelled;
        Ok(SlideState {
            time,
            pose: Pose2::new(
                lerp(c.pose.x, pose_f.x),
                lerp(c.pose.y, pose_f.y),
                lerp(c.pose.theta, pose_f.theta),
            ),
            velocity: Twist2::new(
                c.velocity.vx * left,
                c.velocity.vy * left,
                c.velocity.omega * left,
            ),
            stopped: false,
            overrun: 0.0,
            overrun_velocity: Twist2::ZERO,
        })
    }

    /// The first time at which the thesis's stop measure
    /// `v_f = sqrt(Ẋ² + Ẏ² + θ̇²)` (eq. 4.20, mixed units) falls to `epsilon` (eq. 4.21).
    pub fn time_to_speed(
        &self,
        start: &Pose2,
        velocity: &Twist2,
        epsilon: f64,
    ) -> Result<f64, SlidingError> {
        if !(epsilon.is_finite() && epsilon > 0.0) {
            return Err(SlidingError::setting(
                "epsilon",
                format!("must be finite and positive, got {epsilon}"),
            ));
        }
        let (sc, y0) = self.prepare(start, velocity)?;
        let Some(sc) = sc else {
            return Ok(0.0);
        };
        let k = self.props.gyration_radius;
        let vf = |z: &[f64]| {
            let n = (z[3] * z[3] + z[4] * z[4] + z[5] * z[5]).sqrt();
            sc.s0 * z[LN_S].exp() * (z[3] * z[3] + z[4] * z[4] + (z[5] / k).powi(2)).sqrt() / n
        };
        if vf(&y0) <= epsilon {
            return Ok(0.0);
        }
        let mut hit = None;
        let end = self.run(&sc, y0, |_, y_new, dense| {
            if vf(y_new) <= epsilon {
                let th = solve_dense(dense, |z| epsilon - vf(z));
                hit = Some(dense.eval_component(TIME, th) * sc.time);
                true
            } else {
                false
            }
        })?;
        if let Some(t) = hit {
            return Ok(t);
        }
        let (_, t_f) = self.close(&sc, &end.y, &end.f);
        let t_c = end.y[TIME] * sc.time;
        let v_c = vf(&end.y);
        Ok(t_c + (t_f - t_c) * (1.0 - epsilon / v_c).max(0.0))
    }
}

/// The fraction θ ∈ [0, 1] of a step where `g(dense(θ))` changes sign from ≤ 0 to > 0
/// (bisection; `g(dense(1)) ≥ 0` is assumed).
pub(super) fn solve_dense<const N: usize>(dense: &Dense<N>, g: impl Fn(&[f64; N]) -> f64) -> f64 {
    let (mut lo, mut hi) = (0.0, 1.0);
    if g(&dense.eval(lo)) >= 0.0 {
        return 0.0;
    }
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if g(&dense.eval(mid)) >= 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
        if hi - lo < 1e-15 {
            break;
        }
    }
    hi
}
