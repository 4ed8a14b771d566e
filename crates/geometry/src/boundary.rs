//! Closed convex boundaries made of pieces, and their arc-length parametrisation
//! `t ∈ [0, 1)` (eqs. (3.1)–(3.6)).
//!
//! A piece is a straight segment or an elliptic arc (a circular arc when both semi-axes are
//! equal). Pieces run counter-clockwise, each starting where the previous one ends. The
//! parameter `t` is the travelled fraction of the perimeter from the first vertex, so a
//! particle moving at constant speed covers the boundary in unit time, as in eq. (3.6).

use crate::math::cross;
use crate::quadrature::gauss16;
use crate::GeometryError;
use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

/// One boundary piece, parametrised by a local `u` in its own range.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Piece {
    /// Straight segment from `a` to `b`; local parameter `u ∈ [0, 1]`.
    Segment {
        /// Start point.
        a: Vector2<f64>,
        /// End point.
        b: Vector2<f64>,
    },
    /// Elliptic arc `centre + R(rotation) (semi_a cos u, semi_b sin u)`, `u ∈ [u0, u1]`,
    /// `u1 > u0` (counter-clockwise).
    Arc {
        /// Centre of the ellipse.
        centre: Vector2<f64>,
        /// Semi-axis along the rotated x axis.
        semi_a: f64,
        /// Semi-axis along the rotated y axis.
        semi_b: f64,
        /// Rotation of the ellipse axes (rad).
        rotation: f64,
        /// Start angle parameter.
        u0: f64,
        /// End angle parameter.
        u1: f64,
    },
}

impl Piece {
    /// Range of the local parameter.
    pub fn range(&self) -> (f64, f64) {
        match *self {
            Piece::Segment { .. } => (0.0, 1.0),
            Piece::Arc { u0, u1, .. } => (u0, u1),
        }
    }

    /// For an arc: its centre and semi-axis vectors `(centre, e_a, e_b)`, so that
    /// `γ(u) = centre + e_a cos u + e_b sin u`; `None` for a segment.
    pub fn ellipse_axes(&self) -> Option<(Vector2<f64>, Vector2<f64>, Vector2<f64>)> {
        match *self {
            Piece::Segment { .. } => None,
            Piece::Arc {
                centre,
                semi_a,
                semi_b,
                rotation,
                ..
            } => {
                let (s, c) = rotation.sin_cos();
                Some((
                    centre,
                    Vector2::new(c, s) * semi_a,
                    Vector2::new(-s, c) * semi_b,
                ))
            }
        }
    }

    /// For an arc: the angle parameter `u` (any winding) brought onto the arc's range, or
    /// `None` if it is off the arc (or the piece is a segment).
    pub fn arc_param(&self, u: f64) -> Option<f64> {
        match *self {
            Piece::Segment { .. } => None,
            Piece::Arc { u0, u1, .. } => {
                let w = u0 + (u - u0).rem_euclid(std::f64::consts::TAU);
                (w <= u1).then_some(w)
            }
        }
    }

    /// Point at local parameter `u`.
    pub fn point(&self, u: f64) -> Vector2<f64> {
        match self.ellipse_axes() {
            None => {
                let Piece::Segment { a, b } = *self else {
                    unreachable!()
                };
                a + (b - a) * u
            }
            Some((centre, ea, eb)) => {
                let (su, cu) = u.sin_cos();
                centre + ea * cu + eb * su
            }
        }
    }

    /// Derivative dγ/du at `u`.
    pub fn derivative(&self, u: f64) -> Vector2<f64> {
        match self.ellipse_axes() {
            None => {
                let Piece::Segment { a, b } = *self else {
                    unreachable!()
                };
                b - a
            }
            Some((_, ea, eb)) => {
                let (su, cu) = u.sin_cos();
                eb * cu - ea * su
            }
        }
    }

    /// Start point.
    pub fn start(&self) -> Vector2<f64> {
        self.point(self.range().0)
    }

    /// End point.
    pub fn end(&self) -> Vector2<f64> {
        self.point(self.range().1)
    }

    /// Whether the piece is straight.
    pub fn is_straight(&self) -> bool {
        matches!(self, Piece::Segment { .. })
    }

