//! Sensing during the acceleration stage and correcting the release with what it identified
//! (issue 17, parts 1–2).
//!
//! While the pushers track the trajectory, their force sensors and the camera feed the
//! friction estimator of [`crate::identify`] (through the closed loop's observer hook). With a
//! correction asked for, at a share `at` of the trajectory (default 0.75: most of the push's
//! information is in, a quarter of the trajectory is left to change the velocity) the release
//! velocity is re-planned on the support with the identified μ — the ch. 4 planner's `replan`,
//! warm-started from the planned velocity scaled by √(μ̂/μ), which on one platform is the
//! answer and on two a few slides from it — and the rest of the commanded trajectory becomes
//! a quintic to the same release pose with the commanded release velocity moved by the
//! re-planned change; the law's model plant takes the identified μ too (certainty
//! equivalence: its feed-forward then cancels the friction the part meets, so the tracking
//! lag is the nominal one that the commanded offsets were shot for). The tracking then
//! delivers it.

use crate::error::TransferError;
use crate::identify::{Identification, PushSensing};
use crate::sensors::SensorSettings;
use crate::stage::Delivered;
use crate::trajectory::{AccelerationTrajectory, CorrectableTrajectory};
use graspless_cooperative_control::{PlantState, PushedPlant};
use graspless_core_types::{Pose2, Twist2};
use graspless_geometry::{Part, SupportModel};
use graspless_sliding_dynamics::{
    PlanRequest, PlanStatus, PlannerSettings, ReleasePlanner, WarmStart,
};
use serde::{Deserialize, Serialize};

/// The default share of the acceleration trajectory at which the release is corrected.
pub const CORRECT_AT: f64 = 0.75;

/// What the acceleration stage senses in one run, and whether it corrects the release.
#[derive(Debug, Clone)]
pub struct Sensing<'a> {
    /// The sensors' noise models.
    pub sensors: SensorSettings,
    /// The seed of this run's sensor noise.
    pub seed: u64,
    /// The prior on μ: its standard deviation relative to the nominal μ (in (0, 1];
    /// default [`crate::identify::MU_PRIOR`]).
    pub mu_prior: f64,
    /// Re-plan the release on the identified μ and deliver it (`None`: identify only).
    pub correction: Option<Replan<'a>>,
}

/// What the release correction needs: the candidate's release and goal on the nominal
/// support, and the planner.
#[derive(Debug, Clone)]
pub struct Replan<'a> {
    /// The part.
    pub part: &'a Part,
    /// The nominal support (both platforms); the first platform's μ is replaced by the
    /// identified one.
    pub nominal: &'a SupportModel,
    /// The planned release pose.
    pub release: Pose2,
    /// The goal.
    pub goal: Pose2,
    /// The planned release velocity (on the nominal support).
    pub planned: Twist2,
    /// The ch. 4 planner's settings.
    pub planner: PlannerSettings,
    /// The share of the trajectory at which to correct (in (0, 1)).
    pub at: f64,
}

/// A release correction that was made.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ReleaseCorrection {
    /// When (s from the start of the acceleration).
    pub at: f64,
    /// The μ it used and its standard deviation.
    pub mu: f64,
    /// Standard deviation of `mu`.
    pub sigma: f64,
    /// The re-planned release velocity.
    pub velocity: Twist2,
    /// The re-plan's status (the trajectory is changed only when it converged).
    pub status: PlanStatus,
    /// Slides the re-plan simulated.
    pub simulations: usize,
}

/// What a sensed acceleration stage delivered.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SensedDelivery {
    /// The release state.
    pub delivered: Delivered,
    /// The first platform's μ identified while pushing (`None` without force sensors: an
    /// ideal release).
    pub identification: Option<Identification>,
    /// The release correction, if one was asked for and made.
    pub correction: Option<ReleaseCorrection>,
}

