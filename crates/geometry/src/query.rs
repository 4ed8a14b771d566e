//! Shape queries between a part and a finger by parry2d's GJK, EPA and shape casts.
//!
//! [`PartShape`] implements parry's `SupportMap` for a part's convex boundary (polygons,
//! circular and elliptic arcs, disks, ellipses) with the exact support point of
//! [`crate::Boundary::support`], and parry's `Shape` (with `PointQuery` by the exact
//! nearest point and `RayCast` by GJK), so parry's generic `query::{distance, contact,
//! cast_shapes, closest_points}` dispatch to its support-map GJK/EPA on the true outline.
//! A finger is a parry `Ball` of its radius (radius 0: a point).
//!
//! ```
//! use graspless_core_types::Pose2;
//! use graspless_geometry::{query, Part};
//! use nalgebra::Vector2;
//! let part = Part::disk(0.05, 10.0).unwrap();
//! let pose = Pose2::new(1.0, 0.0, 0.3);
//! // A finger of radius 1 cm, 10 cm from the centre: 4 cm of gap.
//! let d = query::finger_distance(&part, &pose, Vector2::new(1.1, 0.0), 0.01);
//! assert!((d - 0.04).abs() < 1e-9);
//! // Moving toward the part it touches after those 4 cm, pushing along −x.
//! let hit = query::cast_finger(&part, &pose, Vector2::new(1.1, 0.0), -Vector2::x(), 0.01, 1.0)
//!     .unwrap();
//! assert!((hit.distance - 0.04).abs() < 1e-9);
//! assert!((hit.point - Vector2::new(1.05, 0.0)).norm() < 1e-9);
//! assert!((hit.normal + Vector2::x()).norm() < 1e-9);
//! ```

use crate::parry_bridge;
pub use crate::parry_bridge::PartShape;
use crate::Part;
use graspless_core_types::Pose2;
use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

impl From<&Part> for PartShape {
    /// The shape of `part` in its body frame.
    fn from(part: &Part) -> Self {
        PartShape::new(part.boundary())
    }
}

/// The first contact of a moving finger with a part (world frame).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FingerHit {
    /// Distance travelled by the finger's centre to the contact (m).
    pub distance: f64,
    /// The contact point on the part's boundary (m, world frame).
    pub point: Vector2<f64>,
    /// The unit contact normal pointing into the part (world frame).
    pub normal: Vector2<f64>,
}

/// Signed distance between a finger (a disk of `radius` centred at the world point
/// `finger`) and the part at `part_pose`: the gap when apart, minus the penetration depth
/// when they overlap (GJK, then EPA). NaN for non-finite input or a negative radius.
pub fn finger_distance(part: &Part, part_pose: &Pose2, finger: Vector2<f64>, radius: f64) -> f64 {
    let ok = finger.iter().all(|v| v.is_finite())
        && radius.is_finite()
        && radius >= 0.0
        && part_pose.validate().is_ok();
    if !ok {
        return f64::NAN;
    }
    let centre = part_pose.inverse_transform_point(finger);
    parry_bridge::ball_distance(&PartShape::from(part), centre, radius).unwrap_or(f64::NAN)
}

/// The first contact of a finger of `radius` translating from the world point `start`
/// along `dir` (normalised here) for at most `max_distance` with the part at `part_pose`
/// (parry's shape cast). A finger already touching or overlapping the part hits at
/// distance 0. `None` for a miss, or for non-finite input, a zero `dir`, a negative radius
/// or a negative `max_distance`.
pub fn cast_finger(
    part: &Part,
    part_pose: &Pose2,
    start: Vector2<f64>,
    dir: Vector2<f64>,
    radius: f64,
    max_distance: f64,
) -> Option<FingerHit> {
    let n = dir.norm();
    let ok = start.iter().all(|v| v.is_finite())
        && n.is_finite()
        && n > 0.0
        && radius.is_finite()
        && radius >= 0.0
        && max_distance >= 0.0
        && !max_distance.is_nan()
        && part_pose.validate().is_ok();
    if !ok {
        return None;
    }
    let start_b = part_pose.inverse_transform_point(start);
    let dir_b = part_pose.inverse_rotate(dir / n);
    let (distance, point, outward) =
        parry_bridge::ball_cast(&PartShape::from(part), start_b, dir_b, radius, max_distance)?;
    Some(FingerHit {
        distance,
        point: part_pose.transform_point(point),
        normal: -part_pose.rotate(outward),
    })
}
