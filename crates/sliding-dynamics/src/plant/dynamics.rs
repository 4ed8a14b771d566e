//! The plant's scaled equations of motion, its step loop with the stop closing, and the
//! stick (friction-limit) test at rest. See [`super`] for the rules.

use super::{PlantState, PushedPlant};
use crate::ode::{step_factor, Dopri5};
use crate::{IntegrationStats, SlidingError};
use graspless_core_types::{Pose2, Twist2, Wrench2};
use graspless_geometry::support::PlatformMotion;

/// Scaled state: `[X/L, Y/L, kθ/L, vx/V, vy/V, kω/V, W/E, D/E, t V/L]` with `W` the
/// external work and `D` the dissipated energy in units of `E = m V²`.
const N: usize = 9;
/// Index of the scaled time.
const TIME: usize = 8;
/// Components in the step-size control (pose and velocity; the energy counters follow).
const N_ERR: usize = 6;
/// A break-away needs `max (w·ξ − P(ξ))` above this, in units of `m V²/L · V` per unit
/// scaled speed (the support's dissipation at unit speed is of order 1 in these units).
const STICK_TOLERANCE: f64 = 1e-9;
/// The scaled speed up to which a motion opening from rest keeps its break-away direction
/// (below it the direction equation is too stiff for an explicit method: its rate is the
/// friction over the speed).
const OPEN_SPEED: f64 = 1e-3;

/// Accepted steps in a row below [`OPEN_SPEED`] after which the motion is taken on its slow
/// manifold ([`Integration::slow_direction`]): a stop away from the friction limit halves
/// its speed at every step (a step is at most half the predicted time to rest) and is
/// closed within some 25; one near the limit is held by the direction equation's stiffness
/// (its rate, the friction over the speed, against a deceleration the margin inside the
/// limit) to steps proportional to the speed, so it would creep to the step budget.
const SLOW_STEPS: usize = 100;

/// The plant's units.
#[derive(Debug, Clone, Copy)]
pub(super) struct Scales {
    /// Length L: the part's radius (m).
    length: f64,
    /// Speed V = sqrt(μ g L) (m/s).
    speed: f64,
    /// Time L/V (s).
    time: f64,
    /// Radius of gyration k (m).
    k: f64,
}

impl Scales {
    pub(super) fn new(
        part: &graspless_geometry::Part,
        support: &graspless_geometry::SupportModel,
        props: &crate::BodyScales,
    ) -> Self {
        let length = part.radius();
        let speed = (support.deceleration() * length).sqrt();
        Self {
            length,
            speed,
            time: length / speed,
            k: props.gyration_radius,
        }
    }
}

/// The result of one integration.
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct Run {
    pub state: PlantState,
    pub external_work: f64,
    pub dissipated_energy: f64,
    pub stats: IntegrationStats,
}

impl Run {
    /// Accumulates a following run (its state replaces this one's).
    pub fn add(&mut self, r: &Run) {
        self.state = r.state;
        self.external_work += r.external_work;
        self.dissipated_energy += r.dissipated_energy;
        self.stats.steps += r.stats.steps;
        self.stats.rejected_steps += r.stats.rejected_steps;
        self.stats.load_evaluations += r.stats.load_evaluations;
    }
}

/// One integration of the plant under one wrench function and one motion schedule of the
/// support's second platform (its tilt, rates and accelerations).
pub(super) struct Integration<'a, W, T> {
    plant: &'a PushedPlant,
    wrench: W,
    tilt: T,
    sc: Scales,
    loads: usize,
    bad: Option<SlidingError>,
    /// The last stick test's inputs (the scaled body wrench, the resting pose and the
    /// platform's motion, as bits) and its answer: the test is a function of them alone, so
    /// the same inputs again (a held wrench on a still platform, tested at the start and the
    /// end of a rest step) take the same answer without the ascent.
    last_rest: Option<([u64; 12], Option<[f64; 3]>)>,
}

fn norm3(q: &[f64]) -> f64 {
    (q[0] * q[0] + q[1] * q[1] + q[2] * q[2]).sqrt()
}

