//! The two-finger gripper on an arm acting as a virtual fence (§3.6): each push of a ch. 3
//! plan becomes finger-spacing set-points and arm waypoints in the world frame (approach,
//! contact, push, retreat), with transits that keep the fingers off the part and limits on
//! finger travel and arm reach ([`agent`]); the back end executes them in the ch. 3 referee
//! and checks every transit against the part where the referee left it ([`simulator`]).

pub mod agent;
pub mod simulator;

pub use agent::{GripperAgent, GripperArm, GripperCommand, Phase};
pub use simulator::{GripperRun, GripperSimulator};

use graspless_core_types::Pose2;
use graspless_geometry::{FingerSpacing, Part};
use nalgebra::Vector2;

/// Smallest distance from the part (at `part_pose`) to the boundary of a finger disc of
/// `radius` centred at world point `p`: negative when the finger overlaps the part.
pub(crate) fn finger_clearance(
    part: &Part,
    part_pose: &Pose2,
    p: Vector2<f64>,
    radius: f64,
) -> f64 {
    let body = part_pose.inverse_transform_point(p);
    let (_, d) = part.boundary().nearest(body);
    if part.contains(body) {
        -d - radius
    } else {
        d - radius
    }
}

/// The smallest finger clearance along the straight move of the gripper frame from `a` to
/// `b` (both fingers, sampled every `step` m of travel and every `step`-equivalent turn).
pub(crate) fn sweep_clearance(
    part: &Part,
    part_pose: &Pose2,
    spacing: &FingerSpacing,
    a: &Pose2,
    b: &Pose2,
    radius: f64,
    step: f64,
) -> f64 {
    let arm = spacing.x_a2.hypot(spacing.y_a2);
    let travel = (b.position() - a.position()).norm() + arm * (b.theta - a.theta).abs();
    let n = ((travel / step).ceil() as usize).clamp(1, 100_000);
    let mut worst = f64::INFINITY;
    for k in 0..=n {
        let s = k as f64 / n as f64;
        let g = Pose2::new(
            a.x + s * (b.x - a.x),
            a.y + s * (b.y - a.y),
            a.theta + s * (b.theta - a.theta),
        );
        for f in [
            g.position(),
            g.transform_point(Vector2::new(spacing.x_a2, spacing.y_a2)),
        ] {
            worst = worst.min(finger_clearance(part, part_pose, f, radius));
        }
    }
    worst
}