    /// Sub-intervals of the parameter range for quadrature: one for a segment, arcs cut
    /// into at most `max_angle` of their parameter each.
    pub fn intervals(&self, max_angle: f64) -> impl Iterator<Item = (f64, f64)> {
        let (u0, u1) = self.range();
        let n = if self.is_straight() {
            1
        } else {
            (((u1 - u0) / max_angle).ceil() as usize).max(1)
        };
        let h = (u1 - u0) / n as f64;
        (0..n).map(move |k| (u0 + h * k as f64, u0 + h * (k + 1) as f64))
    }

    /// Arc length from the start of the piece to local parameter `u`.
    pub fn length_to(&self, u: f64) -> f64 {
        match *self {
            Piece::Segment { a, b } => (b - a).norm() * u,
            Piece::Arc {
                semi_a, semi_b, u0, ..
            } => {
                if semi_a == semi_b {
                    return semi_a * (u - u0);
                }
                // Composite 16-point Gauss on sub-intervals of at most π/8.
                let n = (((u - u0).abs() / (std::f64::consts::PI / 8.0)).ceil() as usize).max(1);
                let h = (u - u0) / n as f64;
                (0..n)
                    .map(|k| {
                        let a = u0 + h * k as f64;
                        gauss16().integrate(a, a + h, |w| self.derivative(w).norm())
                    })
                    .sum()
            }
        }
    }

    /// Total length of the piece.
    pub fn length(&self) -> f64 {
        self.length_to(self.range().1)
    }

    /// Local parameter at arc length `s` from the start (inverse of [`Piece::length_to`]).
    pub fn param_at_length(&self, s: f64) -> f64 {
        let (u0, u1) = self.range();
        match *self {
            Piece::Segment { .. } => {
                let l = self.length();
                if l > 0.0 {
                    (s / l).clamp(0.0, 1.0)
                } else {
                    0.0
                }
            }
            Piece::Arc { semi_a, semi_b, .. } if semi_a == semi_b => {
                (u0 + s / semi_a).clamp(u0, u1)
            }
            Piece::Arc { .. } => {
                let total = self.length();
                let mut u = u0 + (u1 - u0) * (s / total).clamp(0.0, 1.0);
                for _ in 0..50 {
                    let f = self.length_to(u) - s;
                    let d = self.derivative(u).norm();
                    if d <= 0.0 {
                        break;
                    }
                    let du = f / d;
                    u = (u - du).clamp(u0, u1);
                    if du.abs() < 1e-15 {
                        break;
                    }
                }
                u
            }
        }
    }

    /// Local parameter of the point of the piece nearest to `p`, and its distance.
    pub fn nearest(&self, p: Vector2<f64>) -> (f64, f64) {
        match *self {
            Piece::Segment { a, b } => {
                let e = b - a;
                let l2 = e.norm_squared();
                let u = if l2 > 0.0 {
                    ((p - a).dot(&e) / l2).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                (u, (self.point(u) - p).norm())
            }
            Piece::Arc {
                centre,
                semi_a,
                semi_b,
                rotation,
                u0,
                u1,
            } if semi_a == semi_b => {
                // Circle: the nearest point is along the ray from the centre, if that angle
                // is on the arc; otherwise an end point.
                let d = p - centre;
                let mut best = (u0, (self.point(u0) - p).norm());
                let e1 = (self.point(u1) - p).norm();
                if e1 < best.1 {
                    best = (u1, e1);
                }
                if d.norm() > 0.0 {
                    if let Some(u) = self.arc_param(d.y.atan2(d.x) - rotation) {
                        let e = (d.norm() - semi_a).abs();
                        if e < best.1 {
                            best = (u, e);
                        }
                    }
                }
                best
            }
            Piece::Arc { centre, u0, u1, .. } => {
                // Ellipse: sample, then Newton on (γ − p) · γ' = 0 from the best sample,
                // kept inside the sample's bracket (γ'' = −(γ − centre) on an ellipse).
                let n = 32;
                let h = (u1 - u0) / n as f64;
                let mut best = (u0, f64::INFINITY);
                for k in 0..=n {
                    let u = u0 + h * k as f64;
                    let d = (self.point(u) - p).norm();
                    if d < best.1 {
                        best = (u, d);
                    }
                }
                let (lo, hi) = ((best.0 - h).max(u0), (best.0 + h).min(u1));
                let mut u = best.0;
                for _ in 0..30 {
                    let g = self.point(u);
                    let d1 = self.derivative(u);
                    let f = (g - p).dot(&d1);
                    let df = d1.norm_squared() - (g - p).dot(&(g - centre));
                    if df <= 0.0 {
                        break;
                    }
                    let next = (u - f / df).clamp(lo, hi);
                    let done = (next - u).abs() < 1e-15 * (1.0 + u.abs());
                    u = next;
                    if done {
                        break;
                    }
                }
                let d = (self.point(u) - p).norm();
                if d <= best.1 {
                    (u, d)
                } else {
                    best
                }
            }
        }
    }
}

/// A closed, convex, counter-clockwise boundary with its arc-length parametrisation.
///
/// Serialised as its list of pieces; deserialisation validates them like [`Boundary::new`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "Vec<Piece>", into = "Vec<Piece>")]
pub struct Boundary {
    pieces: Vec<Piece>,
    /// Cumulative length at the start of each piece, plus the total at the end.
    cumulative: Vec<f64>,
}

impl TryFrom<Vec<Piece>> for Boundary {
    type Error = GeometryError;
    fn try_from(pieces: Vec<Piece>) -> Result<Self, Self::Error> {
        Boundary::new(pieces)
    }
}

impl From<Boundary> for Vec<Piece> {
    fn from(b: Boundary) -> Self {
        b.pieces
    }
}

/// A point of the boundary with its frame.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BoundaryPoint {
    /// The parameter t ∈ [0, 1).
    pub t: f64,
    /// The point.
    pub point: Vector2<f64>,
    /// Unit tangent (direction of increasing t, counter-clockwise).
    pub tangent: Vector2<f64>,
    /// Unit outward normal.
    pub normal: Vector2<f64>,
    /// Index of the piece the point lies on.
    pub piece: usize,
}

