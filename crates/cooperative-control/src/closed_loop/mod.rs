//! The closed loop — the pushers' law on the one tick loop of the workspace
//! ([`crate::sampled`]): the law and the force distribution sampled at a rate (zero-order
//! hold) on a true pushed-body plant, with an optional seeded disturbance and an observer
//! hook ([`ClosedLoop::run_observed`]).
//!
//! Two plants take part: the controller's **model** (the part and support the law's
//! feed-forward cancels) and the simulated **truth** (the same, or another support under
//! friction error: [`ClosedLoop::run_on`]). Every tick k (the [`TickRule`]: t_k = k/rate, the
//! last tick shortened to end at the duration) measures the truth's state, evaluates the
//! generalized force ū (5.18)/(6.20) as the model's inverse dynamics of the law's commanded
//! acceleration ([`crate::PushedPlant::required_wrench`]), turns it into the body wrench Rᵀū
//! (5.7), distributes it over the contacts (5.20)/(6.32) within each agent's force limit and
//! holds the contact forces (in the contact frames, as agents pushing on the part do) until
//! the next tick. The truth integrates `m v̇ = F_support + F_agents + δF`,
//! `I₀ ω̇ = T_support + T_agents + δT` (6.1), where the disturbance δ = ε ξ ∘ (F_X, F_Y, T) is
//! the truth's friction scaled componentwise by a seeded uniform ξ ∈ [−1, 1)³ drawn once per
//! tick and a fraction ε (10 % in §6.3; 0: none): the uncertain pressure distribution of
//! §6.1.1. The loop refuses a rate at which the sampled design is unstable (see
//! [`crate::sampling`]) and more than [`MAX_TICKS`] ticks.

mod run;

pub use run::TickObservation;

use crate::distribution::{ContactForces, DistributionSettings, ForceDistributor};
use crate::error::ControlError;
use crate::law::{Controller, DesignedLaw};
use crate::sampling;
use crate::trajectory::{DesiredState, Trajectory};
use crate::{PlantState, PointContact, PushedPlant};
use graspless_core_types::{Pose2, Twist2, Wrench2};
use nalgebra::{DMatrix, Vector3};
use serde::{Deserialize, Serialize};

/// The most ticks one run may take (`duration × rate`): a documented ceiling on the work a
/// run's settings ask for, refused with [`ControlError::TooMuchWork`] above it. It is the
/// thesis's heaviest run (ch6-two-agent: 10 s at 10 kHz), about 6 s of one core at
/// opt-level 2 (a tick costs 40–70 µs with two or three agents).
pub const MAX_TICKS: usize = 100_000;

/// The one tick rule of the workspace: a run of `duration` seconds at `rate` Hz takes
/// `⌈duration · rate⌉` ticks (at least one) at `t_k = k / rate`, every one `1 / rate` long
/// except the last, which ends the run at `duration` exactly.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TickRule {
    /// Number of ticks.
    pub ticks: usize,
    /// The tick period 1/rate (s).
    pub period: f64,
    /// The run's duration (s): the last tick ends here.
    pub duration: f64,
}

impl TickRule {
    /// The rule for `duration` (s, > 0) at `rate` (Hz, > 0); refused above [`MAX_TICKS`].
    pub fn new(duration: f64, rate: f64) -> Result<Self, ControlError> {
        if !(duration.is_finite() && duration > 0.0) {
            return Err(ControlError::setting(
                "duration",
                format!("must be finite and positive, got {duration}"),
            ));
        }
        if !(rate.is_finite() && rate > 0.0) {
            return Err(ControlError::setting(
                "rate",
                format!("must be finite and positive, got {rate}"),
            ));
        }
        // A product a rounding above an integer is that integer (no sliver of a last tick).
        let exact = duration * rate;
        if !(exact <= MAX_TICKS as f64) {
            return Err(ControlError::TooMuchWork {
                what: "closed-loop ticks (duration × rate)",
                asked: exact,
                limit: MAX_TICKS,
            });
        }
        let ticks = ((exact * (1.0 - 1e-12)).ceil() as usize).max(1);
        Ok(Self {
            ticks,
            period: 1.0 / rate,
            duration,
        })
    }

    /// The start time of tick `k` (s).
    pub fn time(&self, k: usize) -> f64 {
        k as f64 * self.period
    }

    /// The length of tick `k` (s): the period, the last tick up to `duration`.
    pub fn step(&self, k: usize) -> f64 {
        if k + 1 >= self.ticks {
            (self.duration - self.time(k)).max(0.0)
        } else {
            self.period
        }
    }
}

