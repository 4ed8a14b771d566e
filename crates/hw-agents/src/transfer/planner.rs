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

use super::tracking::TrackingSettings;
use super::trajectory::AccelerationTrajectory;
use crate::error::positive;
use crate::AgentError;
use graspless_core_types::{Pose2, Twist2};
use graspless_geometry::{Part, SupportModel};
use graspless_sliding_dynamics::{PlanRequest, PlannerSettings, ReleasePlan, ReleasePlanner};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// The pushing agents: how many, their contact friction and their force limit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Pushers {
    /// Number of pushers (≥ 1).
    pub count: usize,
    /// Pusher–part friction coefficient (≥ 0).
    pub friction: f64,
    /// Largest normal force of one pusher (N, > 0).
    pub max_force: f64,
}

impl Pushers {
    /// Checks every field.
    pub fn validate(&self) -> Result<Self, AgentError> {
        if self.count == 0 {
            return Err(AgentError::setting("pushers.count", "must be ≥ 1"));
        }
        if !(self.friction.is_finite() && self.friction >= 0.0) {
            return Err(AgentError::setting(
                "pushers.friction",
                "must be finite and ≥ 0",
            ));
        }
        positive("pushers.max_force", self.max_force)?;
        Ok(*self)
    }
}

/// Settings of the transfer planner.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct TransferSettings {
    /// Share of `count × max_force` the net pushing force may use in the pre-check (default
    /// 0.5: the rest is left to the distribution over contacts and to feedback).
    pub force_fraction: f64,
    /// Candidate release distances as fractions of the reach (default 0.25, 0.5, 0.75, 1).
    pub release_fractions: Vec<f64>,
    /// Time samples of the trajectory checks (default 200).
    pub check_samples: usize,
    /// The ch. 4 release planner's settings (default).
    pub planner: PlannerSettings,
    /// The tracking stage's settings (default).
    pub tracking: TrackingSettings,
}

impl Default for TransferSettings {
    fn default() -> Self {
        Self {
            force_fraction: 0.5,
            release_fractions: vec![0.25, 0.5, 0.75, 1.0],
            check_samples: 200,
            planner: PlannerSettings::default(),
            tracking: TrackingSettings::default(),
        }
    }
}

impl TransferSettings {
    /// Checks every field.
    pub fn validate(&self) -> Result<Self, AgentError> {
        if !(self.force_fraction > 0.0 && self.force_fraction <= 1.0) {
            return Err(AgentError::setting("force_fraction", "must be in (0, 1]"));
        }
        if self.release_fractions.is_empty()
            || self
                .release_fractions
                .iter()
                .any(|f| !(*f > 0.0 && *f <= 1.0))
        {
            return Err(AgentError::setting(
                "release_fractions",
                "need values in (0, 1]",
            ));
        }
        if self.check_samples < 10 {
            return Err(AgentError::setting("check_samples", "must be ≥ 10"));
        }
        self.planner.validate()?;
        self.tracking.validate()?;
        Ok(self.clone())
    }
}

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

/// Plans transfers of one part on one support with one set of pushers.
#[derive(Debug, Clone)]
pub struct TransferPlanner<'a> {
    part: &'a Part,
    support: SupportModel,
    pushers: Pushers,
    reach: f64,
    settings: TransferSettings,
}

impl<'a> TransferPlanner<'a> {
    /// The planner (inputs validated).
    pub fn new(
        part: &'a Part,
        support: SupportModel,
        pushers: Pushers,
        reach: f64,
        settings: TransferSettings,
    ) -> Result<Self, AgentError> {
        Ok(Self {
            part,
            support: support.validate()?,
            pushers: pushers.validate()?,
            reach: positive("reach", reach)?,
            settings: settings.validate()?,
        })
    }

    /// The nominal support.
    pub fn support(&self) -> SupportModel {
        self.support.clone()
    }

