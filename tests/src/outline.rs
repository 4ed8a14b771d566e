//! The part's outline for the reference quasi-static pusher ([`mod@crate::quasi_static`]),
//! derived from the part file's shape alone: no call into `graspless_geometry::contact`,
//! `::query`, `::support` or the part's `Boundary`.
//!
//! - **Its own outline.** [`Part::shape`] (file coordinates) becomes one counter-clockwise
//!   convex polygon in the body frame (minus [`Part::com`]): a polygon's vertices as given
//!   (orientation and arc edges resolved here), circular arcs, disks and ellipses sampled
//!   every [`Outline::ANGLE_STEP`] of normal direction (chord error `ρ Δα²/8` for a radius of
//!   curvature ρ: below 1e-9 m on a 5 cm circle, 4e-8 m on an ellipse of aspect 1/100).
//! - **A round finger is a point on the grown outline.** A finger of radius r touches the
//!   part where its centre touches the outline grown by r (each facet moved out by r, each
//!   vertex replaced by an arc of radius r, sampled like the curves). The contact on the part
//!   is the centre minus r along the facet's outward normal.
//! - **Corners.** A vertex where the normal turns by more than [`Outline::SHARP_TURN`] is a
//!   corner (only a point finger meets one: growing rounds them); the facets between two
//!   corners form a *run*, along which a finger slides without events.
//! - **Queries.** Signed distance and nearest point (polar-angle search about the centre of
//!   mass, then a walk to the nearest facet) and the first touch of a point moving along a
//!   line (Cyrus–Beck clipping against every facet).

use graspless_geometry::{Part, Shape};
use nalgebra::Vector2;
use std::f64::consts::{PI, TAU};

type V2 = Vector2<f64>;

/// Why an outline could not be built.
#[derive(Debug, Clone, PartialEq)]
pub enum OutlineError {
    /// Fewer than three distinct points, or a turn the wrong way (not convex).
    NotConvex(String),
    /// A negative or non-finite finger radius.
    BadRadius(f64),
}

impl std::fmt::Display for OutlineError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::NotConvex(why) => write!(f, "outline: {why}"),
            Self::BadRadius(r) => {
                write!(f, "outline: finger radius must be finite and ≥ 0, got {r}")
            }
        }
    }
}

impl std::error::Error for OutlineError {}

/// The nearest point of the outline to a query point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Nearest {
    /// The facet (from vertex `facet` to `facet + 1`).
    pub facet: usize,
    /// The nearest point (on the facet's segment; on its line when clamped to a run).
    pub point: V2,
    /// Signed distance (negative inside).
    pub distance: f64,
}

/// A convex polygonal outline in the body frame (see the module docs).
#[derive(Debug, Clone)]
pub struct Outline {
    pts: Vec<V2>,
    normals: Vec<V2>,
    angles: Vec<f64>,
    sharp: Vec<bool>,
    run: Vec<usize>,
    runs: Vec<Run>,
    grow: f64,
    radius: f64,
}

/// Facets between two corners (or the whole outline when it has none).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Run {
    /// First facet.
    pub first: usize,
    /// Last facet.
    pub last: usize,
    /// No corner at all: the run is the whole closed outline.
    pub closed: bool,
}

impl Outline {
    /// Sampling step of curves, in turn of the normal (rad).
    pub const ANGLE_STEP: f64 = 5e-5;
    /// A vertex whose normal turns by more than this (rad) is a corner.
    pub const SHARP_TURN: f64 = 1e-3;

    /// The outline of `part` grown by a finger radius (m, ≥ 0; 0 for a point finger).
    pub fn new(part: &Part, finger_radius: f64) -> Result<Self, OutlineError> {
        if !(finger_radius.is_finite() && finger_radius >= 0.0) {
            return Err(OutlineError::BadRadius(finger_radius));
        }
        let com = part.com();
        let raw: Vec<V2> = file_loop(part.shape())?.iter().map(|p| p - com).collect();
        let scale = raw.iter().map(|p| p.norm()).fold(0.0, f64::max);
        let mut pts = dedupe(raw, 1e-12 * scale);
        if finger_radius > 0.0 {
            pts = dedupe(grow(&pts, finger_radius), 1e-12 * scale);
        }
        Self::from_loop(pts, finger_radius)
    }

