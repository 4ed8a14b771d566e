//! The tracking acceleration stage: cooperative pushers (ch. 5–6) track the acceleration
//! trajectory on the true pushed-body plant, then let go.
//!
//! Per candidate ([`AccelerationStage::prepare`]): the contacts are chosen among boundary
//! samples by `cooperative_control::placement::choose_contacts` (smallest peak normal force
//! over the trajectory, every tick feasible in the friction cones); a set whose peak exceeds
//! `pushers.max_force` is refused. The law (ch. 5 backstepping with the QP (5.20), or ch. 6
//! H∞ with the min-max LP (6.32)) is designed on the **nominal** support, with the force
//! limit `max_force` in the distribution (least-violation when a tick cannot be produced).
//!
//! Per run ([`PreparedStage::deliver`]): every tick the law measures the plant and computes
//! the contact forces with the nominal friction model (`ClosedLoop::tick`); the forces are
//! held over the tick on a `PushedPlant` with the **true** support. At the end of the
//! trajectory the pushers let go and the part leaves with whatever pose and velocity the
//! tracking gave it: the slide that follows is simulated from that state, so tracking error
//! shows up in the final pose rather than being assumed away.
//!
//! **Release correction.** Even on the nominal model the tracked part does not arrive at the
//! planned release state: the part sticks at rest until the law's feedback overcomes the
//! static friction (the law models no friction at zero velocity), the gains are slow next to
//! a sub-second trajectory, and the forces are held over each tick. That lag is systematic,
//! so `prepare` corrects for it like a shooting method, on the nominal model only: track,
//! measure the delivered pose and velocity, move the commanded trajectory's end state by the
//! miss (`target += planned − delivered`), repeat `corrections` times. The commanded
//! trajectory is then fixed; every run (nominal or Monte Carlo) tracks it on its own true
//! support, and the final pose is always the forward-simulated slide from what was
//! delivered.

use super::monte_carlo::{AccelerationStage, Delivered, PreparedStage};
use super::planner::{Pushers, TransferCandidate};
use super::task::ControllerChoice;
use super::trajectory::AccelerationTrajectory;
use crate::AgentError;
use graspless_cooperative_control::placement::{choose_contacts, PlacementSettings};
use graspless_cooperative_control::thesis;
use graspless_cooperative_control::{
    ClosedLoop, ClosedLoopSettings, Controller, DistributionSettings, InfeasiblePolicy, PlantState,
    PointContact, PushedPlant, Trajectory,
};
use graspless_core_types::{Pose2, Twist2, Wrench2};
use graspless_geometry::{Part, SupportModel};
use graspless_sliding_dynamics::SimulationSettings;
use serde::{Deserialize, Serialize};

/// The default control rate of the backstepping stage (Hz).
pub const BACKSTEPPING_RATE: f64 = 200.0;

/// Settings of the tracking stage. Every field has a documented default.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TrackingSettings {
    /// Control rate (Hz, zero-order hold). Default `None`: 200 Hz for backstepping (error
    /// poles near −4 s⁻¹), the cooperative-control default rate of the design for H∞ (the
    /// §6.3.1 design needs more than 565 Hz). Refused when the sampled design is unstable.
    pub rate: Option<f64>,
    /// Boundary samples offered to the contact search (evenly spaced in the boundary
    /// parameter, half a step off the first corner). Default 12.
    pub contact_candidates: usize,
    /// Trajectory samples of the contact search. Default 41.
    pub placement_samples: usize,
    /// Attenuation γ of the ch. 6 H∞ design (§6.3.1 gains). Default 0.1.
    pub gamma: f64,
    /// Release corrections on the nominal model (see the module docs). Default 2.
    pub corrections: usize,
}

impl Default for TrackingSettings {
    fn default() -> Self {
        Self {
            rate: None,
            contact_candidates: 12,
            placement_samples: 41,
            gamma: 0.1,
            corrections: 2,
        }
    }
}

impl TrackingSettings {
    /// Checks every field.
    pub fn validate(&self) -> Result<Self, AgentError> {
        if let Some(r) = self.rate {
            crate::error::positive("tracking.rate", r)?;
        }
        crate::error::positive("tracking.gamma", self.gamma)?;
        if self.contact_candidates < 3 {
            return Err(AgentError::setting(
                "tracking.contact_candidates",
                "must be ≥ 3",
            ));
        }
        if self.corrections > 20 {
            return Err(AgentError::setting("tracking.corrections", "must be ≤ 20"));
        }
        if self.placement_samples < 2 {
            return Err(AgentError::setting(
                "tracking.placement_samples",
                "must be ≥ 2",
            ));
        }
        Ok(*self)
    }
}

