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
//! Per run ([`PreparedStage::deliver`]): the cooperative-control closed loop
//! (`ClosedLoop::run_on`) with the **nominal** model plant for the law and a plant on the
//! **true** support as the truth: every tick the law measures the truth and computes the
//! contact forces on the nominal model; the forces are held over the tick on the truth. At the end of the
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

use crate::candidate::TransferCandidate;
use crate::correction::{self, Observed, SensedDelivery, Sensing};
use crate::error::{Refusal, TransferError};
use crate::request::{ControllerChoice, Pushers};
use crate::settings::TrackingSettings;
use crate::stage::{AccelerationStage, Delivered, Prepared, PreparedStage};
use crate::trajectory::{AccelerationTrajectory, CorrectableTrajectory};
use graspless_cooperative_control::placement::{
    choose_contacts, PlacementSettings, PlacementStatus,
};
use graspless_cooperative_control::thesis;
use graspless_cooperative_control::{
    ClosedLoop, ClosedLoopRun, ClosedLoopSettings, Controller, DistributionSettings,
    InfeasiblePolicy, PlantState, PointContact, PushedPlant,
};
use graspless_core_types::{Pose2, Twist2};
use graspless_geometry::{Part, SupportModel};
use graspless_sliding_dynamics::SimulationSettings;
use serde::{Deserialize, Serialize};

