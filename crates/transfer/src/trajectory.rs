//! The acceleration trajectory of the transfer's first stage (Fig. 1.2): from rest at the
//! start pose to the release pose with the planned release velocity.
//!
//! Each of x, y, θ follows a quintic in `τ = t / T` with zero velocity and acceleration at
//! the start and zero acceleration at release (so the pushers' forces start from zero and end
//! at the support friction alone, which the release then removes):
//!
//! `q(τ) = q₀ + c₃ τ³ + c₄ τ⁴ + c₅ τ⁵`, `c₃ = 10Δ − 4VT`, `c₄ = 7VT − 15Δ`, `c₅ = 6Δ − 3VT`
//!
//! for the displacement Δ and release rate V of that coordinate. Along a straight line the
//! motion never backs up nor overshoots the release while `VT/Δ ≤ 5/2`.

use crate::error::TransferError;
use graspless_cooperative_control::{DesiredState, Trajectory};
use graspless_core_types::{Pose2, Twist2};
use serde::{Deserialize, Serialize};

/// A rest-to-release quintic trajectory.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AccelerationTrajectory {
    /// Start pose (at rest).
    pub start: Pose2,
    /// Release pose.
    pub release: Pose2,
    /// Release velocity (world).
    pub release_velocity: Twist2,
    /// Duration T (s).
    pub duration: f64,
    coeffs: [[f64; 3]; 3],
}

impl AccelerationTrajectory {
    /// The quintic from rest at `start` to `release` with `release_velocity` in `duration` s.
    pub fn new(
        start: Pose2,
        release: Pose2,
        release_velocity: Twist2,
        duration: f64,
    ) -> Result<Self, TransferError> {
        start.validate()?;
        release.validate()?;
        let v = Twist2::try_new(
            release_velocity.vx,
            release_velocity.vy,
            release_velocity.omega,
        )?;
        let t = crate::error::positive("duration", duration)?;
        let c = |d: f64, w: f64| {
            let vt = w * t;
            [10.0 * d - 4.0 * vt, 7.0 * vt - 15.0 * d, 6.0 * d - 3.0 * vt]
        };
        Ok(Self {
            start,
            release,
            release_velocity: v,
            duration: t,
            coeffs: [
                c(release.x - start.x, v.vx),
                c(release.y - start.y, v.vy),
                c(release.theta - start.theta, v.omega),
            ],
        })
    }

    /// The desired state at `t` (clamped to `[0, T]`; NaN reads as 0).
    pub fn desired(&self, t: f64) -> DesiredState {
        let rest = DesiredState {
            pose: self.start,
            velocity: Twist2::ZERO,
            acceleration: Twist2::ZERO,
        };
        quintic(&rest, &self.coeffs, self.duration, t)
    }

    /// `n + 1` evenly spaced desired states from 0 to T.
    pub fn sample(&self, n: usize) -> Vec<(f64, DesiredState)> {
        let n = n.max(1);
        (0..=n)
            .map(|k| {
                let t = self.duration * k as f64 / n as f64;
                (t, self.desired(t))
            })
            .collect()
    }
}

/// The cooperative-control view of the trajectory (the ch. 5–6 laws read it), clamped to
/// `[0, T]` like [`AccelerationTrajectory::desired`].
impl Trajectory for AccelerationTrajectory {
    fn desired(&self, t: f64) -> DesiredState {
        AccelerationTrajectory::desired(self, t)
    }
}

/// A quintic from one state (pose, velocity, acceleration) to another in `duration`
/// seconds, per coordinate the Hermite quintic matching all six: the tail of a corrected
/// acceleration trajectory.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QuinticSegment {
    from: DesiredState,
    duration: f64,
    coeffs: [[f64; 3]; 3],
}

