//! The one place where geometry meets parry2d-f64 (which speaks glam through glamx):
//! conversions between nalgebra vectors (our public vocabulary) and parry's, the
//! parry-backed convex polygon used for validation and point queries, and [`PartShape`], a
//! part's exact outline as a parry shape (used by [`crate::query`]).

use crate::Boundary;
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

/// A part's convex boundary (body frame) as a parry `SupportMap` and `Shape`.
#[derive(Debug, Clone, PartialEq)]
pub struct PartShape {
    boundary: Boundary,
}

impl PartShape {
    /// The shape of a part's body-frame `boundary` (`Part::boundary`).
    pub fn new(boundary: &Boundary) -> Self {
        Self {
            boundary: boundary.clone(),
        }
    }

    /// The boundary it is built on.
    pub fn boundary(&self) -> &Boundary {
        &self.boundary
    }
}

/// The part's convex boundary as a parry support map: the exact support point of
/// [`crate::Boundary::support`] (corners and the analytic extremes of circular and elliptic
/// arcs), so that parry's GJK, EPA and shape casts work on the true curved outline.
impl parry2d_f64::shape::SupportMap for PartShape {
    fn local_support_point(&self, dir: PVector) -> PVector {
        to_parry(self.boundary().support(from_parry(dir)).1)
    }
}

mod shape_impl {
    //! parry's `Shape` (with `PointQuery` and `RayCast`) for [`PartShape`], so that the
    //! generic `parry2d_f64::query::{distance, contact, cast_shapes, closest_points}`
    //! dispatch to the support-map algorithms on the exact outline.

    use super::{from_parry, to_parry, PVector, PartShape};
    use crate::density::Region;
    use parry2d_f64::bounding_volume::{Aabb, BoundingSphere};
    use parry2d_f64::mass_properties::MassProperties;
    use parry2d_f64::query::details::local_ray_intersection_with_support_map_with_params;
    use parry2d_f64::query::gjk::VoronoiSimplex;
    use parry2d_f64::query::{PointProjection, PointQuery, Ray, RayCast, RayIntersection};
    use parry2d_f64::shape::{FeatureId, Shape, ShapeType, SupportMap, TypedShape};

    impl PointQuery for PartShape {
        /// The exact nearest boundary point (`Boundary::nearest`), or the point itself when
        /// it is inside and `solid`.
        fn project_local_point(&self, pt: PVector, solid: bool) -> PointProjection {
            let p = from_parry(pt);
            let b = self.boundary();
            let inside = b.contains(p, 0.0);
            if inside && solid {
                return PointProjection::new(true, pt);
            }
            let (t, _) = b.nearest(p);
            PointProjection::new(inside, to_parry(b.point(t)))
        }

        fn project_local_point_and_get_feature(&self, pt: PVector) -> (PointProjection, FeatureId) {
            (self.project_local_point(pt, false), FeatureId::Unknown)
        }
    }

    impl RayCast for PartShape {
        fn cast_local_ray_and_get_normal(
            &self,
            ray: &Ray,
            max_time_of_impact: f64,
            solid: bool,
        ) -> Option<RayIntersection> {
            local_ray_intersection_with_support_map_with_params(
                self,
                &mut VoronoiSimplex::new(),
                ray,
                max_time_of_impact,
                solid,
            )
        }
    }

    impl Shape for PartShape {
        fn compute_local_aabb(&self) -> Aabb {
            let s = |x: f64, y: f64| self.local_support_point(PVector::new(x, y));
            Aabb::new(
                PVector::new(s(-1.0, 0.0).x, s(0.0, -1.0).y),
                PVector::new(s(1.0, 0.0).x, s(0.0, 1.0).y),
            )
        }

        fn compute_local_bounding_sphere(&self) -> BoundingSphere {
            let aabb = self.compute_local_aabb();
            BoundingSphere::new(aabb.center(), aabb.half_extents().length())
        }

        fn clone_dyn(&self) -> Box<dyn Shape> {
            Box::new(self.clone())
        }

        /// Not supported (a scaled part is a different part): `None`.
        fn scale_dyn(&self, _scale: PVector, _num_subdivisions: u32) -> Option<Box<dyn Shape>> {
            None
        }

        /// Uniform areal density `density` over the outline (appendix A quadrature).
        fn mass_properties(&self, density: f64) -> MassProperties {
            let region = Region::new(self.boundary().clone(), density, nalgebra::Vector2::zeros());
            let m = crate::mass::mass_properties(&[region]);
            MassProperties::new(to_parry(m.com), m.mass, m.inertia)
        }

        fn shape_type(&self) -> ShapeType {
            ShapeType::Custom
        }

        fn as_typed_shape(&self) -> TypedShape<'_> {
            TypedShape::Custom(self)
        }

        /// Half the smallest width over 32 directions.
        fn ccd_thickness(&self) -> f64 {
            (0..32)
                .map(|k| {
                    let a = k as f64 * std::f64::consts::PI / 32.0;
                    let d = PVector::new(a.cos(), a.sin());
                    0.5 * (self.local_support_point(d).dot(d)
                        + self.local_support_point(-d).dot(-d))
                })
                .fold(f64::INFINITY, f64::min)
        }

        fn ccd_angular_thickness(&self) -> f64 {
            std::f64::consts::FRAC_PI_2
        }

        fn is_convex(&self) -> bool {
            true
        }

        fn as_support_map(&self) -> Option<&dyn SupportMap> {
            Some(self)
        }
    }
}

/// A ball of radius `radius` at body-frame point `centre` against a part's shape: the
/// signed distance (negative: penetration depth) by GJK and, when they overlap, EPA.
pub fn ball_distance(shape: &PartShape, centre: Vector2<f64>, radius: f64) -> Option<f64> {
    use parry2d_f64::query::details::contact_support_map_support_map;
    let ball = parry2d_f64::shape::Ball::new(radius);
    let pos12 = parry2d_f64::math::Pose::from_translation(to_parry(centre));
    contact_support_map_support_map(&pos12, shape, &ball, f64::MAX).map(|c| c.dist)
}

/// A ball of radius `radius` translating from body-frame `start` along body-frame unit
/// `dir` against a part's shape: the distance to first contact, the contact point on the
/// part and the part's outward normal there (body frame), by parry's shape cast.
pub fn ball_cast(
    shape: &PartShape,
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
