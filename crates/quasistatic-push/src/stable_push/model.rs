//! The two-mode switched system (2.52): the R and P stable-push primitives, their exact
//! flows, and trajectories for a given switching sequence (Fig. 2.2).
//!
//! This is the model the planner uses; it never calls the planner.

use super::StablePushError;
use graspless_core_types::{Pose2, Positive, Twist2};
use nalgebra::Vector2;
use serde::{Deserialize, Serialize};
use std::fmt;

/// The two stable-push primitives of an ability-limited robot (§2.1, generalised in §2.3.4).
///
/// - An **R motion** turns the part counter-clockwise on a circle of radius `radius` about the
///   centre of rotation (COR) at `(-r, 0)` in the part frame, at angular speed `omega`:
///   `X₁ = (−rω sin θ, rω cos θ, ω)` (eq. (2.50) with ERRATA 5: the printed `(−r sin θ,
///   r cos θ, ω)` would have turning radius `r/ω`).
/// - A **P motion** pushes the part straight along its body `+y` axis, tangent to that
///   circle, at speed `speed`: `X₂ = v (−sin θ, cos θ, 0)` (eq. (2.51)).
///
/// Defaults are the thesis's `r = ω = v = 1` (§2.1, §2.4).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PushPrimitives {
    /// Radius r of the R motion's circle (m, default 1). Must be finite and positive.
    pub radius: f64,
    /// Angular speed ω of the R motion (rad/s, CCW, default 1). Must be finite and positive.
    pub omega: f64,
    /// Speed v of the P motion (m/s, default 1). Must be finite and positive.
    pub speed: f64,
}

impl Default for PushPrimitives {
    fn default() -> Self {
        Self::UNIT
    }
}

impl PushPrimitives {
    /// The thesis's primitives `r = 1`, `ω = 1 rad/s`, `v = 1 unit/s` (§2.1).
    pub const UNIT: PushPrimitives = PushPrimitives {
        radius: 1.0,
        omega: 1.0,
        speed: 1.0,
    };

    /// Primitives with radius `radius`, angular speed `omega` and push speed `speed`,
    /// each validated finite and positive.
    pub fn new(radius: f64, omega: f64, speed: f64) -> Result<Self, StablePushError> {
        let p = Self {
            radius,
            omega,
            speed,
        };
        p.validate()
    }

    /// Checks that r, ω and v are finite and positive; returns the checked copy.
    pub fn validate(&self) -> Result<Self, StablePushError> {
        Positive::named("radius", self.radius).map_err(StablePushError::Primitives)?;
        Positive::named("omega", self.omega).map_err(StablePushError::Primitives)?;
        Positive::named("speed", self.speed).map_err(StablePushError::Primitives)?;
        Ok(*self)
    }

    /// The part's twist in its own frame under `motion`: `c₁ = (0, rω, ω)` for R,
    /// `c₂ = (0, v, 0)` for P (§2.1, scaled as in §2.3.4).
    pub fn body_twist(&self, motion: Motion) -> Twist2 {
        match motion {
            Motion::R => Twist2::new(0.0, self.radius * self.omega, self.omega),
            Motion::P => Twist2::new(0.0, self.speed, 0.0),
        }
    }

    /// The vector field of `motion` at `pose`: `q̇ = X₁(q)` or `X₂(q)`, eq. (2.52) with
    /// ERRATA 5, as a world-frame twist.
    pub fn vector_field(&self, motion: Motion, pose: &Pose2) -> Twist2 {
        self.body_twist(motion).body_to_world(pose)
    }

    /// The COR of an R motion started at `pose`, in the world frame: eq. (2.2) with radius r,
    /// `(x − r cos θ, y − r sin θ)`.
    pub fn centre_of_rotation(&self, pose: &Pose2) -> Vector2<f64> {
        let (s, c) = pose.theta.sin_cos();
        Vector2::new(pose.x - self.radius * c, pose.y - self.radius * s)
    }

