//! A boundary clipped to a half-plane `n · p ≤ d`: pieces split where they cross the line
//! and the gap closed with a chord (the regions of a step density field).

use super::{Boundary, Piece};
use nalgebra::Vector2;

impl Boundary {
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
