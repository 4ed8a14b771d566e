//! Two-point contact of a part with two pushing fingers: the virtual fence (§3.2.2,
//! eqs. (3.7)–(3.11)).
//!
//! The agent frame `XOY` sits at finger tip `A₁`; finger `A₂` is at `(x_a2, y_a2)` with
//! `x_a2 > 0`; both push along `+Y`. Finger `A₁` touches the part at `P = γ(t_p)`, `A₂` at
//! `Q = γ(t_q)` with `|PQ| = |A₁A₂|` (3.8). The part's pose in the agent frame follows from
//! (3.9)–(3.10); its centre of mass gives the depth `r_d = y_o` and width `r_w = x_o`.
//! Local minima of the depth over complete pushes (3.11) are the equilibrium orientations,
//! and `PQ` is their virtual stable edge.

use crate::boundary::{Boundary, Piece};
use crate::math::cross;
use crate::part::Part;
use crate::GeometryError;
use graspless_core_types::{angle::wrap_pi, ensure_length, Pose2};
use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

/// The relative position of finger `A₂` in the agent frame.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FingerSpacing {
    /// x of `A₂` (m, > 0).
    pub x_a2: f64,
    /// y of `A₂` (m).
    pub y_a2: f64,
}

impl FingerSpacing {
    /// Validates `x_a2 > 0` and finite values of at most
    /// [`graspless_core_types::MAX_LENGTH`].
    pub fn new(x_a2: f64, y_a2: f64) -> Result<Self, GeometryError> {
        ensure_length("x_a2", x_a2)?;
        ensure_length("y_a2", y_a2)?;
        if x_a2 <= 0.0 {
            return Err(GeometryError::InvalidSpacing(format!(
                "x_a2 must be positive (A2 right of A1), got {x_a2}"
            )));
        }
        Ok(Self { x_a2, y_a2 })
    }

    /// `|A₁A₂|`, the right-hand side of eq. (3.8).
    pub fn distance(&self) -> f64 {
        self.x_a2.hypot(self.y_a2)
    }
}

/// One two-point contact configuration.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TwoPointContact {
    /// Parameter of `P` (finger `A₁`).
    pub t_p: f64,
    /// Parameter of `Q` (finger `A₂`), from eq. (3.8).
    pub t_q: f64,
    /// `P` in the body frame.
    pub p: Vector2<f64>,
    /// `Q` in the body frame.
    pub q: Vector2<f64>,
    /// The part's pose `(x_o, y_o, θ_o)` in the agent frame, eqs. (3.9)–(3.10).
    pub pose: Pose2,
    /// Depth `r_d = y_o`.
    pub depth: f64,
    /// Width `r_w = x_o`.
    pub width: f64,
    /// Whether the complete-push conditions (3.11) hold.
    pub complete: bool,
}

/// An equilibrium orientation: a local minimum of depth over complete pushes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Equilibrium {
    /// The contact at the minimum.
    pub contact: TwoPointContact,
    /// The virtual stable edge `PQ` (body frame).
    pub virtual_edge: [Vector2<f64>; 2],
}

/// Parameter `t_q` of the second contact point for `t_p`: the first boundary point after
/// `P` (counter-clockwise) at distance `|A₁A₂|` (eq. (3.8)), or `None` if the part is too
/// small for the spacing.
///
/// The crossings of the circle of radius `|A₁A₂|` about `P` with segments and circular arcs
/// are found in closed form; with elliptic arcs by a scan of the arc's own parameter with
/// bisection.
pub fn second_contact(boundary: &Boundary, t_p: f64, spacing: &FingerSpacing) -> Option<f64> {
    let p = boundary.point(t_p);
    let target = spacing.distance();
    let mut best: Option<f64> = None; // smallest Δt = (t − t_p) mod 1
    for (i, piece) in boundary.pieces().iter().enumerate() {
        for u in circle_crossings(piece, p, target) {
            let t = boundary.param_of_piece(i, u);
            let dt = (t - t_p).rem_euclid(1.0);
            if dt > 1e-12 && dt < 1.0 - 1e-12 && best.is_none_or(|b| dt < b) {
                best = Some(dt);
            }
        }
    }
    best.map(|dt| (t_p + dt).rem_euclid(1.0))
}

