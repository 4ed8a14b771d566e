//! Sensing during the acceleration stage and correcting the release with what it identified
//! (issue 17, parts 1–2).
//!
//! While the pushers track the trajectory, their force sensors and the camera feed the
//! friction estimator of [`crate::identify`] (through the closed loop's observer hook). With a
//! correction asked for, at a share `at` of the trajectory (default 0.75: most of the push's
//! information is in, a quarter of the trajectory is left to change the velocity) the release
//! velocity is re-planned on the support with the identified μ — the ch. 4 planner's `replan`,
//! warm-started from the planner's [`warm_start`] of the candidate's plan (made once before
//! the runs): on one platform the planned velocity scaled by √(μ̂/μ), which is the answer
//! (one slide); on two the release tabulated over the platforms' μ ratio, interpolated and
//! refined by one Newton step (two slides) — and the rest of the commanded trajectory becomes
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
    PlanRequest, PlanStatus, PlannerSettings, ReleasePlan, ReleasePlanner, WarmStart,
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
    /// The planner's warm start from the candidate's plan on `nominal` ([`warm_start`]:
    /// on two platforms the release tabulated over the platforms' μ ratio, so that the
    /// re-plan takes two slides), made once before the runs. `None`: the planned velocity
    /// alone, scaled by √(μ̂/μ) (exact on one platform; on two, a few slides from the
    /// answer).
    pub warm: Option<&'a WarmStart>,
}

/// The warm start a release correction re-plans from ([`Replan::warm`]): the ch. 4
/// planner's [`ReleasePlanner::warm_start`] from `plan` (planned from `release` on
/// `nominal`), with `settings`. On two platforms it takes some 30 plain and 7 sensitivity
/// slides (once per candidate, not per run); on one, none.
pub fn warm_start(
    part: &Part,
    nominal: &SupportModel,
    settings: PlannerSettings,
    release: &Pose2,
    plan: &ReleasePlan,
) -> Result<WarmStart, TransferError> {
    let planner = ReleasePlanner::new(part, nominal.clone(), settings)?;
    Ok(planner.warm_start(release, plan)?.0)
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
    let planned;
    let warm = match r.warm {
        Some(w) => w,
        None => {
            planned = WarmStart {
                release_velocity: r.planned,
                goal: r.goal,
                support: r.nominal.clone(),
                jacobian: None,
                friction_sensitivity: None,
                friction_nodes: Vec::new(),
            };
            &planned
        }
    };
    let request = PlanRequest {
        start: r.release,
        goal: r.goal,
        initial_guess: None,
    };
    let plan = planner.replan(&request, warm)?;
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{ReleaseOrientation, TransferPlanner, TransferTask};
    use graspless_sliding_dynamics::{SlideSimulator, FRICTION_NODES};
    use graspless_thesis_data::data_path;

    /// The transfer's task on two platforms (`rectangle_two_platforms.json`, the release
    /// `graspless run` chooses: 0.3 m at the goal's orientation) at identified μ₁ over ±10 %
    /// (μ₂ nominal, 21 values): the correction from the planner's warm start re-plans in at
    /// most two plain slides on every one (in one, measured: the table's interpolated
    /// velocity already lands within the tolerance), from the planned velocity alone in
    /// more (81 slides in all against 21). Each
    /// corrected release reaches the goal by simulation at 1e-12 within 1.5e-9 (the planner's
    /// 1e-9 and the default 1e-10 slide's own error, within τ m and 3 τ rad since the slide
    /// steps onto its crossings: 1.3e-10 measured; before, this 0.64 s slide across the
    /// platforms' line missed by up to 1.7e-7 rad at 1e-12, and 4 of the 21 took a third and
    /// fourth slide on slides ten times tighter).
    #[test]
    fn the_correction_replans_in_two_slides_on_two_platforms() {
        let loaded = TransferTask::load(data_path("tasks/rectangle_two_platforms.json")).unwrap();
        let r = &loaded.request;
        let c = TransferPlanner::new(loaded.settings.clone())
            .unwrap()
            .candidate(r, 0.3, ReleaseOrientation::Goal)
            .unwrap()
            .unwrap();
        let settings = loaded.settings.planner;
        let warm = warm_start(
            &r.part,
            &r.support,
            settings,
            &c.release_pose,
            &c.release_plan,
        )
        .unwrap();
        assert_eq!(warm.friction_nodes.len(), FRICTION_NODES);
        let nominal = r.support.mu();
        let goal = c.release_plan.goal;
        let (mut two, mut with_warm, mut plain) = (0, 0, 0);
        let mut worst = 0.0f64;
        let ratios: Vec<f64> = (0..=20).map(|k| 0.9 + 0.01 * f64::from(k)).collect();
        let with = |warm| Replan {
            part: &r.part,
            nominal: &r.support,
            release: c.release_pose,
            goal,
            planned: c.release_velocity(),
            planner: settings,
            at: CORRECT_AT,
            warm,
        };
        for &ratio in &ratios {
            let mu = nominal * ratio;
            let fix = replan(&with(Some(&warm)), mu, 0.0, 0.0).unwrap();
            let what = format!("mu x{ratio}: {fix:?}");
            assert_eq!(fix.status, PlanStatus::Converged, "{what}");
            assert!(fix.simulations <= 2, "{what}");
            two += usize::from(fix.simulations <= 2);
            with_warm += fix.simulations;
            let (p, _) = SlideSimulator::new(&r.part, r.support.with_mu(mu).unwrap())
                .unwrap()
                .with_tolerance(1e-12)
                .unwrap()
                .final_pose(&c.release_pose, &fix.velocity)
                .unwrap();
            worst = worst
                .max(p.distance(&goal))
                .max((p.theta - goal.theta).abs());
            assert!(
                p.distance(&goal) < 1.5e-9 && (p.theta - goal.theta).abs() < 1.5e-9,
                "{what}: {p:?}"
            );
            plain += replan(&with(None), mu, 0.0, 0.0).unwrap().simulations;
        }
        eprintln!(
            "{two} of {} in two slides; slides {with_warm} with the warm start, {plain} without; \
             worst miss at 1e-12 {worst:.1e}",
            ratios.len()
        );
        assert!(
            two == ratios.len() && plain > with_warm,
            "{two}, {with_warm} vs {plain}"
        );
        // Three identified μ of the example's 1000-run Monte Carlo whose second shot missed
        // by 3e-8–9e-8 rad when the default slide carried that much step-control noise on
        // this long slide (30–90 goal tolerances): they took 38, 35 and 48 slides (the last
        // GoalUnreachable) when only misses within 30 tolerances went on to tighter slides,
        // four each with the chord steps on slides a hundred times tighter, and one each
        // since the slide is accurate to its tolerance.
        for mu in [
            0.106_652_838_552_474_65,
            0.110_030_464_258_013_56,
            0.115_681_743_240_086,
        ] {
            let fix = replan(&with(Some(&warm)), mu, 0.0, 0.0).unwrap();
            assert_eq!(fix.status, PlanStatus::Converged, "mu {mu}: {fix:?}");
            assert!(fix.simulations <= 2, "mu {mu}: {fix:?}");
        }
    }
}
