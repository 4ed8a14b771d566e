//! The free-sliding simulator: eqs. (4.18)–(4.19) integrated until the part stops.
//!
//! # Formulation
//!
//! With the world-frame state (X, Y, θ, Ẋ, Ẏ, θ̇) (one consistent order, ERRATA 11), the
//! dynamics (4.18) are `m Ẍ = F_X`, `m Ÿ = F_Y`, `I₀ θ̈ = T`, with (F_X, F_Y, T) the support
//! friction load (4.15)–(4.17) computed by the body (for a [`graspless_geometry::Part`], by
//! geometry's `support_load`; the world twist is turned into the body frame and the load back).
//!
//! Coulomb friction makes the load depend only on the *direction* of the twist, so write the
//! scaled velocity `q = (Ẋ, Ẏ, k θ̇) = s û` with k = sqrt(I₀/m), speed `s = |q|` (kinetic energy
//! ½ m s²) and unit direction û. Then `ṡ = û·a` and `dû/dt = (a − (û·a) û)/s`, where
//! `a = (F_X/m, F_Y/m, k T/I₀)`. The direction equation is singular at the stop (s → 0): this is
//! where a fixed-time-step integrator chatters and an adaptive one collapses its step size.
//!
//! We integrate in the *dissipation time* τ with `dt = s dτ / (μg)` instead. Every equation is
//! then smooth and bounded:
//!
//! ```text
//! dû/dτ = (ã − (û·ã) û),   d ln s/dτ = û·ã ≤ 0,   dt/dτ = s/(μg),   d(X, Y, kθ)/dτ = s² û/(μg),
//! ```
//!
//! with `ã = a/(μg)`. The power of the friction, `m s (û·a) = −μg ∫∫ ρ |v_A| dA`, is negative and
//! proportional to s, so `ln s` falls at a rate bounded away from zero and the physical stop
//! `s = 0` sits at τ = ∞, approached exponentially; the direction û settles on the final
//! motion (a translation, ω/v → 0, or a rotation about a fixed centre, as Goyal et al. found)
//! without any special case. When `s` has fallen by [`SimulationSettings::closing_speed_ratio`]
//! the rest of the slide is closed analytically with the direction frozen
//! (remaining time `s/|ṡ|`, remaining displacement `s² û/(2|ṡ|)`); the part stops in finite
//! time `T_f` and this closing is the stop event (ERRATA 13: no `v ≤ ε` threshold).
//!
//! The integrator is Dormand–Prince 5(4) with step control on the scaled state
//! (lengths in units of `s₀²/(μg)`, times in `s₀/(μg)`); its dense output locates the
//! fixed-time and `v_f = ε` events the thesis's formulation (4.21)–(4.31) needs.

use crate::body::{finite_twist, MassProperties};
use crate::ode::{Dense, Dopri5};
use crate::{SlidingBody, SlidingError};
use graspless_core_types::{ensure_finite, Pose2, Twist2};
use graspless_geometry::SupportModel;
use serde::{Deserialize, Serialize};
use std::cell::Cell;

/// Components of one scaled trajectory (see the module docs).
const M: usize = 8;
/// Index of ln(s/s₀).
const LN_S: usize = 6;
/// Index of the scaled time t μg/s₀.
const TIME: usize = 7;
/// Largest accepted release speed (m/s): beyond it the scaled lengths overflow.
const MAX_SPEED: f64 = 1e6;

/// Integration settings of the simulator. Every field has a documented default.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SimulationSettings {
    /// Absolute and relative tolerance of the Dormand–Prince step control on the scaled
    /// state (lengths in units of s₀²/(μg)). Default `1e-10`; range (0, 1e-2].
    pub tolerance: f64,
    /// A fixed step in the dissipation time τ instead of step control (for convergence
    /// studies). Default `None` (adaptive); range (0, 10].
    pub fixed_step: Option<f64>,
    /// The speed ratio s/s₀ below which the rest of the slide is closed analytically.
    /// The closing leaves a relative error of this order in the travel time and of its
    /// square in the displacement. Default `1e-9`; range (0, 1e-3].
    pub closing_speed_ratio: f64,
    /// Largest number of accepted plus rejected steps. Default `20_000`.
    pub max_steps: usize,
    /// Sample the trajectory every this many seconds (plus the start and the stop).
    /// Default `None`: one sample per integration step.
    pub sample_interval: Option<f64>,
}

