//! Planar twists (velocities).

use crate::{ensure_finite, Pose2, QuantityError};
use nalgebra::{Vector2, Vector3};

/// A planar twist `(vx, vy, ω)`: the velocity of a body's origin and its spin (rad/s, CCW).
///
/// The frame in which `(vx, vy)` is expressed is given by the API that uses it.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Twist2 {
    /// Velocity x (m/s).
    pub vx: f64,
    /// Velocity y (m/s).
    pub vy: f64,
    /// Spin (rad/s, CCW).
    pub omega: f64,
}

crate::triple::triple_serde!(Twist2, "Twist2", vx, vy, omega);

impl Twist2 {
    /// The zero twist.
    pub const ZERO: Twist2 = Twist2 {
        vx: 0.0,
        vy: 0.0,
        omega: 0.0,
    };

    /// A twist from its components.
    pub const fn new(vx: f64, vy: f64, omega: f64) -> Self {
        Self { vx, vy, omega }
    }

    /// A twist whose components are all finite.
    pub fn try_new(vx: f64, vy: f64, omega: f64) -> Result<Self, QuantityError> {
        Ok(Self {
            vx: ensure_finite("twist.vx", vx)?,
            vy: ensure_finite("twist.vy", vy)?,
            omega: ensure_finite("twist.omega", omega)?,
        })
    }

    /// The linear part.
    pub fn linear(&self) -> Vector2<f64> {
        Vector2::new(self.vx, self.vy)
    }

    /// Velocity of the point at `r` (relative to the origin, same frame): `v + ω × r`.
    pub fn point_velocity(&self, r: Vector2<f64>) -> Vector2<f64> {
        Vector2::new(self.vx - self.omega * r.y, self.vy + self.omega * r.x)
    }

    /// The instantaneous centre of rotation (relative to the origin, same frame), or `None`
    /// for a pure translation (ω = 0).
    pub fn centre_of_rotation(&self) -> Option<Vector2<f64>> {
        if self.omega == 0.0 {
            None
        } else {
            Some(Vector2::new(-self.vy / self.omega, self.vx / self.omega))
        }
    }

    /// Expresses a twist given in a body frame in the parent frame of `pose`
    /// (rotates the linear part by θ; spin is frame independent in the plane).
    pub fn body_to_world(&self, pose: &Pose2) -> Twist2 {
        let v = pose.rotate(self.linear());
        Twist2::new(v.x, v.y, self.omega)
    }

    /// Expresses a twist given in the parent frame of `pose` in its body frame.
    pub fn world_to_body(&self, pose: &Pose2) -> Twist2 {
        let v = pose.inverse_rotate(self.linear());
        Twist2::new(v.x, v.y, self.omega)
    }

    /// Euclidean norm of `(vx, vy, ω)` (mixed units; for stop tests only).
    pub fn norm(&self) -> f64 {
        (self.vx * self.vx + self.vy * self.vy + self.omega * self.omega).sqrt()
    }
}

impl From<Twist2> for Vector3<f64> {
    fn from(t: Twist2) -> Self {
        Vector3::new(t.vx, t.vy, t.omega)
    }
}

impl From<Vector3<f64>> for Twist2 {
    fn from(v: Vector3<f64>) -> Self {
        Twist2::new(v.x, v.y, v.z)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cor_has_zero_velocity() {
        let t = Twist2::new(0.3, -0.2, 1.5);
        let c = t.centre_of_rotation().unwrap();
        assert!(t.point_velocity(c).norm() < 1e-15);
    }

    #[test]
    fn frames_round_trip() {
        let pose = Pose2::new(1.0, 2.0, 0.7);
        let t = Twist2::new(0.3, -0.2, 1.5);
        let back = t.body_to_world(&pose).world_to_body(&pose);
        assert!((Vector3::from(back) - Vector3::from(t)).norm() < 1e-15);
    }
}
