//! What a simulation returns: slides and their samples, the final motion, fixed-time
//! states, sensitivities and work counters.

use graspless_core_types::{Pose2, Twist2};
use serde::{Deserialize, Serialize};

/// One sample of a simulated slide.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SlideSample {
    /// Time since release (s).
    pub time: f64,
    /// Pose of the centre of mass and orientation (world frame).
    pub pose: Pose2,
    /// Velocity of the centre of mass (world frame, m/s) and spin (rad/s).
    pub velocity: Twist2,
    /// Kinetic energy ½ m v² + ½ I₀ ω² (J).
    pub kinetic_energy: f64,
}

/// What the last instant of motion looks like.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FinalMotionKind {
    /// The part was released at rest.
    None,
    /// The spin dies relative to the translation (ω/v → 0).
    Translation,
    /// The part turns about a fixed centre of rotation (possibly its COM) as it stops.
    Rotation,
}

/// The limiting motion just before the stop (Goyal et al.; for a uniform disk it is the
/// rolling-like ratio v/(Rω) ≈ 0.653 of Farkas et al.).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FinalMotion {
    /// Translation or rotation.
    pub kind: FinalMotionKind,
    /// The direction of the twist just before the stop, world frame, scaled so that
    /// `vx² + vy² + (k ω)² = 1` (k the radius of gyration).
    pub direction: Twist2,
    /// For a rotation, the centre of rotation in the body frame (m, relative to the COM).
    pub centre_of_rotation: Option<[f64; 2]>,
    /// |v|/(k|ω|) just before the stop (`None` for a translation).
    pub speed_ratio: Option<f64>,
}

/// Work counters of one integration.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct IntegrationStats {
    /// Accepted steps.
    pub steps: usize,
    /// Rejected steps.
    pub rejected_steps: usize,
    /// Support-load evaluations.
    pub load_evaluations: usize,
}

/// A simulated slide from release to rest.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Slide {
    /// The release pose.
    pub start: Pose2,
    /// The release velocity (COM velocity in the world frame, spin).
    pub release_velocity: Twist2,
    /// The pose at rest (θ not wrapped: it counts turns).
    pub final_pose: Pose2,
    /// The time from release to rest (s).
    pub travel_time: f64,
    /// The limiting motion at the stop.
    pub final_motion: FinalMotion,
    /// Samples from release (first) to rest (last, zero velocity).
    pub trajectory: Vec<SlideSample>,
    /// Work counters.
    pub stats: IntegrationStats,
}

/// The state of a slide at a given time (the thesis's fixed-time formulation, eq. 4.27).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SlideState {
    /// The time asked for (s).
    pub time: f64,
    /// Pose at that time.
    pub pose: Pose2,
    /// Velocity at that time (world frame); zero once stopped.
    pub velocity: Twist2,
    /// Whether the part has already stopped.
    pub stopped: bool,
    /// Time elapsed since the stop (s; 0 while moving).
    pub overrun: f64,
    /// Past the stop, the velocity the final motion would have if its deceleration went on
    /// through zero (pointing backwards, growing linearly with [`SlideState::overrun`]); a
    /// smooth continuation for the fixed-time shooting of §4.2. Zero while moving.
    pub overrun_velocity: Twist2,
}

/// The final pose of a slide and its derivative with respect to the release velocity.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SlideSensitivity {
    /// The pose at rest.
    pub final_pose: Pose2,
    /// The travel time (s).
    pub travel_time: f64,
    /// `jacobian[i][j] = ∂(X, Y, θ)_f[i] / ∂(Ẋ, Ẏ, θ̇)_0[j]`.
    pub jacobian: [[f64; 3]; 3],
    /// Work counters.
    pub stats: IntegrationStats,
}