impl Boundary {
    /// Builds a boundary from pieces that join end to start (checked within `1e-9` of the
    /// boundary's size).
    pub fn new(pieces: Vec<Piece>) -> Result<Self, GeometryError> {
        if pieces.is_empty() {
            return Err(GeometryError::Degenerate);
        }
        let scale = pieces
            .iter()
            .map(|p| p.start().norm().max(p.length()))
            .fold(0.0, f64::max)
            .max(f64::MIN_POSITIVE);
        for (i, p) in pieces.iter().enumerate() {
            let next = &pieces[(i + 1) % pieces.len()];
            let gap = (p.end() - next.start()).norm();
            if !gap.is_finite() || gap > 1e-9 * scale {
                return Err(GeometryError::Format(format!(
                    "boundary pieces {i} and {} do not join (gap {gap})",
                    (i + 1) % pieces.len()
                )));
            }
        }
        let mut cumulative = Vec::with_capacity(pieces.len() + 1);
        let mut acc = 0.0;
        for p in &pieces {
            cumulative.push(acc);
            acc += p.length();
        }
        cumulative.push(acc);
        if acc.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) || !acc.is_finite() {
            return Err(GeometryError::Degenerate);
        }
        Ok(Self { pieces, cumulative })
    }

    /// The pieces, counter-clockwise.
    pub fn pieces(&self) -> &[Piece] {
        &self.pieces
    }

    /// The perimeter L.
    pub fn perimeter(&self) -> f64 {
        self.cumulative[self.pieces.len()]
    }

    /// Parameter t at the start of each piece (`T_{V_i}` of §3.2.1 for polygons).
    pub fn piece_starts(&self) -> Vec<f64> {
        let l = self.perimeter();
        self.cumulative[..self.pieces.len()]
            .iter()
            .map(|c| c / l)
            .collect()
    }

    fn locate(&self, t: f64) -> (usize, f64) {
        let t = t.rem_euclid(1.0);
        let s = t * self.perimeter();
        let i = match self.cumulative[1..].iter().position(|&c| s < c) {
            Some(i) => i,
            None => self.pieces.len() - 1,
        };
        let u = self.pieces[i].param_at_length(s - self.cumulative[i]);
        (i, u)
    }

    /// Point at parameter `t` (taken modulo 1). Eq. (3.6) for polygons.
    pub fn point(&self, t: f64) -> Vector2<f64> {
        let (i, u) = self.locate(t);
        self.pieces[i].point(u)
    }

    /// Point, unit tangent and outward normal at parameter `t`.
    ///
    /// At a vertex (a corner between pieces) the tangent is that of the piece that starts
    /// there; the outward normal is the tangent turned clockwise.
    pub fn at(&self, t: f64) -> BoundaryPoint {
        let t = if t.is_finite() {
            t.rem_euclid(1.0)
        } else {
            0.0
        };
        let (i, u) = self.locate(t);
        let p = &self.pieces[i];
        let d = p.derivative(u);
        let n = d.norm();
        let tangent = if n > 0.0 { d / n } else { Vector2::x() };
        BoundaryPoint {
            t,
            point: p.point(u),
            tangent,
            normal: Vector2::new(tangent.y, -tangent.x),
            piece: i,
        }
    }

    /// The parameter of a boundary point (inverse of [`Boundary::point`]). Refuses points
    /// farther than `1e-9 · perimeter` from the boundary.
    pub fn param_of(&self, p: Vector2<f64>) -> Result<f64, GeometryError> {
        let (t, d) = self.nearest(p);
        if d > 1e-9 * self.perimeter() || !d.is_finite() {
            return Err(GeometryError::NotOnBoundary {
                x: p.x,
                y: p.y,
                distance: d,
            });
        }
        Ok(t)
    }

    /// Parameter of the boundary point nearest to `p`, and the distance to it.
    pub fn nearest(&self, p: Vector2<f64>) -> (f64, f64) {
        let mut best = (0.0, f64::INFINITY);
        for (i, piece) in self.pieces.iter().enumerate() {
            let (u, d) = piece.nearest(p);
            if d < best.1 {
                let s = self.cumulative[i] + piece.length_to(u);
                best = ((s / self.perimeter()).rem_euclid(1.0), d);
            }
        }
        best
    }

    /// `n` points evenly spaced in t (for drawing), plus every corner.
    pub fn outline(&self, n: usize) -> Vec<Vector2<f64>> {
        let n = n.max(self.pieces.len());
        let mut pts = Vec::with_capacity(n + self.pieces.len());
        let starts = self.piece_starts();
        let mut corner = 0;
        for k in 0..n {
            let t = k as f64 / n as f64;
            while corner < starts.len() && starts[corner] <= t {
                pts.push(self.pieces[corner].start());
                corner += 1;
            }
            let p = self.point(t);
            if pts
                .last()
                .is_none_or(|q: &Vector2<f64>| (q - p).norm() > 1e-12)
            {
                pts.push(p);
            }
        }
        pts
    }

    /// The same boundary moved by `offset` (every point `p ↦ p + offset`).
    pub fn translated(&self, offset: Vector2<f64>) -> Self {
        let pieces = self
            .pieces
            .iter()
            .map(|p| match *p {
                Piece::Segment { a, b } => Piece::Segment {
                    a: a + offset,
                    b: b + offset,
                },
                Piece::Arc {
                    centre,
                    semi_a,
                    semi_b,
                    rotation,
                    u0,
                    u1,
                } => Piece::Arc {
                    centre: centre + offset,
                    semi_a,
                    semi_b,
                    rotation,
                    u0,
                    u1,
                },
            })
            .collect();
        Self {
            pieces,
            cumulative: self.cumulative.clone(),
        }
    }

    /// A point strictly inside (the mean of the piece start points and midpoints).
    pub fn interior_point(&self) -> Vector2<f64> {
        let mut acc = Vector2::zeros();
        for p in &self.pieces {
            let (u0, u1) = p.range();
            acc += p.start() + p.point(0.5 * (u0 + u1));
        }
        acc / (2 * self.pieces.len()) as f64
    }

    /// Support point: the boundary point farthest along `dir`, and its parameter.
    pub fn support(&self, dir: Vector2<f64>) -> (f64, Vector2<f64>) {
        // Corners and, on arcs, the analytic extreme.
        let mut best = (0.0, self.pieces[0].start(), f64::NEG_INFINITY);
        let starts = self.piece_starts();
        for (i, p) in self.pieces.iter().enumerate() {
            let q = p.start();
            let v = q.dot(&dir);
            if v > best.2 {
                best = (starts[i], q, v);
            }
            if let Some((_, ea, eb)) = p.ellipse_axes() {
                // dir · (e_a cos u + e_b sin u) is largest at u = atan2(dir · e_b, dir · e_a).
                if let Some(u) = p.arc_param(dir.dot(&eb).atan2(dir.dot(&ea))) {
                    let q = p.point(u);
                    let v = q.dot(&dir);
                    if v > best.2 {
                        let t = (self.cumulative[i] + p.length_to(u)) / self.perimeter();
                        best = (t, q, v);
                    }
                }
            }
        }
        (best.0, best.1)
    }

    /// Signed area `½ ∮ γ × γ' du` (positive for counter-clockwise): exact on segments,
    /// Gauss–Legendre on arcs cut to at most π/8.
    pub fn signed_area(&self) -> f64 {
        let rule = gauss16();
        self.pieces
            .iter()
            .map(|p| match *p {
                Piece::Segment { a, b } => 0.5 * cross(a, b),
                _ => p
                    .intervals(std::f64::consts::FRAC_PI_8)
                    .map(|(a, b)| {
                        rule.integrate(a, b, |u| 0.5 * cross(p.point(u), p.derivative(u)))
                    })
                    .sum(),
            })
            .sum()
    }

    /// Clips the boundary to the half-plane `n · p ≤ d`, returning the boundary of the
    /// intersection (convex), or `None` if the intersection has no area.
    pub fn clip(&self, n: Vector2<f64>, d: f64) -> Option<Boundary> {
        let scale = self.perimeter();
        let tol = 1e-12 * scale;
        let inside = |p: Vector2<f64>| n.dot(&p) - d <= tol;
        // Split every piece at its crossings with the line, then keep inside sub-pieces.
        let mut kept: Vec<Piece> = Vec::new();
        for p in &self.pieces {
            for sub in split_at_line(p, n, d) {
                let (a, b) = sub.range();
                if inside(sub.point(0.5 * (a + b))) && inside(sub.start()) && inside(sub.end()) {
                    kept.push(sub);
                }
            }
        }
        if kept.is_empty() {
            return None;
        }
        // Close gaps along the clipping line with chords.
        let mut closed = Vec::with_capacity(kept.len() + 1);
        for i in 0..kept.len() {
            let cur = kept[i];
            closed.push(cur);
            let next = kept[(i + 1) % kept.len()];
            if (cur.end() - next.start()).norm() > tol.max(1e-15) {
                closed.push(Piece::Segment {
                    a: cur.end(),
                    b: next.start(),
                });
            }
        }
        closed.retain(|p| p.length() > tol.max(1e-15));
        let b = Boundary::new(closed).ok()?;
        (b.signed_area() > 1e-12 * scale * scale).then_some(b)
    }
}

