//! The stage-3 guidance law: the tilt to move to (at the actuators' rate) and hold such that
//! a point-mass model of the slide stops at the goal (see the module docs of
//! [`crate::stage3`]).

use super::{TiltActuators, TiltLimits};
use graspless_geometry::support::{PlatformMotion, Tilt};
use nalgebra::{Matrix2, Vector2};

/// The controller's point-mass model of the slide from the estimated state.
#[derive(Debug, Clone, Copy)]
pub(crate) struct SlideModel {
    /// The first platform's μ (identified while pushing).
    pub mu1: f64,
    /// The second platform's μ (estimated now).
    pub mu2: f64,
    /// Gravity (m/s²).
    pub g: f64,
    /// The boundary line's unit normal, towards the second platform.
    pub normal: Vector2<f64>,
    /// The line's offset: a point p is on the second platform when `normal · p ≥ offset`.
    pub offset: f64,
    /// The footprint's extent along the normal from the centre of mass: (behind, ahead) (m,
    /// behind ≤ 0 ≤ ahead).
    pub extent: (f64, f64),
    /// The actuators' limits.
    pub limits: TiltLimits,
    /// The largest pull as a share of μ₂ g.
    pub pull_share: f64,
    /// Where the second platform's tilt axes cross (world): the lever of its motion's
    /// rotating-frame terms.
    pub pivot: Vector2<f64>,
    /// The weight `w` (m/rad) of the change of tilt in [`Self::choose`]'s objective
    /// ([`super::TiltSettings::change_weight`]).
    pub change_weight: f64,
}

/// The model's time step (s).
const STEP: f64 = 0.01;
/// The model's longest prediction (steps): 30 s.
const HORIZON: usize = 3000;
/// Gauss–Newton iterations per tick (warm-started from the last tick's choice).
const ITERATIONS: usize = 2;

impl SlideModel {
    /// The share of the weight beyond the line of a footprint whose centre of mass is at `p`
    /// (linear in the distance over the footprint's extent).
    pub fn share(&self, p: Vector2<f64>) -> f64 {
        let d = self.normal.dot(&p) - self.offset;
        let (lo, hi) = self.extent;
        ((d + hi) / (hi - lo).max(1e-9)).clamp(0.0, 1.0)
    }

    /// The pull (m/s², world) the tilt's in-plane gravity `gt` gives the cells beyond the
    /// line at the share `f`: wholly beyond, `g_t`; straddling, only its component along the
    /// normal, scaled by `f` (the controller applies no torque, see [`Self::applied`]).
    fn pull(&self, gt: Vector2<f64>, f: f64) -> Vector2<f64> {
        if f >= 1.0 {
            gt
        } else {
            self.normal * (f * gt.dot(&self.normal))
        }
    }

    /// The tilt inside the limits nearest to `x` = (α, β): each angle within ±`max_tilt`, the
    /// pull at most `pull_share · μ₂ g`.
    pub fn project(&self, x: [f64; 2]) -> Tilt {
        let max = self.limits.max_tilt;
        let t = Tilt {
            alpha: x[0].clamp(-max, max),
            beta: x[1].clamp(-max, max),
        };
        let pull = t.in_plane_gravity(self.g).norm();
        let cap = self.pull_share * self.mu2 * self.g;
        if pull > cap {
            let k = cap / pull;
            Tilt {
                alpha: t.alpha * k,
                beta: t.beta * k,
            }
        } else {
            t
        }
    }

