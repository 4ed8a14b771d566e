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
///
/// Between two samples a finger moves at most `d` (the travel, `|Δp| + arm·|Δθ|`, of that
/// piece), and a clearance (a signed distance) changes at most as fast as the finger moves:
/// the piece's clearance is at least `(c₀ + c₁ − d)/2`. Where that bound lies more than
/// `step/1000` below the smallest clearance found, the piece is halved and its midpoint
/// sampled, until no piece can hide a smaller one (a finger cutting a corner between two
/// samples — up to `step/2` deep on the plain samples — is found to `step/1000`). Halving
/// stops after [`MAX_SWEEP_SAMPLES`] more samples; the pieces left then count at their
/// bound (the answer errs towards a clip, never past one).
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
    let at = |s: f64| {
        let g = Pose2::new(
            a.x + s * (b.x - a.x),
            a.y + s * (b.y - a.y),
            a.theta + s * (b.theta - a.theta),
        );
        [
            g.position(),
            g.transform_point(Vector2::new(spacing.x_a2, spacing.y_a2)),
        ]
        .map(|f| finger_clearance(part, part_pose, f, radius))
    };
    let samples: Vec<(f64, [f64; 2])> = (0..=n)
        .map(|k| {
            let s = k as f64 / n as f64;
            (s, at(s))
        })
        .collect();
    let mut worst = samples
        .iter()
        .flat_map(|(_, c)| *c)
        .fold(f64::INFINITY, f64::min);
    // Pieces (s₀, s₁, clearances at both ends) that may hide a smaller clearance.
    let bound = |c0: &[f64; 2], c1: &[f64; 2], ds: f64| {
        let d = travel * ds;
        ((c0[0] + c1[0] - d) / 2.0).min((c0[1] + c1[1] - d) / 2.0)
    };
    let tol = step * 1e-3;
    let mut open: Vec<(f64, f64, [f64; 2], [f64; 2])> = samples
        .windows(2)
        .map(|w| (w[0].0, w[1].0, w[0].1, w[1].1))
        .collect();
    let mut budget = MAX_SWEEP_SAMPLES;
    while let Some((s0, s1, c0, c1)) = open.pop() {
        let low = bound(&c0, &c1, s1 - s0);
        if low >= worst - tol || travel * (s1 - s0) <= 2.0 * tol {
            continue;
        }
        if budget == 0 {
            worst = worst.min(low);
            continue;
        }
        budget -= 1;
        let sm = 0.5 * (s0 + s1);
        let cm = at(sm);
        worst = worst.min(cm[0]).min(cm[1]);
        open.push((s0, sm, c0, cm));
        open.push((sm, s1, cm, c1));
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

    /// A point finger cutting the square's corner 0.1 mm deep along a 0.28 mm chord, the
    /// chord between two samples 0.5 mm apart: the plain samples stay 77 µm clear, the
    /// halving finds the cut to the step's thousandth.
    #[test]
    fn a_corner_cut_between_two_samples_is_found() {
        let part =
            Part::polygon(&[[0.0, 0.0], [0.06, 0.0], [0.06, 0.05], [0.0, 0.05]], 36.45).unwrap();
        // Finger A₂ 0.1 m behind A₁ (the gripper turned by π), clear of the part.
        let spacing = FingerSpacing::new(0.1, 0.0).unwrap();
        // The corner at the file's origin, in the body frame (the part at the identity).
        let deepest = Vector2::new(1e-4, 1e-4) - part.com();
        let u = Vector2::new(1.0, -1.0) / 2f64.sqrt();
        // 401 pieces: the deepest point midway between samples 200 and 201.
        let (a, b) = (deepest - u * 0.100125, deepest + u * 0.100125);
        let pi = std::f64::consts::PI;
        let (a, b) = (Pose2::new(a.x, a.y, pi), Pose2::new(b.x, b.y, pi));
        let c = sweep_clearance(&part, &Pose2::IDENTITY, &spacing, &a, &b, 0.0, 5e-4).unwrap();
        assert!((c + 1e-4).abs() <= 5e-7, "{c}");
        // The plain samples alone: the nearest one 0.25 mm from the deepest point.
        let near = deepest + u * (0.20025 * (200.0 / 401.0 - 0.5));
        assert!(finger_clearance(&part, &Pose2::IDENTITY, near, 0.0) > 7e-5);
        // A move that stays clear is not moved by the halving: 1 mm off the corner.
        let off = Vector2::new(-1e-3, -1e-3) / 2f64.sqrt();
        let (a2, b2) = (
            Pose2::new(a.x + off.x, a.y + off.y, pi),
            Pose2::new(b.x + off.x, b.y + off.y, pi),
        );
        let clear =
            sweep_clearance(&part, &Pose2::IDENTITY, &spacing, &a2, &b2, 0.0, 5e-4).unwrap();
        assert!(
            (clear - (1e-3 - 2e-4 / 2f64.sqrt())).abs() < 5e-7,
            "{clear}"
        );
    }
}
