//! Coulomb friction of the support on a part moving with a rigid twist
//! (eqs. (4.1)–(4.17)).
//!
//! Every element `dA` at `r` carries a normal load `p(r) dA` (for a part resting on its own
//! weight, `p = ρ g`) and a friction force `−μ p(r) v̂(r) dA` opposite to its velocity
//! `v(r) = v + ω × r`. The net force `F = −μ ∫ p v̂ dA` (4.13) and torque about the centre of
//! mass `T = −μ ∫ r × p v̂ dA` (4.14) are what this module integrates.
//!
//! The integrand is discontinuous at the instantaneous centre of rotation `c`. When `c` is
//! inside or near the part, the integral is taken over fans with their apex at `c`: along a
//! ray from `c` the velocity direction is constant, so the radial integral is done in closed
//! form (the field is linear on each region), and along the boundary a Gauss rule is
//! refined geometrically toward the point nearest to `c` (where the direction turns
//! fastest). When `c` is more than five part radii away (or for a pure translation) the integrand is smooth and a
//! plain fan rule from an interior point is exact to rounding.

use crate::boundary::{cross, Piece};
use crate::density::Region;
use crate::mass::{for_each_fan_ray, piece_intervals};
use crate::quadrature::{gauss12, gauss6, gauss8};
use graspless_core_types::{Twist2, Wrench2};
use nalgebra::Vector2;

/// The centre of rotation is the fan apex while it is within this many part radii of the
/// centre of mass; farther away the smooth rule is used.
const COR_FAN_RANGE: f64 = 5.0;

fn perp(v: Vector2<f64>) -> Vector2<f64> {
    Vector2::new(-v.y, v.x)
}

/// Friction wrench `(F, T)` per unit μ (i.e. `−∫ p v̂ dA`, `−∫ r × p v̂ dA`) over `regions`
/// whose coordinates have the centre of mass at the origin. `scale` is the largest distance
/// from the origin to the part.
pub(crate) fn friction_wrench(regions: &[Region], twist: &Twist2, scale: f64) -> Wrench2 {
    let v = twist.linear();
    let w = twist.omega;
    let vn = v.norm();
    if !(vn.is_finite() && w.is_finite()) {
        return Wrench2::new(f64::NAN, f64::NAN, f64::NAN);
    }
    if vn == 0.0 && w == 0.0 {
        return Wrench2::ZERO;
    }
    // Centre of rotation, if it is within a few part sizes.
    // c = (−vy/ω, vx/ω): where v + ω × c = 0.
    let near_cor = (w != 0.0)
        .then(|| Vector2::new(-v.y / w, v.x / w))
        .filter(|c| c.norm() <= COR_FAN_RANGE * scale);
    match near_cor {
        Some(c) => regions
            .iter()
            .map(|r| cor_fan(r, c, w.signum(), scale))
            .fold(Wrench2::ZERO, |a, b| a + b),
        None => regions
            .iter()
            .map(|r| smooth_fan(r, twist))
            .fold(Wrench2::ZERO, |a, b| a + b),
    }
}

/// The plain fan rule from an interior point, for a centre of rotation far away (or a pure
/// translation): the direction field is smooth over the part. One pass for all three
/// components.
fn smooth_fan(region: &Region, twist: &Twist2) -> Wrench2 {
    let centre = region.boundary.interior_point();
    let rs = gauss8();
    let mut w = Wrench2::ZERO;
    for_each_fan_ray(
        region,
        centre,
        gauss8(),
        std::f64::consts::FRAC_PI_4,
        |d, wz| {
            for (sn, sw) in rs.nodes.iter().zip(&rs.weights) {
                let p = centre + d * *sn;
                let v = twist.point_velocity(p);
                let n = v.norm();
                if n > 0.0 {
                    let k = -(wz * sw * sn * region.value(p)) / n;
                    w += Wrench2::new(v.x * k, v.y * k, cross(p, v) * k);
                }
            }
        },
    );
    w
}

/// The fan from the centre of rotation `c` over one region; `sign` is the sign of ω.
fn cor_fan(region: &Region, c: Vector2<f64>, sign: f64, scale: f64) -> Wrench2 {
    let rho_c = region.value(c);
    let mut f = Vector2::zeros();
    let mut t = 0.0;
    for piece in region.boundary.pieces() {
        let (u_star, h) = piece.nearest(c);
        if piece.is_straight() && h <= 1e-14 * scale {
            // c on the line of a segment and on it: the fan triangle has no area.
            continue;
        }
        let mut add = |u: f64, wt: f64| {
            let d = piece.point(u) - c;
            let dn = d.norm();
            if dn == 0.0 {
                return;
            }
            let jac = cross(d, piece.derivative(u));
            let beta = region.b.dot(&d);
            let m0 = rho_c / 2.0 + beta / 3.0; // ∫ ρ(c + s d) s ds
            let m1 = rho_c / 3.0 + beta / 4.0; // ∫ ρ(c + s d) s² ds
            let uhat = perp(d) * (sign / dn);
            f -= uhat * (jac * m0 * wt);
            // r × û with r = c + s d; d × û = sign |d|.
            t -= (cross(c, uhat) * m0 + sign * dn * m1) * jac * wt;
        };
        for (a, b) in piece_intervals(piece, std::f64::consts::FRAC_PI_8) {
            for (lo, hi, rule) in graded(a, b, u_star, h, piece, scale) {
                let len = hi - lo;
                for (zn, zw) in rule.nodes.iter().zip(&rule.weights) {
                    add(lo + len * zn, zw * len);
                }
            }
        }
    }
    Wrench2::new(f.x, f.y, t)
}

/// Cuts `[a, b]` into intervals graded geometrically toward `u_star` (the parameter nearest
/// to the centre of rotation, at distance `h`), so that each interval sees a smooth
/// direction field.
fn graded(
    a: f64,
    b: f64,
    u_star: f64,
    h: f64,
    piece: &Piece,
    scale: f64,
) -> Vec<(f64, f64, &'static crate::quadrature::GaussRule)> {
    let speed = piece
        .derivative(u_star.clamp(a, b))
        .norm()
        .max(f64::MIN_POSITIVE);
    let len = (b - a) * speed;
    if h >= 0.5 * len {
        return vec![(a, b, gauss12())];
    }
    let delta0 = h.max(1e-10 * scale) / speed;
    let centre = u_star.clamp(a, b);
    let mut cuts = vec![a, b];
    let mut k = delta0;
    while k < (b - a) {
        for s in [centre - k, centre + k] {
            if s > a && s < b {
                cuts.push(s);
            }
        }
        k *= 2.5;
    }
    if centre > a && centre < b {
        cuts.push(centre);
    }
    cuts.sort_by(f64::total_cmp);
    cuts.dedup();
    cuts.windows(2)
        .filter(|w| w[1] > w[0])
        .map(|w| (w[0], w[1], gauss6()))
        .collect()
}
