//! Convex part outlines: validated polygons and curved convex boundaries.

use crate::boundary::{reflex_joint, Boundary, Piece};
use crate::math::cross;
use crate::parry_bridge;
use crate::GeometryError;
use graspless_core_types::{ensure_finite, ensure_length, Positive};
use nalgebra::Vector2;
use serde::{Deserialize, Serialize};
use std::f64::consts::TAU;

/// A convex outline, as given in a part file (file coordinates).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Shape {
    /// A convex polygon (any orientation; normalised to counter-clockwise).
    Polygon {
        /// Vertices.
        vertices: Vec<[f64; 2]>,
        /// Edges replaced by outward-bulging circular arcs.
        #[serde(default, skip_serializing_if = "Vec::is_empty")]
        arcs: Vec<ArcEdge>,
    },
    /// A disk.
    Disk {
        /// Radius (m).
        radius: f64,
        /// Centre (default origin).
        #[serde(default)]
        center: [f64; 2],
    },
    /// An ellipse.
    Ellipse {
        /// Semi-axis along its rotated x axis (m).
        a: f64,
        /// Semi-axis along its rotated y axis (m).
        b: f64,
        /// Centre (default origin).
        #[serde(default)]
        center: [f64; 2],
        /// Rotation of the axes (rad, default 0).
        #[serde(default)]
        rotation: f64,
    },
    /// A convex closed curve through samples, taken piecewise linear.
    Samples {
        /// Samples in order around the curve.
        points: Vec<[f64; 2]>,
    },
}

/// A polygon edge replaced by a circular arc that bulges outward.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ArcEdge {
    /// Edge index in the input order: the edge from vertex `edge` to vertex `edge + 1`
    /// (mod n) as listed in the file.
    pub edge: usize,
    /// Arc radius, at least half the edge length (m).
    pub radius: f64,
}

fn v2(p: [f64; 2]) -> Vector2<f64> {
    Vector2::new(p[0], p[1])
}

/// Validates a convex polygon: at least 3 finite vertices, duplicates removed, non-zero
/// area, convex and simple; returns counter-clockwise vertices with collinear ones removed
/// (by parry), and for each output vertex the index of the input vertex it came from.
pub fn validate_polygon(
    input: &[[f64; 2]],
) -> Result<(Vec<Vector2<f64>>, Vec<usize>), GeometryError> {
    for p in input {
        ensure_length("polygon vertex x", p[0])?;
        ensure_length("polygon vertex y", p[1])?;
    }
    let scale = input
        .iter()
        .map(|p| p[0].abs().max(p[1].abs()))
        .fold(0.0, f64::max);
    // Drop consecutive duplicates (cyclically).
    let mut pts: Vec<(Vector2<f64>, usize)> = Vec::with_capacity(input.len());
    for (i, p) in input.iter().enumerate() {
        let q = v2(*p);
        if pts
            .last()
            .is_none_or(|(l, _)| (l - q).norm() > 1e-12 * scale.max(f64::MIN_POSITIVE))
        {
            pts.push((q, i));
        }
    }
    while pts.len() > 1 && (pts[0].0 - pts[pts.len() - 1].0).norm() <= 1e-12 * scale {
        pts.pop();
    }
    if pts.len() < 3 {
        return Err(GeometryError::TooFewVertices(pts.len()));
    }
    let n = pts.len();
    let area2: f64 = (0..n)
        .map(|i| cross(pts[i].0, pts[(i + 1) % n].0))
        .sum::<f64>();
    if !area2.is_finite() || area2.abs() <= 1e-12 * scale * scale {
        return Err(GeometryError::Degenerate);
    }
    if area2 < 0.0 {
        pts.reverse();
    }
    // Convexity: no clockwise turn; simplicity: total turning of exactly one revolution.
    let mut turning = 0.0;
    for i in 0..n {
        let a = pts[(i + n - 1) % n].0;
        let b = pts[i].0;
        let c = pts[(i + 1) % n].0;
        let (e1, e2) = (b - a, c - b);
        let cr = cross(e1, e2);
        if cr < -1e-12 * e1.norm() * e2.norm() {
            return Err(GeometryError::NonConvex { vertex: pts[i].1 });
        }
        turning += cr.atan2(e1.dot(&e2));
    }
    let turns = (turning / TAU).round() as i64;
    if turns != 1 {
        return Err(GeometryError::SelfIntersecting { turns });
    }
    let ccw: Vec<Vector2<f64>> = pts.iter().map(|p| p.0).collect();
    let poly = parry_bridge::convex_polygon(&ccw).ok_or(GeometryError::Degenerate)?;
    let kept = parry_bridge::vertices(&poly);
    if kept.len() < 3 {
        return Err(GeometryError::TooFewVertices(kept.len()));
    }
    let origin: Vec<usize> = kept
        .iter()
        .map(|k| {
            pts.iter()
                .find(|(p, _)| p == k)
                .map(|(_, i)| *i)
                .unwrap_or(0)
        })
        .collect();
    Ok((kept, origin))
}

fn full_ellipse(
    centre: Vector2<f64>,
    a: f64,
    b: f64,
    rotation: f64,
) -> Result<Boundary, GeometryError> {
    Boundary::new(vec![Piece::Arc {
        centre,
        semi_a: a,
        semi_b: b,
        rotation,
        u0: 0.0,
        u1: TAU,
    }])
}