/// Local parameters where `piece` meets the circle of radius `r` about `p`: in closed form for
/// segments and circular arcs, by a scan of the arc's own parameter for elliptic arcs.
fn circle_crossings(piece: &Piece, p: Vector2<f64>, r: f64) -> Vec<f64> {
    match *piece {
        Piece::Segment { a, b } => {
            // |a + u e − p|² = r²
            let e = b - a;
            let w = a - p;
            let (qa, qb, qc) = (e.norm_squared(), 2.0 * e.dot(&w), w.norm_squared() - r * r);
            let disc = qb * qb - 4.0 * qa * qc;
            if qa == 0.0 || disc < 0.0 {
                return Vec::new();
            }
            let sq = disc.sqrt();
            [(-qb - sq) / (2.0 * qa), (-qb + sq) / (2.0 * qa)]
                .into_iter()
                .filter(|u| (0.0..=1.0).contains(u))
                .collect()
        }
        Piece::Arc {
            centre,
            semi_a,
            semi_b,
            rotation,
            ..
        } if semi_a == semi_b => {
            // Two circles: centres `centre` (radius R) and `p` (radius r).
            let d = p - centre;
            let dist = d.norm();
            let big = semi_a;
            if dist == 0.0 || dist > big + r || dist < (big - r).abs() {
                return Vec::new();
            }
            let cos_half =
                ((big * big + dist * dist - r * r) / (2.0 * big * dist)).clamp(-1.0, 1.0);
            let half = cos_half.acos();
            let base = d.y.atan2(d.x) - rotation;
            [base - half, base + half]
                .into_iter()
                .filter_map(|ang| piece.arc_param(ang))
                .collect()
        }
        Piece::Arc { u0, u1, .. } => {
            // An elliptic arc: the sign changes of |γ(u) − p|² − r² over 1024 samples of the
            // arc's own parameter (γ(u) = c + e_a cos u + e_b sin u, the samples' cos and
            // sin by rotation, against an arc-length inversion per point in t), each
            // bisected on the exact γ to the last bit.
            let Some((c, ea, eb)) = piece.ellipse_axes() else {
                return Vec::new();
            };
            let g = |u: f64| (piece.point(u) - p).norm_squared() - r * r;
            let n = 1024;
            let (sh, ch) = ((u1 - u0) / n as f64).sin_cos();
            let (mut sk, mut ck) = u0.sin_cos();
            let mut out = Vec::new();
            let (mut ua, mut ga) = (u0, g(u0));
            if ga == 0.0 {
                out.push(u0);
            }
            for k in 1..=n {
                let ub = u0 + (u1 - u0) * k as f64 / n as f64;
                (sk, ck) = (sk * ch + ck * sh, ck * ch - sk * sh);
                let gb = if k == n {
                    g(ub)
                } else {
                    (c + ea * ck + eb * sk - p).norm_squared() - r * r
                };
                if gb == 0.0 {
                    out.push(ub);
                } else if ga != 0.0 && (ga < 0.0) != (gb < 0.0) {
                    let (mut lo, mut hi) = (ua, ub);
                    for _ in 0..60 {
                        let mid = 0.5 * (lo + hi);
                        if (g(mid) < 0.0) == (ga < 0.0) {
                            lo = mid;
                        } else {
                            hi = mid;
                        }
                    }
                    out.push(0.5 * (lo + hi));
                }
                (ua, ga) = (ub, gb);
            }
            out
        }
    }
}

/// The contact configuration for finger `A₁` at `t_p` (eqs. (3.7)–(3.11)).
pub fn contact_at(
    boundary: &Boundary,
    t_p: f64,
    spacing: &FingerSpacing,
) -> Option<TwoPointContact> {
    if !t_p.is_finite() {
        return None;
    }
    let t_p = t_p.rem_euclid(1.0);
    let t_q = second_contact(boundary, t_p, spacing)?;
    let bp = boundary.at(t_p);
    let bq = boundary.at(t_q);
    let (p, q) = (bp.point, bq.point);
    let beta = (q - p).y.atan2((q - p).x);
    let alpha = spacing.y_a2.atan2(spacing.x_a2);
    let theta = wrap_pi(alpha - beta); // (3.9)
    let (s, c) = theta.sin_cos();
    let rot = |v: Vector2<f64>| Vector2::new(c * v.x - s * v.y, s * v.x + c * v.y);
    let o = rot(-p); // (3.10)
                     // (3.11b): the contact tangents, seen in the agent frame, have slopes of opposite sign,
                     // i.e. the part's boundary is trapped in the V the two contacts form. We evaluate the
                     // one-sided tangents that face the other finger (left tangent at P points back along
                     // −t, right tangent at Q forward along +t).
    let tp = rot(boundary.at(t_p - 1e-9).tangent);
    let tq = rot(boundary.at(t_q + 1e-9).tangent);
    let slope_sign = |t: Vector2<f64>| t.y * t.x.signum();
    let trapped = slope_sign(tp) * slope_sign(tq) < 0.0 && tp.y < 0.0 && tq.y > 0.0;
    let complete = o.x > 0.0 && o.x < spacing.x_a2 && trapped;
    Some(TwoPointContact {
        t_p,
        t_q,
        p,
        q,
        pose: Pose2::new(o.x, o.y, theta),
        depth: o.y,
        width: o.x,
        complete,
    })
}

