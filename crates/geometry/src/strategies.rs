//! Proptest strategies for parts (feature `proptest-support`).

use crate::Part;
use nalgebra::Vector2;
use proptest::prelude::*;

/// Vertices of a random convex polygon: the convex hull of 3–12 random points in a box of
/// half-size `extent`, kept only if it has a reasonable area.
pub fn convex_polygon(extent: f64) -> impl Strategy<Value = Vec<[f64; 2]>> {
    proptest::collection::vec((-extent..extent, -extent..extent), 3..12)
        .prop_map(|pts| {
            let v: Vec<Vector2<f64>> = pts.iter().map(|(x, y)| Vector2::new(*x, *y)).collect();
            crate::convex_hull(&v)
                .into_iter()
                .map(|p| [p.x, p.y])
                .collect::<Vec<_>>()
        })
        .prop_filter("hull with area", move |v| {
            v.len() >= 3 && Part::polygon(v, 1.0).is_ok_and(|p| p.mass() > 0.05 * extent * extent)
        })
}

/// A random convex polygon part of uniform density in [1, 100] kg/m².
pub fn polygon_part(extent: f64) -> impl Strategy<Value = Part> {
    (convex_polygon(extent), 1.0f64..100.0)
        .prop_map(|(v, rho)| Part::polygon(&v, rho).expect("filtered"))
}
