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

/// The part's convex boundary as a parry support map: the exact support point of
/// [`crate::Boundary::support`] (corners and the analytic extremes of circular and elliptic
/// arcs), so that parry's GJK, EPA and shape casts work on the true curved outline.
impl parry2d_f64::shape::SupportMap for crate::query::PartShape {
    fn local_support_point(&self, dir: PVector) -> PVector {
        to_parry(self.boundary().support(from_parry(dir)).1)
    }
}

/// A ball of radius `radius` at body-frame point `centre` against a part's shape: the
/// signed distance (negative: penetration depth) by GJK and, when they overlap, EPA.
pub fn ball_distance(
    shape: &crate::query::PartShape,
    centre: Vector2<f64>,
    radius: f64,
) -> Option<f64> {
    use parry2d_f64::query::details::contact_support_map_support_map;
    let ball = parry2d_f64::shape::Ball::new(radius);
    let pos12 = parry2d_f64::math::Pose::from_translation(to_parry(centre));
    contact_support_map_support_map(&pos12, shape, &ball, f64::MAX).map(|c| c.dist)
}

/// A ball of radius `radius` translating from body-frame `start` along body-frame unit
/// `dir` against a part's shape: the distance to first contact, the contact point on the
/// part and the part's outward normal there (body frame), by parry's shape cast.
pub fn ball_cast(
    shape: &crate::query::PartShape,
    start: Vector2<f64>,
    dir: Vector2<f64>,
    radius: f64,
    max_distance: f64,
) -> Option<(f64, Vector2<f64>, Vector2<f64>)> {
    use parry2d_f64::query::details::cast_shapes_support_map_support_map;
    use parry2d_f64::query::ShapeCastOptions;
    let ball = parry2d_f64::shape::Ball::new(radius);
    let pos12 = parry2d_f64::math::Pose::from_translation(to_parry(start));
    let options = ShapeCastOptions {
        max_time_of_impact: max_distance,
        target_distance: 0.0,
        stop_at_penetration: true,
        compute_impact_geometry_on_penetration: true,
    };
    cast_shapes_support_map_support_map(&pos12, to_parry(dir), shape, &ball, options).map(|hit| {
        (
            hit.time_of_impact,
            from_parry(hit.witness1),
            from_parry(hit.normal1),
        )
    })
}