impl QuinticSegment {
    /// From `from` to `to` in `duration` s (> 0).
    pub fn new(from: DesiredState, to: DesiredState, duration: f64) -> Result<Self, TransferError> {
        let t = crate::error::positive("duration", duration)?;
        let f = |p0: f64, v0: f64, a0: f64, p1: f64, v1: f64, a1: f64| {
            // q(τ) = p0 + v0 T τ + ½ a0 T² τ² + c3 τ³ + c4 τ⁴ + c5 τ⁵.
            let d = p1 - p0 - v0 * t - 0.5 * a0 * t * t;
            let dv = (v1 - v0 - a0 * t) * t;
            let da = (a1 - a0) * t * t;
            [
                10.0 * d - 4.0 * dv + 0.5 * da,
                -15.0 * d + 7.0 * dv - da,
                6.0 * d - 3.0 * dv + 0.5 * da,
            ]
        };
        let (a, b) = (&from, &to);
        Ok(Self {
            from,
            duration: t,
            coeffs: [
                f(
                    a.pose.x,
                    a.velocity.vx,
                    a.acceleration.vx,
                    b.pose.x,
                    b.velocity.vx,
                    b.acceleration.vx,
                ),
                f(
                    a.pose.y,
                    a.velocity.vy,
                    a.acceleration.vy,
                    b.pose.y,
                    b.velocity.vy,
                    b.acceleration.vy,
                ),
                f(
                    a.pose.theta,
                    a.velocity.omega,
                    a.acceleration.omega,
                    b.pose.theta,
                    b.velocity.omega,
                    b.acceleration.omega,
                ),
            ],
        })
    }

    /// The state `t` s after the segment's start (clamped to `[0, duration]`).
    pub fn desired(&self, t: f64) -> DesiredState {
        quintic(&self.from, &self.coeffs, self.duration, t)
    }
}

/// Per coordinate `q(t) = p0 + v0 t + ½ a0 t² + c3 τ³ + c4 τ⁴ + c5 τ⁵` (τ = t / T) and its
/// derivatives at `t` clamped to `[0, T]` (NaN reads as 0), from the state `from` and the
/// coefficients `(c3, c4, c5)` of x, y, θ.
fn quintic(from: &DesiredState, coeffs: &[[f64; 3]; 3], big_t: f64, t: f64) -> DesiredState {
    let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, big_t) };
    let s = t / big_t;
    let a = from;
    let p0 = [a.pose.x, a.pose.y, a.pose.theta];
    let v0 = [a.velocity.vx, a.velocity.vy, a.velocity.omega];
    let a0 = [a.acceleration.vx, a.acceleration.vy, a.acceleration.omega];
    let mut p = [0.0; 3];
    let mut v = [0.0; 3];
    let mut acc = [0.0; 3];
    for i in 0..3 {
        let [c3, c4, c5] = coeffs[i];
        p[i] = p0[i] + v0[i] * t + 0.5 * a0[i] * t * t + s * s * s * (c3 + s * (c4 + s * c5));
        v[i] = v0[i] + a0[i] * t + s * s * (3.0 * c3 + s * (4.0 * c4 + s * 5.0 * c5)) / big_t;
        acc[i] = a0[i] + s * (6.0 * c3 + s * (12.0 * c4 + s * 20.0 * c5)) / (big_t * big_t);
    }
    DesiredState {
        pose: Pose2::new(p[0], p[1], p[2]),
        velocity: Twist2::new(v[0], v[1], v[2]),
        acceleration: Twist2::new(acc[0], acc[1], acc[2]),
    }
}

/// An acceleration trajectory whose tail may be replaced once while it is being tracked
/// (the release correction of [`crate::tracking`]): from the switch time on, a
/// [`QuinticSegment`] to the corrected release state.
#[derive(Debug, Default)]
pub struct CorrectableTrajectory {
    base: Option<AccelerationTrajectory>,
    tail: std::sync::OnceLock<(f64, QuinticSegment)>,
}

impl CorrectableTrajectory {
    /// `base`, not yet corrected.
    pub fn new(base: AccelerationTrajectory) -> Self {
        Self {
            base: Some(base),
            tail: std::sync::OnceLock::new(),
        }
    }

    /// Replaces the tail from time `at` by a quintic to the release pose of the base with
    /// the release velocity `velocity` (zero acceleration at release); refused (`false`)
    /// once corrected, or when `at` is not before the release.
    pub fn correct(&self, at: f64, velocity: Twist2) -> bool {
        let Some(base) = &self.base else {
            return false;
        };
        let left = base.duration - at;
        if !(left > 1e-6) {
            return false;
        }
        let to = DesiredState {
            pose: base.release,
            velocity,
            acceleration: Twist2::ZERO,
        };
        match QuinticSegment::new(base.desired(at), to, left) {
            Ok(seg) => self.tail.set((at, seg)).is_ok(),
            Err(_) => false,
        }
    }