    /// The exact flow: the pose reached from `pose` after `motion` for `duration` seconds
    /// (the closed-form integral of eq. (2.52), as in eqs. (2.36) and (2.39)).
    ///
    /// θ is not wrapped, so a plan's final θ is the start's plus the total R rotation.
    pub fn advance(&self, motion: Motion, pose: &Pose2, duration: f64) -> Pose2 {
        self.flow(motion, pose, pose.theta.sin_cos(), duration).0
    }

    /// [`PushPrimitives::advance`] given `(sin θ, cos θ)` of the pose, also returning those of
    /// the end pose (a trajectory's segments chain them: one `sin_cos` per R motion).
    fn flow(
        &self,
        motion: Motion,
        pose: &Pose2,
        (s0, c0): (f64, f64),
        duration: f64,
    ) -> (Pose2, (f64, f64)) {
        match motion {
            Motion::P => {
                let l = self.speed * duration;
                (
                    Pose2::new(pose.x - l * s0, pose.y + l * c0, pose.theta),
                    (s0, c0),
                )
            }
            Motion::R => {
                let turn = self.omega * duration;
                let theta = pose.theta + turn;
                let (s1, c1) = theta.sin_cos();
                let r = self.radius;
                (
                    Pose2::new(pose.x + r * (c1 - c0), pose.y + r * (s1 - s0), theta),
                    (s1, c1),
                )
            }
        }
    }

    /// The time `motion` takes to turn `angle` (R, rad) or to travel `length` (P, m).
    pub fn duration_of(&self, motion: Motion, amount: f64) -> f64 {
        match motion {
            Motion::R => amount / self.omega,
            Motion::P => amount / self.speed,
        }
    }
}

/// One of the two motion modes: `u₁ = 1` (R) or `u₁ = 0` (P) in eq. (2.7).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Motion {
    /// Rotate: counter-clockwise on the circle of radius r (vector field X₁).
    R,
    /// Push: straight along the part's +y axis (vector field X₂).
    P,
}

impl Motion {
    /// `'R'` or `'P'`.
    pub fn letter(self) -> char {
        match self {
            Motion::R => 'R',
            Motion::P => 'P',
        }
    }

    /// The switching signal u₁ of eq. (2.7): 1 for R, 0 for P.
    pub fn u1(self) -> f64 {
        match self {
            Motion::R => 1.0,
            Motion::P => 0.0,
        }
    }
}

impl fmt::Display for Motion {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.letter())
    }
}

/// One segment of a switched trajectory.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Segment {
    /// Which primitive.
    pub motion: Motion,
    /// How long it runs (s).
    pub duration: f64,
    /// When it starts, from the start of the trajectory (s).
    pub start_time: f64,
    /// The part's pose when it starts.
    pub start: Pose2,
    /// The part's pose when it ends.
    pub end: Pose2,
    /// CCW turn of the part during the segment (rad; 0 for P).
    pub rotation: f64,
    /// Path length of the part's origin during the segment (m): `rφ` for R, the push length
    /// for P.
    pub travel: f64,
}

impl Segment {
    /// The segment of `motion` from `start` lasting `duration`, starting at `start_time`.
    pub fn new(
        primitives: &PushPrimitives,
        motion: Motion,
        start: Pose2,
        start_time: f64,
        duration: f64,
    ) -> Self {
        Self::chained(
            primitives,
            motion,
            start,
            start.theta.sin_cos(),
            start_time,
            duration,
        )
        .0
    }

    /// [`Segment::new`] given `(sin θ, cos θ)` of the start pose; also returns those of the
    /// end pose.
    fn chained(
        primitives: &PushPrimitives,
        motion: Motion,
        start: Pose2,
        heading: (f64, f64),
        start_time: f64,
        duration: f64,
    ) -> (Self, (f64, f64)) {
        let (end, end_heading) = primitives.flow(motion, &start, heading, duration);
        let (rotation, travel) = match motion {
            Motion::R => {
                let turn = primitives.omega * duration;
                (turn, primitives.radius * turn)
            }
            Motion::P => (0.0, primitives.speed * duration),
        };
        let segment = Self {
            motion,
            duration,
            start_time,
            start,
            end,
            rotation,
            travel,
        };
        (segment, end_heading)
    }

