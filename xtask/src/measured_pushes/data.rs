//! Reading the measured pushes in place (`pushes.csv`, `shapes.json`), the pose convention
//! and the glitch rule.
//!
//! The data's pose is the origin of the shape's own coordinates; ours is the centre of
//! mass (uniform density: the centroid). For the rectangles, ellipses and the hexagon they
//! coincide; for the triangles they are a few mm apart. [`Shape::to_com`] and
//! [`Shape::to_data`] convert.

use crate::DynResult;
use graspless_core_types::Pose2;
use graspless_geometry::Part;
use nalgebra::Vector2;
use std::collections::BTreeMap;
use std::path::Path;

/// Pusher radius (m, the data's README).
pub const PUSHER_RADIUS: f64 = 0.00475;
/// Pusher–part friction of Zhou's evaluation (the data's README).
pub const PUSHER_FRICTION: f64 = 0.25;
/// A push is clean when the pusher's start gap (distance from its centre to the outline
/// minus its radius) is within this of zero (m); the others carry motion-capture glitches.
pub const GLITCH_GAP: f64 = 2e-3;

/// A part of the data set.
#[derive(Debug, Clone)]
pub struct Shape {
    /// The part (uniform density; body frame at the centre of mass).
    pub part: Part,
    /// The centre of mass in the shape's own coordinates.
    pub com: Vector2<f64>,
    /// Whether it is an ellipse (its outline is curved).
    pub ellipse: Option<[f64; 2]>,
    /// The polygon vertices (shape coordinates), if it is one.
    pub polygon: Option<Vec<[f64; 2]>>,
}

impl Shape {
    /// Our pose (centre of mass) of a data pose (shape origin).
    pub fn to_com(&self, p: &Pose2) -> Pose2 {
        let c = p.transform_point(self.com);
        Pose2::new(c.x, c.y, p.theta)
    }

    /// The data pose (shape origin) of our pose.
    pub fn to_data(&self, p: &Pose2) -> Pose2 {
        let o = p.position() - p.rotate(self.com);
        Pose2::new(o.x, o.y, p.theta)
    }

    /// The part's extreme points in its body frame (from the centre of mass): the polygon's
    /// vertices, or the ellipse's four axis ends.
    pub fn extreme_points(&self) -> Vec<Vector2<f64>> {
        match (&self.polygon, &self.ellipse) {
            (Some(v), _) => v
                .iter()
                .map(|p| Vector2::new(p[0], p[1]) - self.com)
                .collect(),
            (None, Some([a, b])) => vec![
                Vector2::new(*a, 0.0) - self.com,
                Vector2::new(0.0, *b) - self.com,
                Vector2::new(-*a, 0.0) - self.com,
                Vector2::new(0.0, -*b) - self.com,
            ],
            _ => Vec::new(),
        }
    }

    /// The part scaled by `k` about its centre of mass (for a pressure concentrated on the
    /// middle of the face).
    pub fn scaled(&self, k: f64) -> DynResult<Part> {
        let part = match (&self.polygon, &self.ellipse) {
            (Some(v), _) => {
                let pts: Vec<[f64; 2]> = v
                    .iter()
                    .map(|p| {
                        [
                            self.com.x + k * (p[0] - self.com.x),
                            self.com.y + k * (p[1] - self.com.y),
                        ]
                    })
                    .collect();
                Part::polygon(&pts, 1.0)?
            }
            (None, Some([a, b])) => ellipse_part(k * a, k * b, 1.0)?,
            _ => return Err("a shape is a polygon or an ellipse".into()),
        };
        Ok(part)
    }
}

fn ellipse_part(a: f64, b: f64, rho: f64) -> DynResult<Part> {
    Ok(Part::from_json_str(&format!(
        r#"{{"ellipse": {{"a": {a}, "b": {b}}}, "areal_density": {rho}}}"#
    ))?)
}

/// One measured push (data poses: shape origin).
#[derive(Debug, Clone)]
pub struct Push {
    /// `abs` or `plywood`.
    pub surface: String,
    /// The shape's key.
    pub shape: String,
    /// Index within its (surface, shape, speed) log.
    pub index: usize,
    /// Part pose before.
    pub start: Pose2,
    /// Part pose after (measured).
    pub end: Pose2,
    /// Pusher centre at the start and the end.
    pub pusher: [Vector2<f64>; 2],
    /// Zhou's ellipsoid prediction.
    pub ellipsoid: Pose2,
    /// Zhou's poly4 prediction.
    pub poly4: Pose2,
}

impl Push {
    /// The calibration split: every fourth push of each log (index ≡ 0 mod 4).
    pub fn calibration(&self) -> bool {
        self.index % 4 == 0
    }
}

