//! The gripper agent: a virtual-fence plan as finger set-points and arm waypoints.
//!
//! The gripper frame is the thesis's agent frame: origin at finger A₁, A₂ at `(x_a2, y_a2)`,
//! pushing along +Y. For push k with agent pose `P_k` and travel `d_k`:
//! approach to `P_k ∘ (0, −s)` (s the stand-off), contact at `P_k`, push to `P_k ∘ (0, d_k)`,
//! retreat to `P_k ∘ (0, d_k − s)`. The transit from one retreat to the next approach is a
//! straight move of the gripper frame when the fingers clear the part (at its planned pose)
//! by the clearance; otherwise it detours by backing both ends off along their −Y by
//! `detour` first. A transit that still sweeps a finger through the part is refused.

use super::sweep_clearance;
use crate::backend::{CommandStream, Timed};
use crate::error::positive;
use crate::AgentError;
use graspless_core_types::Pose2;
use graspless_geometry::Part;
use graspless_quasistatic_push::virtual_fence::FencePlan;
use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

/// The agent name in command streams.
pub const AGENT: &str = "two-finger-gripper";

/// The arm and its gripper.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct GripperArm {
    /// Arm base in the world frame (m, default (0, −0.3)).
    pub base: [f64; 2],
    /// Largest distance from the base to either finger (m, default 1.2).
    pub reach: f64,
    /// Smallest finger spacing |A₁A₂| (m, default 0.01).
    pub min_spacing: f64,
    /// Largest finger spacing |A₁A₂| (m, default 0.12).
    pub max_spacing: f64,
    /// Finger radius (m, default 0: point fingers as in the thesis).
    pub finger_radius: f64,
    /// Stand-off before contact and after retreat (m, default 0.02).
    pub standoff: f64,
    /// Clearance a transit must keep from the part (m, default 0.005).
    pub clearance: f64,
    /// How far a blocked transit backs off (m, default 0.15).
    pub detour: f64,
    /// Arm speed (m/s, default 0.05): the waypoint times.
    pub speed: f64,
}

impl Default for GripperArm {
    fn default() -> Self {
        Self {
            base: [0.0, -0.3],
            reach: 1.2,
            min_spacing: 0.01,
            max_spacing: 0.12,
            finger_radius: 0.0,
            standoff: 0.02,
            clearance: 0.005,
            detour: 0.15,
            speed: 0.05,
        }
    }
}

impl GripperArm {
    /// Checks every field.
    pub fn validate(&self) -> Result<Self, AgentError> {
        crate::error::finite("base.x", self.base[0])?;
        crate::error::finite("base.y", self.base[1])?;
        positive("reach", self.reach)?;
        positive("min_spacing", self.min_spacing)?;
        positive("max_spacing", self.max_spacing)?;
        if self.max_spacing < self.min_spacing {
            return Err(AgentError::setting("max_spacing", "must be ≥ min_spacing"));
        }
        if !(self.finger_radius.is_finite() && self.finger_radius >= 0.0) {
            return Err(AgentError::setting(
                "finger_radius",
                "must be finite and ≥ 0",
            ));
        }
        positive("standoff", self.standoff)?;
        positive("clearance", self.clearance)?;
        positive("detour", self.detour)?;
        positive("speed", self.speed)?;
        Ok(*self)
    }
}

/// What a waypoint is for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Phase {
    /// Moving between pushes, clear of the part.
    Transit,
    /// To the stand-off behind the contact.
    Approach,
    /// To the push's start (the planned agent pose).
    Contact,
    /// Pushing along +Y.
    Push,
    /// Backing off.
    Retreat,
}

/// A gripper command.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GripperCommand {
    /// Set the fingers' spacing: A₂ at `(x_a2, y_a2)` in the gripper frame.
    Spacing {
        /// x of A₂ (m).
        x_a2: f64,
        /// y of A₂ (m).
        y_a2: f64,
    },
    /// Move the gripper frame in a straight line to `pose` (world).
    Move {
        /// What the move is for.
        phase: Phase,
        /// The target gripper pose.
        pose: Pose2,
    },
}