/// The two-point contact at a given orientation: the part's pose `(x_o, y_o, theta)` in the
/// agent frame when it is turned by `theta` and both fingers, moving along `+Y`, touch it.
///
/// [`contact_at`] parametrises the contacts by `t_p` and takes for `Q` the first crossing of
/// the circle (3.8) after `P`; where that circle crosses the boundary four times the chosen
/// `Q` jumps and a range of orientations has no `t_p`. This construction is by orientation
/// instead: with the part turned by `theta`, its lower envelope `f(x)` (the first contact of
/// a finger moving up at `x`, geometry's [`crate::query::cast_finger`]) is convex, so
/// `f(u) − f(u + x_a2) + y_a2` falls monotonically in `u` and its root (bisection) puts
/// `A₁` at `u` and `A₂` at `u + x_a2` in contact at the same travel. `None` when the part
/// is narrower than the spacing at this orientation or no root exists (one finger always
/// touches first). Accuracy: that of the cast, about 1e-6 of the part's radius.
pub fn contact_at_orientation(part: &Part, spacing: &FingerSpacing, theta: f64) -> Option<Pose2> {
    if !theta.is_finite() {
        return None;
    }
    let r = part.radius();
    let body = Pose2::new(0.0, 0.0, theta);
    let b = part.boundary();
    let (mut xmin, mut xmax) = (f64::INFINITY, f64::NEG_INFINITY);
    for k in 0..512 {
        let x = body.transform_point(b.point(k as f64 / 512.0)).x;
        xmin = xmin.min(x);
        xmax = xmax.max(x);
    }
    let d = spacing.x_a2;
    if xmax - xmin <= d {
        return None;
    }
    let depth = 4.0 * r + spacing.y_a2.abs();
    let up = Vector2::new(0.0, 1.0);
    let hit = |x: f64, y0: f64| {
        crate::query::cast_finger(part, &body, Vector2::new(x, y0), up, 0.0, 4.0 * depth)
            .map(|h| h.distance)
    };
    // g(u) = h₁(u) − h₂(u): > 0 where A₂ touches first (move right), < 0 where A₁ does.
    let g = |u: f64| -> Option<(f64, f64)> {
        let h1 = hit(u, -depth);
        let h2 = hit(u + d, -depth + spacing.y_a2);
        match (h1, h2) {
            (Some(a), Some(c)) => Some((a - c, a)),
            (None, Some(_)) => Some((f64::INFINITY, 0.0)),
            (Some(_), None) => Some((f64::NEG_INFINITY, 0.0)),
            (None, None) => None,
        }
    };
    let margin = 1e-3 * r;
    let (mut lo, mut hi) = (xmin - margin, xmax - d + margin);
    let (glo, _) = g(lo)?;
    let (ghi, _) = g(hi)?;
    if !(glo > 0.0 && ghi < 0.0) {
        return None;
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        let (gm, _) = g(mid)?;
        if gm > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo < 1e-13 * r {
            break;
        }
    }
    let u = 0.5 * (lo + hi);
    let (gu, h1) = g(u)?;
    if !gu.is_finite() || gu.abs() > 1e-6 * r {
        return None;
    }
    // A₁ touches at (u, −depth + h₁); the agent frame has its origin there.
    Some(Pose2::new(-u, depth - h1, theta))
}

/// The depth function sampled at `n` contact parameters (`None` where no contact exists).
pub fn depth_function(
    boundary: &Boundary,
    spacing: &FingerSpacing,
    n: usize,
) -> Vec<Option<TwoPointContact>> {
    (0..n)
        .map(|k| contact_at(boundary, k as f64 / n as f64, spacing))
        .collect()
}