impl Default for SimulationSettings {
    fn default() -> Self {
        Self {
            tolerance: 1e-10,
            fixed_step: None,
            closing_speed_ratio: 1e-9,
            max_steps: 20_000,
            sample_interval: None,
        }
    }
}

impl SimulationSettings {
    /// Checks every field against its documented range.
    pub fn validate(&self) -> Result<Self, SlidingError> {
        let in_range = |v: f64, hi: f64| v.is_finite() && v > 0.0 && v <= hi;
        if !in_range(self.tolerance, 1e-2) {
            return Err(SlidingError::setting(
                "tolerance",
                format!("must be in (0, 1e-2], got {}", self.tolerance),
            ));
        }
        if let Some(h) = self.fixed_step {
            if !in_range(h, 10.0) {
                return Err(SlidingError::setting(
                    "fixed_step",
                    format!("must be in (0, 10], got {h}"),
                ));
            }
        }
        if !in_range(self.closing_speed_ratio, 1e-3) {
            return Err(SlidingError::setting(
                "closing_speed_ratio",
                format!("must be in (0, 1e-3], got {}", self.closing_speed_ratio),
            ));
        }
        if self.max_steps == 0 {
            return Err(SlidingError::setting("max_steps", "must be at least 1"));
        }
        if let Some(dt) = self.sample_interval {
            if !(dt.is_finite() && dt > 0.0) {
                return Err(SlidingError::setting(
                    "sample_interval",
                    format!("must be finite and positive, got {dt}"),
                ));
            }
        }
        Ok(*self)
    }
}

/// One sample of a simulated slide.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SlideSample {
    /// Time since release (s).
    pub time: f64,
    /// Pose of the centre of mass and orientation (world frame).
    pub pose: Pose2,
    /// Velocity of the centre of mass (world frame, m/s) and spin (rad/s).
    pub velocity: Twist2,
    /// Kinetic energy ½ m v² + ½ I₀ ω² (J).
    pub kinetic_energy: f64,
}

/// What the last instant of motion looks like.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FinalMotionKind {
    /// The part was released at rest.
    None,
    /// The spin dies relative to the translation (ω/v → 0).
    Translation,
    /// The part turns about a fixed centre of rotation (possibly its COM) as it stops.
    Rotation,
}

/// The limiting motion just before the stop (Goyal et al.; for a uniform disk it is the
/// rolling-like ratio v/(Rω) ≈ 0.653 of Farkas et al.).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FinalMotion {
    /// Translation or rotation.
    pub kind: FinalMotionKind,
    /// The direction of the twist just before the stop, world frame, scaled so that
    /// `vx² + vy² + (k ω)² = 1` (k the radius of gyration).
    pub direction: Twist2,
    /// For a rotation, the centre of rotation in the body frame (m, relative to the COM).
    pub centre_of_rotation: Option<[f64; 2]>,
    /// |v|/(k|ω|) just before the stop (`None` for a translation).
    pub speed_ratio: Option<f64>,
}

/// Work counters of one integration.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct IntegrationStats {
    /// Accepted steps.
    pub steps: usize,
    /// Rejected steps.
    pub rejected_steps: usize,
    /// Support-load evaluations.
    pub load_evaluations: usize,
}

/// A simulated slide from release to rest.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Slide {
    /// The release pose.
    pub start: Pose2,
    /// The release velocity (COM velocity in the world frame, spin).
    pub release_velocity: Twist2,
    /// The pose at rest (θ not wrapped: it counts turns).
    pub final_pose: Pose2,
    /// The time from release to rest (s).
    pub travel_time: f64,
    /// The limiting motion at the stop.
    pub final_motion: FinalMotion,
    /// Samples from release (first) to rest (last, zero velocity).
    pub trajectory: Vec<SlideSample>,
    /// Work counters.
    pub stats: IntegrationStats,
}

