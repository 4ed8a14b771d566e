//! The arc length of an elliptic arc, tabulated once per boundary: `Boundary::point(t)` on an
//! ellipse inverts the arc length, and doing that by quadrature over the whole arc on every
//! call made the virtual fence's contact scans (thousands of points per contact) take minutes.
//!
//! The arc's parameter range is cut into the same equal panels of at most π/8 that
//! [`Piece::length_to`] integrates over, with the length at each panel end; a length within a
//! panel is the panel's start plus one 16-point Gauss rule, and its inverse is Newton's method
//! on that (both one panel's work instead of the whole arc's). Segments and circular arcs need
//! no table (their length is linear in the parameter).

use super::Piece;
use crate::quadrature::gauss16;
use std::f64::consts::PI;

/// Panel ends `u_k` and the arc length `s_k` from the arc's start to each.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct ArcLengthTable {
    u: Vec<f64>,
    s: Vec<f64>,
}

fn speed(piece: &Piece, u: f64) -> f64 {
    piece.derivative(u).norm()
}

impl ArcLengthTable {
    /// The table of an elliptic (non-circular) arc; `None` for anything else.
    pub(crate) fn new(piece: &Piece) -> Option<Self> {
        let Piece::Arc {
            semi_a,
            semi_b,
            u0,
            u1,
            ..
        } = *piece
        else {
            return None;
        };
        if semi_a == semi_b {
            return None;
        }
        // The panels of `Piece::length_to(u1)`, so that the total is `Piece::length()`.
        let n = (((u1 - u0).abs() / (PI / 8.0)).ceil() as usize).max(1);
        let h = (u1 - u0) / n as f64;
        let mut u = Vec::with_capacity(n + 1);
        let mut s = Vec::with_capacity(n + 1);
        let mut acc = 0.0;
        for k in 0..=n {
            let a = u0 + h * k as f64;
            u.push(a);
            s.push(acc);
            if k < n {
                acc += gauss16().integrate(a, a + h, |w| speed(piece, w));
            }
        }
        Some(Self { u, s })
    }

    /// Arc length from the arc's start to parameter `u` (clamped to the arc).
    pub(crate) fn length_to(&self, piece: &Piece, u: f64) -> f64 {
        let last = self.u.len() - 1;
        let u = u.clamp(self.u[0], self.u[last]);
        let k = self.u[1..last].partition_point(|&b| b <= u);
        self.s[k] + gauss16().integrate(self.u[k], u, |w| speed(piece, w))
    }

    /// The parameter at arc length `s` from the arc's start (clamped to the arc).
    pub(crate) fn param_at_length(&self, piece: &Piece, s: f64) -> f64 {
        let last = self.s.len() - 1;
        let s = s.clamp(0.0, self.s[last]);
        let k = self.s[1..last].partition_point(|&b| b <= s);
        let (ua, ub) = (self.u[k], self.u[k + 1]);
        let (sa, sb) = (self.s[k], self.s[k + 1]);
        // Newton's method kept inside a bracket [lo, hi] of the root (bisection when a step
        // would leave it: the speed can vary a hundredfold across a thin ellipse's panel).
        let length = |u: f64| sa + gauss16().integrate(ua, u, |w| speed(piece, w));
        let (mut lo, mut hi) = (ua, ub);
        let mut u = if sb > sa {
            ua + (ub - ua) * (s - sa) / (sb - sa)
        } else {
            ua
        };
        for _ in 0..100 {
            let f = length(u) - s;
            if f == 0.0 {
                break;
            }
            if f < 0.0 {
                lo = u;
            } else {
                hi = u;
            }
            let d = speed(piece, u);
            let newton = u - f / d;
            let next = if d > 0.0 && newton > lo && newton < hi {
                newton
            } else {
                0.5 * (lo + hi)
            };
            if (next - u).abs() <= 1e-15 * (1.0 + u.abs()) || hi - lo <= 1e-15 * (1.0 + u.abs()) {
                u = next;
                break;
            }
            u = next;
        }
        u
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector2;

    fn ellipse(a: f64, b: f64, u0: f64, u1: f64) -> Piece {
        Piece::Arc {
            centre: Vector2::new(0.01, -0.02),
            semi_a: a,
            semi_b: b,
            rotation: 0.3,
            u0,
            u1,
        }
    }

    #[test]
    fn agrees_with_the_piece_and_inverts_itself() {
        // Against a fine quadrature (2048 panels): the table and `Piece::length_to` are both
        // exact to 1e-12 on moderate ellipses; on a 100:1 one (its speed varies a
        // hundredfold within 0.01 rad of a panel) both carry the 16-point rule's error, about
        // 1e-5 of the length. The boundary uses the table both ways, so its t ↔ point map is
        // consistent regardless; the inverse is exact to 1e-12 rad everywhere.
        for (piece, accuracy) in [
            (ellipse(0.05, 0.03, 0.0, 2.0 * PI), 1e-12),
            (ellipse(0.2, 0.002, -1.0, 2.5), 5e-5),
            (ellipse(0.01, 0.04, 0.3, 0.9), 1e-12),
        ] {
            let table = ArcLengthTable::new(&piece).unwrap();
            let total = piece.length();
            assert_eq!(table.s[table.s.len() - 1], total);
            let (u0, u1) = piece.range();
            let fine = |u: f64| {
                let h = (u - u0) / 2048.0;
                (0..2048)
                    .map(|k| {
                        let a = u0 + h * k as f64;
                        gauss16().integrate(a, a + h, |w| speed(&piece, w))
                    })
                    .sum::<f64>()
            };
            for k in 0..=200 {
                let u = u0 + (u1 - u0) * k as f64 / 200.0;
                let ours = table.length_to(&piece, u);
                let exact = fine(u);
                let e = (ours - exact).abs() / total;
                assert!(e <= accuracy, "{u}: table {e:e}");
                let e = (piece.length_to(u) - exact).abs() / total;
                assert!(e <= accuracy, "{u}: piece {e:e}");
                let back = table.param_at_length(&piece, ours);
                assert!((back - u).abs() <= 1e-12, "{u} -> {back}");
            }
        }
        assert!(ArcLengthTable::new(&ellipse(0.05, 0.05, 0.0, 1.0)).is_none());
    }
}