    /// Where the point mass at `p` moving with `v` stops when the actuators move from `now`
    /// (angles and rates) towards `target` through their profile and stay there (`None`: no stop within the
    /// horizon).
    pub fn stop(
        &self,
        p: Vector2<f64>,
        v: Vector2<f64>,
        now: TiltActuators,
        target: Tilt,
    ) -> Option<Vector2<f64>> {
        let (mut p, mut v, mut actuators) = (p, v, now);
        let mut tilt = actuators.tilt();
        let normal_part = self.applied(&target, Some(self.normal));
        // The tilt's in-plane gravity and normal factor, recomputed only when the tilt
        // changes: it holds once the actuators reach what they head for (most steps).
        let (mut trig_of, mut gt, mut nf) =
            (tilt, tilt.in_plane_gravity(self.g), tilt.normal_factor());
        for _ in 0..HORIZON {
            let speed = v.norm();
            if speed <= 1e-9 {
                return Some(p);
            }
            let f = self.share(p);
            // The actuators head for what the controller applies: before the line and
            // while straddling only the target's pull along the normal (see `applied`).
            let heading = if f >= 1.0 { target } else { normal_part };
            let before = actuators.rates();
            let next = actuators.step(&heading, &self.limits, STEP);
            if tilt != trig_of {
                (trig_of, gt, nf) = (tilt, tilt.in_plane_gravity(self.g), tilt.normal_factor());
            }
            let (mut mu, mut pull) = (self.mu1 * (1.0 - f), self.pull(gt, f));
            if f > 0.0 {
                // The platform's motion over the step (the actuators' rate and its change)
                // at the centre of mass: its normal load and in-plane terms on the share f.
                let after = actuators.rates();
                let motion = PlatformMotion {
                    tilt,
                    rate: after,
                    acceleration: [(after[0] - before[0]) / STEP, (after[1] - before[1]) / STEP],
                };
                if motion.is_still() {
                    mu += self.mu2 * f * nf;
                } else {
                    // `PlatformMotion::on_point` less the gravity known here.
                    let (frame, normal) = motion.frame_acceleration(p - self.pivot, v);
                    mu += self.mu2 * f * (nf - normal / self.g).max(0.0);
                    pull += frame * f;
                }
            }
            let a = pull - v * (self.g * mu / speed);
            // Stops within the step (friction beats the pull along the motion): close it.
            let along = a.dot(&v) / speed;
            if along < 0.0 && speed <= -along * STEP {
                return Some(p + v * (0.5 * speed / -along));
            }
            p += v * STEP + a * (0.5 * STEP * STEP);
            v += a * STEP;
            tilt = next;
        }
        None
    }

    /// Levenberg–Marquardt steps with backtracking on the target tilt x = (α, β) towards a
    /// predicted stop at `goal`, inside the limits, from `warm` (the last tick's choice): they
    /// minimise `|stop(x) − goal|² + w² |x − warm|²`, `w` = [`Self::change_weight`] (m/rad).
    ///
    /// The penalty on the change of tilt keeps the choice well posed as the part stops: the
    /// stop's sensitivity J to the tilt falls with the speed squared, and a plain
    /// Gauss–Newton step `−J⁺ r` then grows without bound on the residual r the model's and
    /// the estimate's errors leave (the command jumped to the pull's cap in the last ticks
    /// before the stop). With the penalty a step is at most `|r| / (2w)` whatever J and it
    /// goes to zero with J; as the accepted steps lower the objective, the change from the
    /// last tick stays below `|r(warm)| / w`: the command holds once the tilt can no longer
    /// move the stop.
    /// While J ≫ w (most of the slide) the steps are Gauss–Newton's, and since the penalty
    /// is on the change from the last tick, a steady choice still zeroes the residual.
    pub fn choose(
        &self,
        p: Vector2<f64>,
        v: Vector2<f64>,
        now: TiltActuators,
        warm: Tilt,
        goal: Vector2<f64>,
    ) -> Tilt {
        let r = |t: Tilt| self.stop(p, v, now, t).map(|s| s - goal);
        let w = self.change_weight;
        let anchor = Vector2::new(warm.alpha, warm.beta);
        // The penalised objective at x with its residual rx.
        let cost = |x: &Tilt, rx: &Vector2<f64>| {
            rx.norm_squared() + w * w * (Vector2::new(x.alpha, x.beta) - anchor).norm_squared()
        };
        let mut x = self.project([warm.alpha, warm.beta]);
        let Some(mut r0) = r(x) else {
            return Tilt::LEVEL;
        };
        let h = 1e-3 * self.limits.max_tilt;
        for _ in 0..ITERATIONS {
            if r0.norm() < 1e-6 {
                break;
            }
            // Finite differences of the stop (the model is cheap; the projection is not
            // differentiated).
            let col = |da: f64, db: f64| {
                let y = Tilt {
                    alpha: x.alpha + da,
                    beta: x.beta + db,
                };
                r(y).map(|ry| (ry - r0) / h)
            };
            let (Some(c0), Some(c1)) = (col(h, 0.0), col(0.0, h)) else {
                break;
            };
            let j = Matrix2::from_columns(&[c0, c1]);
            let jt = j.transpose();
            let jtj = jt * j;
            let damping = w * w + 1e-6 * jtj.trace().max(1e-12);
            let Some(inv) = (jtj + Matrix2::identity() * damping).try_inverse() else {
                break;
            };
            let off = Vector2::new(x.alpha, x.beta) - anchor;
            let d = -(inv * (jt * r0 + off * (w * w)));
            let mut accepted = false;
            let mut step = 1.0;
            let before = cost(&x, &r0);
            for _ in 0..4 {
                let y = self.project([x.alpha + step * d[0], x.beta + step * d[1]]);
                if let Some(ry) = r(y) {
                    if cost(&y, &ry) < before {
                        (x, r0, accepted) = (y, ry, true);
                        break;
                    }
                }
                step *= 0.5;
            }
            if !accepted {
                break;
            }
        }
        x
    }

