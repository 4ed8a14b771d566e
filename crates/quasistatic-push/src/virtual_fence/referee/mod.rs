//! The referee: a quasi-static simulator of two fingers pushing a part (§3.1.1).
//!
//! Fingers `A₁` (at the agent frame's origin) and `A₂` (at `(x_a2, y_a2)` in it) translate
//! together along the agent frame's +Y at unit speed: a use of the workspace's one
//! quasi-static pusher simulator ([`crate::pusher::PushSimulator`]) with two fingers in a
//! rigid frame on a straight path and the exact limit surface of the support
//! ([`crate::pusher::ExactLimitSurface`]). While no finger touches, the part rests; the first
//! contact is found by casting the fingers along +Y against the part; while fingers touch,
//! the part moves with the minimum-power twist (frictionless fingers, or the Coulomb modes of
//! fingers with friction μ_f), integrated with Heun's method on SE(2). Once both fingers
//! touch and the part no longer turns, the rest of the push is one rigid translation.
//!
//! The referee knows only the part, its support and the finger positions: it does not call
//! `depth_function`, `equilibria` or `contact_at`.

use super::{FenceError, FencePush, RefereeSettings, SupportModel};
use crate::pusher::{
    self, ExactLimitSurface, LimitSurface, PushSettings, PushSimulator, PushTrajectory, Pusher,
    TabulatedLimitSurface,
};
use graspless_core_types::Pose2;
use graspless_geometry::{FingerSpacing, Part};
use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

/// Which finger.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Finger {
    /// `A₁`, at the agent frame's origin.
    A1,
    /// `A₂`, at `(x_a2, y_a2)`.
    A2,
}

/// A contact made or broken during a push.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ContactEvent {
    /// Finger travel at the event (m).
    pub travel: f64,
    /// The finger.
    pub finger: Finger,
    /// `true` when the contact is made, `false` when it breaks.
    pub made: bool,
}

/// One sample of a push.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RefereeSample {
    /// Finger travel (m).
    pub travel: f64,
    /// The part's pose (world).
    pub pose: Pose2,
    /// Whether `A₁`, `A₂` touch.
    pub touching: [bool; 2],
}

/// The referee's account of one push.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PushRun {
    /// The part's pose before the push.
    pub start_pose: Pose2,
    /// The part's pose after it.
    pub final_pose: Pose2,
    /// Finger travel at the first contact, if any (m).
    pub first_contact: Option<f64>,
    /// The trajectory.
    pub samples: Vec<RefereeSample>,
    /// Contacts made and broken, in order.
    pub events: Vec<ContactEvent>,
    /// Whether both fingers touch at the end.
    pub both_touching_at_end: bool,
    /// Complete push (§3.1.2): both fingers touch at the end and no contact broke after
    /// both had touched.
    pub complete: bool,
    /// Finger travel at which the part stopped turning relative to the fingers (m), if it did.
    pub settled_at: Option<f64>,
    /// Largest scaled residual of the quasi-static solves.
    pub max_residual: f64,
    /// Largest finger normal force during the push (N).
    pub peak_normal_force: f64,
    /// Integration steps.
    pub steps: usize,
}

/// The referee's account of a plan.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RefereeRun {
    /// The part's pose after the last push.
    pub final_pose: Pose2,
    /// Each push.
    pub pushes: Vec<PushRun>,
}

/// The quasi-static two-finger push simulator, on the exact limit surface of the support
/// (the referee) or, for the planner's capture scan, on a table of it
/// ([`FenceReferee::scout`]).
#[derive(Debug, Clone)]
pub struct FenceReferee<L: LimitSurface = ExactLimitSurface> {
    sim: PushSimulator<L>,
    settings: RefereeSettings,
}

impl FenceReferee {
    /// A referee for `part` on `support`.
    pub fn new(
        part: Part,
        support: SupportModel,
        settings: RefereeSettings,
    ) -> Result<Self, FenceError> {
        let settings = settings.validate()?;
        let surface =
            ExactLimitSurface::new(&part, &support).map_err(|_| FenceError::QuasiStatic {
                travel: 0.0,
                reason: "the support's friction limit is not finite and positive",
            })?;
        let sim = PushSimulator::new(part, surface, settings.push_settings())?;
        Ok(Self { sim, settings })
    }

    /// A fast approximation of this referee for scanning many candidate pushes: the exact
    /// limit surface tabulated at `resolution` cells per face side
    /// ([`TabulatedLimitSurface`]) and the simulator's steps replaced by `steps`. The
    /// planner uses it only to choose which pushes to run in the referee itself.
    pub fn scout(
        &self,
        resolution: usize,
        steps: PushSettings,
    ) -> Result<FenceReferee<TabulatedLimitSurface>, FenceError> {
        let table = TabulatedLimitSurface::new(self.sim.surface(), resolution).map_err(|_| {
            FenceError::QuasiStatic {
                travel: 0.0,
                reason: "the support's friction load could not be tabulated",
            }
        })?;
        let settings = RefereeSettings {
            simulation: steps,
            ..self.settings
        }
        .validate()?;
        let sim = PushSimulator::new(self.sim.part().clone(), table, settings.push_settings())?;
        Ok(FenceReferee { sim, settings })
    }
}