/// The state of a slide at a given time (the thesis's fixed-time formulation, eq. 4.27).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SlideState {
    /// The time asked for (s).
    pub time: f64,
    /// Pose at that time.
    pub pose: Pose2,
    /// Velocity at that time (world frame); zero once stopped.
    pub velocity: Twist2,
    /// Whether the part has already stopped.
    pub stopped: bool,
    /// Time elapsed since the stop (s; 0 while moving).
    pub overrun: f64,
    /// Past the stop, the velocity the final motion would have if its deceleration went on
    /// through zero (pointing backwards, growing linearly with [`SlideState::overrun`]); a
    /// smooth continuation for the fixed-time shooting of §4.2. Zero while moving.
    pub overrun_velocity: Twist2,
}

/// The final pose of a slide and its derivative with respect to the release velocity.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SlideSensitivity {
    /// The pose at rest.
    pub final_pose: Pose2,
    /// The travel time (s).
    pub travel_time: f64,
    /// `jacobian[i][j] = ∂(X, Y, θ)_f[i] / ∂(Ẋ, Ẏ, θ̇)_0[j]`.
    pub jacobian: [[f64; 3]; 3],
    /// Work counters.
    pub stats: IntegrationStats,
}

/// Scales of one run (see the module docs).
#[derive(Debug, Clone, Copy)]
struct Scales {
    /// Release speed s₀ = |(Ẋ, Ẏ, kθ̇)| (m/s).
    s0: f64,
    /// Length unit s₀²/(μg) (m).
    length: f64,
    /// Time unit s₀/(μg) (s).
    time: f64,
    /// The release pose.
    start: Pose2,
}

/// The end of one integration.
struct RunEnd<const N: usize> {
    y: [f64; N],
    f: [f64; N],
    stats: IntegrationStats,
}

/// Simulates free slides of one body on one support.
///
/// ```
/// # use graspless_sliding_dynamics::{SlideSimulator, SupportModel};
/// # use graspless_geometry::Part;
/// # use graspless_core_types::{Pose2, Twist2};
/// let part = Part::from_json_str(r#"{"disk": {"radius": 0.05}, "areal_density": 10.0}"#).unwrap();
/// let sim = SlideSimulator::new(&part, SupportModel::new(0.2, 9.8).unwrap()).unwrap();
/// // Pure translation stops after v²/(2μg) in v/(μg) (ERRATA 14).
/// let slide = sim.simulate(&Pose2::IDENTITY, &Twist2::new(0.5, 0.0, 0.0)).unwrap();
/// assert!((slide.final_pose.x - 0.25 / (2.0 * 0.2 * 9.8)).abs() < 1e-9);
/// assert!((slide.travel_time - 0.5 / (0.2 * 9.8)).abs() < 1e-9);
/// ```
#[derive(Debug, Clone)]
pub struct SlideSimulator<'a, B: SlidingBody + ?Sized> {
    body: &'a B,
    support: SupportModel,
    props: MassProperties,
    settings: SimulationSettings,
}

impl<'a, B: SlidingBody + ?Sized> SlideSimulator<'a, B> {
    /// A simulator with the default [`SimulationSettings`].
    pub fn new(body: &'a B, support: SupportModel) -> Result<Self, SlidingError> {
        Ok(Self {
            body,
            support: support.validate()?,
            props: MassProperties::of(body)?,
            settings: SimulationSettings::default(),
        })
    }

    /// The same simulator with other settings.
    pub fn with_settings(mut self, settings: SimulationSettings) -> Result<Self, SlidingError> {
        self.settings = settings.validate()?;
        Ok(self)
    }

    /// The body's mass properties.
    pub fn mass_properties(&self) -> &MassProperties {
        &self.props
    }

    /// The support.
    pub fn support(&self) -> &SupportModel {
        &self.support
    }

