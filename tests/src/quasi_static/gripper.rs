//! Replaying a two-finger gripper's executed finger paths in the reference pusher: the
//! gripper frame (finger A₁ at its origin, A₂ at a fixed offset in it) moves through a list
//! of waypoints, each move a straight line of the frame's `(x, y, θ)` (the command stream's
//! meaning of a move). Nothing of the agent's own execution is used: not its referee, not
//! its sweep sampling.
//!
//! - **A move without turn** translates both fingers along one direction: it is one
//!   reference push ([`ReferencePusher::push`]), which finds for itself whether and where
//!   the fingers meet the part, and moves the part if they do.
//! - **A move that turns** carries the fingers along curves, which the reference does not
//!   push along. It must keep off the part, and the replay proves it does: the fingers'
//!   signed distance to the (finger-grown) outline is sampled every [`TRANSIT_SAMPLE`] of
//!   path, and since between two samples a finger travels at most the path bound `L`
//!   (`|Δp| + |Δθ| |A₁A₂|` per sample), no point between them comes closer than the
//!   smaller sample's distance minus `L/2`. That lower bound is the move's clearance; a
//!   non-positive one is a move that may touch the part ([`GripperReplay::touching`]).

use super::{QuasiStaticError, ReferencePush, ReferencePusher};
use graspless_core_types::Pose2;
use nalgebra::Vector2;

/// Path between clearance samples of a turning move (m of finger travel).
pub const TRANSIT_SAMPLE: f64 = 2e-4;

/// What happened in one move.
#[derive(Debug, Clone, PartialEq)]
pub enum ReplayedMove {
    /// A straight translation of the fingers, pushed in the reference.
    Push(ReferencePush),
    /// A turning move, with its proven clearance lower bound (m; ≤ 0: may touch).
    Turn {
        /// The lower bound on both fingers' distance from the part along the move.
        clearance: f64,
    },
}

/// The replay of a gripper's waypoints.
#[derive(Debug, Clone, PartialEq)]
pub struct GripperReplay {
    /// Where the part ended.
    pub final_pose: Pose2,
    /// The part's pose after each move (one per waypoint after the first).
    pub poses: Vec<Pose2>,
    /// Each move (one per waypoint after the first).
    pub moves: Vec<ReplayedMove>,
    /// Moves that turn and may touch the part (indices into [`GripperReplay::moves`]).
    pub touching: Vec<usize>,
}

impl GripperReplay {
    /// The indices of the moves that moved the part by more than `tol` (m, with the angle
    /// counted as `radius Δθ`).
    pub fn moved_part(&self, start: &Pose2, radius: f64, tol: f64) -> Vec<usize> {
        let mut before = *start;
        let mut out = Vec::new();
        for (k, after) in self.poses.iter().enumerate() {
            let d = (after.position() - before.position())
                .norm()
                .max(radius * (after.theta - before.theta).abs());
            if d > tol {
                out.push(k);
            }
            before = *after;
        }
        out
    }
}

impl ReferencePusher {
    /// Replays the gripper frame through `waypoints` (world) with A₂ at `spacing` in its
    /// frame, the part starting at `part_pose` (see the module docs).
    pub fn replay_gripper(
        &self,
        part_pose: Pose2,
        spacing: Vector2<f64>,
        waypoints: &[Pose2],
    ) -> Result<GripperReplay, QuasiStaticError> {
        let mut pose = part_pose;
        let mut out = GripperReplay {
            final_pose: pose,
            poses: Vec::new(),
            moves: Vec::new(),
            touching: Vec::new(),
        };
        for (k, w) in waypoints.windows(2).enumerate() {
            let (a, b) = (w[0], w[1]);
            let fingers = |g: &Pose2| [g.position(), g.transform_point(spacing)];
            let d = b.position() - a.position();
            let replayed = if b.theta == a.theta {
                let run = if d.norm() > 0.0 {
                    self.push(pose, &fingers(&a), d / d.norm(), d.norm())?
                } else {
                    self.push(pose, &fingers(&a), Vector2::x(), 0.0)?
                };
                pose = run.final_pose;
                ReplayedMove::Push(run)
            } else {
                let path = d.norm() + (b.theta - a.theta).abs() * spacing.norm();
                let n = ((path / TRANSIT_SAMPLE).ceil() as usize).clamp(1, 1_000_000);
                let mut worst = f64::INFINITY;
                for i in 0..=n {
                    let s = i as f64 / n as f64;
                    let g = Pose2::new(
                        a.x + s * (b.x - a.x),
                        a.y + s * (b.y - a.y),
                        a.theta + s * (b.theta - a.theta),
                    );
                    for f in fingers(&g) {
                        let c = pose.inverse_transform_point(f);
                        worst = worst.min(self.outline.nearest(c).distance);
                    }
                }
                let clearance = worst - 0.5 * path / n as f64;
                if clearance <= 0.0 {
                    out.touching.push(k);
                }
                ReplayedMove::Turn { clearance }
            };
            out.moves.push(replayed);
            out.poses.push(pose);
        }
        out.final_pose = pose;
        Ok(out)
    }
}
