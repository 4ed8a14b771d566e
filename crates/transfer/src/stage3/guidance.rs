//! The stage-3 guidance law: the tilt to move to (at the actuators' rate) and hold such that
//! a point-mass model of the slide stops at the goal (see the module docs of
//! [`crate::stage3`]).

use super::{TiltActuators, TiltLimits};
use graspless_geometry::support::{PlatformMotion, Tilt};
use nalgebra::{Matrix2, SMatrix, SVector, Vector2};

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

/// The hedged choice of [`SlideModel::choose_hedged`]: the target now and each friction
/// scenario's target once the camera tells the scenarios apart.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Hedge {
    /// What the actuators head for now.
    pub first: Tilt,
    /// The recourse if μ₂ is the lower scenario.
    pub low: Tilt,
    /// The recourse if μ₂ is the higher scenario.
    pub high: Tilt,
}

impl Hedge {
    /// All level.
    pub fn level() -> Self {
        Self::all(Tilt::LEVEL)
    }

    /// All `t`.
    pub fn all(t: Tilt) -> Self {
        Self {
            first: t,
            low: t,
            high: t,
        }
    }
}

/// The model's time step (s).
const STEP: f64 = 0.01;
/// The model's longest prediction (steps): 30 s.
const HORIZON: usize = 3000;
/// Gauss–Newton iterations per tick (warm-started from the last tick's choice).
const ITERATIONS: usize = 2;
/// The hedged choice's iterations per tick (warm-started from the last tick's).
const HEDGED_ITERATIONS: usize = 1;

