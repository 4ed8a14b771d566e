//! Proptest strategies for parts (feature `proptest-support`) that reach the hard cases:
//! slivers and near-collinear vertices (no area floor beyond what [`Part::new`] accepts),
//! sizes from 1 mm to 1 m, step and slope densities, ellipses and arc edges.

use crate::{ArcEdge, Part, ScalarField, Shape};
use nalgebra::Vector2;
use proptest::prelude::*;

/// A part size (m), log-uniform from 1 mm to 1 m.
pub fn size() -> impl Strategy<Value = f64> {
    (-3.0f64..=0.0).prop_map(|e| 10f64.powf(e))
}

fn hull(pts: &[(f64, f64)]) -> Vec<[f64; 2]> {
    let v: Vec<Vector2<f64>> = pts.iter().map(|(x, y)| Vector2::new(*x, *y)).collect();
    crate::convex_hull(&v)
        .into_iter()
        .map(|p| [p.x, p.y])
        .collect()
}

/// Vertices of a random convex polygon within a box of half-size `extent`, any shape a part
/// file may hold: the convex hull of 3–12 random points, a sliver (a triangle or
/// quadrilateral with aspect ratio down to 1e-3), or a regular-ish polygon with one vertex
/// pushed to within 1e-9 … 1e-3 of the line through its neighbours (near-collinear). Only
/// outlines [`Part::polygon`] accepts are kept.
pub fn convex_polygon(extent: f64) -> impl Strategy<Value = Vec<[f64; 2]>> {
    let cloud = proptest::collection::vec((-extent..extent, -extent..extent), 3..12)
        .prop_map(|pts| hull(&pts));
    let sliver = (
        -3.0f64..-1.0,
        0.0f64..std::f64::consts::TAU,
        0.05f64..0.95,
        any::<bool>(),
    )
        .prop_map(move |(log_aspect, turn, apex, quad)| {
            let (l, w) = (extent, extent * 10f64.powf(log_aspect));
            let mut pts = vec![(-l, 0.0), (l, 0.0), (-l + 2.0 * apex * l, w)];
            if quad {
                pts.push((-l + 2.0 * (1.0 - apex) * l, -w));
            }
            let (s, c) = turn.sin_cos();
            let turned: Vec<(f64, f64)> = pts
                .iter()
                .map(|(x, y)| (c * x - s * y, s * x + c * y))
                .collect();
            hull(&turned)
        });
    let near_collinear =
        (4usize..9, -9.0f64..-3.0, 0.0f64..1.0).prop_map(move |(n, log_bulge, phase)| {
            let mut pts: Vec<[f64; 2]> = (0..n)
                .map(|i| {
                    let a = std::f64::consts::TAU * (i as f64 + phase) / n as f64;
                    [extent * a.cos(), extent * a.sin()]
                })
                .collect();
            // Vertex 1 onto the chord from vertex 0 to vertex 2, bulging out by a hair.
            let (a, b) = (Vector2::from(pts[0]), Vector2::from(pts[2]));
            let mid = (a + b) / 2.0;
            let out = mid / mid.norm();
            let p = mid + out * (extent * 10f64.powf(log_bulge));
            pts.insert(1, [p.x, p.y]);
            pts.remove(2);
            pts
        });
    prop_oneof![4 => cloud, 1 => sliver, 1 => near_collinear]
        .prop_filter("a polygon Part::polygon accepts", |v| {
            Part::polygon(v, 1.0).is_ok()
        })
}

/// An areal density field (kg/m², file coordinates) positive over a box of half-size
/// `extent`: uniform in [1, 100], a step (the "step" part: a jump up to 10× across a random
/// line) or a linear field (the "slope" part: down to a tenth of its peak across the box).
pub fn density(extent: f64) -> impl Strategy<Value = ScalarField> {
    prop_oneof![
        (1.0f64..100.0).prop_map(ScalarField::Uniform),
        (
            0.0f64..std::f64::consts::TAU,
            -0.7f64..0.7,
            1.0f64..100.0,
            0.1f64..10.0
        )
            .prop_map(move |(a, off, below, ratio)| ScalarField::Step {
                normal: [a.cos(), a.sin()],
                offset: off * extent,
                below,
                above: below * ratio,
            }),
        (0.0f64..std::f64::consts::TAU, 0.0f64..0.9, 1.0f64..100.0).prop_map(
            move |(a, slope, at_origin)| {
                // |gradient · p| ≤ |gradient| √2 extent < at_origin over the box.
                let g = slope * at_origin / (std::f64::consts::SQRT_2 * extent);
                ScalarField::Linear {
                    at_origin,
                    gradient: [g * a.cos(), g * a.sin()],
                }
            }
        ),
    ]
}

/// A random convex polygon part of uniform density in [1, 100] kg/m² within `extent`.
pub fn polygon_part(extent: f64) -> impl Strategy<Value = Part> {
    (convex_polygon(extent), 1.0f64..100.0)
        .prop_map(|(v, rho)| Part::polygon(&v, rho).expect("filtered"))
}

/// An ellipse of semi-axes up to `extent` (aspect down to 1e-2), off-centre and turned.
pub fn ellipse(extent: f64) -> impl Strategy<Value = Shape> {
    (
        0.1f64..=1.0,
        -2.0f64..=0.0,
        -0.5f64..0.5,
        -0.5f64..0.5,
        -4.0f64..4.0,
    )
        .prop_map(move |(a, log_aspect, cx, cy, rotation)| Shape::Ellipse {
            a: a * extent,
            b: a * extent * 10f64.powf(log_aspect),
            center: [cx * extent, cy * extent],
            rotation,
        })
}

/// A convex polygon with one or two of its edges bulged into circular arcs (radius from
/// half the edge length to 20 edge lengths), kept only if the outline stays convex.
pub fn arc_polygon(extent: f64) -> impl Strategy<Value = Shape> {
    (
        convex_polygon(extent),
        proptest::collection::vec((0usize..12, 0.5f64..20.0), 1..3),
    )
        .prop_map(|(vertices, picks)| {
            let n = vertices.len();
            let mut arcs: Vec<ArcEdge> = Vec::new();
            for (e, k) in picks {
                let edge = e % n;
                if arcs.iter().any(|a| a.edge == edge) {
                    continue;
                }
                let (a, b) = (vertices[edge], vertices[(edge + 1) % n]);
                let len = (a[0] - b[0]).hypot(a[1] - b[1]);
                arcs.push(ArcEdge {
                    edge,
                    radius: (k * len).max(0.5 * len * (1.0 + 1e-9)),
                });
            }
            Shape::Polygon { vertices, arcs }
        })
        .prop_filter("a convex arc outline", |s| s.boundary().is_ok())
}

/// Any part the hard cases need: a polygon (hull, sliver or near-collinear), an ellipse or
/// an arc-edged polygon, of size 1 mm to 1 m, with a uniform, step or slope density.
pub fn part() -> impl Strategy<Value = Part> {
    part_of_size(1e-3, 1.0)
}

/// [`part`] with sizes in a chosen range (m), for tests whose other inputs are scaled.
pub fn part_of_size(min: f64, max: f64) -> impl Strategy<Value = Part> {
    (min.log10()..=max.log10()).prop_flat_map(|e| {
        let extent = 10f64.powf(e);
        let shape = prop_oneof![
            3 => convex_polygon(extent).prop_map(|vertices| Shape::Polygon { vertices, arcs: vec![] }),
            1 => ellipse(extent),
            1 => arc_polygon(extent),
        ];
        (shape, density(extent))
            .prop_filter_map("a part Part::new accepts", |(s, d)| Part::new(s, d).ok())
    })
}