    /// The part.
    pub fn part(&self) -> &'a Part {
        self.part
    }

    /// The pushers.
    pub fn pushers(&self) -> &Pushers {
        &self.pushers
    }

    /// The candidate releasing at `distance` (m, ≤ reach) along the line from `start` to
    /// `goal`, at `orientation`.
    pub fn candidate(
        &self,
        start: &Pose2,
        goal: &Pose2,
        distance: f64,
        orientation: ReleaseOrientation,
    ) -> Result<TransferCandidate, AgentError> {
        start.validate()?;
        goal.validate()?;
        positive("distance", distance)?;
        let infeasible = |reason: String| AgentError::TransferInfeasible { reason };
        if distance > self.reach * (1.0 + 1e-12) {
            return Err(infeasible(format!(
                "release distance {distance} m beyond reach {}",
                self.reach
            )));
        }
        let line = goal.position() - start.position();
        let total = line.norm();
        if !(distance < total) {
            return Err(infeasible(format!(
                "release distance {distance} m leaves no slide to a goal {total} m away"
            )));
        }
        let dir = line / total;
        let p = start.position() + distance * dir;
        let theta = match orientation {
            ReleaseOrientation::Start => start.theta,
            ReleaseOrientation::Goal => goal.theta,
        };
        let release_pose = Pose2::new(p.x, p.y, theta);
        let planner = ReleasePlanner::new(self.part, self.support.clone(), self.settings.planner)?;
        let release_plan = planner.plan(&PlanRequest {
            start: release_pose,
            goal: *goal,
            initial_guess: None,
        })?;
        if !release_plan.converged() {
            return Err(infeasible(format!(
                "no release velocity slides from {release_pose:?} to the goal ({:?})",
                release_plan.status
            )));
        }
        let v = release_plan.release_velocity;
        let speed = v.vx.hypot(v.vy);
        // Durations T = β d / v for β on a grid up to 5/2 (no overshoot); the smallest peak force.
        let mut best: Option<(f64, AccelerationTrajectory, f64, f64, f64)> = None;
        for k in 1..=20 {
            let beta = 2.5 * k as f64 / 20.0;
            let t = if speed > 0.0 {
                beta * distance / speed
            } else {
                beta
            };
            let tr = AccelerationTrajectory::new(*start, release_pose, v, t)?;
            let (peak_f, peak_t, min_push, reach_used) = self.check(&tr);
            if reach_used > self.reach * (1.0 + 1e-9) {
                continue;
            }
            if best.as_ref().is_none_or(|b| peak_f < b.0) {
                best = Some((peak_f, tr, peak_t, min_push, reach_used));
            }
        }
        let Some((peak_force, trajectory, peak_torque, min_push, _)) = best else {
            return Err(infeasible(
                "every acceleration trajectory leaves the reach".into(),
            ));
        };
        let limit =
            self.settings.force_fraction * self.pushers.count as f64 * self.pushers.max_force;
        if peak_force > limit {
            return Err(infeasible(format!(
                "the acceleration needs {peak_force:.3} N, the pushers may give {limit:.3} N"
            )));
        }
        if peak_torque > limit * self.part.radius() {
            return Err(infeasible(format!(
                "the acceleration needs {peak_torque:.4} N·m, the pushers may give {:.4} N·m",
                limit * self.part.radius()
            )));
        }
        if min_push < 0.0 {
            return Err(infeasible(format!(
                "the trajectory needs the pushers to pull ({min_push:.3} N backwards)"
            )));
        }
        Ok(TransferCandidate {
            distance,
            orientation,
            release_pose,
            slide_length: (goal.position() - p).norm(),
            release_plan,
            trajectory,
            peak_force,
            peak_torque,
            min_push,
        })
    }

    /// The release options `(distance from the start, orientation)`: each of
    /// `release_fractions` of `reach` (short of the goal), at the start's and at the goal's
    /// orientation.
    pub fn release_options(&self, start: &Pose2, goal: &Pose2) -> Vec<(f64, ReleaseOrientation)> {
        let total = (goal.position() - start.position()).norm();
        self.settings
            .release_fractions
            .iter()
            .flat_map(|&f| {
                let d = (f * self.reach).min(total * (1.0 - 1e-3));
                [ReleaseOrientation::Start, ReleaseOrientation::Goal].map(|o| (d, o))
            })
            .collect()
    }

    /// Every candidate (distance fractions × both orientations), feasible or with its error.
    pub fn candidates(
        &self,
        start: &Pose2,
        goal: &Pose2,
    ) -> Vec<(
        f64,
        ReleaseOrientation,
        Result<TransferCandidate, AgentError>,
    )> {
        // Independent release plans: in parallel (rayon), in `release_options`' order.
        self.release_options(start, goal)
            .into_par_iter()
            .map(|(d, o)| (d, o, self.candidate(start, goal, d, o)))
            .collect()
    }

    /// (peak |F|, peak |τ|, min forward push, largest distance from the start).
    fn check(&self, tr: &AccelerationTrajectory) -> (f64, f64, f64, f64) {
        let n = self.settings.check_samples;
        let (mut pf, mut pt, mut push, mut reach) = (0.0f64, 0.0f64, f64::INFINITY, 0.0f64);
        for k in 0..=n {
            let t = tr.duration * k as f64 / n as f64;
            let d = tr.desired(t);
            let w = tr.required_wrench(self.part, &self.support, t);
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