    /// What the controller applies of a target: wholly on the second platform, the target.
    /// Before the line (`lever` the line's normal) and while the part straddles it (`lever`
    /// towards the centroid of the cells beyond it), only the target's pull along the lever,
    /// which has no torque about the centre of mass: the release made the orientation right,
    /// the tilt leaves the spin alone.
    pub fn applied(&self, target: &Tilt, lever: Option<Vector2<f64>>) -> Tilt {
        let Some(l) = lever else {
            return *target;
        };
        let gt = target.in_plane_gravity(self.g);
        Tilt::for_pull(l * gt.dot(&l), self.g).unwrap_or(Tilt::LEVEL)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn model(max_tilt: f64) -> SlideModel {
        SlideModel {
            mu1: 0.1,
            mu2: 0.1,
            g: 9.8,
            normal: Vector2::new(1.0, 0.0),
            offset: -1.0,
            extent: (-0.03, 0.03),
            limits: TiltLimits {
                max_tilt,
                ..TiltLimits::default()
            },
            pull_share: 0.8,
            // The tilt axes cross halfway along the slide: the platform's motion acts.
            pivot: Vector2::new(0.07, 0.0),
            change_weight: super::super::TiltSettings::default().change_weight,
        }
    }

    #[test]
    fn level_stop_is_the_closed_form() {
        let m = model(0.05);
        let v = 0.5;
        let s = m
            .stop(
                Vector2::zeros(),
                Vector2::new(v, 0.0),
                TiltActuators::default(),
                Tilt::LEVEL,
            )
            .unwrap();
        let d = v * v / (2.0 * 0.1 * 9.8);
        assert!(
            (s.x - d).abs() < 1e-3 * d && s.y.abs() < 1e-12,
            "{s} vs {d}"
        );
    }

    #[test]
    fn the_choice_reaches_a_reachable_goal_and_stays_in_the_limits() {
        let m = model(0.05);
        let (p, v) = (Vector2::zeros(), Vector2::new(0.5, 0.0));
        let goal = Vector2::new(0.14, 0.01);
        let mut t = Tilt::LEVEL;
        for _ in 0..5 {
            t = m.choose(p, v, TiltActuators::default(), t, goal);
        }
        let s = m.stop(p, v, TiltActuators::default(), t).unwrap();
        assert!((s - goal).norm() < 1e-4, "{s} {t:?}");
        assert!(t.magnitude() <= 0.05);
        // Farther than the largest pull allows: the pull is capped.
        let t = m.choose(
            p,
            v,
            TiltActuators::default(),
            Tilt::LEVEL,
            Vector2::new(5.0, 0.0),
        );
        assert!(t.in_plane_gravity(9.8).norm() <= 0.8 * 0.1 * 9.8 * (1.0 + 1e-12));
        assert!(t.beta > 0.0);
    }

    /// As the part stops the tilt loses its hold on the stop (here 2 cm/s, the stop 0.2 mm
    /// ahead, the goal 0.36 mm from it): the choice moves the tilt towards the goal by at
    /// most the miss over the change weight, where the plain Gauss–Newton step (weight 0)
    /// jumps to the pull's cap.
    #[test]
    fn the_choice_holds_as_the_part_stops() {
        let m = model(0.05);
        let (p, v) = (Vector2::zeros(), Vector2::new(0.02, 0.0));
        let warm = Tilt {
            alpha: 0.002,
            beta: -0.003,
        };
        let now = TiltActuators::at_rest(warm);
        let s = m.stop(p, v, now, warm).unwrap();
        let goal = s + Vector2::new(3e-4, 2e-4);
        let miss = (s - goal).norm();
        let change = |t: Tilt| (t.alpha - warm.alpha).hypot(t.beta - warm.beta);
        let t = m.choose(p, v, now, warm, goal);
        let after = m.stop(p, v, now, t).unwrap();
        eprintln!(
            "change {:.3e} rad (bound {:.3e}), miss {miss:.3e} → {:.3e} m",
            change(t),
            miss / m.change_weight,
            (after - goal).norm()
        );
        assert!(change(t) <= miss / m.change_weight, "{t:?}");
        assert!((after - goal).norm() < miss);
        let plain = SlideModel {
            change_weight: 0.0,
            ..m
        }
        .choose(p, v, now, warm, goal);
        eprintln!("plain Gauss–Newton: change {:.3e} rad", change(plain));
        assert!(change(plain) > 0.03, "{plain:?}");
    }
}