/// Splits a piece where it crosses the line `n · p = d`.
fn split_at_line(p: &Piece, n: Vector2<f64>, d: f64) -> Vec<Piece> {
    match *p {
        Piece::Segment { a, b } => {
            let fa = n.dot(&a) - d;
            let fb = n.dot(&b) - d;
            if fa * fb < 0.0 {
                let u = fa / (fa - fb);
                let m = a + (b - a) * u;
                vec![Piece::Segment { a, b: m }, Piece::Segment { a: m, b }]
            } else {
                vec![*p]
            }
        }
        Piece::Arc {
            centre,
            semi_a,
            semi_b,
            rotation,
            u0,
            u1,
        } => {
            // n·γ(u) − d = n·centre − d + A cos u + B sin u.
            let (_, ex, ey) = p.ellipse_axes().expect("an arc");
            let (aa, bb, k) = (n.dot(&ex), n.dot(&ey), n.dot(&centre) - d);
            let r = (aa * aa + bb * bb).sqrt();
            let mut cuts = Vec::new();
            if r > 0.0 && k.abs() < r {
                let phi = bb.atan2(aa);
                let delta = (-k / r).acos();
                for base in [phi + delta, phi - delta] {
                    for m in -3..=3 {
                        let u = base + m as f64 * std::f64::consts::TAU;
                        if u > u0 + 1e-14 && u < u1 - 1e-14 {
                            cuts.push(u);
                        }
                    }
                }
            }
            cuts.sort_by(f64::total_cmp);
            let mut out = Vec::new();
            let mut lo = u0;
            for u in cuts.into_iter().chain(std::iter::once(u1)) {
                out.push(Piece::Arc {
                    centre,
                    semi_a,
                    semi_b,
                    rotation,
                    u0: lo,
                    u1: u,
                });
                lo = u;
            }
            out
        }
    }
}
