//! Choosing the release and planning the first two stages of the transfer (Fig. 1.2): a
//! release pose within the pushers' reach, the release velocity that slides the part from
//! there to the goal (ch. 4), and an acceleration trajectory from rest at the start to that
//! release that the pushers' force limits allow.
//!
//! Candidates lie on the straight line from the start to the goal, at fractions of the
//! reach, released either at the start's orientation (the slide does the whole turn, as the
//! thesis's slides of Tables 4.1–4.3 do) or at the goal's (the pushers turn the part and the
//! slide is a translation). The force check here is the conservative pre-check on the net
//! wrench (a share of `count × max_force`, pushing only forward); the force distribution of
//! ch. 5–6 checks the individual contact forces when the trajectory is tracked.

use crate::error::{positive, Refusal, TransferError};
use crate::request::Pushers;
use crate::settings::{TransferSettings, MAX_ACCELERATION_TIME};
use crate::trajectory::AccelerationTrajectory;
use graspless_cooperative_control::PlantState;
use graspless_core_types::{Pose2, Twist2};
use graspless_geometry::{Part, SupportModel};
use graspless_sliding_dynamics::plant::PushedPlant;
use graspless_sliding_dynamics::{PlanRequest, ReleasePlan, ReleasePlanner, SimulationSettings};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Which orientation a candidate releases at.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ReleaseOrientation {
    /// The start's: the slide does the whole turn (as the thesis's slides).
    Start,
    /// The goal's: the pushers turn the part, the slide translates it.
    Goal,
}

/// One planned candidate: release, slide plan and acceleration trajectory.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TransferCandidate {
    /// Release distance from the start (m).
    pub distance: f64,
    /// Release orientation rule.
    pub orientation: ReleaseOrientation,
    /// Release pose.
    pub release_pose: Pose2,
    /// The ch. 4 plan from the release pose to the goal.
    pub release_plan: ReleasePlan,
    /// The acceleration trajectory.
    pub trajectory: AccelerationTrajectory,
    /// Largest net pushing force along the trajectory (N).
    pub peak_force: f64,
    /// Largest net pushing torque (N·m).
    pub peak_torque: f64,
    /// Smallest forward component of the net pushing force (N; must be ≥ 0).
    pub min_push: f64,
    /// Straight distance the part slides after release (m).
    pub slide_length: f64,
}

impl TransferCandidate {
    /// The planned release velocity.
    pub fn release_velocity(&self) -> Twist2 {
        self.release_plan.release_velocity
    }
}

/// A candidate planned, or the reason it was refused.
pub type Planned = Result<TransferCandidate, Refusal>;

/// Plans the release candidates of one transfer: one part on its nominal support (the model
/// plant, whose inverse dynamics the force pre-check uses), one set of pushers, one reach.
#[derive(Debug, Clone)]
pub(crate) struct ReleaseCandidates<'a> {
    part: &'a Part,
    model: PushedPlant,
    pushers: Pushers,
    reach: f64,
    settings: &'a TransferSettings,
}

impl<'a> ReleaseCandidates<'a> {
    /// The candidate planner (inputs validated by the caller's request).
    pub(crate) fn new(
        part: &'a Part,
        support: &SupportModel,
        pushers: Pushers,
        reach: f64,
        settings: &'a TransferSettings,
    ) -> Result<Self, TransferError> {
        Ok(Self {
            part,
            model: PushedPlant::new(part.clone(), support.clone(), SimulationSettings::default())?,
            pushers: pushers.validate()?,
            reach: positive("reach", reach)?,
            settings,
        })
    }

