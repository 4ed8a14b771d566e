//! A plan is data: the pushes in order, each replayable from its agent pose, spacing and
//! distance alone.

use graspless_core_types::Pose2;
use graspless_geometry::FingerSpacing;
use serde::{Deserialize, Serialize};

/// Equilibrium or non-equilibrium push (§3.1.2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PushKind {
    /// Starts at the equilibrium orientation: translates the part, eq. (3.15).
    Equilibrium,
    /// Starts off equilibrium: the part turns into the equilibrium, eq. (3.26).
    NonEquilibrium,
}

/// Sense of a push's reorientation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Turn {
    /// Counter-clockwise (θ_n > 0).
    Ccw,
    /// Clockwise (θ_n < 0).
    Cw,
    /// No turn (an equilibrium push).
    None,
}

/// The family of a plan's non-equilibrium sequence (§3.5.2, Fig. 3.11).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SequenceKind {
    /// No non-equilibrium push.
    None,
    /// Counter-clockwise pushes only.
    Ccw,
    /// Clockwise pushes only.
    Cw,
    /// Clockwise pushes, then counter-clockwise ones.
    CwCcw,
    /// Counter-clockwise pushes, then clockwise ones.
    CcwCw,
}

/// Whether the plan reaches the goal.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FenceStatus {
    /// The pushes reach the goal (by the planner's model, eqs. (3.15), (3.26)).
    Planned,
    /// No sequence within the search bounds reaches the goal position (e.g. the Δθ = π
    /// dead zone with the reversal pushes switched off); `pushes` is empty.
    Infeasible,
}

/// How the minimum push distances M_n were obtained (ERRATA 8).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MinPushSource {
    /// Quasi-static simulation with the known support pressure ([`super::FenceReferee`]),
    /// times [`super::FenceSettings::min_push_factor`].
    Referee,
}

/// One push of a plan.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FencePush {
    /// Equilibrium or non-equilibrium.
    pub kind: PushKind,
    /// Sense of the reorientation.
    pub direction: Turn,
    /// Finger travel along the agent frame's +Y (m), approach clearance included.
    pub distance: f64,
    /// Planned reorientation θ_n of the part (rad; 0 for an equilibrium push).
    pub reorientation: f64,
    /// The agent frame at the start of the push in the world frame: origin at finger A₁,
    /// A₂ at `(x_a2, y_a2)` in it; both fingers move `distance` along its +Y.
    pub agent_pose: Pose2,
    /// The part's pose after the push, by the planner's model.
    pub part_pose_after: Pose2,
}

/// A virtual-fence plan.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FencePlan {
    /// Planned or infeasible.
    pub status: FenceStatus,
    /// The finger spacing of every push.
    pub spacing: FingerSpacing,
    /// The pushes in order.
    pub pushes: Vec<FencePush>,
    /// Σ push distances (m).
    pub total_push_distance: f64,
    /// The part's pose after the last push, by the planner's model.
    pub planned_final_pose: Pose2,
    /// The plan's cost: total push distance plus the set-up cost per push (m).
    pub cost: f64,
    /// The family of the non-equilibrium sequence.
    pub sequence: SequenceKind,
    /// Where M_n came from.
    pub min_push_source: MinPushSource,
    /// The start pose.
    pub start: Pose2,
    /// The goal pose.
    pub goal: Pose2,
}

impl FencePlan {
    /// Number of non-equilibrium pushes.
    pub fn non_equilibrium_count(&self) -> usize {
        self.pushes
            .iter()
            .filter(|p| p.kind == PushKind::NonEquilibrium)
            .count()
    }

    /// The equilibrium-push distances in order (m), clearance excluded is not tracked: these
    /// are the full finger travels.
    pub fn equilibrium_distances(&self) -> Vec<f64> {
        self.pushes
            .iter()
            .filter(|p| p.kind == PushKind::Equilibrium)
            .map(|p| p.distance)
            .collect()
    }
}

/// A planning request: move the part from `start` to `goal` (world poses of its centre of
/// mass).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FenceRequest {
    /// Start pose.
    pub start: Pose2,
    /// Goal pose.
    pub goal: Pose2,
}

impl FenceRequest {
    /// From `start` to `goal`.
    pub fn new(start: Pose2, goal: Pose2) -> Self {
        Self { start, goal }
    }
}