    /// The switch time and the release velocity of the tail, once corrected.
    pub fn correction(&self) -> Option<(f64, Twist2)> {
        self.tail
            .get()
            .map(|(at, seg)| (*at, seg.desired(seg.duration).velocity))
    }
}

impl Trajectory for CorrectableTrajectory {
    fn desired(&self, t: f64) -> DesiredState {
        match (self.tail.get(), &self.base) {
            (Some((at, seg)), _) if t >= *at => seg.desired(t - at),
            (_, Some(base)) => base.desired(t),
            _ => DesiredState {
                pose: Pose2::IDENTITY,
                velocity: Twist2::ZERO,
                acceleration: Twist2::ZERO,
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn boundary_conditions_and_consistency() {
        let tr = AccelerationTrajectory::new(
            Pose2::new(0.1, -0.2, 0.3),
            Pose2::new(0.5, 0.1, 1.0),
            Twist2::new(0.4, 0.3, 0.5),
            1.7,
        )
        .unwrap();
        let d0 = tr.desired(0.0);
        assert_eq!(d0.pose, tr.start);
        assert_eq!(d0.velocity.norm(), 0.0);
        assert_eq!(d0.acceleration.norm(), 0.0);
        let d1 = tr.desired(tr.duration);
        assert!(d1.pose.distance(&tr.release) < 1e-12);
        assert!((d1.velocity.vx - 0.4).abs() < 1e-12 && (d1.velocity.omega - 0.5).abs() < 1e-12);
        assert!(d1.acceleration.norm() < 1e-12);
        // Velocity is the derivative of the pose (central differences).
        let h = 1e-6;
        let (a, b) = (tr.desired(0.8 - h), tr.desired(0.8 + h));
        let v = tr.desired(0.8).velocity;
        assert!(((b.pose.x - a.pose.x) / (2.0 * h) - v.vx).abs() < 1e-6);
        assert!(
            ((b.velocity.omega - a.velocity.omega) / (2.0 * h)
                - tr.desired(0.8).acceleration.omega)
                .abs()
                < 1e-6
        );
        assert!(
            AccelerationTrajectory::new(tr.start, tr.release, tr.release_velocity, 0.0).is_err()
        );
        // The cooperative-control view is the same trajectory.
        assert_eq!(Trajectory::desired(&tr, 0.8), tr.desired(0.8));
    }

    #[test]
    fn quintic_segment_matches_both_ends_and_a_correction_joins_smoothly() {
        let tr = AccelerationTrajectory::new(
            Pose2::IDENTITY,
            Pose2::new(0.3, 0.05, 0.2),
            Twist2::new(0.5, 0.1, 0.3),
            1.2,
        )
        .unwrap();
        let c = CorrectableTrajectory::new(tr);
        assert_eq!(Trajectory::desired(&c, 0.5), tr.desired(0.5));
        let v = Twist2::new(0.52, 0.1, 0.3);
        assert!(c.correct(0.9, v));
        assert!(!c.correct(1.0, v), "corrected once");
        let (a, b) = (tr.desired(0.9), Trajectory::desired(&c, 0.9));
        assert!(a.pose.distance(&b.pose) < 1e-15);
        assert!((a.velocity.vx - b.velocity.vx).abs() < 1e-14);
        assert!((a.acceleration.vx - b.acceleration.vx).abs() < 1e-12);
        let end = Trajectory::desired(&c, 1.2);
        assert!(end.pose.distance(&tr.release) < 1e-14);
        assert!((end.velocity.vx - 0.52).abs() < 1e-12 && end.acceleration.norm() < 1e-10);
        assert_eq!(c.correction().unwrap().0, 0.9);
        // Velocity is the derivative of the pose along the tail.
        let h = 1e-6;
        let (p, q) = (
            Trajectory::desired(&c, 1.0 - h),
            Trajectory::desired(&c, 1.0 + h),
        );
        let mid = Trajectory::desired(&c, 1.0);
        assert!(((q.pose.y - p.pose.y) / (2.0 * h) - mid.velocity.vy).abs() < 1e-6);
        assert!(!CorrectableTrajectory::new(tr).correct(1.3, v));
    }
}
