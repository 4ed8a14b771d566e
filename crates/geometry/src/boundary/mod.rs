//! Closed convex boundaries made of pieces, and their arc-length parametrisation
//! `t ∈ [0, 1)` (eqs. (3.1)–(3.6)).
//!
//! A piece is a straight segment or an elliptic arc (a circular arc when both semi-axes are
//! equal). Pieces run counter-clockwise, each starting where the previous one ends. The
//! parameter `t` is the travelled fraction of the perimeter from the first vertex, so a
//! particle moving at constant speed covers the boundary in unit time, as in eq. (3.6).

//!
//! - [`piece`]: segments and elliptic arcs, their parametrisation and nearest points.
//! - this module: the closed boundary, its arc-length parameter, support points and area.
//! - `clip`: the boundary clipped to a half-plane (for step density fields).

mod arc_length;
mod clip;
pub mod piece;
mod validate;

pub(crate) use validate::reflex_joint;

pub use piece::Piece;

use crate::math::cross;
use crate::quadrature::gauss16;
use crate::GeometryError;
use arc_length::ArcLengthTable;
use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

/// A closed, convex, counter-clockwise boundary with its arc-length parametrisation.
///
/// Serialised as its list of pieces; deserialisation validates them like [`Boundary::new`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "Vec<Piece>", into = "Vec<Piece>")]
pub struct Boundary {
    pieces: Vec<Piece>,
    /// Cumulative length at the start of each piece, plus the total at the end.
    cumulative: Vec<f64>,
    /// Arc-length tables of the elliptic arcs (`None` for the other pieces).
    tables: Vec<Option<ArcLengthTable>>,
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
    /// boundary's size): finite pieces, arcs with positive semi-axes and a parameter range
    /// in `(0, 2π]`, counter-clockwise ([`GeometryError::Clockwise`]), convex at every joint
    /// ([`GeometryError::NonConvex`] names the piece starting at the reflex joint) and
    /// winding once ([`GeometryError::SelfIntersecting`]).
    pub fn new(pieces: Vec<Piece>) -> Result<Self, GeometryError> {
        if pieces.is_empty() {
            return Err(GeometryError::Degenerate);
        }
        validate::check_pieces(&pieces)?;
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
        let tables = pieces.iter().map(ArcLengthTable::new).collect();
        let b = Self {
            pieces,
            cumulative,
            tables,
        };
        let area = b.signed_area();
        if !(area > 0.0) {
            return Err(if area < 0.0 {
                GeometryError::Clockwise { signed_area: area }
            } else {
                GeometryError::Degenerate
            });
        }
        let min_length = 1e-12 * acc;
        if let Some(i) = reflex_joint(&b.pieces, min_length) {
            return Err(GeometryError::NonConvex {
                vertex: (i + 1) % b.pieces.len(),
            });
        }
        let turns = validate::windings(&b.pieces, min_length);
        if (turns - 1.0).abs() > 1e-6 {
            return Err(GeometryError::SelfIntersecting {
                turns: turns.round() as i64,
            });
        }
        Ok(b)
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
        let piece = &self.pieces[i];
        let s = s - self.cumulative[i];
        let u = match &self.tables[i] {
            Some(table) => table.param_at_length(piece, s),
            None => piece.param_at_length(s),
        };
        (i, u)
    }

    /// Arc length from the start of piece `i` to its local parameter `u`.
    fn length_in_piece(&self, i: usize, u: f64) -> f64 {
        let piece = &self.pieces[i];
        match &self.tables[i] {
            Some(table) => table.length_to(piece, u),
            None => piece.length_to(u),
        }
    }

    /// The boundary parameter t of piece `i`'s local parameter `u`.
    pub fn param_of_piece(&self, i: usize, u: f64) -> f64 {
        ((self.cumulative[i] + self.length_in_piece(i, u)) / self.perimeter()).rem_euclid(1.0)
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
                best = (self.param_of_piece(i, u), d);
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
            tables: self.tables.clone(),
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
                        let t = self.param_of_piece(i, u);
                        best = (t, q, v);
                    }
                }
            }
        }
        (best.0, best.1)
    }

    /// Whether `p` lies in the region the boundary encloses (boundary included, with the
    /// area tolerance `tol` in m²): on the inner side of every straight piece, and for every
    /// arc inside its ellipse or on the inner side of its chord.
    pub fn contains(&self, p: Vector2<f64>, tol: f64) -> bool {
        self.pieces.iter().all(|piece| match *piece {
            Piece::Segment { a, b } => cross(b - a, p - a) >= -tol,
            Piece::Arc {
                semi_a,
                semi_b,
                u0,
                u1,
                ..
            } => {
                let (centre, ea, eb) = piece.ellipse_axes().expect("an arc");
                let d = p - centre;
                let (x, y) = (d.dot(&ea) / semi_a, d.dot(&eb) / semi_b);
                let in_ellipse = (x / semi_a).powi(2) + (y / semi_b).powi(2) <= 1.0 + 1e-12;
                let full = u1 - u0 >= std::f64::consts::TAU - 1e-12;
                in_ellipse
                    || (!full
                        && cross(piece.point(u1) - piece.point(u0), p - piece.point(u0)) >= -tol)
            }
        })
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
}