    fn from_loop(pts: Vec<V2>, grow: f64) -> Result<Self, OutlineError> {
        let n = pts.len();
        if n < 3 {
            return Err(OutlineError::NotConvex(format!("{n} distinct points")));
        }
        let normals: Vec<V2> = (0..n)
            .map(|k| {
                let e = pts[(k + 1) % n] - pts[k];
                Vector2::new(e.y, -e.x) / e.norm()
            })
            .collect();
        let mut sharp = vec![false; n];
        for k in 0..n {
            let (a, b) = (normals[(k + n - 1) % n], normals[k]);
            let turn = cross(a, b).atan2(a.dot(&b));
            if turn < -1e-9 {
                return Err(OutlineError::NotConvex(format!(
                    "the outline turns by {turn} rad at vertex {k}"
                )));
            }
            sharp[k] = turn > Self::SHARP_TURN;
        }
        let mut angles = Vec::with_capacity(n);
        let mut a = pts[0].y.atan2(pts[0].x);
        angles.push(a);
        for k in 1..n {
            let raw = pts[k].y.atan2(pts[k].x) - pts[k - 1].y.atan2(pts[k - 1].x);
            a += raw.rem_euclid(TAU);
            angles.push(a);
        }
        if (a - angles[0]) >= TAU {
            return Err(OutlineError::NotConvex(
                "the centre of mass is not inside the outline".into(),
            ));
        }
        // Runs: facets from one corner to the next.
        let mut run = vec![0; n];
        let mut runs = Vec::new();
        match (0..n).find(|&k| sharp[k]) {
            None => runs.push(Run {
                first: 0,
                last: n - 1,
                closed: true,
            }),
            Some(k0) => {
                let mut first = k0;
                for j in 0..n {
                    let k = (k0 + j) % n;
                    if j > 0 && sharp[k] {
                        runs.push(Run {
                            first,
                            last: (k + n - 1) % n,
                            closed: false,
                        });
                        first = k;
                    }
                    run[k] = runs.len();
                }
                runs.push(Run {
                    first,
                    last: (k0 + n - 1) % n,
                    closed: false,
                });
            }
        }
        let radius = pts.iter().map(|p| p.norm()).fold(0.0, f64::max);
        Ok(Self {
            pts,
            normals,
            angles,
            sharp,
            run,
            runs,
            grow,
            radius,
        })
    }

    /// Number of vertices (= facets).
    pub fn len(&self) -> usize {
        self.pts.len()
    }

    /// Never empty (at least three vertices).
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Vertex `k` (mod the count).
    pub fn vertex(&self, k: usize) -> V2 {
        self.pts[k % self.pts.len()]
    }

    /// Outward unit normal of facet `k`.
    pub fn normal(&self, k: usize) -> V2 {
        self.normals[k % self.pts.len()]
    }

    /// Whether vertex `k` is a corner.
    pub fn is_corner(&self, k: usize) -> bool {
        self.sharp[k % self.pts.len()]
    }

    /// The run of facet `k`.
    pub fn run_of(&self, k: usize) -> Run {
        self.runs[self.run[k % self.pts.len()]]
    }

    /// The finger radius the outline is grown by (m).
    pub fn grow(&self) -> f64 {
        self.grow
    }

