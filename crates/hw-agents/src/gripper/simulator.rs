//! The gripper's back end: plays the waypoints, enforces the finger travel and the arm's
//! reach, runs every push in the ch. 3 referee ([`FenceReferee`]) and checks every other
//! move against the part where the referee left it (not where the plan expected it).

use super::agent::{GripperArm, GripperCommand, Phase, AGENT};
use super::sweep_clearance;
use crate::backend::{Backend, CommandStream};
use crate::AgentError;
use graspless_core_types::{angle::wrap_pi, Pose2};
use graspless_geometry::FingerSpacing;
use graspless_quasistatic_push::virtual_fence::{FenceReferee, PushRun};
use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

/// A move that swept a finger into the part.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Sweep {
    /// Index of the command.
    pub index: usize,
    /// Its phase.
    pub phase: Phase,
    /// The smallest clearance (m, negative: overlap).
    pub clearance: f64,
}

/// What an execution did.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GripperRun {
    /// Where the part ended.
    pub final_pose: Pose2,
    /// The goal from the stream.
    pub goal: Pose2,
    /// Position error (m).
    pub position_error: f64,
    /// Orientation error wrapped to [0, π] (rad).
    pub orientation_error: f64,
    /// The referee's account of each push.
    pub pushes: Vec<PushRun>,
    /// Moves other than pushes that overlapped the part (empty when all cleared it).
    pub sweeps: Vec<Sweep>,
    /// The smallest clearance of any move other than a push or a retreat (m).
    pub min_clearance: f64,
}

/// Overlap below this (m) counts as a sweep through the part.
pub const SWEEP_TOLERANCE: f64 = 1e-6;

/// The simulated gripper: the arm's limits and the ch. 3 referee.
#[derive(Debug, Clone)]
pub struct GripperSimulator {
    arm: GripperArm,
    referee: FenceReferee,
}

impl GripperSimulator {
    /// The simulator (settings validated).
    pub fn new(arm: GripperArm, referee: FenceReferee) -> Result<Self, AgentError> {
        Ok(Self {
            arm: arm.validate()?,
            referee,
        })
    }
}

impl Backend<GripperCommand> for GripperSimulator {
    type Report = GripperRun;

    fn agent(&self) -> &str {
        AGENT
    }

    fn execute(
        &mut self,
        stream: &CommandStream<GripperCommand>,
    ) -> Result<GripperRun, AgentError> {
        stream.validate()?;
        stream.expect_agent(AGENT)?;
        let a = self.arm;
        let base = Vector2::new(a.base[0], a.base[1]);
        let mut spacing: Option<FingerSpacing> = None;
        let mut gripper: Option<Pose2> = None;
        let mut contact: Option<Pose2> = None;
        let mut part = stream.start;
        let mut pushes = Vec::new();
        let mut sweeps = Vec::new();
        let mut min_clearance = f64::INFINITY;
        for (index, c) in stream.commands.iter().enumerate() {
            let bad = |reason: String| AgentError::Stream { index, reason };
            match c.command {
                GripperCommand::Spacing { x_a2, y_a2 } => {
                    let s = FingerSpacing::new(x_a2, y_a2)?;
                    let w = s.distance();
                    if !(w >= a.min_spacing && w <= a.max_spacing) {
                        return Err(AgentError::FingerTravel {
                            spacing: w,
                            min: a.min_spacing,
                            max: a.max_spacing,
                        });
                    }
                    spacing = Some(s);
                }
                GripperCommand::Move { phase, pose } => {
                    pose.validate()?;
                    let Some(sp) = spacing else {
                        return Err(bad("a move before the fingers' spacing is set".into()));
                    };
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
                    let Some(from) = gripper else {
                        gripper = Some(pose); // the first move places the gripper
                        continue;
                    };
                    match phase {
                        Phase::Push => {
                            let Some(start) = contact.take() else {
                                return Err(bad("a push without a contact move before it".into()));
                            };
                            let rel = start.inverse().compose(&pose);
                            if rel.x.abs() > 1e-9 || wrap_pi(rel.theta).abs() > 1e-9 || rel.y < 0.0
                            {
                                return Err(bad(
                                    "a push must move straight along the gripper's +Y".into(),
                                ));
                            }
                            let run = self.referee.push(part, &start, &sp, rel.y)?;
                            part = run.final_pose;
                            pushes.push(run);
                        }
                        _ => {
                            let clearance = sweep_clearance(
                                self.referee.part(),
                                &part,
                                &sp,
                                &from,
                                &pose,
                                a.finger_radius,
                                5e-4,
                            )?;
                            if phase != Phase::Retreat {
                                min_clearance = min_clearance.min(clearance);
                            }
                            if clearance < -SWEEP_TOLERANCE {
                                sweeps.push(Sweep {
                                    index,
                                    phase,
                                    clearance,
                                });
                            }
                            if phase == Phase::Contact {
                                contact = Some(pose);
                            }
                        }
                    }
                    gripper = Some(pose);
                }
            }
        }
        Ok(GripperRun {
            final_pose: part,
            goal: stream.goal,
            position_error: (part.position() - stream.goal.position()).norm(),
            orientation_error: wrap_pi(part.theta - stream.goal.theta).abs(),
            pushes,
            sweeps,
            min_clearance,
        })
    }
}