/// Settings of a closed-loop run. Every field has a documented default.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ClosedLoopSettings {
    /// Control rate (Hz). Default `None`: [`sampling::default_rate`] of the design.
    pub rate: Option<f64>,
    /// Simulated time (s). Default 10.
    pub duration: f64,
    /// Disturbance as a fraction of the friction, ε ∈ [0, 1]. Default 0.
    pub disturbance: f64,
    /// Seed of the disturbance. Default 0.
    pub seed: u64,
    /// Record every this many ticks (tick 0 always); 0 records none. Default 1.
    pub record_every: usize,
    /// Final position error (m) under which the run counts as tracked. Default 0.01.
    pub tracking_tolerance: f64,
    /// Position error (m) beyond which the run stops as diverged. Default 100.
    pub divergence_limit: f64,
}

impl Default for ClosedLoopSettings {
    fn default() -> Self {
        Self {
            rate: None,
            duration: 10.0,
            disturbance: 0.0,
            seed: 0,
            record_every: 1,
            tracking_tolerance: 0.01,
            divergence_limit: 100.0,
        }
    }
}

impl ClosedLoopSettings {
    /// Checks every field's range.
    pub fn validate(&self) -> Result<Self, ControlError> {
        if let Some(r) = self.rate {
            if !(r.is_finite() && r > 0.0) {
                return Err(ControlError::setting(
                    "rate",
                    format!("must be finite and positive, got {r}"),
                ));
            }
        }
        if !(self.duration.is_finite() && self.duration > 0.0) {
            return Err(ControlError::setting(
                "duration",
                format!("must be finite and positive, got {}", self.duration),
            ));
        }
        if !(0.0..=1.0).contains(&self.disturbance) {
            return Err(ControlError::setting(
                "disturbance",
                format!("must be in [0, 1], got {}", self.disturbance),
            ));
        }
        if !(self.tracking_tolerance.is_finite() && self.tracking_tolerance > 0.0) {
            return Err(ControlError::setting(
                "tracking_tolerance",
                "must be finite and positive",
            ));
        }
        if !(self.divergence_limit.is_finite() && self.divergence_limit > 0.0) {
            return Err(ControlError::setting(
                "divergence_limit",
                "must be finite and positive",
            ));
        }
        Ok(self.clone())
    }
}

/// How a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ClosedLoopStatus {
    /// Final position error within tolerance, every tick's wrench produced exactly.
    Tracked,
    /// Within tolerance, but some ticks were limited (force limit or least violation).
    Saturated,
    /// The final position error exceeds the tolerance.
    Missed,
    /// The error exceeded the divergence limit; the run stopped early.
    Diverged,
}

/// One recorded tick.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ClosedLoopSample {
    /// Time (s).
    pub t: f64,
    /// Measured pose, world frame.
    pub pose: Pose2,
    /// Measured velocity (ẋ, ẏ, θ̇), world frame.
    pub velocity: Twist2,
    /// The desired state.
    pub desired: DesiredState,
    /// The generalized force ū (world frame, about the COM).
    pub generalized_force: Wrench2,
    /// The contact forces held over the tick.
    pub forces: ContactForces,
    /// The disturbance factors ε ξ of the tick, per component of the true friction
    /// (dimensionless; zero without a disturbance).
    pub disturbance: Vector3<f64>,
}

/// The result of a closed-loop run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ClosedLoopRun {
    /// How the run ended.
    pub status: ClosedLoopStatus,
    /// The control rate (Hz).
    pub rate: f64,
    /// Ticks simulated.
    pub ticks: usize,
    /// Time simulated (s): the settings' duration unless the run diverged earlier.
    pub duration: f64,
    /// Spectral radius of the sampled nominal error map at this rate (< 1).
    pub spectral_radius: f64,
    /// The lowest rate (Hz) holding the design.
    pub lowest_stable_rate: f64,
    /// Recorded ticks.
    pub samples: Vec<ClosedLoopSample>,
    /// The pose after the last tick (the delivered state).
    pub final_pose: Pose2,
    /// The velocity after the last tick.
    pub final_velocity: Twist2,
    /// Largest position error |(x, y) − (x_d, y_d)| (m) over the ticks.
    pub max_position_error: f64,
    /// Position error at the end (m).
    pub final_position_error: f64,
    /// Largest |θ − θ_d| (rad).
    pub max_orientation_error: f64,
    /// |θ − θ_d| at the end (rad).
    pub final_orientation_error: f64,
    /// Largest normal force of any agent (N).
    pub max_normal_force: f64,
    /// Each agent's largest normal force (N), in contact order.
    pub peak_normal_force: Vec<f64>,
    /// Largest cone, sign or limit violation of the distributed forces (N).
    pub max_cone_violation: f64,
    /// Largest |required − achieved| body wrench (N / N·m, Euclidean).
    pub max_wrench_violation: f64,
    /// Largest |ū| force part (N).
    pub max_generalized_force: f64,
    /// Ticks whose forces hit the force limit.
    pub saturated_ticks: usize,
    /// Ticks that needed the least-violation fallback.
    pub least_violation_ticks: usize,
    /// Ticks that were limited either way (force limit or least violation).
    pub limited_ticks: usize,
    /// Whether each agent's normal force stayed positive on every tick.
    pub kept_pushing: Vec<bool>,
    /// Each agent's smallest normal force (N).
    pub min_normal_force: Vec<f64>,
    /// Mean |u_k − u_{k−1}| (N) per tick: how much the forces jump.
    pub mean_force_change: f64,
    /// Largest |u_k − u_{k−1}| (N).
    pub max_force_change: f64,
    /// ∫ |position error|² dt (m²·s): the tracking cost.
    pub tracking_cost: f64,
}