impl Shape {
    /// Validates the shape and builds its boundary in file coordinates.
    pub fn boundary(&self) -> Result<Boundary, GeometryError> {
        match self {
            Shape::Disk { radius, center } => {
                let r = ensure_length(
                    "disk radius",
                    Positive::named("disk radius", *radius)?.get(),
                )?;
                ensure_length("disk center x", center[0])?;
                ensure_length("disk center y", center[1])?;
                full_ellipse(v2(*center), r, r, 0.0)
            }
            Shape::Ellipse {
                a,
                b,
                center,
                rotation,
            } => {
                let a = ensure_length("ellipse a", Positive::named("ellipse a", *a)?.get())?;
                let b = ensure_length("ellipse b", Positive::named("ellipse b", *b)?.get())?;
                ensure_length("ellipse center x", center[0])?;
                ensure_length("ellipse center y", center[1])?;
                ensure_finite("ellipse rotation", *rotation)?;
                full_ellipse(v2(*center), a, b, *rotation)
            }
            Shape::Samples { points } => {
                let (v, _) = validate_polygon(points)?;
                polygon_boundary(&v, &[])
            }
            Shape::Polygon { vertices, arcs } => {
                let (v, origin) = validate_polygon(vertices)?;
                // Map arc edges given in input indices onto the validated polygon.
                let n_in = vertices.len();
                let mut mapped = Vec::with_capacity(arcs.len());
                for (i, arc) in arcs.iter().enumerate() {
                    if arcs[..i].iter().any(|a| a.edge == arc.edge) {
                        return Err(GeometryError::DuplicateArc { edge: arc.edge });
                    }
                    if arc.edge >= n_in {
                        return Err(GeometryError::InvalidArc {
                            edge: arc.edge,
                            reason: format!("the polygon has only {n_in} edges"),
                        });
                    }
                    let k = origin.iter().position(|&o| o == arc.edge).ok_or_else(|| {
                        GeometryError::InvalidArc {
                            edge: arc.edge,
                            reason: "its start vertex was removed as duplicate or collinear".into(),
                        }
                    })?;
                    // If the input was clockwise the polygon was reversed: edge i→i+1 of the
                    // input is then the edge ending at the vertex from input i.
                    let reversed = {
                        let a = v2(vertices[0]);
                        let area2: f64 = (0..n_in)
                            .map(|i| cross(v2(vertices[i]) - a, v2(vertices[(i + 1) % n_in]) - a))
                            .sum();
                        area2 < 0.0
                    };
                    let m = v.len();
                    let (k, far) = if reversed {
                        ((k + m - 1) % m, (k + m - 1) % m)
                    } else {
                        (k, (k + 1) % m)
                    };
                    // The edge's other end must be the file's next vertex (or a duplicate of
                    // it): where that vertex was removed as collinear, the validated edge runs
                    // on to a later one and the arc would span a longer edge than the file's
                    // (a file whose arc then meets a straight edge at a reflex turn, i.e. a
                    // non-convex part, was silently made convex).
                    let next = v2(vertices[(arc.edge + 1) % n_in]);
                    let scale = vertices
                        .iter()
                        .map(|p| p[0].abs().max(p[1].abs()))
                        .fold(0.0, f64::max);
                    if (v[far] - next).norm() > 1e-12 * scale.max(f64::MIN_POSITIVE) {
                        return Err(GeometryError::InvalidArc {
                            edge: arc.edge,
                            reason: "its end vertex was removed as collinear (the arc would span \
                                     a longer edge than the file's)"
                                .into(),
                        });
                    }
                    mapped.push((k, arc.edge, arc.radius));
                }
                polygon_boundary(&v, &mapped)
            }
        }
    }
}

/// Boundary of a counter-clockwise convex polygon with some edges turned into arcs
/// `(edge index in v, input edge index, radius)`.
fn polygon_boundary(
    v: &[Vector2<f64>],
    arcs: &[(usize, usize, f64)],
) -> Result<Boundary, GeometryError> {
    let n = v.len();
    let mut pieces = Vec::with_capacity(n);
    for i in 0..n {
        let (a, b) = (v[i], v[(i + 1) % n]);
        if let Some(&(_, input_edge, radius)) = arcs.iter().find(|(k, _, _)| *k == i) {
            let r = ensure_length("arc radius", Positive::named("arc radius", radius)?.get())?;
            let e = b - a;
            let half = 0.5 * e.norm();
            if r < half * (1.0 - 1e-12) {
                return Err(GeometryError::InvalidArc {
                    edge: input_edge,
                    reason: format!("radius {r} is less than half the edge length {half}"),
                });
            }
            let out = Vector2::new(e.y, -e.x) / e.norm();
            let h = (r * r - half * half).max(0.0).sqrt();
            let centre = (a + b) * 0.5 - out * h;
            let u0 = (a - centre).y.atan2((a - centre).x);
            let sweep = 2.0 * (half / r).min(1.0).asin();
            pieces.push(Piece::Arc {
                centre,
                semi_a: r,
                semi_b: r,
                rotation: 0.0,
                u0,
                u1: u0 + sweep,
            });
        } else {
            pieces.push(Piece::Segment { a, b });
        }
    }
    // Convexity at the joints between pieces (arcs change the tangents there).
    if let Some(i) = reflex_joint(&pieces, 0.0) {
        let edge = arcs
            .iter()
            .find(|(k, _, _)| *k == i || *k == (i + 1) % n)
            .map_or(i, |a| a.1);
        return Err(GeometryError::InvalidArc {
            edge,
            reason: "the arc makes the outline non-convex at a vertex".into(),
        });
    }
    Boundary::new(pieces)
}