impl SlideModel {
    /// The model steps in `time` (s), at least one.
    pub fn steps(time: f64) -> usize {
        ((time / STEP).round() as usize).max(1)
    }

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
        self.stop_switching(p, v, now, target, HORIZON, target)
    }

    /// [`Self::stop`] with the actuators heading for `first` for `switch` model steps and
    /// for `then` after them.
    pub fn stop_switching(
        &self,
        p: Vector2<f64>,
        v: Vector2<f64>,
        now: TiltActuators,
        first: Tilt,
        switch: usize,
        then: Tilt,
    ) -> Option<Vector2<f64>> {
        let (mut p, mut v, mut actuators) = (p, v, now);
        let mut tilt = actuators.tilt();
        let mut target = first;
        let mut normal_part = self.applied(&target, Some(self.normal));
        // The tilt's in-plane gravity and normal factor, recomputed only when the tilt
        // changes: it holds once the actuators reach what they head for (most steps).
        let (mut trig_of, mut gt, mut nf) =
            (tilt, tilt.in_plane_gravity(self.g), tilt.normal_factor());
        for step in 0..HORIZON {
            if step == switch {
                target = then;
                normal_part = self.applied(&target, Some(self.normal));
            }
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

    /// The hedged choice: a first target `first` the actuators head for during `switch`
    /// model steps, then, for each of the two friction scenarios μ̂₂ ∓ `sigma`, the target
    /// that scenario moves to once the camera has told it apart (`low`, `high`). Minimises
    /// the two scenarios' predicted misses squared plus `w²` times the first target's
    /// change from the last tick and the recourses' departures from the first target
    /// squared (Levenberg–Marquardt as in [`Self::choose`], one iteration a tick). The first
    /// target moves towards the scenarios' targets by the penalties' balance, and only
    /// while a scenario still misses (by more than 1 µm): once both reach the goal with
    /// their recourse the choice holds, so the tilt applied changes when the estimate
    /// makes one scenario's goal unreachable from it, not with every change of μ̂₂.
    #[allow(clippy::too_many_arguments)]
    pub fn choose_hedged(
        &self,
        p: Vector2<f64>,
        v: Vector2<f64>,
        now: TiltActuators,
        warm: Hedge,
        goal: Vector2<f64>,
        sigma: f64,
        switch: usize,
    ) -> Hedge {
        let lo = SlideModel {
            mu2: (self.mu2 - sigma).max(1e-3),
            ..*self
        };
        let hi = SlideModel {
            mu2: self.mu2 + sigma,
            ..*self
        };
        let w = self.change_weight;
        let anchor = Vector2::new(warm.first.alpha, warm.first.beta);
        let vec = |t: &Tilt| Vector2::new(t.alpha, t.beta);
        let tilt = |x: Vector2<f64>| Tilt {
            alpha: x[0],
            beta: x[1],
        };
        // The residuals: the two misses and the three penalties.
        let residual = |h: &Hedge| -> Option<SVector<f64, 10>> {
            let rl = lo.stop_switching(p, v, now, h.first, switch, h.low)? - goal;
            let rh = hi.stop_switching(p, v, now, h.first, switch, h.high)? - goal;
            let f = vec(&h.first);
            let a = (f - anchor) * w;
            let b = (vec(&h.low) - f) * w;
            let c = (vec(&h.high) - f) * w;
            Some(SVector::<f64, 10>::from_column_slice(&[
                rl.x, rl.y, rh.x, rh.y, a.x, a.y, b.x, b.y, c.x, c.y,
            ]))
        };
        let project = |h: &Hedge| Hedge {
            first: self.project([h.first.alpha, h.first.beta]),
            low: self.project([h.low.alpha, h.low.beta]),
            high: self.project([h.high.alpha, h.high.beta]),
        };
        let mut x = project(&warm);
        let Some(mut r0) = residual(&x) else {
            return Hedge::level();
        };
        let h = 1e-3 * self.limits.max_tilt;
        for _ in 0..HEDGED_ITERATIONS {
            if r0.rows(0, 4).norm() < 1e-6 {
                break;
            }
            let mut j = SMatrix::<f64, 10, 6>::zeros();
            // Finite differences of the misses: the first target moves both, each recourse
            // its own scenario's.
            for k in 0..2 {
                let mut d = Vector2::zeros();
                d[k] = h;
                let f = tilt(vec(&x.first) + d);
                let rl = lo.stop_switching(p, v, now, f, switch, x.low);
                let rh = hi.stop_switching(p, v, now, f, switch, x.high);
                let l = tilt(vec(&x.low) + d);
                let rl2 = lo.stop_switching(p, v, now, x.first, switch, l);
                let g = tilt(vec(&x.high) + d);
                let rh2 = hi.stop_switching(p, v, now, x.first, switch, g);
                let (Some(rl), Some(rh), Some(rl2), Some(rh2)) = (rl, rh, rl2, rh2) else {
                    return x;
                };
                let (rl, rh, rl2, rh2) = (rl - goal, rh - goal, rl2 - goal, rh2 - goal);
                for i in 0..2 {
                    j[(i, k)] = (rl[i] - r0[i]) / h;
                    j[(2 + i, k)] = (rh[i] - r0[2 + i]) / h;
                    j[(i, 2 + k)] = (rl2[i] - r0[i]) / h;
                    j[(2 + i, 4 + k)] = (rh2[i] - r0[2 + i]) / h;
                }
                // The penalties (linear).
                j[(4 + k, k)] = w;
                j[(6 + k, k)] = -w;
                j[(6 + k, 2 + k)] = w;
                j[(8 + k, k)] = -w;
                j[(8 + k, 4 + k)] = w;
            }
            let jt = j.transpose();
            let jtj = jt * j;
            let damping = 1e-6 * jtj.trace().max(1e-12);
            let Some(inv) = (jtj + SMatrix::<f64, 6, 6>::identity() * damping).try_inverse() else {
                break;
            };
            let d = -(inv * (jt * r0));
            let before = r0.norm_squared();
            let mut accepted = false;
            let mut step = 1.0;
            for _ in 0..4 {
                let y = project(&Hedge {
                    first: tilt(vec(&x.first) + Vector2::new(d[0], d[1]) * step),
                    low: tilt(vec(&x.low) + Vector2::new(d[2], d[3]) * step),
                    high: tilt(vec(&x.high) + Vector2::new(d[4], d[5]) * step),
                });
                if let Some(ry) = residual(&y) {
                    if ry.norm_squared() < before {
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

    /// The hedged choice: each friction scenario's stop, with the shared first target for
    /// the recourse time and its own after, reaches a goal both can reach; with σ 0 the
    /// scenarios are one.
    #[test]
    fn the_hedged_choice_reaches_a_reachable_goal_in_both_scenarios() {
        let m = model(0.05);
        let (p, v, now) = (
            Vector2::zeros(),
            Vector2::new(0.5, 0.0),
            TiltActuators::default(),
        );
        let goal = Vector2::new(0.14, 0.01);
        let (sigma, switch) = (0.005, 3);
        // Ticks of one iteration each, warm-started, as in the loop.
        let mut h = Hedge::level();
        for _ in 0..20 {
            h = m.choose_hedged(p, v, now, h, goal, sigma, switch);
        }
        for (mu2, then) in [(0.1 - sigma, h.low), (0.1 + sigma, h.high)] {
            let s = SlideModel { mu2, ..m }
                .stop_switching(p, v, now, h.first, switch, then)
                .unwrap();
            assert!((s - goal).norm() < 1e-4, "{mu2}: {s} {h:?}");
        }
        // The scenarios need opposite corrections: the lower friction less pull along x.
        assert!(h.low.beta < h.high.beta, "{h:?}");
        assert!(h.first.magnitude() <= 0.05);
        // σ 0: the scenarios are one, their recourses the same tilt, and it reaches the goal.
        let mut one = Hedge::level();
        for _ in 0..20 {
            one = m.choose_hedged(p, v, now, one, goal, 0.0, switch);
        }
        let apart = (one.low.alpha - one.high.alpha).hypot(one.low.beta - one.high.beta);
        assert!(apart < 1e-12, "{one:?}");
        let s = m
            .stop_switching(p, v, now, one.first, switch, one.low)
            .unwrap();
        assert!((s - goal).norm() < 1e-4, "{s} {one:?}");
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