/// Turns virtual-fence plans for one part into gripper command streams.
#[derive(Debug, Clone)]
pub struct GripperAgent {
    arm: GripperArm,
    part: Part,
}

impl GripperAgent {
    /// The agent (settings validated).
    pub fn new(arm: GripperArm, part: Part) -> Result<Self, AgentError> {
        Ok(Self {
            arm: arm.validate()?,
            part,
        })
    }

    /// The arm.
    pub fn arm(&self) -> &GripperArm {
        &self.arm
    }

    /// The commands for `plan`, starting with the gripper at `home` (world; the first command
    /// after the spacing places it there).
    pub fn commands(
        &self,
        plan: &FencePlan,
        home: &Pose2,
    ) -> Result<CommandStream<GripperCommand>, AgentError> {
        home.validate()?;
        let a = &self.arm;
        let sp = plan.spacing;
        let width = sp.x_a2.hypot(sp.y_a2);
        if !(width >= a.min_spacing && width <= a.max_spacing) {
            return Err(AgentError::FingerTravel {
                spacing: width,
                min: a.min_spacing,
                max: a.max_spacing,
            });
        }
        let mut moves: Vec<(Phase, Pose2)> = Vec::new();
        let mut at = *home;
        let mut part_pose = plan.start;
        for (index, push) in plan.pushes.iter().enumerate() {
            let p = push.agent_pose;
            let off = |pose: &Pose2, y: f64| pose.compose(&Pose2::new(0.0, y, 0.0));
            let approach = off(&p, -a.standoff);
            let end = off(&p, push.distance);
            let retreat = off(&p, push.distance - a.standoff);
            // Transit: straight, or backed off at both ends.
            let clear = |from: &Pose2, to: &Pose2| -> Result<bool, AgentError> {
                Ok(
                    sweep_clearance(&self.part, &part_pose, &sp, from, to, a.finger_radius, 1e-3)?
                        >= a.clearance,
                )
            };
            if clear(&at, &approach)? {
                moves.push((Phase::Transit, approach));
            } else {
                let up = off(&at, -a.detour);
                let down = off(&approach, -a.detour);
                if clear(&at, &up)? && clear(&up, &down)? && clear(&down, &approach)? {
                    moves.extend([
                        (Phase::Transit, up),
                        (Phase::Transit, down),
                        (Phase::Transit, approach),
                    ]);
                } else {
                    return Err(AgentError::ApproachBlocked { push: index });
                }
            }
            // The approach to contact must not sweep through the part either.
            if sweep_clearance(
                &self.part,
                &part_pose,
                &sp,
                &approach,
                &p,
                a.finger_radius,
                1e-3,
            )? < 0.0
            {
                return Err(AgentError::ApproachBlocked { push: index });
            }
            moves.extend([
                (Phase::Contact, p),
                (Phase::Push, end),
                (Phase::Retreat, retreat),
            ]);
            at = retreat;
            part_pose = push.part_pose_after;
        }
        // Reach: every waypoint's fingers within the arm's reach.
        let base = Vector2::new(a.base[0], a.base[1]);
        for (_, pose) in &moves {
            for f in [
                pose.position(),
                pose.transform_point(Vector2::new(sp.x_a2, sp.y_a2)),
            ] {
                let d = (f - base).norm();
                if d > a.reach {
                    return Err(AgentError::OutOfReach {
                        distance: d,
                        reach: a.reach,
                    });
                }
            }
        }
        let mut commands = vec![
            Timed::new(
                0.0,
                GripperCommand::Spacing {
                    x_a2: sp.x_a2,
                    y_a2: sp.y_a2,
                },
            ),
            Timed::new(
                0.0,
                GripperCommand::Move {
                    phase: Phase::Transit,
                    pose: *home,
                },
            ),
        ];
        let mut t = 0.0;
        let mut prev = *home;
        for (phase, pose) in moves {
            let d = (pose.position() - prev.position()).norm()
                + width * (pose.theta - prev.theta).abs();
            t += d / a.speed;
            commands.push(Timed::new(t, GripperCommand::Move { phase, pose }));
            prev = pose;
        }
        CommandStream::new(AGENT, plan.start, plan.goal, commands)
    }
}
