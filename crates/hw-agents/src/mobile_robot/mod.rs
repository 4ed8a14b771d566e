//! The two-mode mobile robot (§1.1, §2.4): the robot and its derived primitives
//! ([`robot`]), the agent that checks the part's stable push and schedules a ch. 2 plan as
//! wheel commands ([`agent`]), and its simulated back end ([`simulator`]).

pub mod agent;
pub mod robot;
pub mod simulator;

pub use agent::{
    MobileRobotAgent, ModeStability, Mounting, RobotSchedule, ScheduleStatus, WheelCommand,
};
pub use robot::TwoModeRobot;
pub use simulator::{RobotRun, RobotSample, RobotSimSettings, RobotSimulator, WheelNoise};
