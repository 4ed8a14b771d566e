//! The scaled free-sliding dynamics in the dissipation time (see [`super`]): the initial
//! scaling, the right-hand side, the Dormand–Prince step loop and the analytic closing.

use super::{SlideSimulator, LN_S, M, MAX_SPEED, TIME};
use crate::body::finite_twist;
use crate::ode::{Dense, Dopri5};
use crate::{
    FinalMotion, FinalMotionKind, IntegrationStats, SlideSample, SlidingBody, SlidingError,
};
use graspless_core_types::{Pose2, Twist2};
use std::cell::Cell;

/// Scales of one run (see the module docs).
#[derive(Debug, Clone, Copy)]
pub(super) struct Scales {
    /// Release speed s₀ = |(Ẋ, Ẏ, kθ̇)| (m/s).
    pub(super) s0: f64,
    /// Length unit s₀²/(μg) (m).
    pub(super) length: f64,
    /// Time unit s₀/(μg) (s).
    pub(super) time: f64,
    /// The release pose.
    pub(super) start: Pose2,
}

/// The end of one integration.
pub(super) struct RunEnd<const N: usize> {
    pub(super) y: [f64; N],
    pub(super) f: [f64; N],
    pub(super) stats: IntegrationStats,
}

impl<B: SlidingBody + ?Sized> SlideSimulator<'_, B> {
    /// Validates the release and builds the scaled initial state (`None` scales: at rest).
    pub(super) fn prepare(
        &self,
        start: &Pose2,
        velocity: &Twist2,
    ) -> Result<(Option<Scales>, [f64; M]), SlidingError> {
        start.validate()?;
        finite_twist("release velocity", velocity)?;
        let k = self.props.gyration_radius;
        let q = [velocity.vx, velocity.vy, k * velocity.omega];
        let s0 = norm3(&q);
        if !(s0.is_finite() && s0 <= MAX_SPEED) {
            return Err(SlidingError::SpeedTooLarge {
                speed: s0,
                max: MAX_SPEED,
            });
        }
        let mut y0 = [0.0; M];
        if s0 == 0.0 || s0 * s0 / self.support.deceleration() == 0.0 {
            return Ok((None, y0));
        }
        y0[3] = q[0] / s0;
        y0[4] = q[1] / s0;
        y0[5] = q[2] / s0;
        let mug = self.support.deceleration();
        Ok((
            Some(Scales {
                s0,
                length: s0 * s0 / mug,
                time: s0 / mug,
                start: *start,
            }),
            y0,
        ))
    }

    /// Scaled friction acceleration ã = (F_X/m, F_Y/m, k T/I₀)/(μg) for the unit scaled
    /// world-frame twist direction `u` at `pose` (the position matters on a support whose
    /// friction varies over the plane).
    #[inline]
    pub(super) fn accel(&self, u: [f64; 3], pose: &Pose2, bad: &Cell<Option<Twist2>>) -> [f64; 3] {
        let k = self.props.gyration_radius;
        let rot = Pose2::new(0.0, 0.0, pose.theta);
        let body = Twist2::new(u[0], u[1], u[2] / k).world_to_body(&rot);
        let w = self
            .body
            .support_load(pose, &body, &self.support)
            .body_to_world(&rot);
        let a = self.scale_load(&w);
        if !(a[0].is_finite() && a[1].is_finite() && a[2].is_finite()) {
            bad.set(Some(body));
            return [0.0; 3];
        }
        a
    }

    /// A world-frame support wrench in the scaled units of ã: `(F_X/m, F_Y/m, k T/I₀)/(μg)`.
    #[inline]
    pub(super) fn scale_load(&self, w: &graspless_core_types::Wrench2) -> [f64; 3] {
        let k = self.props.gyration_radius;
        let mug = self.support.deceleration();
        [
            w.fx / (self.props.mass() * mug),
            w.fy / (self.props.mass() * mug),
            k * w.torque / (self.props.inertia() * mug),
        ]
    }

    /// The scaled right-hand side of one trajectory.
    #[inline]
    pub(super) fn rhs_member(
        &self,
        sc: &Scales,
        y: &[f64],
        out: &mut [f64],
        bad: &Cell<Option<Twist2>>,
    ) {
        let sigma = y[LN_S].exp();
        let n = (y[3] * y[3] + y[4] * y[4] + y[5] * y[5]).sqrt();
        let u = [y[3] / n, y[4] / n, y[5] / n];
        let a = self.accel(u, &self.pose_of(sc, y), bad);
        let dot = u[0] * a[0] + u[1] * a[1] + u[2] * a[2];
        let s2 = sigma * sigma;
        for i in 0..3 {
            out[i] = s2 * u[i];
            out[3 + i] = a[i] - dot * u[i];
        }
        out[LN_S] = dot;
        out[TIME] = sigma;
    }

    /// Integrates a bundle of `N / 8` scaled trajectories on the first one's steps until the
    /// first has slowed to the closing speed ratio or `observe` returns `true`.
    pub(super) fn run<const N: usize>(
        &self,
        sc: &Scales,
        y0: [f64; N],
        observe: impl FnMut(&[f64; N], &[f64; N], &Dense<N>) -> bool,
    ) -> Result<RunEnd<N>, SlidingError> {
        let members = N / M;
        let rhs = |y: &[f64; N], bad: &Cell<Option<Twist2>>| {
            let mut out = [0.0; N];
            for m in 0..members {
                let o = m * M;
                self.rhs_member(sc, &y[o..o + M], &mut out[o..o + M], bad);
            }
            out
        };
        self.run_with(sc, y0, rhs, members, members, observe)
    }

    /// Integrates `y' = rhs(y)` whose first 8 components are one scaled trajectory (the step
    /// control sees only those) until it has slowed to the closing speed ratio or `observe`
    /// returns `true`. The twist directions of the first `normalized` blocks of 8 are
    /// renormalised after each step; `loads` support loads are counted per evaluation.
    pub(super) fn run_with<const N: usize>(
        &self,
        sc: &Scales,
        y0: [f64; N],
        rhs: impl Fn(&[f64; N], &Cell<Option<Twist2>>) -> [f64; N],
        normalized: usize,
        loads: usize,
        mut observe: impl FnMut(&[f64; N], &[f64; N], &Dense<N>) -> bool,
    ) -> Result<RunEnd<N>, SlidingError> {
        let bad = Cell::new(None);
        let mut ode = Dopri5::new(|y: &[f64; N]| rhs(y, &bad), M, self.settings.tolerance);
        let ln_stop = self.settings.closing_speed_ratio.ln();
        let mut stats = IntegrationStats::default();
        let mut y = y0;
        let mut f = ode.rhs(&y);
        let nonfinite = |b: &Cell<Option<Twist2>>| {
            b.get().map(|t| SlidingError::NonFiniteLoad {
                vx: t.vx,
                vy: t.vy,
                omega: t.omega,
            })
        };
        if let Some(e) = nonfinite(&bad) {
            return Err(e);
        }
        let mut h = self
            .settings
            .fixed_step
            .unwrap_or(0.05 * (self.settings.tolerance / 1e-10).powf(0.2));
        let h_max = 4.0;
        // Goal-oriented error weights. The scaled angle kθ/L is measured in units of L/k rad:
        // weight it by k/L so that the orientation is as accurate in radians as the position
        // is in metres. An error δ in the direction û or in ln s moves the rest of the slide
        // by about σ² δ in place (σ² L δ m, σ² (L/k) δ rad), so their weights carry the same
        // k/L and, late in the slide (σ small), may grow as 1/σ², up to a relative 1e-6 (the
        // time, moved by σ δ, keeps that much). Above τ = 1e-10 the steps are long enough
        // for the embedded estimate of the direction's error to fall behind its effect on
        // the orientation (a direction weight of 1 leaves 6.5 τ on the step part's Table 4.1
        // slide at 1e-6, 0.5 leaves 1.2 τ): its weight falls as (1e-10/τ)^0.1 there.
        let tol = self.settings.tolerance;
        let w_angle = (self.props.gyration_radius / sc.length).clamp(1e-3, 1.0);
        let w_direction = w_angle * (1e-10 / tol).min(1.0).powf(0.1);
        let loose_max = (1e-6 / tol).max(1.0);
        let mut budget = self.settings.max_steps;
        // The label of the load's smooth piece at the step's start (see `piece_at`),
        // and whether the step being tried was cut to end on a crossing.
        let locate = self.settings.fixed_step.is_none();
        let mut piece = if locate { self.piece_at(sc, &y) } else { None };
        let mut cut = false;
        while y[LN_S] > ln_stop {
            if budget == 0 || !(h > 1e-12) {
                // A dissipative load keeps every scaled equation bounded, so neither can
                // happen short of a load that does not brake the part.
                return Err(SlidingError::DidNotStop {
                    max_steps: self.settings.max_steps,
                });
            }
            budget -= 1;
            let sigma = y[LN_S].exp();
            let loose = (1.0 / (sigma * sigma)).min(loose_max);
            let w_dir = w_direction * loose;
            let weight = [1.0, 1.0, w_angle, w_dir, w_dir, w_dir, w_dir, 1.0];
            let out = ode.step(&y, &f, h, &weight);
            if let Some(e) = nonfinite(&bad) {
                return Err(e);
            }
            if self.settings.fixed_step.is_none() && out.err > 1.0 {
                stats.rejected_steps += 1;
                h *= crate::ode::step_factor(out.err).min(0.9);
                continue;
            }
            // A step over which the load crosses into another smooth piece (the centre of
            // rotation crossing the footprint's boundary, a density line or the platforms'
            // line; the platforms' line crossing a corner of the footprint) is cut to end on
            // the crossing (located on the dense output): the error estimate of a step that
            // straddles the load's singular second derivative misses its error. The straddling step counts as rejected; the cut one is taken as it ends, and
            // the step after it grows from the cut size (a step that starts on the crossing
            // at the old size misses its error too).
            let piece_new = if locate {
                self.piece_at(sc, &out.y_new)
            } else {
                None
            };
            if !cut && piece.is_some() && piece_new != piece {
                let (mut lo, mut hi) = (0.0f64, 1.0f64);
                while hi - lo > 1e-9 {
                    let mid = 0.5 * (lo + hi);
                    if self.piece_at(sc, &out.dense.eval(mid)) == piece {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                if hi > 1e-3 && hi < 0.999 {
                    stats.rejected_steps += 1;
                    cut = true;
                    h *= hi;
                    continue;
                }
            }
            cut = false;
            let mut y_new = out.y_new;
            for m in 0..normalized {
                let o = m * M;
                let n = (y_new[o + 3].powi(2) + y_new[o + 4].powi(2) + y_new[o + 5].powi(2)).sqrt();
                for v in &mut y_new[o + 3..o + 6] {
                    *v /= n;
                }
            }
            stats.steps += 1;
            let halt = observe(&y, &y_new, &out.dense);
            y = y_new;
            f = out.f_new;
            piece = piece_new;
            if halt {
                break;
            }
            if self.settings.fixed_step.is_none() {
                h = (h * crate::ode::step_factor(out.err)).min(h_max);
            }
        }
        stats.load_evaluations = ode.evaluations * loads;
        Ok(RunEnd { y, f, stats })
    }

    /// The label of the load's smooth piece ([`SlidingBody::load_piece`]) at the scaled
    /// state `z`: its pose and its body-frame centre of rotation (for a pure translation,
    /// the centre of mass's own label with the centre of rotation off the part).
    pub(super) fn piece_at(&self, sc: &Scales, z: &[f64]) -> Option<u64> {
        let k = self.props.gyration_radius;
        let pose = self.pose_of(sc, z);
        let b = Twist2::new(z[3], z[4], z[5] / k).world_to_body(&Pose2::new(0.0, 0.0, pose.theta));
        let cor = b
            .centre_of_rotation()
            .map_or([f64::INFINITY; 2], |c| [c.x, c.y]);
        self.body.load_piece(&pose, cor, &self.support)
    }

    /// The stop: closes the remaining motion of a member analytically (direction frozen,
    /// constant deceleration |ṡ|) and returns the world pose at rest and the travel time.
    pub(super) fn close(&self, sc: &Scales, y: &[f64], f: &[f64]) -> (Pose2, f64) {
        let sigma = y[LN_S].exp();
        let rate = -f[LN_S];
        let rate = if rate > 1e-12 { rate } else { 1.0 };
        let n = (y[3] * y[3] + y[4] * y[4] + y[5] * y[5]).sqrt();
        let tail = sigma * sigma / (2.0 * rate);
        let z = [
            y[0] + tail * y[3] / n,
            y[1] + tail * y[4] / n,
            y[2] + tail * y[5] / n,
        ];
        let time = (y[TIME] + sigma / rate) * sc.time;
        (self.pose_of(sc, &z), time)
    }

    pub(super) fn pose_of(&self, sc: &Scales, z: &[f64]) -> Pose2 {
        Pose2::new(
            sc.start.x + z[0] * sc.length,
            sc.start.y + z[1] * sc.length,
            sc.start.theta + z[2] * sc.length / self.props.gyration_radius,
        )
    }

    pub(super) fn sample(&self, sc: &Scales, z: &[f64]) -> SlideSample {
        let k = self.props.gyration_radius;
        let n = (z[3] * z[3] + z[4] * z[4] + z[5] * z[5]).sqrt();
        let s = sc.s0 * z[LN_S].exp();
        let velocity = Twist2::new(s * z[3] / n, s * z[4] / n, s * z[5] / (n * k));
        SlideSample {
            time: z[TIME] * sc.time,
            pose: self.pose_of(sc, z),
            velocity,
            kinetic_energy: 0.5 * self.props.mass() * s * s,
        }
    }

    pub(super) fn final_motion(&self, sc: &Scales, y: &[f64]) -> FinalMotion {
        let k = self.props.gyration_radius;
        let n = (y[3] * y[3] + y[4] * y[4] + y[5] * y[5]).sqrt();
        let u = [y[3] / n, y[4] / n, y[5] / n];
        let direction = Twist2::new(u[0], u[1], u[2] / k);
        let lin = (u[0] * u[0] + u[1] * u[1]).sqrt();
        // The spin has died relative to the translation when the COR is far outside the
        // part: |v|/(k|ω|) beyond 1e6.
        if u[2].abs() * 1e6 <= lin {
            return FinalMotion {
                kind: FinalMotionKind::Translation,
                direction,
                centre_of_rotation: None,
                speed_ratio: None,
            };
        }
        let theta = sc.start.theta + y[2] * sc.length / k;
        let body = direction.world_to_body(&Pose2::new(0.0, 0.0, theta));
        let c = body.centre_of_rotation().map(|c| [c.x, c.y]);
        FinalMotion {
            kind: FinalMotionKind::Rotation,
            direction,
            centre_of_rotation: c,
            speed_ratio: Some(lin / u[2].abs()),
        }
    }
}

pub(super) fn norm3(q: &[f64; 3]) -> f64 {
    (q[0] * q[0] + q[1] * q[1] + q[2] * q[2]).sqrt()
}
