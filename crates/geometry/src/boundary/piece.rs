//! One boundary piece: a straight segment or an elliptic (circular) arc, with its local
//! parameter, arc length, axes and nearest point.

use crate::quadrature::gauss16;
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
                // Ellipse: sample, then Newton on (γ − p) · γ' = 0 from the best sample.
                let h = (u1 - u0) / NEAREST_SAMPLES as f64;
                let mut best = (u0, f64::INFINITY);
                for k in 0..=NEAREST_SAMPLES {
                    let u = u0 + h * k as f64;
                    let d = (self.point(u) - p).norm();
                    if d < best.1 {
                        best = (u, d);
                    }
                }
                let u = self.refine_nearest(p, centre, best.0);
                let d = (self.point(u) - p).norm();
                if d <= best.1 {
                    (u, d)
                } else {
                    best
                }
            }
        }
    }

    /// A second local minimum of the distance from `p` along a non-circular arc, away from
    /// the nearest point `u_star` ([`Piece::nearest`]): `(u, distance)`, or `None` on
    /// segments, circles (one minimum) and arcs with no other. The best other local minimum
    /// of the same samples as [`Piece::nearest`], refined by the same Newton iteration.
    ///
    /// From a point inside an ellipse the distance has at most two local minima (at most
    /// four normals); about a thin ellipse's centre both are the middles of the long sides,
    /// a width apart, and a rule graded toward the nearest point must be graded toward both.
    pub(crate) fn other_nearest(&self, p: Vector2<f64>, u_star: f64) -> Option<(f64, f64)> {
        let Piece::Arc {
            centre,
            semi_a,
            semi_b,
            u0,
            u1,
            ..
        } = *self
        else {
            return None;
        };
        if semi_a == semi_b {
            return None;
        }
        let n = NEAREST_SAMPLES;
        let h = (u1 - u0) / n as f64;
        let full = u1 - u0 >= std::f64::consts::TAU - 1e-12;
        let dist = |u: f64| (self.point(u) - p).norm();
        let samples: [f64; NEAREST_SAMPLES + 1] = std::array::from_fn(|k| dist(u0 + h * k as f64));
        // Parameter distance, on a closed ellipse the shorter way round.
        let gap = |u: f64, v: f64| {
            let d = (u - v).abs();
            if full {
                d.min(std::f64::consts::TAU - d)
            } else {
                d
            }
        };
        let mut best: Option<(f64, f64)> = None;
        for k in 0..n + usize::from(!full) {
            let prev = match k {
                0 if full => samples[n - 1],
                0 => f64::INFINITY,
                k => samples[k - 1],
            };
            let next = samples.get(k + 1).copied().unwrap_or(f64::INFINITY);
            let (u, d) = (u0 + h * k as f64, samples[k]);
            if d <= prev && d <= next && gap(u, u_star) > 1.5 * h && best.is_none_or(|b| d < b.1) {
                best = Some((u, d));
            }
        }
        let u = self.refine_nearest(p, centre, best?.0);
        (gap(u, u_star) > h).then(|| (u, dist(u)))
    }

    /// Newton on `(γ − p) · γ' = 0` from the sample `start` of an arc of the ellipse about
    /// `centre` (`γ'' = −(γ − centre)`), kept inside the sample's bracket (on a closed
    /// ellipse the bracket may straddle `u0 ≡ u1`; the result is wrapped into the range).
    fn refine_nearest(&self, p: Vector2<f64>, centre: Vector2<f64>, start: f64) -> f64 {
        let (u0, u1) = self.range();
        let h = (u1 - u0) / NEAREST_SAMPLES as f64;
        let full = u1 - u0 >= std::f64::consts::TAU - 1e-12;
        let (lo, hi) = if full {
            (start - h, start + h)
        } else {
            ((start - h).max(u0), (start + h).min(u1))
        };
        let mut u = start;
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
        if full {
            u = u0 + (u - u0).rem_euclid(u1 - u0);
        }
        u
    }
}

/// Samples of an elliptic arc's parameter range searched for its nearest point.
const NEAREST_SAMPLES: usize = 32;
