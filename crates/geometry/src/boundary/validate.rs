//! What makes a list of pieces a boundary: finite pieces, arcs with positive semi-axes and a
//! parameter range in `(0, 2π]`, a counter-clockwise orientation, no reflex joint, and one
//! winding (the tangent turns by exactly 2π).

use super::Piece;
use crate::math::cross;
use crate::GeometryError;
use graspless_core_types::{ensure_finite, Positive};
use std::f64::consts::TAU;

/// A joint whose tangent turns clockwise by more than this (rad) is reflex.
pub(crate) const REFLEX_TOLERANCE: f64 = 1e-9;

/// Checks every piece on its own: finite values, positive semi-axes, `0 < u1 − u0 ≤ 2π`
/// (an arc winding many times would make every quadrature loop over its range).
pub(super) fn check_pieces(pieces: &[Piece]) -> Result<(), GeometryError> {
    for (i, p) in pieces.iter().enumerate() {
        match *p {
            Piece::Segment { a, b } => {
                for v in [a.x, a.y, b.x, b.y] {
                    ensure_finite("segment end", v)?;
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
                for v in [centre.x, centre.y, rotation, u0, u1] {
                    ensure_finite("arc parameter", v)?;
                }
                Positive::named("arc semi-axis a", semi_a)?;
                Positive::named("arc semi-axis b", semi_b)?;
                let sweep = u1 - u0;
                if !(sweep > 0.0 && sweep <= TAU * (1.0 + 1e-12)) {
                    return Err(GeometryError::ArcRange { piece: i, u0, u1 });
                }
            }
        }
    }
    Ok(())
}

/// The turn of the tangent from the end of `p` to the start of `q` (rad, in (−π, π]).
fn joint_turn(p: &Piece, q: &Piece) -> f64 {
    let t_out = p.derivative(p.range().1);
    let t_in = q.derivative(q.range().0);
    cross(t_out, t_in).atan2(t_out.dot(&t_in))
}

/// The turn of the tangent along one piece (rad, in [0, 2π]).
fn piece_turn(p: &Piece) -> f64 {
    let (u0, u1) = p.range();
    if p.is_straight() {
        0.0
    } else if u1 - u0 >= TAU * (1.0 - 1e-12) {
        TAU
    } else {
        let (a, b) = (p.derivative(u0), p.derivative(u1));
        cross(a, b).atan2(a.dot(&b)).rem_euclid(TAU)
    }
}

/// The pieces with a length above `min_length` (joints are taken between them).
fn visible(pieces: &[Piece], min_length: f64) -> Vec<&Piece> {
    pieces.iter().filter(|p| p.length() > min_length).collect()
}

/// The index (among `pieces`) of the first piece whose end turns clockwise into the next
/// one, if any: the outline is not convex there.
pub(crate) fn reflex_joint(pieces: &[Piece], min_length: f64) -> Option<usize> {
    let v = visible(pieces, min_length);
    let n = v.len();
    (0..n)
        .find(|&i| joint_turn(v[i], v[(i + 1) % n]) < -REFLEX_TOLERANCE)
        .and_then(|i| pieces.iter().position(|p| std::ptr::eq(p, v[i])))
}

/// The total turn of the tangent around the boundary divided by 2π (1 for a simple convex
/// outline).
pub(super) fn windings(pieces: &[Piece], min_length: f64) -> f64 {
    let v = visible(pieces, min_length);
    let n = v.len();
    let total: f64 = (0..n)
        .map(|i| piece_turn(v[i]) + joint_turn(v[i], v[(i + 1) % n]))
        .sum();
    total / TAU
}