    /// Largest distance of a vertex from the centre of mass (m).
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// The smallest width of the outline (m): attained flush with a facet, so exact over
    /// the facets for up to 4096 of them; over 1440 directions beyond (sampled curves,
    /// whose widths vary smoothly).
    pub fn min_width(&self) -> f64 {
        let n = self.pts.len();
        let width_along = |e: V2| {
            let (lo, hi) = self
                .pts
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |m, p| {
                    let d = p.dot(&e);
                    (m.0.min(d), m.1.max(d))
                });
            hi - lo
        };
        if n <= 4096 {
            self.normals
                .iter()
                .map(|nu| width_along(*nu))
                .fold(f64::INFINITY, f64::min)
        } else {
            (0..1440)
                .map(|j| {
                    let a = PI * j as f64 / 1440.0;
                    width_along(Vector2::new(a.cos(), a.sin()))
                })
                .fold(f64::INFINITY, f64::min)
        }
    }

    /// The facet that the ray from the centre of mass through `c` crosses.
    pub fn locate(&self, c: V2) -> usize {
        let a0 = self.angles[0];
        let phi = a0 + (c.y.atan2(c.x) - a0).rem_euclid(TAU);
        // Largest k with angles[k] ≤ phi (angles increase from a0 by less than 2π).
        self.angles.partition_point(|&a| a <= phi).saturating_sub(1)
    }

    fn segment_distance(&self, k: usize, c: V2) -> (f64, V2) {
        let n = self.pts.len();
        let (a, b) = (self.pts[k % n], self.pts[(k + 1) % n]);
        let e = b - a;
        let t = ((c - a).dot(&e) / e.norm_squared()).clamp(0.0, 1.0);
        let p = a + e * t;
        ((c - p).norm(), p)
    }

    /// Signed distance from `c` to the outline and the nearest point.
    pub fn nearest(&self, c: V2) -> Nearest {
        let n = self.pts.len();
        let k0 = self.locate(c);
        let line = |k: usize| self.normals[k % n].dot(&(c - self.pts[k % n]));
        if line(k0) <= 0.0 {
            // Inside: the nearest facet line (the largest, least negative, distance).
            let k = walk(k0, n, |k| -line(k));
            let d = line(k);
            return Nearest {
                facet: k,
                point: c - self.normals[k] * d,
                distance: d,
            };
        }
        let k = walk(k0, n, |k| self.segment_distance(k, c).0);
        let (d, p) = self.segment_distance(k, c);
        Nearest {
            facet: k,
            point: p,
            distance: d,
        }
    }

    /// The nearest point on one run's facets, or on the line of its end facet when `c` lies
    /// beyond one of its corners (so that a finger passing a corner is seen continuing on
    /// the run's last facet line until the step that crossed the corner is cut back).
    pub fn nearest_on_run(&self, c: V2, run: Run) -> Nearest {
        let near = self.nearest(c);
        if run.closed || self.in_run(near.facet, run) {
            return near;
        }
        let before = (c - self.pts[run.first]).norm();
        let after = (c - self.pts[(run.last + 1) % self.pts.len()]).norm();
        let k = if before <= after { run.first } else { run.last };
        let d = self.normals[k].dot(&(c - self.pts[k]));
        Nearest {
            facet: k,
            point: c - self.normals[k] * d,
            distance: d,
        }
    }

    /// How far `c` lies inside the run's span, measured along its end facets from its two
    /// corners (m; negative once it has passed one). Infinite for a closed run.
    pub fn run_margin(&self, c: V2, run: Run) -> f64 {
        if run.closed {
            return f64::INFINITY;
        }
        let n = self.pts.len();
        let a = self.pts[run.first];
        let ea = (self.pts[(run.first + 1) % n] - a).normalize();
        let b = self.pts[(run.last + 1) % n];
        let eb = (b - self.pts[run.last]).normalize();
        (c - a).dot(&ea).min((b - c).dot(&eb))
    }

    /// Whether facet `k` belongs to `run`.
    pub fn in_run(&self, k: usize, run: Run) -> bool {
        run.closed || self.run[k % self.pts.len()] == self.run[run.first]
    }

    /// Distance (≤ `max`) that a point starting at `c` (outside or on the outline) travels
    /// along the unit direction `dir` before it reaches the outline, if it does (Cyrus–Beck
    /// clipping of the line against every facet's half-plane). A point already on or inside
    /// the outline whose path enters it answers 0.
    pub fn cast(&self, c: V2, dir: V2, max: f64) -> Option<f64> {
        let (mut enter, mut exit) = (f64::NEG_INFINITY, f64::INFINITY);
        for (p, nu) in self.pts.iter().zip(&self.normals) {
            let dist = nu.dot(&(c - p)); // > 0 outside this facet's half-plane
            let rate = nu.dot(&dir);
            if rate.abs() < 1e-15 {
                if dist > 0.0 {
                    return None;
                }
                continue;
            }
            let t = -dist / rate;
            if rate < 0.0 {
                enter = enter.max(t);
            } else {
                exit = exit.min(t);
            }
        }
        let scale = 1e-12 * self.radius;
        if enter > exit + scale || exit <= scale {
            return None;
        }
        let t = enter.max(0.0);
        (t <= max).then_some(t)
    }
}