    /// When it ends (s).
    pub fn end_time(&self) -> f64 {
        self.start_time + self.duration
    }
}

/// A trajectory of the switched system (2.52) for a given switching sequence and switching
/// times: the forward problem of Fig. 2.2.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SwitchedTrajectory {
    /// The initial pose.
    pub start: Pose2,
    /// The primitives driving it.
    pub primitives: PushPrimitives,
    /// The segments in order.
    pub segments: Vec<Segment>,
}

impl SwitchedTrajectory {
    /// Integrates `motions[i]` for `durations[i]` seconds in turn from `start`.
    ///
    /// ```
    /// use graspless_quasistatic_push::stable_push::{Motion, PushPrimitives, SwitchedTrajectory};
    /// use graspless_core_types::Pose2;
    /// // Fig. 2.2: u₁ = 1, 0, 1, 0 with switches at 2, 5 and 8 s.
    /// let traj = SwitchedTrajectory::new(
    ///     Pose2::IDENTITY,
    ///     PushPrimitives::UNIT,
    ///     &[(Motion::R, 2.0), (Motion::P, 3.0), (Motion::R, 3.0), (Motion::P, 2.0)],
    /// )?;
    /// assert_eq!(traj.sequence(), "RPRP");
    /// assert_eq!(traj.switching_times(), vec![2.0, 5.0, 8.0]);
    /// assert!((traj.final_pose().theta - 5.0).abs() < 1e-12);
    /// # Ok::<(), graspless_quasistatic_push::stable_push::StablePushError>(())
    /// ```
    pub fn new(
        start: Pose2,
        primitives: PushPrimitives,
        motions: &[(Motion, f64)],
    ) -> Result<Self, StablePushError> {
        start.validate().map_err(StablePushError::Start)?;
        primitives.validate()?;
        Self::from_valid(start, primitives, motions)
    }

    /// [`SwitchedTrajectory::new`] for a start pose and primitives already validated (the
    /// planner's): checks only the durations.
    pub(crate) fn from_valid(
        start: Pose2,
        primitives: PushPrimitives,
        motions: &[(Motion, f64)],
    ) -> Result<Self, StablePushError> {
        let mut segments = Vec::with_capacity(motions.len());
        let mut pose = start;
        let mut heading = start.theta.sin_cos();
        let mut t = 0.0;
        for (index, &(motion, duration)) in motions.iter().enumerate() {
            if !(duration.is_finite() && duration >= 0.0) {
                return Err(StablePushError::Duration { index, duration });
            }
            let (seg, next) = Segment::chained(&primitives, motion, pose, heading, t, duration);
            pose = seg.end;
            heading = next;
            t += duration;
            segments.push(seg);
        }
        Ok(Self {
            start,
            primitives,
            segments,
        })
    }

    /// Total duration (s).
    pub fn total_time(&self) -> f64 {
        self.segments.last().map_or(0.0, Segment::end_time)
    }

    /// The times at which the motion switches (the ends of all segments but the last).
    pub fn switching_times(&self) -> Vec<f64> {
        let n = self.segments.len().saturating_sub(1);
        self.segments[..n].iter().map(Segment::end_time).collect()
    }

    /// The pose at the end.
    pub fn final_pose(&self) -> Pose2 {
        self.segments.last().map_or(self.start, |s| s.end)
    }

    /// The poses at the switching times (the starts of all segments but the first).
    pub fn switch_poses(&self) -> Vec<Pose2> {
        self.segments.iter().skip(1).map(|s| s.start).collect()
    }

    /// The letters of the sequence (`"RPRP"`).
    pub fn sequence(&self) -> String {
        self.segments.iter().map(|s| s.motion.letter()).collect()
    }

    /// The pose at time `t` (clamped to `[0, total_time]`; NaN gives the start).
    pub fn pose_at(&self, t: f64) -> Pose2 {
        if t.is_nan() || t <= 0.0 {
            return self.start;
        }
        for seg in &self.segments {
            if t < seg.end_time() {
                return self.primitives.advance(
                    seg.motion,
                    &seg.start,
                    (t - seg.start_time).max(0.0),
                );
            }
        }
        self.final_pose()
    }