/// The default acceleration stage: track the trajectory with cooperative pushers.
#[derive(Debug, Clone)]
pub struct TrackedRelease {
    controller: ControllerChoice,
    pushers: Pushers,
    nominal: SupportModel,
    settings: TrackingSettings,
}

impl TrackedRelease {
    /// The stage for `pushers` running `controller`, designed on the `nominal` support.
    pub fn new(
        controller: ControllerChoice,
        pushers: Pushers,
        nominal: SupportModel,
        settings: TrackingSettings,
    ) -> Result<Self, AgentError> {
        let pushers = pushers.validate()?;
        if !(2..=3).contains(&pushers.count) {
            return Err(AgentError::setting(
                "pushers.count",
                format!(
                    "the tracking stage drives 2 or 3 pushers, got {}",
                    pushers.count
                ),
            ));
        }
        Ok(Self {
            controller,
            pushers,
            nominal: nominal.validate()?,
            settings: settings.validate()?,
        })
    }

    /// The cooperative-control law of the controller choice (the crate's published gains).
    pub fn law(&self) -> Controller {
        match self.controller {
            ControllerChoice::Backstepping => thesis::backstepping(),
            ControllerChoice::HInfinity => Controller::thesis_h_infinity(self.settings.gamma),
        }
    }

    /// The force distribution of the controller choice, limited to `max_force`.
    pub fn distribution(&self) -> DistributionSettings {
        let base = match self.controller {
            ControllerChoice::Backstepping => thesis::quadratic_distribution(),
            ControllerChoice::HInfinity => thesis::minmax_distribution(),
        };
        DistributionSettings {
            force_limit: Some(self.pushers.max_force),
            infeasible: InfeasiblePolicy::LeastViolation,
            ..base
        }
    }

    /// The boundary samples offered to the contact search.
    pub fn contact_candidates(&self, part: &Part) -> Result<Vec<PointContact>, AgentError> {
        let n = self.settings.contact_candidates;
        (0..n)
            .map(|k| {
                let t = (k as f64 + 0.5) / n as f64;
                Ok(PointContact::at_parameter(part, t, self.pushers.friction)?)
            })
            .collect()
    }

    /// Chooses the contacts and designs the closed loop for `candidate` (the concrete form
    /// of [`AccelerationStage::prepare`], for callers that want the recorded run).
    pub fn prepare_tracking(
        &self,
        part: &Part,
        candidate: &TransferCandidate,
    ) -> Result<PreparedTracking, AgentError> {
        let trajectory = candidate.trajectory;
        let candidates = self.contact_candidates(part)?;
        let placement = choose_contacts(
            part,
            &self.nominal,
            &candidates,
            &trajectory,
            &PlacementSettings {
                agents: self.pushers.count,
                samples: self.settings.placement_samples,
                duration: trajectory.duration,
            },
        )?
        .ok_or_else(|| AgentError::TransferInfeasible {
            reason: format!(
                "no {} contacts among {} boundary samples produce the acceleration in their friction cones",
                self.pushers.count,
                candidates.len()
            ),
        })?;
        if placement.peak_normal_force > self.pushers.max_force {
            return Err(AgentError::TransferInfeasible {
                reason: format!(
                    "the acceleration needs {:.3} N on one pusher, max_force is {:.3} N",
                    placement.peak_normal_force, self.pushers.max_force
                ),
            });
        }
        let contacts: Vec<PointContact> =
            placement.indices.iter().map(|&i| candidates[i]).collect();
        let law = self.law();
        let closed_loop = ClosedLoop::new(
            part.clone(),
            self.nominal.clone(),
            contacts.clone(),
            &law,
            self.distribution(),
            ClosedLoopSettings {
                rate: self.settings.rate.or(match self.controller {
                    ControllerChoice::Backstepping => Some(BACKSTEPPING_RATE),
                    ControllerChoice::HInfinity => None,
                }),
                duration: trajectory.duration,
                ..ClosedLoopSettings::default()
            },
        )?;
        let mut prepared = PreparedTracking {
            part: part.clone(),
            planned: trajectory,
            trajectory,
            contacts,
            planned_peak_force: placement.peak_normal_force,
            closed_loop,
            corrections: Vec::new(),
            nominal_delivery: None,
        };
        prepared.correct(&self.nominal, self.settings.corrections)?;
        Ok(prepared)
    }
}

