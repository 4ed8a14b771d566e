//! The mobile-robot agent: where the part sits on the robot, whether both modes are stable
//! pushes for it, and a ch. 2 plan turned into a timed schedule of wheel commands.

use super::TwoModeRobot;
use crate::backend::{CommandStream, Timed};
use crate::error::positive;
use crate::AgentError;
use graspless_core_types::{angle::wrap_pi, Pose2, Twist2};
use graspless_geometry::{Part, SupportModel};
use graspless_quasistatic_push::stable_push::{
    plan, Motion, PusherEdge, StabilityCheck, StabilityReport, StablePushPlan, SwitchedTrajectory,
};
use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

/// The agent name in command streams.
pub const AGENT: &str = "two-mode-robot";

/// Relative tolerance on the plan's R radius against the robot's.
pub const RADIUS_TOLERANCE: f64 = 1e-6;

/// How closely (m and rad, after scaling) a plan's own segments must end at its goal.
pub const PLAN_GOAL_TOLERANCE: f64 = 1e-6;

/// One wheel command: both wheel speeds (rad/s) from its time until the next command.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WheelCommand {
    /// Which mode (`Some(P)` straight, `Some(R)` turning, `None` stopped).
    pub mode: Option<Motion>,
    /// Left wheel speed (rad/s).
    pub left: f64,
    /// Right wheel speed (rad/s).
    pub right: f64,
}

/// How the part sits against the robot's pusher plate.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Mounting {
    /// Distance from the axle centre forward to the pusher plate (m, default 0.05).
    pub plate_offset: f64,
    /// Where along the contact edge the robot's axis meets it, from the edge's midpoint
    /// towards its end `b` (m, default 0).
    pub lateral: f64,
}

impl Default for Mounting {
    fn default() -> Self {
        Self {
            plate_offset: 0.05,
            lateral: 0.0,
        }
    }
}

/// Whether a schedule runs the plan at its own speeds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ScheduleStatus {
    /// The robot's Ω and v are the plan's (scaled): the schedule is the plan, in time too.
    Exact,
    /// Same path, the robot's own speeds: the durations differ from the plan's and the
    /// sequence need not be time-optimal for this robot.
    Retimed,
}

/// A schedule of wheel commands for one plan.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RobotSchedule {
    /// Whether the timing is the plan's.
    pub status: ScheduleStatus,
    /// The nominal motion of the robot's frame, in metres at the robot's speeds.
    pub trajectory: SwitchedTrajectory,
    /// The wheel commands (the last one stops).
    pub stream: CommandStream<WheelCommand>,
    /// Total duration (s).
    pub duration: f64,
}

/// Stability of the two modes for the mounted part.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ModeStability {
    /// The R mode.
    pub rotation: StabilityReport,
    /// The P mode.
    pub push: StabilityReport,
}

/// A two-mode robot pushing one part on one flat contact edge over one support.
#[derive(Debug, Clone)]
pub struct MobileRobotAgent {
    robot: TwoModeRobot,
    part: Part,
    contact: PusherEdge,
    support: SupportModel,
    part_in_robot: Pose2,
    stability: ModeStability,
}

impl MobileRobotAgent {
    /// The agent for `part` pushed on `contact` (a flat edge of the part, see
    /// [`PusherEdge::new`]) mounted as `mounting`, on `support`.
    ///
    /// Refuses invalid settings and, with [`AgentError::UnstablePrimitive`], a part for
    /// which either mode is not a stable push (the check of
    /// [`graspless_quasistatic_push::stable_push::StabilityCheck`] on the part's true twist
    /// for this mounting).
    pub fn new(
        robot: TwoModeRobot,
        part: Part,
        contact: PusherEdge,
        mounting: Mounting,
        support: SupportModel,
    ) -> Result<Self, AgentError> {
        let robot = robot.validate()?;
        positive("plate_offset", mounting.plate_offset)?;
        crate::error::finite("lateral", mounting.lateral)?;
        let part_in_robot = mount(&contact, &mounting)?;
        let check = StabilityCheck::new(&part, contact, &support)?;
        let mode = |m: Motion| {
            let (l, r) = robot.wheel_speeds(m);
            part_twist(&robot.body_twist(l, r), &part_in_robot)
        };
        let stability = ModeStability {
            rotation: check.twist(&mode(Motion::R)),
            push: check.twist(&mode(Motion::P)),
        };
        for (m, rep) in [
            (Motion::R, &stability.rotation),
            (Motion::P, &stability.push),
        ] {
            if !rep.stable {
                return Err(AgentError::UnstablePrimitive {
                    motion: m,
                    margin: rep.margin,
                });
            }
        }
        Ok(Self {
            robot,
            part,
            contact,
            support,
            part_in_robot,
            stability,
        })
    }

    /// The robot.
    pub fn robot(&self) -> &TwoModeRobot {
        &self.robot
    }

    /// The part.
    pub fn part(&self) -> &Part {
        &self.part
    }

    /// The contact edge.
    pub fn contact(&self) -> &PusherEdge {
        &self.contact
    }

    /// The support the part slides on.
    pub fn support(&self) -> &SupportModel {
        &self.support
    }

    /// The part's pose in the robot frame.
    pub fn part_in_robot(&self) -> Pose2 {
        self.part_in_robot
    }

    /// The stability of both modes.
    pub fn stability(&self) -> &ModeStability {
        &self.stability
    }

    /// The robot's world pose when the part is at `part_pose`.
    pub fn robot_pose(&self, part_pose: &Pose2) -> Pose2 {
        part_pose.compose(&self.part_in_robot.inverse())
    }