    /// The settings.
    pub fn settings(&self) -> &SimulationSettings {
        &self.settings
    }

    /// The body.
    pub fn body(&self) -> &'a B {
        self.body
    }

    /// Kinetic energy ½ m v² + ½ I₀ ω² of a twist (J).
    pub fn kinetic_energy(&self, v: &Twist2) -> f64 {
        0.5 * self.props.mass * (v.vx * v.vx + v.vy * v.vy)
            + 0.5 * self.props.inertia * v.omega * v.omega
    }

    /// Simulates the slide released at `start` with `velocity` until it stops, with a
    /// sampled trajectory (eqs. 4.18–4.19).
    pub fn simulate(&self, start: &Pose2, velocity: &Twist2) -> Result<Slide, SlidingError> {
        let (sc, y0) = self.prepare(start, velocity)?;
        let Some(sc) = sc else {
            let s = SlideSample {
                time: 0.0,
                pose: *start,
                velocity: Twist2::ZERO,
                kinetic_energy: 0.0,
            };
            return Ok(Slide {
                start: *start,
                release_velocity: *velocity,
                final_pose: *start,
                travel_time: 0.0,
                final_motion: FinalMotion {
                    kind: FinalMotionKind::None,
                    direction: Twist2::ZERO,
                    centre_of_rotation: None,
                    speed_ratio: None,
                },
                trajectory: vec![s],
                stats: IntegrationStats::default(),
            });
        };
        let mut samples = vec![self.sample(&sc, &y0)];
        let interval = self.settings.sample_interval.map(|dt| dt / sc.time);
        let mut next_sample = interval.unwrap_or(0.0);
        let end = self.run(&sc, y0, |_y, y_new, dense| {
            match interval {
                None => samples.push(self.sample(&sc, y_new)),
                Some(dt) => {
                    while next_sample <= y_new[TIME] {
                        let th = solve_dense(dense, |z| z[TIME] - next_sample);
                        samples.push(self.sample(&sc, &dense.eval(th)));
                        next_sample += dt;
                    }
                }
            }
            false
        })?;
        let (pose, time) = self.close(&sc, &end.y[..M], &end.f[..M]);
        check_finite_pose(&pose)?;
        samples.push(SlideSample {
            time,
            pose,
            velocity: Twist2::ZERO,
            kinetic_energy: 0.0,
        });
        Ok(Slide {
            start: *start,
            release_velocity: *velocity,
            final_pose: pose,
            travel_time: time,
            final_motion: self.final_motion(&sc, &end.y),
            trajectory: samples,
            stats: end.stats,
        })
    }

    /// The pose at rest and the travel time, without a trajectory (the planner's shot).
    pub fn final_pose(
        &self,
        start: &Pose2,
        velocity: &Twist2,
    ) -> Result<(Pose2, f64), SlidingError> {
        let (sc, y0) = self.prepare(start, velocity)?;
        let Some(sc) = sc else {
            return Ok((*start, 0.0));
        };
        let end = self.run(&sc, y0, |_, _, _| false)?;
        let (pose, time) = self.close(&sc, &end.y, &end.f);
        check_finite_pose(&pose)?;
        Ok((pose, time))
    }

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

    /// The pose at rest and its Jacobian with respect to the release velocity.
    ///
    /// Three copies of the slide, each with one velocity component perturbed by
    /// `relative_step` (times the release speed, divided by k for the spin), are integrated on
    /// the nominal slide's steps (internal numerical differentiation): the derivative of the
    /// discrete solution, free of the noise that step-size control puts into plain finite
    /// differences. One call costs about four slides.
    pub fn final_pose_sensitivity(
        &self,
        start: &Pose2,
        velocity: &Twist2,
        relative_step: f64,
    ) -> Result<SlideSensitivity, SlidingError> {
        if !(relative_step.is_finite() && relative_step > 0.0 && relative_step < 0.1) {
            return Err(SlidingError::setting(
                "relative_step",
                format!("must be in (0, 0.1), got {relative_step}"),
            ));
        }
        let (sc, y0) = self.prepare(start, velocity)?;
        let Some(sc) = sc else {
            return Err(SlidingError::Quantity(
                "the sensitivity of a slide needs a nonzero release velocity".into(),
            ));
        };
        let k = self.props.gyration_radius;
        let q = [velocity.vx, velocity.vy, k * velocity.omega];
        let dq = relative_step * sc.s0;
        let mut y = [0.0; 4 * M];
        y[..M].copy_from_slice(&y0);
        for j in 0..3 {
            let mut qj = q;
            qj[j] += dq;
            let sj = norm3(&qj);
            let o = (j + 1) * M;
            y[o + 3] = qj[0] / sj;
            y[o + 4] = qj[1] / sj;
            y[o + 5] = qj[2] / sj;
            y[o + LN_S] = (sj / sc.s0).ln();
        }
        let end = self.run(&sc, y, |_, _, _| false)?;
        let (p0, t0) = self.close(&sc, &end.y[..M], &end.f[..M]);
        check_finite_pose(&p0)?;
        // Column j: the pose at rest of member j + 1, differenced against the nominal.
        let column = |j: usize| {
            let o = (j + 1) * M;
            let (pj, _) = self.close(&sc, &end.y[o..o + M], &end.f[o..o + M]);
            let step = if j == 2 { dq / k } else { dq };
            [
                (pj.x - p0.x) / step,
                (pj.y - p0.y) / step,
                (pj.theta - p0.theta) / step,
            ]
        };
        let cols = [column(0), column(1), column(2)];
        let jac: [[f64; 3]; 3] = std::array::from_fn(|i| std::array::from_fn(|j| cols[j][i]));
        if jac.iter().flatten().any(|v| !v.is_finite()) {
            return Err(SlidingError::Quantity(
                "the slide's Jacobian is not finite".into(),
            ));
        }
        Ok(SlideSensitivity {
            final_pose: p0,
            travel_time: t0,
            jacobian: jac,
            stats: end.stats,
        })
    }

    /// Validates the release and builds the scaled initial state (`None` scales: at rest).
    fn prepare(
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
            return Err(SlidingError::Quantity(format!(
                "release speed must be at most {MAX_SPEED} m/s, got {s0}"
            )));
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
    /// world-frame twist direction `u` and orientation `theta`.
    #[inline]
    fn accel(&self, u: [f64; 3], theta: f64, bad: &Cell<Option<Twist2>>) -> [f64; 3] {
        let k = self.props.gyration_radius;
        let pose = Pose2::new(0.0, 0.0, theta);
        let body = Twist2::new(u[0], u[1], u[2] / k).world_to_body(&pose);
        let w = self
            .body
            .support_load(&body, &self.support)
            .body_to_world(&pose);
        let mug = self.support.deceleration();
        let a = [
            w.fx / (self.props.mass * mug),
            w.fy / (self.props.mass * mug),
            k * w.torque / (self.props.inertia * mug),
        ];
        if !(a[0].is_finite() && a[1].is_finite() && a[2].is_finite()) {
            bad.set(Some(body));
            return [0.0; 3];
        }
        a
    }

    /// The scaled right-hand side of one trajectory.
    #[inline]
    fn rhs_member(&self, sc: &Scales, y: &[f64], out: &mut [f64], bad: &Cell<Option<Twist2>>) {
        let sigma = y[LN_S].exp();
        let n = (y[3] * y[3] + y[4] * y[4] + y[5] * y[5]).sqrt();
        let u = [y[3] / n, y[4] / n, y[5] / n];
        let theta = sc.start.theta + y[2] * sc.length / self.props.gyration_radius;
        let a = self.accel(u, theta, bad);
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
    fn run<const N: usize>(
        &self,
        sc: &Scales,
        y0: [f64; N],
        mut observe: impl FnMut(&[f64; N], &[f64; N], &Dense<N>) -> bool,
    ) -> Result<RunEnd<N>, SlidingError> {
        let bad = Cell::new(None);
        let members = N / M;
        let mut ode = Dopri5::new(
            |y: &[f64; N]| {
                let mut out = [0.0; N];
                for m in 0..members {
                    let o = m * M;
                    self.rhs_member(sc, &y[o..o + M], &mut out[o..o + M], &bad);
                }
                out
            },
            M,
            self.settings.tolerance,
        );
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
        let mut budget = self.settings.max_steps;
        while y[LN_S] > ln_stop {
            if budget == 0 || !(h > 1e-12) {
                // A dissipative load keeps every scaled equation bounded, so neither can
                // happen short of a load that does not brake the part.
                return Err(SlidingError::DidNotStop {
                    max_steps: self.settings.max_steps,
                });
            }
            budget -= 1;
            // Goal-oriented error weights: an error δ in the direction or in ln s moves the
            // rest of the slide by about σ δ in time and σ² δ in place, so late in the slide
            // (σ small) they may grow as 1/σ, up to a relative 1e-6.
            let sigma = y[LN_S].exp();
            let loose = (1.0 / sigma).min((1e-6 / self.settings.tolerance).max(1.0));
            // The scaled angle kθ/L is measured in units of L/k rad; weight it so the
            // orientation is as accurate in radians as the position is in metres.
            let w_angle = (self.props.gyration_radius / sc.length).clamp(1e-3, 1.0);
            let weight = [1.0, 1.0, w_angle, loose, loose, loose, loose, 1.0];
            let out = ode.step(&y, &f, h, &weight);
            if let Some(e) = nonfinite(&bad) {
                return Err(e);
            }
            if self.settings.fixed_step.is_none() && out.err > 1.0 {
                stats.rejected_steps += 1;
                h *= crate::ode::step_factor(out.err).min(0.9);
                continue;
            }
            let mut y_new = out.y_new;
            for m in 0..members {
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
            if halt {
                break;
            }
            if self.settings.fixed_step.is_none() {
                h = (h * crate::ode::step_factor(out.err)).min(h_max);
            }
        }
        stats.load_evaluations = ode.evaluations * members;
        Ok(RunEnd { y, f, stats })
    }

    /// The stop: closes the remaining motion of a member analytically (direction frozen,
    /// constant deceleration |ṡ|) and returns the world pose at rest and the travel time.
    fn close(&self, sc: &Scales, y: &[f64], f: &[f64]) -> (Pose2, f64) {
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

    fn pose_of(&self, sc: &Scales, z: &[f64]) -> Pose2 {
        Pose2::new(
            sc.start.x + z[0] * sc.length,
            sc.start.y + z[1] * sc.length,
            sc.start.theta + z[2] * sc.length / self.props.gyration_radius,
        )
    }

    fn sample(&self, sc: &Scales, z: &[f64]) -> SlideSample {
        let k = self.props.gyration_radius;
        let n = (z[3] * z[3] + z[4] * z[4] + z[5] * z[5]).sqrt();
        let s = sc.s0 * z[LN_S].exp();
        let velocity = Twist2::new(s * z[3] / n, s * z[4] / n, s * z[5] / (n * k));
        SlideSample {
            time: z[TIME] * sc.time,
            pose: self.pose_of(sc, z),
            velocity,
            kinetic_energy: 0.5 * self.props.mass * s * s,
        }
    }

    fn final_motion(&self, sc: &Scales, y: &[f64]) -> FinalMotion {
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

fn norm3(q: &[f64; 3]) -> f64 {
    (q[0] * q[0] + q[1] * q[1] + q[2] * q[2]).sqrt()
}

fn check_finite_pose(p: &Pose2) -> Result<(), SlidingError> {
    p.validate()
        .map(|_| ())
        .map_err(|e| SlidingError::Quantity(format!("final pose: {e}")))
}

/// The fraction θ ∈ [0, 1] of a step where `g(dense(θ))` changes sign from ≤ 0 to > 0
/// (bisection; `g(dense(1)) ≥ 0` is assumed).
fn solve_dense<const N: usize>(dense: &Dense<N>, g: impl Fn(&[f64; N]) -> f64) -> f64 {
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