impl<'a, W: FnMut(f64, &PlantState) -> Wrench2, T: Fn(f64) -> PlatformMotion>
    Integration<'a, W, T>
{
    pub(super) fn new(plant: &'a PushedPlant, wrench: W, tilt: T) -> Self {
        Self {
            plant,
            wrench,
            tilt,
            sc: plant.scales,
            loads: 0,
            bad: None,
            last_rest: None,
        }
    }

    fn to_scaled(&self, s: &PlantState) -> [f64; N] {
        let (l, v, k) = (self.sc.length, self.sc.speed, self.sc.k);
        [
            s.pose.x / l,
            s.pose.y / l,
            k * s.pose.theta / l,
            s.twist.vx / v,
            s.twist.vy / v,
            k * s.twist.omega / v,
            0.0,
            0.0,
            0.0,
        ]
    }

    fn state_of(&self, z: &[f64]) -> PlantState {
        let (l, v, k) = (self.sc.length, self.sc.speed, self.sc.k);
        PlantState {
            pose: Pose2::new(z[0] * l, z[1] * l, z[2] * l / k),
            twist: Twist2::new(z[3] * v, z[4] * v, z[5] * v / k),
        }
    }

    /// The external wrench at scaled time `tau` (the agents' and the in-plane pull of a tilted
    /// second platform: gravity's and its motion's, geometry's `SupportModel::pull_moving`),
    /// checked finite.
    fn external(&mut self, tau: f64, s: &PlantState) -> Wrench2 {
        let t = tau * self.sc.time;
        let p = &self.plant;
        let motion = (self.tilt)(t);
        let pull = if motion.is_still() {
            p.support.gravity_at(&p.part, &s.pose, &motion.tilt)
        } else {
            let body = s.twist.world_to_body(&s.pose);
            p.support.pull_moving(&p.part, &s.pose, &motion, &body)
        };
        let w = (self.wrench)(t, s) + pull;
        if !(w.fx.is_finite() && w.fy.is_finite() && w.torque.is_finite()) && self.bad.is_none() {
            self.bad = Some(SlidingError::NonFiniteWrench {
                t: tau * self.sc.time,
                fx: w.fx,
                fy: w.fy,
                torque: w.torque,
            });
        }
        w
    }

    /// Scaled support wrench `(F/(mV²/L), τ/(k mV²/L))` in the world frame for the scaled
    /// world twist direction `q` at `pose` and scaled time `tau` (the friction under each
    /// cell, with the second platform's tilt and motion then; `moving` the scaled world
    /// twist the part actually has, for the Coriolis term).
    fn support_scaled(&mut self, q: &[f64], moving: &[f64], pose: &Pose2, tau: f64) -> [f64; 3] {
        let (v, k) = (self.sc.speed, self.sc.k);
        let rot = Pose2::new(0.0, 0.0, pose.theta);
        let body = Twist2::new(q[0] * v, q[1] * v, q[2] * v / k).world_to_body(&rot);
        self.loads += 1;
        let motion = (self.tilt)(tau * self.sc.time);
        let w = if motion.is_still() {
            self.plant
                .support
                .load_at(&self.plant.part, pose, &body, &motion.tilt)
        } else {
            let actual =
                Twist2::new(moving[0] * v, moving[1] * v, moving[2] * v / k).world_to_body(&rot);
            self.plant
                .support
                .load_moving(&self.plant.part, pose, &body, &motion, &actual)
        }
        .body_to_world(&rot);
        if !(w.fx.is_finite() && w.fy.is_finite() && w.torque.is_finite()) && self.bad.is_none() {
            self.bad = Some(SlidingError::NonFiniteLoad {
                vx: body.vx,
                vy: body.vy,
                omega: body.omega,
            });
        }
        self.scale_wrench(&w)
    }

    fn scale_wrench(&self, w: &Wrench2) -> [f64; 3] {
        let unit = self.plant.props.mass() * self.sc.speed * self.sc.speed / self.sc.length;
        [w.fx / unit, w.fy / unit, w.torque / (self.sc.k * unit)]
    }

    /// The scaled right-hand side; with `frozen`, the velocity keeps that (unit, world)
    /// direction and only its speed evolves (the opening of a motion from rest).
    fn rhs(&mut self, z: &[f64; N], frozen: Option<[f64; 3]>) -> [f64; N] {
        let tau = z[TIME];
        let s = self.state_of(z);
        let q = [z[3], z[4], z[5]];
        let ext = self.external(tau, &s);
        let ext = self.scale_wrench(&ext);
        let dot = |a: &[f64; 3], b: &[f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
        let (sup, acc) = match frozen {
            Some(u) => {
                let sup = self.support_scaled(&u, &q, &s.pose, tau);
                let along = dot(&ext, &u) + dot(&sup, &u);
                (sup, [u[0] * along, u[1] * along, u[2] * along])
            }
            None if norm3(&q) > 0.0 => {
                let sup = self.support_scaled(&q, &q, &s.pose, tau);
                (sup, [ext[0] + sup[0], ext[1] + sup[1], ext[2] + sup[2]])
            }
            None => ([0.0; 3], ext),
        };
        [
            q[0],
            q[1],
            q[2],
            acc[0],
            acc[1],
            acc[2],
            dot(&ext, &q),
            -dot(&sup, &q),
            1.0,
        ]
    }

    /// At rest at scaled time `tau`: `None` if the external wrench is inside the friction
    /// limit (stick), else the world-frame scaled direction of the break-away twist.
    fn breakaway(&mut self, tau: f64, st: &PlantState) -> Result<Option<[f64; 3]>, SlidingError> {
        let ext = self.external(tau, st);
        if let Some(e) = self.bad.take() {
            return Err(e);
        }
        let pose = Pose2::new(0.0, 0.0, st.pose.theta);
        let w = self.scale_wrench(&ext.world_to_body(&pose));
        let wn = norm3(&w);
        if wn == 0.0 {
            return Ok(None);
        }
        // The part in its own frame (body twists and wrenches), where it rests.
        let here = st.pose;
        let motion = (self.tilt)(tau * self.sc.time);
        let key = [
            w[0],
            w[1],
            w[2],
            here.x,
            here.y,
            here.theta,
            motion.tilt.alpha,
            motion.tilt.beta,
            motion.rate[0],
            motion.rate[1],
            motion.acceleration[0],
            motion.acceleration[1],
        ]
        .map(f64::to_bits);
        if let Some((k, answer)) = self.last_rest {
            if k == key {
                return Ok(answer);
            }
        }
        let answer = self.stick_test(tau, &here, w, wn)?;
        self.last_rest = Some((key, answer));
        Ok(answer)
    }

    /// [`Self::breakaway`]'s ascent for the scaled body wrench `w` (norm `wn > 0`) at the
    /// resting pose `here`.
    fn stick_test(
        &mut self,
        tau: f64,
        here: &Pose2,
        w: [f64; 3],
        wn: f64,
    ) -> Result<Option<[f64; 3]>, SlidingError> {
        let here = *here;
        let pose = Pose2::new(0.0, 0.0, here.theta);
        let at_rest = |this: &mut Self, xi: &[f64; 3]| this.load_at_rest(tau, &here, xi);
        let g = |xi: &[f64; 3], this: &mut Self| this.excess(tau, &here, &w, xi);
        // A sufficient condition first (three loads instead of the ascent's dozens): if it
        // holds, the maximum of g is below zero and the ascent would answer "stick" too
        // (checked against the ascent in builds with debug assertions).
        let start = [w[0] / wn, w[1] / wn, w[2] / wn];
        if surely_sticks(w, |xi| at_rest(self, xi)) {
            if let Some(e) = self.bad.take() {
                return Err(e);
            }
            if cfg!(debug_assertions) {
                let ascent = self.ascend(start, false, &mut |xi, this| g(xi, this))?;
                debug_assert!(
                    ascent.0 <= STICK_TOLERANCE,
                    "the stick bound said stick, the ascent found {}",
                    ascent.0
                );
            }
            return Ok(None);
        }
        let (val, xi) = self.ascend(start, false, &mut |xi, this| g(xi, this))?;
        if val <= STICK_TOLERANCE {
            return Ok(None);
        }
        let n = norm3(&xi);
        // Back to the world frame.
        let v = pose.rotate(nalgebra::Vector2::new(xi[0] / n, xi[1] / n));
        Ok(Some([v.x, v.y, xi[2] / n]))
    }

    /// The support load at the resting pose `here` for the scaled body twist direction `xi`
    /// (body axes; the Coriolis term off, as at rest).
    fn load_at_rest(&mut self, tau: f64, here: &Pose2, xi: &[f64; 3]) -> [f64; 3] {
        let (v, k) = (self.sc.speed, self.sc.k);
        let body = Twist2::new(xi[0] * v, xi[1] * v, xi[2] * v / k);
        self.loads += 1;
        let motion = (self.tilt)(tau * self.sc.time);
        let w =
            self.plant
                .support
                .load_moving(&self.plant.part, here, &body, &motion, &Twist2::ZERO);
        self.scale_wrench(&w)
    }

    /// `g(ξ) = w·ξ − P(ξ) = (w + F_s(ξ))·ξ` for the scaled body wrench `w` and twist `ξ` at
    /// the pose `here` (concave, positively homogeneous), and its gradient `w + F_s(ξ)`.
    fn excess(&mut self, tau: f64, here: &Pose2, w: &[f64; 3], xi: &[f64; 3]) -> (f64, [f64; 3]) {
        let sup = self.load_at_rest(tau, here, xi);
        let grad = [w[0] + sup[0], w[1] + sup[1], w[2] + sup[2]];
        (grad[0] * xi[0] + grad[1] * xi[1] + grad[2] * xi[2], grad)
    }

    /// The direction of a slow motion (speed below [`OPEN_SPEED`]) on its slow manifold, and
    /// its scaled acceleration along it: the local maximiser `u` over unit scaled twists,
    /// from the current direction `q`, of `g(u) = w·u − P(u)` (the rate of work of the net
    /// wrench per unit speed), and `g(u)`. At low speed the direction relaxes at the rate
    /// |F_s|/s, far faster than the speed changes near the friction limit, to where the net
    /// wrench has no component across the motion — a stationary point of `g` on the sphere —
    /// and the speed then changes at `g(u)`: it falls (the part stops within `s/|g|`) when the
    /// wrench is inside the limit, grows when it is outside.
    fn slow_direction(
        &mut self,
        tau: f64,
        st: &PlantState,
        q: &[f64],
    ) -> Result<(f64, [f64; 3]), SlidingError> {
        let ext = self.external(tau, st);
        if let Some(e) = self.bad.take() {
            return Err(e);
        }
        let rot = Pose2::new(0.0, 0.0, st.pose.theta);
        let w = self.scale_wrench(&ext.world_to_body(&rot));
        let n = norm3(q);
        let lin = rot.inverse_rotate(nalgebra::Vector2::new(q[0], q[1]));
        let start = [lin.x / n, lin.y / n, q[2] / n];
        let here = st.pose;
        let (val, xi) =
            self.ascend(start, true, &mut |xi, this| this.excess(tau, &here, &w, xi))?;
        let n = norm3(&xi);
        let v = rot.rotate(nalgebra::Vector2::new(xi[0] / n, xi[1] / n));
        Ok((val, [v.x, v.y, xi[2] / n]))
    }

    /// The projected ascent of the concave `g` from the unit `start`, over the unit ball
    /// (or, with `sphere`, over the unit sphere): the largest value found and where.
    fn ascend(
        &mut self,
        start: [f64; 3],
        sphere: bool,
        g: &mut impl FnMut(&[f64; 3], &mut Self) -> (f64, [f64; 3]),
    ) -> Result<(f64, [f64; 3]), SlidingError> {
        let mut xi = start;
        let (mut val, mut grad) = g(&xi, self);
        let mut alpha = 0.5;
        for _ in 0..80 {
            let mut cand = [0.0; 3];
            for i in 0..3 {
                cand[i] = xi[i] + alpha * grad[i];
            }
            let n = norm3(&cand);
            if n == 0.0 || !n.is_finite() {
                break;
            }
            if n > 1.0 || sphere {
                cand.iter_mut().for_each(|c| *c /= n);
            }
            let (gv, gg) = g(&cand, self);
            if gv > val {
                let moved = norm3(&[cand[0] - xi[0], cand[1] - xi[1], cand[2] - xi[2]]);
                (xi, val, grad) = (cand, gv, gg);
                alpha *= 1.5;
                if moved < 1e-12 {
                    break;
                }
            } else {
                alpha *= 0.3;
                if alpha < 1e-12 {
                    break;
                }
            }
        }
        if let Some(e) = self.bad.take() {
            return Err(e);
        }
        Ok((val, xi))
    }

    /// Integrates from `state` at `t0` for `dt` seconds.
    pub(super) fn run(
        mut self,
        state: &PlantState,
        t0: f64,
        dt: f64,
        mut observe: impl FnMut(f64, &PlantState),
    ) -> Result<Run, SlidingError> {
        let settings = self.plant.settings;
        let mut z = self.to_scaled(state);
        let mut tau = t0 / self.sc.time;
        z[TIME] = tau;
        let end = (t0 + dt) / self.sc.time;
        let s_close = settings.closing_speed_ratio;
        let mut stats = IntegrationStats::default();
        let mut budget = settings.max_steps;
        let mut h = settings
            .fixed_step
            .unwrap_or(0.05 * (settings.tolerance / 1e-10).powf(0.2));
        // The direction of an opening motion (frozen until the speed reaches OPEN_SPEED).
        let mut frozen: Option<[f64; 3]> = None;
        let mut f: Option<[f64; N]> = None;
        // Accepted steps in a row below OPEN_SPEED.
        let mut slow = 0;
        while tau < end {
            if budget == 0 {
                return Err(SlidingError::DidNotStop {
                    max_steps: settings.max_steps,
                });
            }
            budget -= 1;
            let speed = norm3(&z[3..6]);
            if speed == 0.0 && frozen.is_none() {
                // At rest: stick, or break away (now or later in this rest step).
                f = None;
                slow = 0;
                let st = self.state_of(&z);
                if let Some(dir) = self.breakaway(tau, &st)? {
                    frozen = Some(dir);
                    continue;
                }
                let next = (tau + 1.0).min(end);
                if self.breakaway(next, &st)?.is_none() {
                    tau = next;
                } else {
                    // Bisect on time for the first break-away.
                    let (mut lo, mut hi) = (tau, next);
                    for _ in 0..50 {
                        let mid = 0.5 * (lo + hi);
                        if self.breakaway(mid, &st)?.is_some() {
                            hi = mid;
                        } else {
                            lo = mid;
                        }
                    }
                    tau = hi;
                    frozen = self.breakaway(hi, &st)?;
                }
                z[TIME] = tau;
                stats.steps += 1;
                observe(tau * self.sc.time, &self.state_of(&z));
                continue;
            }
            if slow >= SLOW_STEPS && speed > 0.0 {
                // Near the friction limit: on the slow manifold, direction frozen there (it
                // is decided again after as many steps more if the motion stays slow).
                slow = 0;
                let st = self.state_of(&z);
                let (_, u) = self.slow_direction(tau, &st, &z[3..6])?;
                for i in 0..3 {
                    z[3 + i] = u[i] * speed;
                }
                frozen = Some(u);
                f = None;
            }
            let k1 = match f {
                Some(f) => f,
                None => self.rhs(&z, frozen),
            };
            if let Some(e) = self.bad.take() {
                return Err(e);
            }
            let ds = if speed > 0.0 {
                (k1[3] * z[3] + k1[4] * z[4] + k1[5] * z[5]) / speed
            } else {
                norm3(&k1[3..6])
            };
            // Closing: below the closing speed and slowing down.
            if speed <= s_close && ds < 0.0 {
                let t_stop = speed / -ds;
                let span = t_stop.min(end - tau);
                let left = 1.0 - span / t_stop; // remaining fraction of the speed
                                                // Work and dissipation over the closing: the powers per unit speed times
                                                // the distance travelled.
                let travelled = speed * span + 0.5 * ds * span * span;
                z[6] += k1[6] / speed * travelled;
                z[7] += k1[7] / speed * travelled;
                for i in 0..3 {
                    let u = z[3 + i] / speed;
                    z[i] += u * travelled;
                    z[3 + i] = if left > 0.0 { u * speed * left } else { 0.0 };
                }
                tau = if end - tau <= span { end } else { tau + span };
                z[TIME] = tau;
                f = None;
                frozen = None;
                stats.steps += 1;
                observe(tau * self.sc.time, &self.state_of(&z));
                continue;
            }
            let mut step = h.min(end - tau);
            if ds < 0.0 {
                step = step.min(0.5 * speed / -ds);
            }
            let out = {
                let this = &mut self;
                let mut ode = Dopri5::new(
                    |y: &[f64; N]| this.rhs(y, frozen),
                    N_ERR,
                    settings.tolerance,
                );
                ode.step(&z, &k1, step, &[])
            };
            if let Some(e) = self.bad.take() {
                return Err(e);
            }
            if settings.fixed_step.is_none() && out.err > 1.0 {
                stats.rejected_steps += 1;
                h = step * step_factor(out.err).min(0.9);
                continue;
            }
            stats.steps += 1;
            z = out.y_new;
            f = Some(out.f_new);
            tau = if end - tau <= step { end } else { tau + step };
            z[TIME] = tau;
            slow = if norm3(&z[3..6]) < OPEN_SPEED {
                slow + 1
            } else {
                0
            };
            if frozen.is_some() && norm3(&z[3..6]) >= OPEN_SPEED {
                frozen = None;
                f = None;
            }
            observe(tau * self.sc.time, &self.state_of(&z));
            if settings.fixed_step.is_none() {
                h = (step * step_factor(out.err)).min(4.0);
            }
        }
        if let Some(e) = self.bad.take() {
            return Err(e);
        }
        stats.load_evaluations = self.loads;
        let energy = self.plant.props.mass() * self.sc.speed * self.sc.speed;
        Ok(Run {
            state: self.state_of(&z),
            external_work: z[6] * energy,
            dissipated_energy: z[7] * energy,
            stats,
        })
    }
}

/// A sufficient condition for `w·ξ ≤ P(ξ)` over every scaled twist direction ξ, with
/// `P(ξ) = −load(ξ)·ξ = Σ m_i |v_i|` the dissipated power (`m_i ≥ 0` the cells' friction
/// loads, `v_i = ξ_l + ξ_ω r_i⊥` in scaled units), from three loads: translations along
/// x and y give the total `M = Σ m_i` and the friction centroid `c`, the spin about `c`
/// gives `S = |Σ m_i û_i|` (`û_i = (r_i − c)⊥/|r_i − c|`) and `R = Σ m_i |r_i − c|`.
/// With `q = ξ_l + ξ_ω c⊥`, `a = |q|`, `b = |ξ_ω|`: `Σ m_i v_i = M q` gives `P ≥ M a`, and
/// `v_i·(sign ξ_ω û_i)` gives `P ≥ R b − S a`; while `w·ξ ≤ |w_l| a + |τ'| b` with
/// `τ' = w_ω − w_l·c⊥`. The linear left side stays under the convex right side on the
/// quadrant `a, b ≥ 0` if it does on the rays `b = 0`, `a = 0` and where the two bounds
/// cross: `|τ'| ≤ R` and `|w_l| + |τ'| (M + S)/R ≤ M`, here with a relative margin of
/// 1e-6 for the quadrature's error.
pub(super) fn surely_sticks(w: [f64; 3], mut load: impl FnMut(&[f64; 3]) -> [f64; 3]) -> bool {
    const MARGIN: f64 = 1e-6;
    let tx = load(&[1.0, 0.0, 0.0]);
    let ty = load(&[0.0, 1.0, 0.0]);
    let m = -tx[0];
    if !(m > 0.0) || !m.is_finite() {
        return false;
    }
    // sup(e_x) = −M (1, 0, −c_y), sup(e_y) = −M (0, 1, c_x).
    let c = [-ty[2] / m, tx[2] / m];
    // The spin about c: ξ = (−c⊥, 1) = (c_y, −c_x, 1).
    let sp = load(&[c[1], -c[0], 1.0]);
    let s = (sp[0] * sp[0] + sp[1] * sp[1]).sqrt();
    // sup[2] = c × F_s − R.
    let r = c[0] * sp[1] - c[1] * sp[0] - sp[2];
    if !(r > 0.0) || !s.is_finite() || !r.is_finite() {
        return false;
    }
    let wl = (w[0] * w[0] + w[1] * w[1]).sqrt();
    // w_l·c⊥ with c⊥ = (−c_y, c_x).
    let tau = (w[2] - (-w[0] * c[1] + w[1] * c[0])).abs();
    let slack = 1.0 + MARGIN;
    tau * slack <= r && (wl + tau * (m + s) / r) * slack <= m
}

#[cfg(test)]
mod tests {
    use super::surely_sticks;

    /// An independent load: a 9 × 5 cloud of cells with uneven friction loads, `−Σ m_i
    /// (v̂_i, r_i × v̂_i)` for the scaled twist ξ.
    fn cloud() -> Vec<([f64; 2], f64)> {
        let mut cells = Vec::new();
        for i in 0..9 {
            for j in 0..5 {
                let r = [-0.7 + 0.2 * i as f64, -0.3 + 0.15 * j as f64];
                cells.push((r, 1.0 + 0.8 * r[0] + 0.3 * r[1] * r[1]));
            }
        }
        cells
    }

    fn load(cells: &[([f64; 2], f64)], xi: &[f64; 3]) -> [f64; 3] {
        let mut out = [0.0; 3];
        for (r, m) in cells {
            let v = [xi[0] - xi[2] * r[1], xi[1] + xi[2] * r[0]];
            let n = (v[0] * v[0] + v[1] * v[1]).sqrt();
            if n > 0.0 {
                let u = [v[0] / n, v[1] / n];
                out[0] -= m * u[0];
                out[1] -= m * u[1];
                out[2] -= m * (r[0] * u[1] - r[1] * u[0]);
            }
        }
        out
    }

    /// The largest `w·ξ − P(ξ)` over a fine grid of unit twist directions.
    fn worst(cells: &[([f64; 2], f64)], w: &[f64; 3]) -> f64 {
        let mut best = f64::NEG_INFINITY;
        let n = 60;
        for i in 0..=n {
            let z = -1.0 + 2.0 * i as f64 / n as f64;
            let rho = (1.0 - z * z).max(0.0).sqrt();
            for j in 0..2 * n {
                let phi = std::f64::consts::PI * j as f64 / n as f64;
                let xi = [rho * phi.cos(), rho * phi.sin(), z];
                let l = load(cells, &xi);
                let p = -(l[0] * xi[0] + l[1] * xi[1] + l[2] * xi[2]);
                best = best.max(w[0] * xi[0] + w[1] * xi[1] + w[2] * xi[2] - p);
            }
        }
        best
    }

    /// Whenever the bound says "stick", no twist direction dissipates less than the wrench
    /// would do work; and it does say so for wrenches well inside the limit set (force and
    /// torque together), so it saves the ascent in the common case.
    #[test]
    fn the_stick_bound_never_claims_a_wrench_that_moves_the_part() {
        let cells = cloud();
        let m: f64 = cells.iter().map(|c| c.1).sum();
        let mut claimed = 0;
        let mut inside = 0;
        for k in 0..200 {
            let a = k as f64 * 2.399_963;
            let size = 0.05 + 0.95 * ((k * 37) % 100) as f64 / 100.0;
            let w = [
                size * m * a.cos() * 0.8,
                size * m * a.sin() * 0.8,
                size * m * 0.3 * (1.7 * a).sin(),
            ];
            let sticks = worst(&cells, &w) <= 0.0;
            if surely_sticks(w, |xi| load(&cells, xi)) {
                claimed += 1;
                assert!(
                    sticks,
                    "claimed stick for {w:?}, worst {}",
                    worst(&cells, &w)
                );
            }
            inside += sticks as usize;
        }
        // The bound is not vacuous: it claims a good share of the sticking wrenches.
        assert!(inside > 50, "{inside} sticking wrenches");
        eprintln!("{claimed} of {inside} sticking wrenches claimed");
        assert!(claimed * 3 >= inside, "{claimed} of {inside} claimed");
    }
}