    /// The candidate releasing at `distance` (m, ≤ reach) along the line from `start` to
    /// `goal`, at `orientation`, or why it is refused.
    pub(crate) fn candidate(
        &self,
        start: &Pose2,
        goal: &Pose2,
        distance: f64,
        orientation: ReleaseOrientation,
    ) -> Result<Planned, TransferError> {
        start.validate()?;
        goal.validate()?;
        positive("distance", distance)?;
        if distance > self.reach * (1.0 + 1e-12) {
            return Ok(Err(Refusal::BeyondReach {
                distance,
                reach: self.reach,
            }));
        }
        let line = goal.position() - start.position();
        let total = line.norm();
        if !(distance < total) {
            return Ok(Err(Refusal::NoSlide { distance, total }));
        }
        let dir = line / total;
        let p = start.position() + distance * dir;
        let theta = match orientation {
            ReleaseOrientation::Start => start.theta,
            ReleaseOrientation::Goal => goal.theta,
        };
        let release_pose = Pose2::new(p.x, p.y, theta);
        let planner = ReleasePlanner::new(
            self.part,
            self.model.support().clone(),
            self.settings.planner,
        )?;
        let release_plan = planner.plan(&PlanRequest {
            start: release_pose,
            goal: *goal,
            initial_guess: None,
        })?;
        if !release_plan.converged() {
            return Ok(Err(Refusal::NoReleaseVelocity {
                release: release_pose,
                status: release_plan.status,
            }));
        }
        let v = release_plan.release_velocity;
        let speed = v.vx.hypot(v.vy);
        // Durations T = β d / v for β on a grid up to 5/2 (no overshoot), at most
        // MAX_ACCELERATION_TIME; the smallest peak force.
        let mut best: Option<(f64, AccelerationTrajectory, f64, f64, f64)> = None;
        let mut shortest = f64::INFINITY;
        for k in 1..=20 {
            let beta = 2.5 * k as f64 / 20.0;
            let t = if speed > 0.0 {
                beta * distance / speed
            } else {
                beta
            };
            shortest = shortest.min(t);
            if !(t <= MAX_ACCELERATION_TIME) {
                continue;
            }
            let tr = AccelerationTrajectory::new(*start, release_pose, v, t)?;
            let (peak_f, peak_t, min_push, reach_used) = self.check(&tr);
            if reach_used > self.reach * (1.0 + 1e-9) {
                continue;
            }
            if best.as_ref().is_none_or(|b| peak_f < b.0) {
                best = Some((peak_f, tr, peak_t, min_push, reach_used));
            }
        }
        if !(shortest <= MAX_ACCELERATION_TIME) {
            return Ok(Err(Refusal::AccelerationTooLong {
                shortest,
                ceiling: MAX_ACCELERATION_TIME,
            }));
        }
        let Some((peak_force, trajectory, peak_torque, min_push, _)) = best else {
            return Ok(Err(Refusal::LeavesReach));
        };
        let limit =
            self.settings.force_fraction * self.pushers.count as f64 * self.pushers.max_force;
        if peak_force > limit {
            return Ok(Err(Refusal::NetForce {
                needed: peak_force,
                available: limit,
            }));
        }
        if peak_torque > limit * self.part.radius() {
            return Ok(Err(Refusal::NetTorque {
                needed: peak_torque,
                available: limit * self.part.radius(),
            }));
        }
        if min_push < 0.0 {
            return Ok(Err(Refusal::Pulls { push: min_push }));
        }
        Ok(Ok(TransferCandidate {
            distance,
            orientation,
            release_pose,
            slide_length: (goal.position() - p).norm(),
            release_plan,
            trajectory,
            peak_force,
            peak_torque,
            min_push,
        }))
    }

    /// The release options `(distance from the start, orientation)`: each of
    /// `release_fractions` of `reach` (short of the goal: at most 0.999 of the way), at the
    /// start's and at the goal's orientation, each option once (fractions beyond a goal
    /// within the reach all release at 0.999 of the way).
    ///
    /// At one distance the start's orientation comes first (the thesis's slides do the
    /// turn), except for a goal within the reach: there the nearest releases leave a slide
    /// of a fraction of a millimetre, which can do a turn only by a near-pure spin release
    /// (for the rectangle's goal (0.21, 0.11, −1.84) at reach 0.3: 1 mm/s and −12.8 rad/s, a
    /// grid of 20 s to 7 min of acceleration), so the goal's orientation comes first and the
    /// pushers do the turn.
    pub(crate) fn release_options(
        &self,
        start: &Pose2,
        goal: &Pose2,
    ) -> Vec<(f64, ReleaseOrientation)> {
        let total = (goal.position() - start.position()).norm();
        let order = if total <= self.reach {
            [ReleaseOrientation::Goal, ReleaseOrientation::Start]
        } else {
            [ReleaseOrientation::Start, ReleaseOrientation::Goal]
        };
        let mut options: Vec<(f64, ReleaseOrientation)> = Vec::new();
        for &f in &self.settings.release_fractions {
            let d = (f * self.reach).min(total * (1.0 - 1e-3));
            for o in order {
                if !options.contains(&(d, o)) {
                    options.push((d, o));
                }
            }
        }
        options
    }

    /// Every candidate (distance fractions × both orientations), planned or refused, in
    /// `release_options`' order (planned in parallel: independent release plans).
    pub(crate) fn candidates(
        &self,
        start: &Pose2,
        goal: &Pose2,
    ) -> Vec<(f64, ReleaseOrientation, Result<Planned, TransferError>)> {
        self.release_options(start, goal)
            .into_par_iter()
            .map(|(d, o)| (d, o, self.candidate(start, goal, d, o)))
            .collect()
    }

    /// (peak |F|, peak |τ|, min forward push, largest distance from the start) of the net
    /// wrench the pushers must give: the model plant's inverse dynamics of the trajectory.
    fn check(&self, tr: &AccelerationTrajectory) -> (f64, f64, f64, f64) {
        let n = self.settings.check_samples;
        let (mut pf, mut pt, mut push, mut reach) = (0.0f64, 0.0f64, f64::INFINITY, 0.0f64);
        for k in 0..=n {
            let t = tr.duration * k as f64 / n as f64;
            let d = tr.desired(t);
            let state = PlantState {
                pose: d.pose,
                twist: d.velocity,
            };
            let w = self.model.required_wrench(&state, &d.acceleration);
            pf = pf.max(w.force().norm());
            pt = pt.max(w.torque.abs());
            let v = d.velocity.linear();
            if v.norm() > 0.0 {
                push = push.min(w.force().dot(&(v / v.norm())));
            }
            reach = reach.max((d.pose.position() - tr.start.position()).norm());
        }
        (pf, pt, push, reach)
    }
}
