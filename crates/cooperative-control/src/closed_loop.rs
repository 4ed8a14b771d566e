//! The closed loop: the law and the force distribution sampled at a rate (zero-order hold) on
//! the true pushed-body plant, with a seeded disturbance.
//!
//! Every tick k (t_k = k/rate) measures the plant state, evaluates the generalized force ū
//! (5.18)/(6.20) with the modelled friction f(q), turns it into the body wrench Rᵀū (5.7),
//! distributes it over the contacts (5.20)/(6.32) and holds the contact forces (in the contact
//! frames, as agents pushing on the part do) until the next tick. The plant integrates
//! `m v̇ = F_support + F_agents + δF`, `I₀ ω̇ = T_support + T_agents + δT` (6.1), where the
//! disturbance δ = ε ξ ∘ (F_X, F_Y, T) is the friction scaled componentwise by a seeded uniform
//! ξ ∈ [−1, 1)³ drawn once per tick and a fraction ε (10 % in §6.3): the uncertain pressure
//! distribution of §6.1.1. The loop refuses a rate at which the sampled design is unstable
//! (see [`crate::sampling`]).

use crate::distribution::{ContactForces, DistributionSettings, ForceDistributor};
use crate::error::ControlError;
use crate::law::{Controller, DesignedLaw};
use crate::rng::SplitMix64;
use crate::sampling;
use crate::trajectory::{DesiredState, Trajectory};
use crate::{wrench_matrix, PlantState, PointContact, PushedPlant, SupportModel};
use graspless_core_types::{Pose2, Twist2, Wrench2};
use graspless_geometry::Part;
use graspless_sliding_dynamics::SimulationSettings;
use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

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
    /// Record every this many ticks (tick 0 always). Default 1.
    pub record_every: usize,
    /// Final position error (m) under which the run counts as tracked. Default 0.01.
    pub tracking_tolerance: f64,
    /// Position error (m) beyond which the run stops as diverged. Default 100.
    pub divergence_limit: f64,
    /// Settings of the plant's integrator. Default `SimulationSettings::default()`.
    pub plant: SimulationSettings,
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
            plant: SimulationSettings::default(),
        }
    }
}