/// Every equilibrium orientation of `part` for the spacing: local minima of the depth
/// function `r_d(t_p)` (refined by golden-section search) at which the push is complete.
///
/// The minimum is taken of the depth function itself, not of its restriction to complete
/// pushes: an end of a complete-push interval where the depth keeps falling is not an
/// equilibrium (the part would keep turning).
pub fn equilibria(part: &Part, spacing: &FingerSpacing) -> Vec<Equilibrium> {
    let b = part.boundary();
    let n = 2048;
    let samples = depth_function(b, spacing, n);
    let depth = |t: f64| contact_at(b, t, spacing).map_or(f64::INFINITY, |c| c.depth);
    let mut out: Vec<Equilibrium> = Vec::new();
    for k in 0..n {
        let get = |i: usize| samples[i % n].map_or(f64::INFINITY, |c| c.depth);
        let (dm, d0, dp) = (get(k + n - 1), get(k), get(k + 1));
        if !(d0.is_finite() && d0 <= dm && d0 < dp) {
            continue;
        }
        let h = 1.0 / n as f64;
        let (mut lo, mut hi) = (k as f64 * h - h, k as f64 * h + h);
        let g = 0.5 * (5f64.sqrt() - 1.0);
        for _ in 0..100 {
            let m1 = hi - g * (hi - lo);
            let m2 = lo + g * (hi - lo);
            if depth(m1) < depth(m2) {
                hi = m2;
            } else {
                lo = m1;
            }
        }
        let t = 0.5 * (lo + hi);
        // Refuse minima that sit on a jump of the depth function (where the second contact
        // jumps to another stretch of boundary): a true minimum has no lower neighbour.
        let is_min = [1e-7, 1e-6, 1e-5, 1e-4]
            .iter()
            .all(|&e| depth(t - e) >= depth(t) - 1e-13 && depth(t + e) >= depth(t) - 1e-13);
        if !is_min {
            continue;
        }
        if let Some(c) = contact_at(b, t, spacing).filter(|c| c.complete) {
            // A minimum sitting on a flat stretch shows up at several samples: keep one.
            let dup = out.iter().any(|e| {
                (wrap_pi(e.contact.pose.theta - c.pose.theta)).abs() < 1e-6
                    && (e.contact.depth - c.depth).abs() < 1e-9
            });
            if !dup {
                out.push(Equilibrium {
                    contact: c,
                    virtual_edge: [c.p, c.q],
                });
            }
        }
    }
    out
}

/// Whether `p` lies on the inner side of every straight piece (a quick sanity test used by
/// the tests; curved pieces are not checked).
pub fn inside_straight_pieces(boundary: &Boundary, p: Vector2<f64>) -> bool {
    boundary.pieces().iter().all(|piece| match *piece {
        Piece::Segment { a, b } => cross(b - a, p - a) >= 0.0,
        _ => true,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The scan-and-bisect form of [`second_contact`] for any boundary: the test oracle.
    fn second_contact_scan(boundary: &Boundary, t_p: f64, target: f64) -> Option<f64> {
        let p = boundary.point(t_p);
        let dist = |dt: f64| (boundary.point(t_p + dt) - p).norm() - target;
        let n = 1024;
        let mut prev = 0.0;
        for k in 1..n {
            let dt = k as f64 / n as f64;
            if dist(dt) >= 0.0 {
                let (mut lo, mut hi) = (prev, dt);
                for _ in 0..60 {
                    let mid = 0.5 * (lo + hi);
                    if dist(mid) >= 0.0 {
                        hi = mid;
                    } else {
                        lo = mid;
                    }
                }
                return Some((t_p + 0.5 * (lo + hi)).rem_euclid(1.0));
            }
            prev = dt;
        }
        None
    }

    /// The closed-form crossing is at distance |A₁A₂|, nothing before it along the boundary
    /// reaches that distance (fine scan), and it is never later than the coarse scan's
    /// (which can step over a short excursion above |A₁A₂| near a corner).
    #[test]
    fn closed_form_second_contact_is_the_first_crossing() {
        for text in [
            r#"{"polygon": [[0,0],[0.05,0],[0,0.1]], "areal_density": 1}"#,
            r#"{"polygon": [[0,0],[0.08,0],[0.08,0.05],[0,0.05]], "arcs": [{"edge": 1, "radius": 0.03}], "areal_density": 1}"#,
            r#"{"disk": {"radius": 0.04}, "areal_density": 1}"#,
            r#"{"ellipse": {"a": 0.05, "b": 0.03, "rotation": 0.4}, "areal_density": 1}"#,
        ] {
            let part = Part::from_json_str(text).unwrap();
            let b = part.boundary();
            let sp = FingerSpacing::new(0.05, 0.01).unwrap();
            let target = sp.distance();
            for k in 0..200 {
                let t = k as f64 / 200.0;
                let p = b.point(t);
                let a = second_contact(b, t, &sp);
                let s = second_contact_scan(b, t, target);
                assert_eq!(a.is_some(), s.is_some(), "{text}: t = {t}");
                let (Some(a), Some(s)) = (a, s) else { continue };
                let da = (a - t).rem_euclid(1.0);
                let ds = (s - t).rem_euclid(1.0);
                assert!(((b.point(a) - p).norm() - target).abs() < 1e-12);
                assert!(da <= ds + 1e-9, "{text}: t = {t}: {a} after the scan's {s}");
                for m in 1..2000 {
                    let q = b.point(t + da * m as f64 / 2000.0);
                    assert!((q - p).norm() < target + 1e-12, "{text}: t = {t}");
                }
            }
        }
    }
}