/// One control tick's output.
#[derive(Debug, Clone, PartialEq)]
pub struct Tick {
    /// The desired state.
    pub desired: DesiredState,
    /// ū (world frame, about the COM).
    pub generalized_force: Wrench2,
    /// The distributed contact forces.
    pub forces: ContactForces,
}

/// A designed closed loop: the law designed for the controller's model plant, the force
/// distribution over the contacts, and the control rate. The one tick loop of the
/// workspace: scenarios, the transfer's acceleration stage and its Monte Carlo run on it.
#[derive(Debug, Clone)]
pub struct ClosedLoop {
    model: PushedPlant,
    law: DesignedLaw,
    distributor: ForceDistributor,
    settings: ClosedLoopSettings,
    rate: f64,
    rule: TickRule,
    spectral_radius: f64,
    lowest_stable_rate: f64,
}

impl ClosedLoop {
    /// Designs the law, checks the rate and builds the distributor for `contacts` on the
    /// controller's `model` plant (its part and support are what the law's feed-forward
    /// cancels; the per-agent force limit is `distribution.force_limit`).
    pub fn new(
        model: PushedPlant,
        contacts: Vec<PointContact>,
        controller: &Controller,
        distribution: DistributionSettings,
        settings: ClosedLoopSettings,
    ) -> Result<Self, ControlError> {
        let settings = settings.validate()?;
        let law = controller.design()?;
        let (kp, kd) = law.error_gains();
        let rate = match settings.rate {
            Some(r) => r,
            None => sampling::default_rate(&kp, &kd)?,
        };
        // The work ceiling first: a rate too high to run is refused as such, before the
        // sampled design is checked (at 1e300 Hz its spectral radius rounds to 1).
        let rule = TickRule::new(settings.duration, rate)?;
        let spectral_radius = sampling::check_rate(&kp, &kd, rate)?;
        let lowest_stable_rate = sampling::lowest_stable_rate(&kp, &kd)?;
        let distributor = ForceDistributor::new(&contacts, model.part().radius(), distribution)?;
        Ok(Self {
            model,
            law,
            distributor,
            settings,
            rate,
            rule,
            spectral_radius,
            lowest_stable_rate,
        })
    }

    /// The control rate (Hz).
    pub fn rate(&self) -> f64 {
        self.rate
    }

    /// The settings.
    pub fn settings(&self) -> &ClosedLoopSettings {
        &self.settings
    }

    /// Records every `every` ticks in later runs (0: none; see
    /// [`ClosedLoopSettings::record_every`]).
    pub fn set_record_every(&mut self, every: usize) {
        self.settings.record_every = every;
    }

    /// The tick rule of a run (the settings' duration at the loop's rate).
    pub fn tick_rule(&self) -> TickRule {
        self.rule
    }

    /// The designed law.
    pub fn law(&self) -> &DesignedLaw {
        &self.law
    }

    /// The contacts.
    pub fn contacts(&self) -> &[PointContact] {
        self.distributor.contacts()
    }

    /// The body-frame wrench matrix W.
    pub fn wrench_matrix(&self) -> &DMatrix<f64> {
        self.distributor.wrench_matrix()
    }

    /// The controller's model plant.
    pub fn model(&self) -> &PushedPlant {
        &self.model
    }

    /// One control tick at time `t` in `state`: the law (5.18)/(6.20) on the model plant,
    /// then the distribution (5.20)/(6.32) of `Rᵀ ū` (5.7).
    pub fn tick(
        &self,
        trajectory: &dyn Trajectory,
        t: f64,
        state: &PlantState,
        previous: Option<&[f64]>,
    ) -> Result<Tick, ControlError> {
        self.tick_with(
            &self.model,
            &self.distributor,
            trajectory,
            t,
            state,
            previous,
        )
    }

    fn tick_with(
        &self,
        model: &PushedPlant,
        distributor: &ForceDistributor,
        trajectory: &dyn Trajectory,
        t: f64,
        state: &PlantState,
        previous: Option<&[f64]>,
    ) -> Result<Tick, ControlError> {
        let desired = trajectory.desired(t);
        let u = self.law.generalized_force(model, state, &desired);
        let forces = distributor.distribute(&u.world_to_body(&state.pose), previous)?;
        Ok(Tick {
            desired,
            generalized_force: u,
            forces,
        })
    }
}