impl AccelerationStage for TrackedRelease {
    fn name(&self) -> &'static str {
        "tracking"
    }

    fn prepare<'a>(
        &'a self,
        part: &'a Part,
        candidate: &TransferCandidate,
    ) -> Result<Box<dyn PreparedStage + 'a>, AgentError> {
        Ok(Box::new(self.prepare_tracking(part, candidate)?))
    }
}

/// The tracking stage prepared for one candidate: contacts chosen, law designed.
#[derive(Debug, Clone)]
pub struct PreparedTracking {
    part: Part,
    planned: AccelerationTrajectory,
    trajectory: AccelerationTrajectory,
    corrections: Vec<ReleaseMiss>,
    contacts: Vec<PointContact>,
    planned_peak_force: f64,
    closed_loop: ClosedLoop,
    /// The last correction round's run on the nominal support (tracking is deterministic:
    /// a nominal delivery is this run, not a fifth one).
    nominal_delivery: Option<(SupportModel, Delivered)>,
}

/// How far the tracked release missed the planned one on the nominal model, before one
/// correction.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ReleaseMiss {
    /// Position (m).
    pub position: f64,
    /// Orientation (rad, absolute).
    pub orientation: f64,
    /// COM speed (m/s).
    pub speed: f64,
    /// Spin (rad/s, absolute).
    pub spin: f64,
}

/// One recorded control tick of the tracking stage.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrackSample {
    /// Time (s).
    pub t: f64,
    /// Measured pose.
    pub pose: Pose2,
    /// Desired pose.
    pub desired: Pose2,
    /// Normal force of each pusher held over the tick (N).
    pub normal: Vec<f64>,
    /// Tangential force of each pusher (N).
    pub tangential: Vec<f64>,
}

/// A tracked acceleration stage.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrackedRun {
    /// What was handed over at release.
    pub delivered: Delivered,
    /// The contacts (body frame).
    pub contacts: Vec<PointContact>,
    /// Control rate (Hz).
    pub rate: f64,
    /// Ticks simulated.
    pub ticks: usize,
    /// Ticks whose forces hit `max_force` or needed the least-violation fallback.
    pub limited_ticks: usize,
    /// Largest |required − produced| body wrench (N / N·m).
    pub max_wrench_violation: f64,
    /// Largest position error from the trajectory (m).
    pub max_tracking_error: f64,
    /// Release pose minus the planned one: position (m).
    pub release_position_error: f64,
    /// Release orientation minus the planned one (rad, absolute).
    pub release_orientation_error: f64,
    /// |release velocity − planned| (COM speed, m/s).
    pub release_speed_error: f64,
    /// |release spin − planned| (rad/s).
    pub release_spin_error: f64,
    /// Recorded ticks (empty unless asked for).
    pub samples: Vec<TrackSample>,
}

impl PreparedTracking {
    /// The chosen contacts (body frame).
    pub fn contacts(&self) -> &[PointContact] {
        &self.contacts
    }

    /// The peak normal force the contact search predicted on the nominal trajectory (N).
    pub fn planned_peak_force(&self) -> f64 {
        self.planned_peak_force
    }

    /// The control rate (Hz).
    pub fn rate(&self) -> f64 {
        self.closed_loop.rate()
    }

    /// The commanded trajectory (the planned one with its end state corrected).
    pub fn commanded(&self) -> &AccelerationTrajectory {
        &self.trajectory
    }

    /// The nominal release misses before each correction (the last entry: after them all).
    pub fn corrections(&self) -> &[ReleaseMiss] {
        &self.corrections
    }

    /// Shooting on the nominal model: `rounds` times, track, then move the commanded end
    /// state by the miss; records the misses (and the final one).
    fn correct(&mut self, nominal: &SupportModel, rounds: usize) -> Result<(), AgentError> {
        let goal = (self.planned.release, self.planned.release_velocity);
        for round in 0..=rounds {
            let run = self.track(nominal, false)?;
            self.corrections.push(ReleaseMiss {
                position: run.release_position_error,
                orientation: run.release_orientation_error,
                speed: run.release_speed_error,
                spin: run.release_spin_error,
            });
            if round == rounds {
                self.nominal_delivery = Some((nominal.clone(), run.delivered));
                break;
            }
            let (p, v) = (run.delivered.pose, run.delivered.velocity);
            let t = &self.trajectory;
            let pose = Pose2::try_new(
                t.release.x + goal.0.x - p.x,
                t.release.y + goal.0.y - p.y,
                t.release.theta + goal.0.theta - p.theta,
            )?;
            let twist = Twist2::try_new(
                t.release_velocity.vx + goal.1.vx - v.vx,
                t.release_velocity.vy + goal.1.vy - v.vy,
                t.release_velocity.omega + goal.1.omega - v.omega,
            )?;
            self.trajectory = AccelerationTrajectory::new(t.start, pose, twist, t.duration)?;
        }
        Ok(())
    }