impl ClosedLoopSettings {
    /// Checks every field's range.
    pub fn validate(&self) -> Result<(), ControlError> {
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
        if self.record_every == 0 {
            return Err(ControlError::setting("record_every", "must be at least 1"));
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
        Ok(())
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
    /// Measured pose (x, y, θ), world frame.
    pub pose: [f64; 3],
    /// Measured velocity (ẋ, ẏ, θ̇), world frame.
    pub velocity: [f64; 3],
    /// The desired state.
    pub desired: DesiredState,
    /// The generalized force ū (world frame, N, N, N·m).
    pub generalized_force: [f64; 3],
    /// The contact forces held over the tick.
    pub forces: ContactForces,
    /// The disturbance wrench factor ε ξ of the tick.
    pub disturbance: [f64; 3],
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
    /// Spectral radius of the sampled nominal error map at this rate (< 1).
    pub spectral_radius: f64,
    /// The lowest rate (Hz) holding the design.
    pub lowest_stable_rate: f64,
    /// Recorded ticks.
    pub samples: Vec<ClosedLoopSample>,
    /// The state after the last tick.
    pub final_pose: [f64; 3],
    /// The velocity after the last tick.
    pub final_velocity: [f64; 3],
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
    /// ū (world frame).
    pub generalized_force: [f64; 3],
    /// The distributed contact forces.
    pub forces: ContactForces,
}

/// A designed closed loop on a part, its support and its contacts.
#[derive(Debug, Clone)]
pub struct ClosedLoop {
    plant: PushedPlant,
    contacts: Vec<PointContact>,
    law: DesignedLaw,
    distributor: ForceDistributor,
    settings: ClosedLoopSettings,
    rate: f64,
    spectral_radius: f64,
    lowest_stable_rate: f64,
}

fn pose3(p: &Pose2) -> [f64; 3] {
    [p.x, p.y, p.theta]
}

fn twist3(v: &Twist2) -> [f64; 3] {
    [v.vx, v.vy, v.omega]
}

impl ClosedLoop {
    /// Designs the law for the part, checks the rate, and builds the distributor.
    pub fn new(
        part: Part,
        support: SupportModel,
        contacts: Vec<PointContact>,
        controller: &Controller,
        distribution: DistributionSettings,
        settings: ClosedLoopSettings,
    ) -> Result<Self, ControlError> {
        settings.validate()?;
        if contacts.is_empty() {
            return Err(ControlError::setting(
                "contacts",
                "at least one contact is needed",
            ));
        }
        let law = controller.design(part.mass(), part.inertia())?;
        let (kp, kd) = law.error_gains();
        let rate = match settings.rate {
            Some(r) => r,
            None => sampling::default_rate(&kp, &kd)?,
        };
        let spectral_radius = sampling::check_rate(&kp, &kd, rate)?;
        let lowest_stable_rate = sampling::lowest_stable_rate(&kp, &kd)?;
        let w = wrench_matrix(&contacts);
        let mu = contacts.iter().map(|c| c.mu).collect();
        let distributor = ForceDistributor::new(w, mu, part.radius(), distribution)?;
        let plant = PushedPlant::new(part, support, settings.plant)?;
        Ok(Self {
            plant,
            contacts,
            law,
            distributor,
            settings,
            rate,
            spectral_radius,
            lowest_stable_rate,
        })
    }

    /// The control rate (Hz).
    pub fn rate(&self) -> f64 {
        self.rate
    }

    /// The designed law.
    pub fn law(&self) -> &DesignedLaw {
        &self.law
    }

    /// The contacts.
    pub fn contacts(&self) -> &[PointContact] {
        &self.contacts
    }

    /// The body-frame wrench matrix W.
    pub fn wrench_matrix(&self) -> &DMatrix<f64> {
        self.distributor.wrench_matrix()
    }

    /// The plant.
    pub fn plant(&self) -> &PushedPlant {
        &self.plant
    }

    /// The modelled support friction on the part in `state`, world frame about the COM.
    pub fn friction(&self, state: &PlantState) -> Wrench2 {
        let bt = state.twist.world_to_body(&state.pose);
        let load = self.plant.support().load(self.plant.part(), &bt);
        let f = state.pose.rotate(load.force());
        Wrench2::new(f.x, f.y, load.torque)
    }

    /// One control tick at time `t` in `state`: law (5.18)/(6.20), then distribution.
    pub fn tick(
        &self,
        trajectory: &dyn Trajectory,
        t: f64,
        state: &PlantState,
        previous: Option<&[f64]>,
    ) -> Result<Tick, ControlError> {
        let desired = trajectory.desired(t);
        let part = self.plant.part();
        let fr = self.friction(state);
        let friction = [
            fr.fx / part.mass(),
            fr.fy / part.mass(),
            fr.torque / part.inertia(),
        ];
        let u = self.law.generalized_force(
            pose3(&state.pose),
            twist3(&state.twist),
            &desired,
            friction,
        );
        let (s, c) = state.pose.theta.sin_cos();
        let body = [c * u[0] + s * u[1], -s * u[0] + c * u[1], u[2]];
        let forces = self.distributor.distribute(body, previous)?;
        Ok(Tick {
            desired,
            generalized_force: u,
            forces,
        })
    }

    /// Simulates the loop from `initial` over the settings' duration.
    pub fn run(
        &self,
        trajectory: &dyn Trajectory,
        initial: PlantState,
    ) -> Result<ClosedLoopRun, ControlError> {
        let s = &self.settings;
        initial.pose.validate()?;
        for v in twist3(&initial.twist) {
            if !v.is_finite() {
                return Err(ControlError::setting("initial.twist", "must be finite"));
            }
        }
        let h = 1.0 / self.rate;
        let ticks = (s.duration * self.rate).round().max(1.0) as usize;
        let n = self.contacts.len();
        let mut rng = SplitMix64::new(s.seed);
        let mut state = initial;
        let mut previous: Option<Vec<f64>> = None;
        let mut samples = Vec::with_capacity(ticks / s.record_every + 2);
        let mut run = ClosedLoopRun {
            status: ClosedLoopStatus::Tracked,
            rate: self.rate,
            ticks: 0,
            spectral_radius: self.spectral_radius,
            lowest_stable_rate: self.lowest_stable_rate,
            samples: Vec::new(),
            final_pose: [0.0; 3],
            final_velocity: [0.0; 3],
            max_position_error: 0.0,
            final_position_error: 0.0,
            max_orientation_error: 0.0,
            final_orientation_error: 0.0,
            max_normal_force: 0.0,
            max_cone_violation: 0.0,
            max_wrench_violation: 0.0,
            max_generalized_force: 0.0,
            saturated_ticks: 0,
            least_violation_ticks: 0,
            kept_pushing: vec![true; n],
            min_normal_force: vec![f64::INFINITY; n],
            mean_force_change: 0.0,
            max_force_change: 0.0,
            tracking_cost: 0.0,
        };
        let errors = |state: &PlantState, d: &DesiredState| {
            (
                (state.pose.x - d.pose[0]).hypot(state.pose.y - d.pose[1]),
                (state.pose.theta - d.pose[2]).abs(),
            )
        };
        let mut diverged = false;
        for k in 0..ticks {
            let t = k as f64 * h;
            let tick = self.tick(trajectory, t, &state, previous.as_deref())?;
            let (pe, oe) = errors(&state, &tick.desired);
            run.max_position_error = run.max_position_error.max(pe);
            run.max_orientation_error = run.max_orientation_error.max(oe);
            run.tracking_cost += pe * pe * h;
            let f = &tick.forces;
            run.max_normal_force = run.max_normal_force.max(f.max_normal);
            run.max_cone_violation = run.max_cone_violation.max(f.cone_violation);
            let wv = f.violation.iter().map(|v| v * v).sum::<f64>().sqrt();
            run.max_wrench_violation = run.max_wrench_violation.max(wv);
            run.max_generalized_force = run
                .max_generalized_force
                .max(tick.generalized_force[0].hypot(tick.generalized_force[1]));
            run.saturated_ticks += usize::from(f.at_limit);
            run.least_violation_ticks += usize::from(f.least_violation);
            for i in 0..n {
                let fn_i = f.forces[2 * i];
                run.min_normal_force[i] = run.min_normal_force[i].min(fn_i);
                run.kept_pushing[i] &= fn_i > 1e-9 * f.max_normal.max(1e-12);
            }
            if let Some(p) = &previous {
                let d = p
                    .iter()
                    .zip(&f.forces)
                    .map(|(a, b)| (a - b) * (a - b))
                    .sum::<f64>()
                    .sqrt();
                run.mean_force_change += d / (ticks.max(2) - 1) as f64;
                run.max_force_change = run.max_force_change.max(d);
            }
            let xi = if s.disturbance > 0.0 {
                [0, 1, 2].map(|_| s.disturbance * rng.symmetric())
            } else {
                [0.0; 3]
            };
            if k % s.record_every == 0 {
                samples.push(ClosedLoopSample {
                    t,
                    pose: pose3(&state.pose),
                    velocity: twist3(&state.twist),
                    desired: tick.desired,
                    generalized_force: tick.generalized_force,
                    forces: tick.forces.clone(),
                    disturbance: xi,
                });
            }
            let contacts = &self.contacts;
            let u = &tick.forces.forces;
            let plant = &self.plant;
            let apply = |_: f64, st: &PlantState| {
                let mut body = Wrench2::ZERO;
                for (i, c) in contacts.iter().enumerate() {
                    body += c.wrench(u[2 * i], u[2 * i + 1]);
                }
                let fw = st.pose.rotate(body.force());
                let mut w = Wrench2::new(fw.x, fw.y, body.torque);
                if s.disturbance > 0.0 {
                    let bt = st.twist.world_to_body(&st.pose);
                    let load = plant.support().load(plant.part(), &bt);
                    let lf = st.pose.rotate(load.force());
                    w += Wrench2::new(xi[0] * lf.x, xi[1] * lf.y, xi[2] * load.torque);
                }
                w
            };
            state = self.plant.advance(&state, t, h, apply)?;
            run.ticks = k + 1;
            previous = Some(tick.forces.forces);
            let d_next = trajectory.desired(t + h);
            let (pe, _) = errors(&state, &d_next);
            if !(pe <= s.divergence_limit) {
                diverged = true;
                break;
            }
        }
        let t_end = run.ticks as f64 * h;
        let d_end = trajectory.desired(t_end);
        let (pe, oe) = errors(&state, &d_end);
        run.final_position_error = pe;
        run.final_orientation_error = oe;
        run.final_pose = pose3(&state.pose);
        run.final_velocity = twist3(&state.twist);
        if !diverged {
            run.max_position_error = run.max_position_error.max(pe);
            run.max_orientation_error = run.max_orientation_error.max(oe);
        }
        run.status = if diverged || !pe.is_finite() {
            ClosedLoopStatus::Diverged
        } else if pe > s.tracking_tolerance {
            ClosedLoopStatus::Missed
        } else if run.saturated_ticks + run.least_violation_ticks > 0 {
            ClosedLoopStatus::Saturated
        } else {
            ClosedLoopStatus::Tracked
        };
        run.samples = samples;
        Ok(run)
    }
}