/// The facet near `k0` that minimises `f` (unimodal along the visible part of a convex
/// outline): gallop from `k0` the way `f` falls, doubling the stride, then bisect the last
/// bracket by ternary search.
fn walk(k0: usize, n: usize, f: impl Fn(usize) -> f64) -> usize {
    let at = |i: i64| i.rem_euclid(n as i64) as usize;
    let k = k0 as i64;
    let f0 = f(k0);
    let dir = if f(at(k + 1)) < f0 {
        1
    } else if f(at(k - 1)) < f0 {
        -1
    } else {
        return k0;
    };
    // Gallop: the last point that fell, and the first beyond it that did not.
    let (mut lo, mut best, mut fb) = (k, k + dir, f(at(k + dir)));
    let mut stride = 1i64;
    let hi = loop {
        stride *= 2;
        if stride as usize > n {
            break best + dir;
        }
        let next = best + dir * stride;
        let fnx = f(at(next));
        if fnx >= fb {
            break next;
        }
        lo = best;
        best = next;
        fb = fnx;
    };
    // Ternary search on [lo, hi] (ordered along `dir`).
    let (mut a, mut b) = if dir > 0 { (lo, hi) } else { (hi, lo) };
    while b - a > 2 {
        let m1 = a + (b - a) / 3;
        let m2 = b - (b - a) / 3;
        if f(at(m1)) < f(at(m2)) {
            b = m2;
        } else {
            a = m1;
        }
    }
    (a..=b)
        .min_by(|i, j| f(at(*i)).total_cmp(&f(at(*j))))
        .map(at)
        .unwrap_or(k0)
}

fn cross(a: V2, b: V2) -> f64 {
    a.x * b.y - a.y * b.x
}

fn v2(p: [f64; 2]) -> V2 {
    Vector2::new(p[0], p[1])
}

/// Points of the circular arc about `o` of radius `rho` from angle `a0` turning CCW by
/// `sweep`, without the end points.
fn arc(o: V2, rho: f64, a0: f64, sweep: f64, out: &mut Vec<V2>) {
    let m = (sweep / Outline::ANGLE_STEP).ceil() as usize;
    for j in 1..m {
        let a = a0 + sweep * j as f64 / m as f64;
        out.push(o + Vector2::new(a.cos(), a.sin()) * rho);
    }
}

