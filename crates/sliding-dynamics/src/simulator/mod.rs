//! The free-sliding simulator: eqs. (4.18)–(4.19) integrated until the part stops.
//!
//! - [`settings`]: the integration settings (shared with the pushed-body plant).
//! - [`output`]: slides, samples, final motions, states and sensitivities.
//! - `dynamics`: the scaled equations in the dissipation time, the step loop and the
//!   analytic closing at the stop.
//! - `events`: fixed-time states and the thesis's speed threshold, from dense output.
//! - `sensitivity`: the final pose's Jacobian by internal numerical differentiation.
//!
//! # Formulation
//!
//! With the world-frame state (X, Y, θ, Ẋ, Ẏ, θ̇) (one consistent order, ERRATA 11), the
//! dynamics (4.18) are `m Ẍ = F_X`, `m Ÿ = F_Y`, `I₀ θ̈ = T`, with (F_X, F_Y, T) the support
//! friction load (4.15)–(4.17) computed by the body (for a [`graspless_geometry::Part`], by
//! geometry's `SupportModel::load`; the world twist is turned into the body frame and the load back).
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
//! fixed-time and `v_f = ε` events the thesis's formulation (4.21)–(4.31) needs. The error
//! weights are goal-oriented (the angle, the direction and ln s weighted by their effect on
//! the pose at rest in radians), and a step is cut to end where the load stops being C²
//! ([`crate::SlidingBody::load_piece`]: the centre of rotation crossing the footprint's
//! boundary, a density line or the platforms' line), so that the pose at rest lies within
//! about τ m and 3 τ rad of the exact one at tolerance τ (`docs/sliding.md`).

mod dynamics;
mod events;
pub mod output;
mod sensitivity;
pub mod settings;

pub use output::{
    FinalMotion, FinalMotionKind, IntegrationStats, Slide, SlideSample, SlideSensitivity,
    SlideState,
};
pub use settings::SimulationSettings;

use crate::body::BodyScales;
use crate::{SlidingBody, SlidingError};
use events::solve_dense;
use graspless_core_types::{Pose2, Twist2};
use graspless_geometry::SupportModel;

/// Components of one scaled trajectory (see the module docs).
const M: usize = 8;
/// Index of ln(s/s₀).
const LN_S: usize = 6;
/// Index of the scaled time t μg/s₀.
const TIME: usize = 7;
/// Largest accepted release speed (m/s): beyond it the scaled lengths overflow.
const MAX_SPEED: f64 = 1e6;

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
    props: BodyScales,
    settings: SimulationSettings,
}

impl<'a, B: SlidingBody + ?Sized> SlideSimulator<'a, B> {
    /// A simulator with the default [`SimulationSettings`].
    pub fn new(body: &'a B, support: SupportModel) -> Result<Self, SlidingError> {
        Ok(Self {
            body,
            support,
            props: BodyScales::of(body)?,
            settings: SimulationSettings::default(),
        })
    }

    /// The same simulator with other settings.
    pub fn with_settings(mut self, settings: SimulationSettings) -> Result<Self, SlidingError> {
        self.settings = settings.validate()?;
        Ok(self)
    }

    /// The same simulator with the step-control tolerance `tolerance` (a looser one for the
    /// planner's early shots, see [`crate::planner`]).
    pub fn with_tolerance(&self, tolerance: f64) -> Result<Self, SlidingError> {
        Ok(Self {
            body: self.body,
            support: self.support.clone(),
            props: self.props,
            settings: SimulationSettings {
                tolerance,
                ..self.settings
            }
            .validate()?,
        })
    }

    /// The body's mass properties.
    pub fn mass_properties(&self) -> &BodyScales {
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
        0.5 * self.props.mass() * (v.vx * v.vx + v.vy * v.vy)
            + 0.5 * self.props.inertia() * v.omega * v.omega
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
        let mut too_many = false;
        let end = self.run(&sc, y0, |_y, y_new, dense| {
            match interval {
                None => samples.push(self.sample(&sc, y_new)),
                Some(dt) => {
                    while next_sample <= y_new[TIME] {
                        // The ceiling (also the way out when `dt` is below the time's ulp).
                        if samples.len() >= SimulationSettings::MAX_SAMPLES {
                            too_many = true;
                            return true;
                        }
                        let th = solve_dense(dense, |z| z[TIME] - next_sample);
                        samples.push(self.sample(&sc, &dense.eval(th)));
                        next_sample += dt;
                    }
                }
            }
            false
        })?;
        if too_many {
            return Err(SlidingError::TooMuchWork {
                what: "slide samples (duration / sample_interval)",
                value: None,
                ceiling: SimulationSettings::MAX_SAMPLES as f64,
            });
        }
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
}

fn check_finite_pose(p: &Pose2) -> Result<(), SlidingError> {
    p.validate()
        .map(|_| ())
        .map_err(SlidingError::NonFinitePose)
}
