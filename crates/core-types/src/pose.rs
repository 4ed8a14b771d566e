//! Planar poses and frame transforms.

use crate::{angle::wrap_pi, ensure_finite, QuantityError};
use nalgebra::{Isometry2, Point2, Vector2, Vector3};

/// A planar pose `(x, y, θ)`: a body frame placed in a parent frame.
///
/// `(x, y)` is the body origin in the parent frame and `θ` the CCW turn of the body's axes
/// from the parent's. `θ` is kept as given (not wrapped) so that plans can express multi-turn
/// motions; use [`Pose2::wrapped`] to normalise.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Pose2 {
    /// Origin x (m).
    pub x: f64,
    /// Origin y (m).
    pub y: f64,
    /// Orientation (rad, CCW).
    pub theta: f64,
}

crate::triple::triple_serde!(Pose2, "Pose2", x, y, theta);

impl Pose2 {
    /// The identity pose (0, 0, 0).
    pub const IDENTITY: Pose2 = Pose2 {
        x: 0.0,
        y: 0.0,
        theta: 0.0,
    };

    /// A pose from its components (unchecked; see [`Pose2::try_new`]).
    pub const fn new(x: f64, y: f64, theta: f64) -> Self {
        Self { x, y, theta }
    }

    /// A pose whose components are all finite.
    pub fn try_new(x: f64, y: f64, theta: f64) -> Result<Self, QuantityError> {
        Ok(Self {
            x: ensure_finite("pose.x", x)?,
            y: ensure_finite("pose.y", y)?,
            theta: ensure_finite("pose.theta", theta)?,
        })
    }

    /// Checks that every component is finite.
    pub fn validate(&self) -> Result<Self, QuantityError> {
        Self::try_new(self.x, self.y, self.theta)
    }

    /// The origin as a vector.
    pub fn position(&self) -> Vector2<f64> {
        Vector2::new(self.x, self.y)
    }

    /// The same pose with θ wrapped to (-π, π].
    pub fn wrapped(&self) -> Self {
        Self::new(self.x, self.y, wrap_pi(self.theta))
    }

    /// Rotates a vector by θ (body to parent directions).
    pub fn rotate(&self, v: Vector2<f64>) -> Vector2<f64> {
        let (s, c) = self.theta.sin_cos();
        Vector2::new(c * v.x - s * v.y, s * v.x + c * v.y)
    }

    /// Rotates a vector by -θ (parent to body directions).
    pub fn inverse_rotate(&self, v: Vector2<f64>) -> Vector2<f64> {
        let (s, c) = self.theta.sin_cos();
        Vector2::new(c * v.x + s * v.y, -s * v.x + c * v.y)
    }

    /// Maps a point from body coordinates to parent coordinates.
    pub fn transform_point(&self, p: Vector2<f64>) -> Vector2<f64> {
        self.rotate(p) + self.position()
    }

    /// Maps a point from parent coordinates to body coordinates.
    pub fn inverse_transform_point(&self, p: Vector2<f64>) -> Vector2<f64> {
        self.inverse_rotate(p - self.position())
    }

    /// `self ∘ other`: `other` is a pose in this pose's body frame; the result is in the
    /// parent frame. θ adds without wrapping.
    pub fn compose(&self, other: &Pose2) -> Pose2 {
        let p = self.transform_point(other.position());
        Pose2::new(p.x, p.y, self.theta + other.theta)
    }

    /// The inverse transform: the parent frame seen from the body frame.
    pub fn inverse(&self) -> Pose2 {
        let p = self.inverse_rotate(-self.position());
        Pose2::new(p.x, p.y, -self.theta)
    }

    /// `other` expressed in this pose's frame (`self⁻¹ ∘ other`).
    pub fn relative(&self, other: &Pose2) -> Pose2 {
        self.inverse().compose(other)
    }

    /// Distance between origins plus nothing else (m).
    pub fn distance(&self, other: &Pose2) -> f64 {
        (self.position() - other.position()).norm()
    }

    /// As `[x, y, θ]`.
    pub fn to_array(&self) -> [f64; 3] {
        [self.x, self.y, self.theta]
    }
}

impl From<Pose2> for Isometry2<f64> {
    fn from(p: Pose2) -> Self {
        Isometry2::new(Vector2::new(p.x, p.y), p.theta)
    }
}

impl From<Isometry2<f64>> for Pose2 {
    fn from(iso: Isometry2<f64>) -> Self {
        Pose2::new(
            iso.translation.vector.x,
            iso.translation.vector.y,
            iso.rotation.angle(),
        )
    }
}

impl From<Pose2> for Vector3<f64> {
    fn from(p: Pose2) -> Self {
        Vector3::new(p.x, p.y, p.theta)
    }
}

impl From<Vector3<f64>> for Pose2 {
    fn from(v: Vector3<f64>) -> Self {
        Pose2::new(v.x, v.y, v.z)
    }
}

impl From<[f64; 3]> for Pose2 {
    fn from(a: [f64; 3]) -> Self {
        Pose2::new(a[0], a[1], a[2])
    }
}

impl From<Pose2> for Point2<f64> {
    fn from(p: Pose2) -> Self {
        Point2::new(p.x, p.y)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn compose_inverse_is_identity() {
        let a = Pose2::new(0.3, -1.2, 2.1);
        let i = a.compose(&a.inverse());
        assert!(i.x.abs() < 1e-12 && i.y.abs() < 1e-12 && i.theta.abs() < 1e-12);
    }

    #[test]
    fn matches_nalgebra() {
        let a = Pose2::new(0.3, -1.2, 2.1);
        let b = Pose2::new(-0.7, 0.4, -0.5);
        let ours = a.compose(&b);
        let theirs: Pose2 = (Isometry2::from(a) * Isometry2::from(b)).into();
        assert!((ours.x - theirs.x).abs() < 1e-12);
        assert!((ours.y - theirs.y).abs() < 1e-12);
        assert!((wrap_pi(ours.theta) - theirs.theta).abs() < 1e-12);
        let p = Vector2::new(0.25, 0.5);
        let q = a.transform_point(p);
        assert!((a.inverse_transform_point(q) - p).norm() < 1e-12);
    }

    #[test]
    fn try_new_refuses_nan() {
        assert!(Pose2::try_new(f64::NAN, 0.0, 0.0).is_err());
        assert!(Pose2::try_new(0.0, 0.0, f64::INFINITY).is_err());
    }
}