    /// The motion running at time `t` (`None` outside the trajectory).
    pub fn motion_at(&self, t: f64) -> Option<Motion> {
        self.segments
            .iter()
            .find(|s| t >= s.start_time && t < s.end_time())
            .map(|s| s.motion)
    }

    /// `n + 1` evenly spaced `(t, pose)` samples from 0 to the total time (`n ≥ 1`).
    pub fn sample(&self, n: usize) -> Vec<(f64, Pose2)> {
        let n = n.max(1);
        let total = self.total_time();
        (0..=n)
            .map(|i| {
                let t = total * i as f64 / n as f64;
                (t, self.pose_at(t))
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn r_motion_keeps_the_cor_fixed() {
        let p = PushPrimitives::new(0.7, 2.0, 0.3).unwrap();
        let q0 = Pose2::new(0.4, -1.0, 0.9);
        let q1 = p.advance(Motion::R, &q0, 1.3);
        let c0 = p.centre_of_rotation(&q0);
        let c1 = p.centre_of_rotation(&q1);
        assert!((c0 - c1).norm() < 1e-14);
        assert!((q1.theta - (0.9 + 2.6)).abs() < 1e-14);
        // The COR is at (-r, 0) in the part frame.
        let local = q0.inverse_transform_point(c0);
        assert!((local - Vector2::new(-0.7, 0.0)).norm() < 1e-14);
    }

    #[test]
    fn rpr_matches_eq_2_36() {
        // Eq. (2.36) at r = ω = v = 1 with t1 = 0.8, t2 = 2.0, t = 3.1.
        let (t1, t2, t) = (0.8f64, 2.0f64, 3.1f64);
        let traj = SwitchedTrajectory::new(
            Pose2::IDENTITY,
            PushPrimitives::UNIT,
            &[(Motion::R, t1), (Motion::P, t2 - t1), (Motion::R, t - t2)],
        )
        .unwrap();
        let q = traj.final_pose();
        let x = -1.0 - t1.sin() * (t2 - t1) + (t - t2 + t1).cos();
        let y = t1.cos() * (t2 - t1) + (t - t2 + t1).sin();
        // (2.36) prints cos(t − t₂) and sin(t − t₂); the heading in the last arc is
        // t − t₂ + t₁, so the arc term is cos/sin of that (as in its third row).
        assert!((q.x - x).abs() < 1e-12 && (q.y - y).abs() < 1e-12, "{q:?}");
        assert!((q.theta - (t - t2 + t1)).abs() < 1e-12);
    }

    #[test]
    fn sampler_is_continuous_and_clamped() {
        let traj = SwitchedTrajectory::new(
            Pose2::new(1.0, 2.0, PI / 3.0),
            PushPrimitives::new(2.0, 0.5, 1.5).unwrap(),
            &[(Motion::P, 1.0), (Motion::R, 2.0), (Motion::P, 0.5)],
        )
        .unwrap();
        for s in &traj.segments {
            let before = traj.pose_at(s.end_time() - 1e-9);
            let after = traj.pose_at(s.end_time() + 1e-9);
            assert!(before.distance(&after) < 1e-8);
        }
        assert_eq!(traj.pose_at(f64::NAN), traj.start);
        assert_eq!(traj.pose_at(-1.0), traj.start);
        assert_eq!(traj.pose_at(1e9), traj.final_pose());
        assert_eq!(traj.motion_at(1.5), Some(Motion::R));
        assert_eq!(traj.sample(10).len(), 11);
    }

    #[test]
    fn refuses_bad_input() {
        assert!(PushPrimitives::new(0.0, 1.0, 1.0).is_err());
        assert!(PushPrimitives::new(1.0, -1.0, 1.0).is_err());
        assert!(PushPrimitives::new(1.0, 1.0, f64::NAN).is_err());
        let bad =
            SwitchedTrajectory::new(Pose2::IDENTITY, PushPrimitives::UNIT, &[(Motion::P, -1.0)]);
        assert!(matches!(
            bad,
            Err(StablePushError::Duration { index: 0, .. })
        ));
    }
}