impl<L: LimitSurface> FenceReferee<L> {
    /// The part.
    pub fn part(&self) -> &Part {
        self.sim.part()
    }

    /// The settings.
    pub fn settings(&self) -> &RefereeSettings {
        &self.settings
    }

    /// Executes a plan push by push from `start`, using only each push's agent pose, the
    /// spacing and the distance.
    pub fn execute(
        &self,
        start: Pose2,
        spacing: &FingerSpacing,
        pushes: &[FencePush],
    ) -> Result<RefereeRun, FenceError> {
        super::error::finite_pose("start", &start)?;
        let mut pose = start;
        let mut runs = Vec::with_capacity(pushes.len());
        for p in pushes {
            let run = self.push(pose, &p.agent_pose, spacing, p.distance)?;
            pose = run.final_pose;
            runs.push(run);
        }
        Ok(RefereeRun {
            final_pose: pose,
            pushes: runs,
        })
    }

    /// Simulates one push: the part starts at `part_pose`, the fingers in the agent frame
    /// `agent_pose` and travel `distance` along its +Y.
    pub fn push(
        &self,
        part_pose: Pose2,
        agent_pose: &Pose2,
        spacing: &FingerSpacing,
        distance: f64,
    ) -> Result<PushRun, FenceError> {
        super::error::finite_pose("part", &part_pose)?;
        super::error::finite_pose("agent", agent_pose)?;
        let spacing = FingerSpacing::new(spacing.x_a2, spacing.y_a2)?;
        if !(distance.is_finite() && distance >= 0.0) {
            return Err(FenceError::setting(
                "distance",
                format!("push distance must be finite and ≥ 0, got {distance}"),
            ));
        }
        let dir = agent_pose.rotate(Vector2::new(0.0, 1.0));
        let origin = agent_pose.position();
        let second = agent_pose.transform_point(Vector2::new(spacing.x_a2, spacing.y_a2));
        let finger = self.settings.finger();
        let pusher = Pusher::new(
            vec![(Vector2::zeros(), finger), (second - origin, finger)],
            vec![origin, origin + dir * distance],
        )?;
        let t = self.sim.simulate(part_pose, &pusher)?;
        Ok(PushRun::from_trajectory(t))
    }
}

impl PushRun {
    /// The fence's account of a two-finger trajectory.
    fn from_trajectory(t: PushTrajectory) -> Self {
        let finger = |i: usize| if i == 0 { Finger::A1 } else { Finger::A2 };
        // Replay the events: a complete push (§3.1.2) breaks no contact after both touched.
        let mut touching = [false; 2];
        let mut both_since: Option<f64> = None;
        let mut broke_after_both = false;
        let mut events = Vec::with_capacity(t.events.len());
        for (k, e) in t.events.iter().enumerate() {
            if !e.made && both_since.is_some() {
                broke_after_both = true;
            }
            touching[e.finger.min(1)] = e.made;
            let group_ends = t.events.get(k + 1).is_none_or(|n| n.travel != e.travel);
            if group_ends && touching[0] && touching[1] {
                both_since.get_or_insert(e.travel);
            }
            events.push(ContactEvent {
                travel: e.travel,
                finger: finger(e.finger),
                made: e.made,
            });
        }
        let both_touching_at_end = t.touching_at_end.iter().all(|&b| b);
        PushRun {
            start_pose: t.start_pose,
            final_pose: t.final_pose,
            first_contact: t.first_contact,
            samples: t
                .samples
                .iter()
                .map(|s| RefereeSample {
                    travel: s.travel,
                    pose: s.pose,
                    touching: [s.touching[0], s.touching[1]],
                })
                .collect(),
            events,
            both_touching_at_end,
            complete: both_touching_at_end && !broke_after_both,
            settled_at: t.settled_at,
            max_residual: t.max_residual,
            peak_normal_force: t.peak_normal_force,
            steps: t.steps,
        }
    }
}

impl From<pusher::PushError> for FenceError {
    fn from(e: pusher::PushError) -> Self {
        use pusher::PushError as P;
        match e {
            P::StepBudget { max_steps } => FenceError::StepBudget { max_steps },
            P::QuasiStatic { travel, reason } => FenceError::QuasiStatic { travel, reason },
            P::InvalidSetting { name, reason } => FenceError::InvalidSetting { name, reason },
            P::Geometry(g) => FenceError::Geometry(g),
            other => FenceError::Push(other),
        }
    }
}

#[cfg(test)]
mod tests;