/// The shape as one counter-clockwise loop in file coordinates.
fn file_loop(shape: &Shape) -> Result<Vec<V2>, OutlineError> {
    let mut out = Vec::new();
    match shape {
        Shape::Disk { radius, center } => {
            // Facets centred on the axes (a multiple of 4, half a step off them): a push
            // through the centre along an axis is exactly symmetric.
            let m = axis_count();
            for j in 0..m {
                let a = TAU * (j as f64 + 0.5) / m as f64;
                out.push(v2(*center) + Vector2::new(a.cos(), a.sin()) * *radius);
            }
        }
        Shape::Ellipse {
            a,
            b,
            center,
            rotation,
        } => {
            // Uniform in the normal's direction φ: the point of normal φ is at the
            // parameter t with tan t = (b/a) tan φ.
            let m = axis_count();
            let (s, c) = rotation.sin_cos();
            for j in 0..m {
                let phi = TAU * (j as f64 + 0.5) / m as f64;
                let t = (b * phi.sin()).atan2(a * phi.cos());
                let (x, y) = (a * t.cos(), b * t.sin());
                out.push(v2(*center) + Vector2::new(c * x - s * y, s * x + c * y));
            }
        }
        Shape::Samples { points } => {
            out = points.iter().map(|p| v2(*p)).collect();
            if signed_area(&out) < 0.0 {
                out.reverse();
            }
        }
        Shape::Polygon { vertices, arcs } => {
            let n = vertices.len();
            let v: Vec<V2> = vertices.iter().map(|p| v2(*p)).collect();
            let ccw = signed_area(&v) > 0.0;
            // Edges in counter-clockwise order as (from, to, input edge index).
            let edges: Vec<(usize, usize, usize)> = if ccw {
                (0..n).map(|i| (i, (i + 1) % n, i)).collect()
            } else {
                (0..n).rev().map(|i| ((i + 1) % n, i, i)).collect()
            };
            for (from, to, input) in edges {
                let (a, b) = (v[from], v[to]);
                out.push(a);
                if let Some(edge) = arcs.iter().find(|e| e.edge == input) {
                    let rho = edge.radius;
                    let chord = (b - a).norm();
                    let inward = Vector2::new(a.y - b.y, b.x - a.x) / chord;
                    let h = (rho * rho - chord * chord / 4.0).max(0.0).sqrt();
                    let o = (a + b) / 2.0 + inward * h;
                    let a0 = (a - o).y.atan2((a - o).x);
                    let sweep = 2.0 * (chord / (2.0 * rho)).min(1.0).asin();
                    arc(o, rho, a0, sweep, &mut out);
                }
            }
        }
    }
    Ok(out)
}

/// Samples of a closed curve: the smallest multiple of 4 at most [`Outline::ANGLE_STEP`]
/// apart.
fn axis_count() -> usize {
    4 * (TAU / (4.0 * Outline::ANGLE_STEP)).ceil() as usize
}

fn signed_area(p: &[V2]) -> f64 {
    let n = p.len();
    (0..n).map(|k| cross(p[k], p[(k + 1) % n])).sum::<f64>() / 2.0
}

/// Drops points within `tol` of their predecessor (cyclically).
fn dedupe(pts: Vec<V2>, tol: f64) -> Vec<V2> {
    let mut out: Vec<V2> = Vec::with_capacity(pts.len());
    for p in pts {
        if out.last().is_none_or(|q| (p - q).norm() > tol) {
            out.push(p);
        }
    }
    while out.len() > 1 && (out[0] - out[out.len() - 1]).norm() <= tol {
        out.pop();
    }
    out
}

/// The loop grown by `r`: facets moved out by r, vertices replaced by arcs of radius r.
fn grow(pts: &[V2], r: f64) -> Vec<V2> {
    let n = pts.len();
    let normal = |k: usize| {
        let e = pts[(k + 1) % n] - pts[k % n];
        Vector2::new(e.y, -e.x) / e.norm()
    };
    let mut out = Vec::with_capacity(2 * n);
    for (k, p) in pts.iter().enumerate() {
        let (a, b) = (normal(k + n - 1), normal(k));
        let a0 = a.y.atan2(a.x);
        let turn = cross(a, b).atan2(a.dot(&b)).clamp(0.0, PI);
        out.push(p + a * r);
        arc(*p, r, a0, turn, &mut out);
        out.push(p + b * r);
    }
    out
}