    /// The part's world pose when the robot is at `robot_pose`.
    pub fn part_pose(&self, robot_pose: &Pose2) -> Pose2 {
        robot_pose.compose(&self.part_in_robot)
    }

    /// Plans the time-optimal push from the part at `start` to `goal` (world, metres) for
    /// this robot's own primitives, and schedules it.
    pub fn plan(&self, start: &Pose2, goal: &Pose2) -> Result<RobotSchedule, AgentError> {
        start.validate()?;
        goal.validate()?;
        let p = plan(
            &self.robot_pose(start),
            &self.robot_pose(goal),
            &self.robot.primitives()?,
        )?;
        self.schedule(&p, 1.0)
    }

    /// Turns a ch. 2 plan for the robot's frame, drawn in units of `scale` metres (the thesis
    /// takes `r = 15 cm` as one unit, §2.4), into a timed wheel schedule.
    ///
    /// Refuses a plan whose R radius times `scale` is not the robot's R (relative
    /// [`RADIUS_TOLERANCE`]), whose segments do not end at its goal
    /// ([`PLAN_GOAL_TOLERANCE`]), or with a segment the robot cannot run (a negative or
    /// non-finite duration or turn). Durations follow the robot's own Ω and v.
    pub fn schedule(&self, plan: &StablePushPlan, scale: f64) -> Result<RobotSchedule, AgentError> {
        positive("scale", scale)?;
        plan.start().validate()?;
        plan.goal.validate()?;
        let robot_r = self.robot.r_radius();
        let plan_r = plan.primitives().radius * scale;
        if !((plan_r - robot_r).abs() <= RADIUS_TOLERANCE * robot_r) {
            return Err(AgentError::RadiusMismatch {
                plan: plan_r,
                robot: robot_r,
            });
        }
        let miss_pos = plan.goal_error.position * scale;
        let miss_ang = plan.goal_error.orientation;
        if !(miss_pos <= PLAN_GOAL_TOLERANCE && miss_ang <= PLAN_GOAL_TOLERANCE) {
            return Err(AgentError::PlanMissesGoal {
                position: miss_pos,
                orientation: miss_ang,
            });
        }
        let (omega, v) = (self.robot.angular_speed(), self.robot.push_speed());
        let mut commands = Vec::with_capacity(plan.segments().len() + 1);
        let mut pieces = Vec::with_capacity(plan.segments().len());
        let mut t = 0.0;
        for (index, seg) in plan.segments().iter().enumerate() {
            let amount = match seg.motion {
                Motion::R => seg.rotation,
                Motion::P => seg.travel * scale,
            };
            if !(amount.is_finite() && amount >= 0.0) {
                return Err(AgentError::Stream {
                    index,
                    reason: format!(
                        "the {} segment's amount {amount} cannot be driven",
                        seg.motion
                    ),
                });
            }
            if amount == 0.0 {
                continue;
            }
            let (left, right) = self.robot.wheel_speeds(seg.motion);
            commands.push(Timed::new(
                t,
                WheelCommand {
                    mode: Some(seg.motion),
                    left,
                    right,
                },
            ));
            let duration = match seg.motion {
                Motion::R => amount / omega,
                Motion::P => amount / v,
            };
            pieces.push((seg.motion, duration));
            t += duration;
        }
        commands.push(Timed::new(
            t,
            WheelCommand {
                mode: None,
                left: 0.0,
                right: 0.0,
            },
        ));
        let scaled = |p: &Pose2| Pose2::new(p.x * scale, p.y * scale, p.theta);
        let start = self.part_pose(&scaled(&plan.start()));
        let goal = self.part_pose(&scaled(&plan.goal));
        let exact = ((plan.primitives().omega - omega).abs() <= RADIUS_TOLERANCE * omega)
            && ((plan.primitives().speed * scale - v).abs() <= RADIUS_TOLERANCE * v);
        let trajectory =
            SwitchedTrajectory::new(scaled(&plan.start()), self.robot.primitives()?, &pieces)?;
        Ok(RobotSchedule {
            status: if exact {
                ScheduleStatus::Exact
            } else {
                ScheduleStatus::Retimed
            },
            trajectory,
            stream: CommandStream::new(AGENT, start, goal, commands)?,
            duration: t,
        })
    }
}

/// The part's pose in the robot frame for `contact` and `mounting`: the contact's inward
/// normal along the robot's `+y`, the contact point on the plate.
fn mount(contact: &PusherEdge, mounting: &Mounting) -> Result<Pose2, AgentError> {
    let n = contact.normal;
    let theta = std::f64::consts::FRAC_PI_2 - n.y.atan2(n.x);
    let along = contact.b - contact.a;
    let dir = if along.norm() > 0.0 {
        along / along.norm()
    } else {
        Vector2::zeros()
    };
    let c = 0.5 * (contact.a + contact.b) + mounting.lateral * dir;
    let rot = Pose2::new(0.0, 0.0, wrap_pi(theta));
    let p = Vector2::new(0.0, mounting.plate_offset) - rot.rotate(c);
    Ok(Pose2::new(p.x, p.y, wrap_pi(theta)))
}

/// The part's body twist when the robot moves with body twist `robot` and carries the part
/// at `part_in_robot`.
pub(crate) fn part_twist(robot: &Twist2, part_in_robot: &Pose2) -> Twist2 {
    let v = robot.point_velocity(part_in_robot.position());
    let vb = part_in_robot.inverse_rotate(v);
    Twist2::new(vb.x, vb.y, robot.omega)
}