/// The default control rate of the backstepping stage (Hz).
pub const BACKSTEPPING_RATE: f64 = 200.0;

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
    ) -> Result<Self, TransferError> {
        let pushers = pushers.validate()?;
        if !(2..=3).contains(&pushers.count) {
            return Err(TransferError::setting(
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
            nominal,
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

    /// The force distribution of the controller choice, limited to `max_force` per pusher.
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
    pub fn contact_candidates(&self, part: &Part) -> Result<Vec<PointContact>, TransferError> {
        let n = self.settings.contact_candidates;
        (0..n)
            .map(|k| {
                let t = (k as f64 + 0.5) / n as f64;
                Ok(PointContact::at_parameter(part, t, self.pushers.friction)?)
            })
            .collect()
    }

    /// Chooses the contacts and designs the closed loop for `candidate` (the concrete form
    /// of [`AccelerationStage::prepare`], for callers that want the recorded run), or why
    /// the candidate is refused.
    pub fn prepare_tracking(
        &self,
        part: &Part,
        candidate: &TransferCandidate,
    ) -> Result<Prepared<PreparedTracking>, TransferError> {
        let trajectory = candidate.trajectory;
        let candidates = self.contact_candidates(part)?;
        let model = PushedPlant::new(
            part.clone(),
            self.nominal.clone(),
            SimulationSettings::default(),
        )?;
        let placement = choose_contacts(
            &model,
            &candidates,
            &trajectory,
            &PlacementSettings {
                agents: self.pushers.count,
                samples: self.settings.placement_samples,
                duration: trajectory.duration,
                // The discrete search alone: the continuous refinement costs some 0.7 s per
                // candidate, ten times the whole nominal transfer.
                refine_subsets: 0,
                ..PlacementSettings::default()
            },
        )?;
        if placement.status == PlacementStatus::NoFeasibleSubset {
            return Ok(Err(Refusal::NoContacts {
                agents: self.pushers.count,
                candidates: candidates.len(),
            }));
        }
        if placement.peak_normal_force > self.pushers.max_force {
            return Ok(Err(Refusal::PusherForce {
                needed: placement.peak_normal_force,
                max: self.pushers.max_force,
            }));
        }
        let contacts: Vec<PointContact> =
            placement.indices.iter().map(|&i| candidates[i]).collect();
        let law = self.law();
        let closed_loop = ClosedLoop::new(
            model,
            contacts.clone(),
            &law,
            self.distribution(),
            ClosedLoopSettings {
                rate: self.settings.rate.or(match self.controller {
                    ControllerChoice::Backstepping => Some(BACKSTEPPING_RATE),
                    ControllerChoice::HInfinity => None,
                }),
                duration: trajectory.duration,
                record_every: 0,
                ..ClosedLoopSettings::default()
            },
        )?;
        let mut prepared = PreparedTracking {
            planned: trajectory,
            trajectory,
            contacts,
            planned_peak_force: placement.peak_normal_force,
            closed_loop,
            corrections: Vec::new(),
            nominal_delivery: None,
        };
        prepared.correct(self.settings.corrections)?;
        Ok(Ok(prepared))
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
    ) -> Result<Prepared<Box<dyn PreparedStage + 'a>>, TransferError> {
        Ok(self
            .prepare_tracking(part, candidate)?
            .map(|p| Box::new(p) as Box<dyn PreparedStage + 'a>))
    }
}

/// The tracking stage prepared for one candidate: contacts chosen, law designed on the
/// nominal model, the commanded trajectory corrected.
#[derive(Debug, Clone)]
pub struct PreparedTracking {
    planned: AccelerationTrajectory,
    trajectory: AccelerationTrajectory,
    corrections: Vec<ReleaseMiss>,
    contacts: Vec<PointContact>,
    planned_peak_force: f64,
    closed_loop: ClosedLoop,
    /// The last correction round's run on the nominal support (tracking is deterministic:
    /// a nominal delivery is this run, not a fifth one).
    nominal_delivery: Option<Delivered>,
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

/// A tracked acceleration stage: the closed-loop run and the release it delivered.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrackedRun {
    /// What was handed over at release.
    pub delivered: Delivered,
    /// The contacts (body frame).
    pub contacts: Vec<PointContact>,
    /// The closed-loop run (peaks, violations, limited ticks, the recorded ticks when asked
    /// for).
    pub run: ClosedLoopRun,
    /// The release miss against the planned release state.
    pub miss: ReleaseMiss,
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
    fn correct(&mut self, rounds: usize) -> Result<(), TransferError> {
        let goal = (self.planned.release, self.planned.release_velocity);
        let nominal = self.closed_loop.model().clone();
        for round in 0..=rounds {
            let run = self.track_on(&nominal, false)?;
            self.corrections.push(run.miss);
            if round == rounds {
                self.nominal_delivery = Some(run.delivered);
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

    /// Tracks the commanded trajectory with the part on the true `support` (the law keeps
    /// the nominal model), recording every tick when `record`; the pushers let go at the
    /// trajectory's end. The miss is measured against the planned release state.
    pub fn track(&self, support: &SupportModel, record: bool) -> Result<TrackedRun, TransferError> {
        let model = self.closed_loop.model();
        let truth = PushedPlant::new(model.part().clone(), support.clone(), *model.settings())?;
        self.track_on(&truth, record)
    }

    fn track_on(&self, truth: &PushedPlant, record: bool) -> Result<TrackedRun, TransferError> {
        let tr = &self.trajectory;
        let run = if record {
            let mut recording = self.closed_loop.clone();
            recording.set_record_every(1);
            recording.run_on(truth, tr, PlantState::at_rest(tr.start))?
        } else {
            self.closed_loop
                .run_on(truth, tr, PlantState::at_rest(tr.start))?
        };
        let delivered = self.delivered_of(&run);
        Ok(TrackedRun {
            miss: self.miss_of(&delivered),
            delivered,
            contacts: self.contacts.clone(),
            run,
        })
    }

    fn delivered_of(&self, run: &ClosedLoopRun) -> Delivered {
        Delivered {
            pose: run.final_pose,
            velocity: run.final_velocity,
            peak_force: Some(run.max_normal_force),
            pusher_peak_forces: run.peak_normal_force.clone(),
        }
    }

    fn miss_of(&self, d: &Delivered) -> ReleaseMiss {
        let (pose, v) = (d.pose, d.velocity);
        let (release, planned) = (self.planned.release, self.planned.release_velocity);
        ReleaseMiss {
            position: (pose.position() - release.position()).norm(),
            orientation: (pose.theta - release.theta).abs(),
            speed: (v.vx - planned.vx).hypot(v.vy - planned.vy),
            spin: (v.omega - planned.omega).abs(),
        }
    }

    /// Tracks with the sensors on (see [`crate::correction`]): the force sensors and the
    /// camera identify the first platform's μ through the closed loop's observer and, with a
    /// correction asked for, the release is re-planned on it and delivered.
    pub fn track_sensed(
        &self,
        support: &SupportModel,
        sensing: &Sensing<'_>,
    ) -> Result<SensedDelivery, TransferError> {
        Ok(self.sensed_run(support, sensing, false)?.0)
    }

    /// [`PreparedTracking::track_sensed`] with every tick of the closed loop recorded (the
    /// forces the pushers applied to the truth, before and after a correction), for a
    /// referee to replay; the delivery is the same.
    pub fn track_sensed_recorded(
        &self,
        support: &SupportModel,
        sensing: &Sensing<'_>,
    ) -> Result<(SensedDelivery, ClosedLoopRun), TransferError> {
        self.sensed_run(support, sensing, true)
    }

    fn sensed_run(
        &self,
        support: &SupportModel,
        sensing: &Sensing<'_>,
        record: bool,
    ) -> Result<(SensedDelivery, ClosedLoopRun), TransferError> {
        let tr = self.trajectory;
        let traj = CorrectableTrajectory::new(tr);
        let model = self.closed_loop.model();
        let truth = correction::truth(model, support)?;
        let mut recording;
        let closed_loop = if record {
            recording = self.closed_loop.clone();
            recording.set_record_every(1);
            &recording
        } else {
            &self.closed_loop
        };
        let mut kept = None;
        let sensed = correction::sensed(
            model.part(),
            model.support(),
            &tr,
            &traj,
            sensing,
            |observe| {
                let run = closed_loop.run_observed(
                    &truth,
                    &traj,
                    PlantState::at_rest(tr.start),
                    &mut |o| {
                        let forces = |i: usize| o.forces.agent(i);
                        observe(Observed {
                            t: o.t,
                            h: o.h,
                            state: o.state,
                            contacts: o.contacts,
                            forces: &forces,
                        })
                    },
                )?;
                let delivered = self.delivered_of(&run);
                kept = Some(run);
                Ok(delivered)
            },
        )?;
        // `sensed` runs the loop exactly once and returns its delivery only then.
        let run = kept.expect("the sensed run ran the closed loop");
        Ok((sensed, run))
    }
}

impl PreparedStage for PreparedTracking {
    fn deliver(&self, support: &SupportModel) -> Result<Delivered, TransferError> {
        match &self.nominal_delivery {
            Some(delivered) if self.closed_loop.model().support() == support => {
                Ok(delivered.clone())
            }
            _ => Ok(self.track(support, false)?.delivered),
        }
    }

    fn deliver_sensed(
        &self,
        support: &SupportModel,
        sensing: &Sensing<'_>,
    ) -> Result<SensedDelivery, TransferError> {
        self.track_sensed(support, sensing)
    }
}
