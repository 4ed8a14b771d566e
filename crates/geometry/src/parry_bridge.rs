//! The one place where geometry meets parry2d-f64 (which speaks glam through glamx):
//! conversions between nalgebra vectors (our public vocabulary) and parry's, and the
//! parry-backed convex polygon used for validation and point queries.

use nalgebra::Vector2;
use parry2d_f64::math::Vector as PVector;
use parry2d_f64::shape::ConvexPolygon;

/// nalgebra → parry.
pub fn to_parry(v: Vector2<f64>) -> PVector {
    PVector::new(v.x, v.y)
}

/// parry → nalgebra.
pub fn from_parry(v: PVector) -> Vector2<f64> {
    Vector2::new(v.x, v.y)
}

/// A parry convex polygon from counter-clockwise vertices; collinear vertices are removed
/// by parry. `None` if fewer than three vertices remain.
pub fn convex_polygon(ccw: &[Vector2<f64>]) -> Option<ConvexPolygon> {
    ConvexPolygon::from_convex_polyline(ccw.iter().copied().map(to_parry).collect())
}

/// The vertices of a parry convex polygon.
pub fn vertices(poly: &ConvexPolygon) -> Vec<Vector2<f64>> {
    poly.points().iter().copied().map(from_parry).collect()
}

/// The convex hull of a point cloud (parry's hull), as counter-clockwise vertices.
pub fn convex_hull(points: &[Vector2<f64>]) -> Vec<Vector2<f64>> {
    let pts: Vec<PVector> = points.iter().copied().map(to_parry).collect();
    parry2d_f64::transformation::convex_hull(&pts)
        .into_iter()
        .map(from_parry)
        .collect()
}
