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
        let t = if t.is_nan() {
            0.0
        } else {
            t.clamp(0.0, self.duration)
        };
        let big_t = self.duration;
        let s = t / big_t;
        let q0 = [self.start.x, self.start.y, self.start.theta];
        let mut p = [0.0; 3];
        let mut v = [0.0; 3];
        let mut a = [0.0; 3];
        for i in 0..3 {
            let [c3, c4, c5] = self.coeffs[i];
            p[i] = q0[i] + s * s * s * (c3 + s * (c4 + s * c5));
            v[i] = s * s * (3.0 * c3 + s * (4.0 * c4 + s * 5.0 * c5)) / big_t;
            a[i] = s * (6.0 * c3 + s * (12.0 * c4 + s * 20.0 * c5)) / (big_t * big_t);
        }
        DesiredState {
            pose: Pose2::new(p[0], p[1], p[2]),
            velocity: Twist2::new(v[0], v[1], v[2]),
            acceleration: Twist2::new(a[0], a[1], a[2]),
        }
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
}