/// Reads `shapes.json`.
pub fn read_shapes(dir: &Path) -> DynResult<BTreeMap<String, Shape>> {
    let text = std::fs::read_to_string(dir.join("shapes.json"))?;
    let v: serde_json::Value = serde_json::from_str(&text)?;
    let obj = v.as_object().ok_or("shapes.json: not an object")?;
    let mut out = BTreeMap::new();
    for (name, s) in obj {
        let mass = s["mass"].as_f64().ok_or("shapes.json: no mass")?;
        let (part, ellipse, polygon) = if let Some(poly) = s["polygon"].as_array() {
            let v: Vec<[f64; 2]> = poly
                .iter()
                .map(|p| {
                    Ok([
                        p[0].as_f64().ok_or("vertex")?,
                        p[1].as_f64().ok_or("vertex")?,
                    ])
                })
                .collect::<Result<_, &str>>()?;
            let area = 0.5
                * (0..v.len())
                    .map(|i| {
                        let (a, b) = (v[i], v[(i + 1) % v.len()]);
                        a[0] * b[1] - a[1] * b[0]
                    })
                    .sum::<f64>()
                    .abs();
            (Part::polygon(&v, mass / area)?, None, Some(v))
        } else if let Some(e) = s["ellipse"].as_array() {
            let (a, b) = (
                e[0].as_f64().ok_or("semi-axis")?,
                e[1].as_f64().ok_or("semi-axis")?,
            );
            (
                ellipse_part(a, b, mass / (std::f64::consts::PI * a * b))?,
                Some([a, b]),
                None,
            )
        } else {
            return Err(format!("shapes.json: {name} is neither polygon nor ellipse").into());
        };
        let com = part.com();
        out.insert(
            name.clone(),
            Shape {
                part,
                com,
                ellipse,
                polygon,
            },
        );
    }
    Ok(out)
}

/// Reads `pushes.csv`.
pub fn read_pushes(dir: &Path) -> DynResult<Vec<Push>> {
    let text = std::fs::read_to_string(dir.join("pushes.csv"))?;
    let mut lines = text.lines();
    let header: Vec<&str> = lines
        .next()
        .ok_or("pushes.csv: empty")?
        .split(',')
        .collect();
    let col = |name: &str| -> DynResult<usize> {
        header
            .iter()
            .position(|h| *h == name)
            .ok_or_else(|| format!("pushes.csv: no column {name}").into())
    };
    let names = [
        "start_x",
        "start_y",
        "start_theta",
        "end_x",
        "end_y",
        "end_theta",
        "pusher_start_x",
        "pusher_start_y",
        "pusher_end_x",
        "pusher_end_y",
        "ellipsoid_model_x",
        "ellipsoid_model_y",
        "ellipsoid_model_theta",
        "poly4_model_x",
        "poly4_model_y",
        "poly4_model_theta",
    ];
    let idx: Vec<usize> = names.iter().map(|n| col(n)).collect::<DynResult<_>>()?;
    let (c_surf, c_shape, c_index) = (col("surface")?, col("shape")?, col("index")?);
    let mut out = Vec::new();
    for (k, line) in lines.enumerate() {
        if line.trim().is_empty() {
            continue;
        }
        let f: Vec<&str> = line.split(',').collect();
        let num = |i: usize| -> DynResult<f64> {
            let v: f64 = f
                .get(i)
                .ok_or_else(|| format!("pushes.csv row {}: short", k + 2))?
                .parse()?;
            if v.is_finite() {
                Ok(v)
            } else {
                Err(format!("pushes.csv row {}: not finite", k + 2).into())
            }
        };
        let v: Vec<f64> = idx.iter().map(|&i| num(i)).collect::<DynResult<_>>()?;
        let pose = |o: usize| Pose2::new(v[o], v[o + 1], v[o + 2]);
        out.push(Push {
            surface: f[c_surf].to_string(),
            shape: f[c_shape].to_string(),
            index: f[c_index].parse()?,
            start: pose(0),
            end: pose(3),
            pusher: [Vector2::new(v[6], v[7]), Vector2::new(v[8], v[9])],
            ellipsoid: pose(10),
            poly4: pose(13),
        });
    }
    Ok(out)
}

/// The pusher's start gap (m): distance from its centre to the part's outline (negative
/// inside) minus its radius.
pub fn start_gap(shape: &Shape, push: &Push) -> f64 {
    let pose = shape.to_com(&push.start);
    let d = graspless_geometry::query::finger_distance(&shape.part, &pose, push.pusher[0], 0.0);
    d - PUSHER_RADIUS
}
