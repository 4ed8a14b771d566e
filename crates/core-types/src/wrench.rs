//! Planar wrenches (force and torque).

use crate::Pose2;
use nalgebra::{Vector2, Vector3};
use std::ops::{Add, AddAssign, Mul, Neg, Sub};

/// A planar wrench `(fx, fy, τ)`: a force and a torque about the body origin.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Wrench2 {
    /// Force x (N).
    pub fx: f64,
    /// Force y (N).
    pub fy: f64,
    /// Torque about the origin (N·m, CCW).
    pub torque: f64,
}

crate::triple::triple_serde!(Wrench2, "Wrench2", fx, fy, torque);

impl Wrench2 {
    /// The zero wrench.
    pub const ZERO: Wrench2 = Wrench2 {
        fx: 0.0,
        fy: 0.0,
        torque: 0.0,
    };

    /// A wrench from its components.
    pub const fn new(fx: f64, fy: f64, torque: f64) -> Self {
        Self { fx, fy, torque }
    }

    /// The wrench of a force `f` applied at point `p` (relative to the origin).
    pub fn from_force_at(f: Vector2<f64>, p: Vector2<f64>) -> Self {
        Self::new(f.x, f.y, p.x * f.y - p.y * f.x)
    }

    /// The force part.
    pub fn force(&self) -> Vector2<f64> {
        Vector2::new(self.fx, self.fy)
    }

    /// Power of this wrench on a twist expressed in the same frame and about the same origin.
    pub fn power(&self, t: &crate::Twist2) -> f64 {
        self.fx * t.vx + self.fy * t.vy + self.torque * t.omega
    }

    /// Rotates the force from the body frame of `pose` to its parent frame (torque unchanged).
    pub fn body_to_world(&self, pose: &Pose2) -> Wrench2 {
        let f = pose.rotate(self.force());
        Wrench2::new(f.x, f.y, self.torque)
    }

    /// Rotates the force from the parent frame of `pose` to its body frame.
    pub fn world_to_body(&self, pose: &Pose2) -> Wrench2 {
        let f = pose.inverse_rotate(self.force());
        Wrench2::new(f.x, f.y, self.torque)
    }
}

impl From<Wrench2> for Vector3<f64> {
    fn from(w: Wrench2) -> Self {
        Vector3::new(w.fx, w.fy, w.torque)
    }
}

impl From<Vector3<f64>> for Wrench2 {
    fn from(v: Vector3<f64>) -> Self {
        Wrench2::new(v.x, v.y, v.z)
    }
}

impl Add for Wrench2 {
    type Output = Wrench2;
    fn add(self, o: Wrench2) -> Wrench2 {
        Wrench2::new(self.fx + o.fx, self.fy + o.fy, self.torque + o.torque)
    }
}

impl AddAssign for Wrench2 {
    fn add_assign(&mut self, o: Wrench2) {
        *self = *self + o;
    }
}

impl Sub for Wrench2 {
    type Output = Wrench2;
    fn sub(self, o: Wrench2) -> Wrench2 {
        Wrench2::new(self.fx - o.fx, self.fy - o.fy, self.torque - o.torque)
    }
}

impl Neg for Wrench2 {
    type Output = Wrench2;
    fn neg(self) -> Wrench2 {
        Wrench2::new(-self.fx, -self.fy, -self.torque)
    }
}

impl Mul<f64> for Wrench2 {
    type Output = Wrench2;
    fn mul(self, s: f64) -> Wrench2 {
        Wrench2::new(self.fx * s, self.fy * s, self.torque * s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn force_at_point_torque() {
        let w = Wrench2::from_force_at(Vector2::new(0.0, 2.0), Vector2::new(0.5, 0.0));
        assert_eq!(w.torque, 1.0);
    }
}