    /// Tracks the commanded trajectory on a plant with the true `support`, recording every
    /// tick when `record`; the pushers let go at the trajectory's end. Release errors are
    /// measured against the planned release state.
    pub fn track(&self, support: &SupportModel, record: bool) -> Result<TrackedRun, AgentError> {
        let tr = &self.trajectory;
        let plant = PushedPlant::new(
            self.part.clone(),
            support.clone(),
            SimulationSettings::default(),
        )?;
        // A run of its own: the clone's force distributor builds its solver afresh at the
        // first tick, so a run's forces do not depend on earlier or concurrent runs (clarabel's
        // kept solver carries state between ticks; a shared one made seeded Monte Carlo runs
        // differ at 1e-12 between repetitions).
        let closed_loop = self.closed_loop.clone();
        let h = 1.0 / closed_loop.rate();
        let ticks = ((tr.duration / h).ceil() as usize).max(1);
        let n = self.contacts.len();
        let mut state = PlantState::at_rest(tr.start);
        let mut previous: Option<Vec<f64>> = None;
        let mut peaks = vec![0.0f64; n];
        let (mut limited, mut max_wv, mut max_err) = (0usize, 0.0f64, 0.0f64);
        let mut samples = Vec::with_capacity(if record { ticks + 1 } else { 0 });
        for k in 0..ticks {
            let t = k as f64 * h;
            let dt = h.min(tr.duration - t);
            let tick = closed_loop.tick(tr, t, &state, previous.as_deref())?;
            let d = tick.desired;
            max_err = max_err.max((state.pose.x - d.pose[0]).hypot(state.pose.y - d.pose[1]));
            let f = &tick.forces;
            limited += usize::from(f.at_limit || f.least_violation);
            max_wv = max_wv.max(f.violation.iter().map(|v| v * v).sum::<f64>().sqrt());
            for (i, p) in peaks.iter_mut().enumerate() {
                *p = p.max(f.forces[2 * i]);
            }
            if record {
                samples.push(TrackSample {
                    t,
                    pose: state.pose,
                    desired: Pose2::new(d.pose[0], d.pose[1], d.pose[2]),
                    normal: (0..n).map(|i| f.forces[2 * i]).collect(),
                    tangential: (0..n).map(|i| f.forces[2 * i + 1]).collect(),
                });
            }
            let body = self
                .contacts
                .iter()
                .enumerate()
                .fold(Wrench2::ZERO, |acc, (i, c)| {
                    acc + c.wrench(f.forces[2 * i], f.forces[2 * i + 1])
                });
            state = plant.advance(&state, t, dt, |_, st| {
                let fw = st.pose.rotate(body.force());
                Wrench2::new(fw.x, fw.y, body.torque)
            })?;
            previous = Some(tick.forces.forces);
        }
        let end = Trajectory::desired(tr, tr.duration);
        max_err = max_err.max((state.pose.x - end.pose[0]).hypot(state.pose.y - end.pose[1]));
        if record {
            samples.push(TrackSample {
                t: tr.duration,
                pose: state.pose,
                desired: tr.release,
                normal: vec![0.0; n],
                tangential: vec![0.0; n],
            });
        }
        let v = state.twist;
        let (release, planned) = (self.planned.release, self.planned.release_velocity);
        Ok(TrackedRun {
            delivered: Delivered {
                pose: state.pose,
                velocity: v,
                peak_force: Some(peaks.iter().copied().fold(0.0, f64::max)),
                pusher_peak_forces: peaks,
            },
            contacts: self.contacts.clone(),
            rate: self.closed_loop.rate(),
            ticks,
            limited_ticks: limited,
            max_wrench_violation: max_wv,
            max_tracking_error: max_err,
            release_position_error: (state.pose.position() - release.position()).norm(),
            release_orientation_error: (state.pose.theta - release.theta).abs(),
            release_speed_error: (v.vx - planned.vx).hypot(v.vy - planned.vy),
            release_spin_error: (v.omega - planned.omega).abs(),
            samples,
        })
    }
}

impl PreparedStage for PreparedTracking {
    fn deliver(&self, support: &SupportModel) -> Result<Delivered, AgentError> {
        match &self.nominal_delivery {
            Some((nominal, delivered)) if nominal == support => Ok(delivered.clone()),
            _ => Ok(self.track(support, false)?.delivered),
        }
    }
}