/// The re-plan on the identified μ (see the module docs).
pub(crate) fn replan(
    r: &Replan<'_>,
    mu: f64,
    sigma: f64,
    at: f64,
) -> Result<ReleaseCorrection, TransferError> {
    let nominal_mu = r.nominal.mu();
    let mu = mu.clamp(0.2 * nominal_mu, 5.0 * nominal_mu);
    let support = r.nominal.with_mu(mu)?;
    let planner = ReleasePlanner::new(r.part, support, r.planner)?;
    // The planner's warm start scales the planned velocity by √(μ̂/μ) itself.
    let warm = WarmStart {
        release_velocity: r.planned,
        goal: r.goal,
        support: r.nominal.clone(),
        jacobian: None,
        friction_sensitivity: None,
    };
    let request = PlanRequest {
        start: r.release,
        goal: r.goal,
        initial_guess: None,
    };
    let plan = planner.replan(&request, &warm)?;
    Ok(ReleaseCorrection {
        at,
        mu,
        sigma,
        velocity: plan.release_velocity,
        status: plan.status,
        simulations: plan.simulations,
    })
}

/// Runs a tracked acceleration with sensing: `run(observer)` tracks `trajectory` on the truth
/// calling `observer` every tick, which may return the support the law's model plant should
/// take from the next tick on; the estimator rides on it and, with a correction asked for,
/// corrects `trajectory` once and gives the law the identified support.
pub(crate) fn sensed(
    part: &Part,
    nominal: &SupportModel,
    base: &AccelerationTrajectory,
    trajectory: &CorrectableTrajectory,
    sensing: &Sensing<'_>,
    run: impl FnOnce(
        &mut dyn FnMut(Observed<'_>) -> Option<SupportModel>,
    ) -> Result<Delivered, TransferError>,
) -> Result<SensedDelivery, TransferError> {
    let mut sense = PushSensing::new(
        part,
        nominal,
        &base.start,
        sensing.sensors.validate()?,
        sensing.mu_prior,
        sensing.seed,
    );
    let mut correction: Option<ReleaseCorrection> = None;
    let mut failure: Option<TransferError> = None;
    let switch = sensing.correction.as_ref().map(|r| r.at * base.duration);
    let delivered = run(&mut |o: Observed<'_>| {
        sense.on_tick(o.t, o.h, o.state, o.contacts, o.forces);
        let (Some(r), Some(at)) = (&sensing.correction, switch) else {
            return None;
        };
        let next = o.t + o.h;
        if correction.is_some() || failure.is_some() || next + 1e-12 < at {
            return None;
        }
        let id = sense.identification();
        match replan(r, id.mu, id.sigma, next) {
            Ok(c) => {
                // The law's model plant takes the identified μ (certainty equivalence).
                let model = nominal.with_mu(c.mu).ok();
                if c.status == PlanStatus::Converged {
                    let dv = Twist2::new(
                        c.velocity.vx - r.planned.vx,
                        c.velocity.vy - r.planned.vy,
                        c.velocity.omega - r.planned.omega,
                    );
                    trajectory.correct(
                        next,
                        Twist2::new(
                            base.release_velocity.vx + dv.vx,
                            base.release_velocity.vy + dv.vy,
                            base.release_velocity.omega + dv.omega,
                        ),
                    );
                }
                correction = Some(c);
                model
            }
            Err(e) => {
                failure = Some(e);
                None
            }
        }
    })?;
    if let Some(e) = failure {
        return Err(e);
    }
    Ok(SensedDelivery {
        delivered,
        identification: Some(sense.identification()),
        correction,
    })
}

/// One tick as the sensing sees it.
pub(crate) struct Observed<'a> {
    pub(crate) t: f64,
    pub(crate) h: f64,
    pub(crate) state: &'a PlantState,
    pub(crate) contacts: &'a [graspless_cooperative_control::PointContact],
    pub(crate) forces: &'a dyn Fn(usize) -> (f64, f64),
}

/// The truth plant of a run: the model's part and settings on the true `support`.
pub(crate) fn truth(
    model: &PushedPlant,
    support: &SupportModel,
) -> Result<PushedPlant, TransferError> {
    Ok(PushedPlant::new(
        model.part().clone(),
        support.clone(),
        *model.settings(),
    )?)
}
