//! The two-finger gripper on an arm acting as a virtual fence (§3.6): each push of a ch. 3
//! plan becomes finger-spacing set-points and arm waypoints in the world frame (approach,
//! contact, push, retreat), with transits that keep the fingers off the part and limits on
//! finger travel and arm reach ([`agent`]); the back end executes them in the ch. 3 referee
//! and checks every transit against the part where the referee left it ([`simulator`]).

pub mod agent;
pub mod simulator;

pub use agent::{GripperAgent, GripperArm, GripperCommand, Phase};
pub use simulator::{GripperRun, GripperSimulator};

use crate::error::AgentError;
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

/// The most clearance samples of one straight gripper move (the transits the agent plans and
/// the back end checks): 100 m of travel at the planner's 1 mm step, 50 m at the back end's
/// 0.5 mm (a few tens of ms). A longer move is refused ([`AgentError::TooMuchWork`]) rather
/// than sampled more coarsely.
pub const MAX_SWEEP_SAMPLES: usize = 100_000;

/// The smallest finger clearance along the straight move of the gripper frame from `a` to
/// `b` (both fingers, sampled every `step` m of travel and every `step`-equivalent turn), or
/// [`AgentError::TooMuchWork`] when that takes more than [`MAX_SWEEP_SAMPLES`] samples.
pub(crate) fn sweep_clearance(
    part: &Part,
    part_pose: &Pose2,
    spacing: &FingerSpacing,
    a: &Pose2,
    b: &Pose2,
    radius: f64,
    step: f64,
) -> Result<f64, AgentError> {
    let arm = spacing.x_a2.hypot(spacing.y_a2);
    let travel = (b.position() - a.position()).norm() + arm * (b.theta - a.theta).abs();
    let samples = (travel / step).ceil();
    if !(samples <= MAX_SWEEP_SAMPLES as f64) {
        return Err(AgentError::TooMuchWork {
            what: "gripper move clearance samples (travel / step)",
            asked: samples,
            limit: MAX_SWEEP_SAMPLES,
        });
    }
    let n = (samples as usize).max(1);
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
    Ok(worst)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_move_beyond_the_sample_ceiling_is_refused_not_sampled_coarsely() {
        let part =
            Part::polygon(&[[0.0, 0.0], [0.06, 0.0], [0.06, 0.05], [0.0, 0.05]], 36.45).unwrap();
        let spacing = FingerSpacing::new(0.1, 0.0).unwrap();
        let far = |x: f64| Pose2::new(x, -0.2, 0.0);
        let sweep = |b: &Pose2, step: f64| {
            sweep_clearance(
                &part,
                &Pose2::IDENTITY,
                &spacing,
                &far(-1.0),
                b,
                0.005,
                step,
            )
        };
        // At the ceiling (100 m at 1 mm: exactly MAX_SWEEP_SAMPLES samples) it samples ...
        let ceiling = MAX_SWEEP_SAMPLES as f64 * 1e-3;
        assert!(sweep(&far(-1.0 + ceiling - 5e-4), 1e-3).unwrap() > 0.1);
        // ... one step more is refused, and so is a non-finite or a zero step.
        for (b, step) in [
            (far(-1.0 + ceiling + 2e-3), 1e-3),
            (far(1.0), 0.0),
            (far(1.0), f64::NAN),
        ] {
            match sweep(&b, step) {
                Err(AgentError::TooMuchWork { limit, .. }) => assert_eq!(limit, MAX_SWEEP_SAMPLES),
                other => panic!("{b:?} at {step}: {other:?}"),
            }
        }
        // A zero-length move is one sample (both ends).
        assert!(sweep(&far(-1.0), 1e-3).unwrap() > 0.1);
    }
}
