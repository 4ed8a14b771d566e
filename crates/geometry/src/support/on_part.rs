//! What a support does to a part resting on it: the friction load of eqs. (4.13)–(4.17)
//! (force and torque for a rigid twist) and the power it dissipates, and a pressure field
//! over the part. The integrals are fans (see the parent module).

use super::{SupportModel, SupportPressure, COR_FAN_RANGE};
use crate::boundary::Piece;
use crate::density::{Region, ScalarField};
use crate::mass::for_each_fan_ray;
use crate::math::{cross, perp};
use crate::part::Part;
use crate::quadrature::{gauss12, gauss6, gauss8};
use crate::GeometryError;
use graspless_core_types::{Positive, Twist2, Wrench2};
use nalgebra::Vector2;

impl SupportModel {
    /// Support friction on `part` moving with `body_twist` — the velocity of its centre of
    /// mass in body axes and its spin: force in body axes and torque about the centre of
    /// mass. Eqs. (4.13)–(4.17).
    ///
    /// A zero twist gives a zero wrench (static friction is not determined by the twist).
    /// NaN or infinite input gives NaN output.
    pub fn load(&self, part: &Part, body_twist: &Twist2) -> Wrench2 {
        match &self.pressure {
            None => {
                friction_wrench(part.regions(), body_twist, part.radius())
                    * (self.mu.get() * self.gravity)
            }
            Some(p) => friction_wrench(&p.regions, body_twist, part.radius()) * self.mu.get(),
        }
    }

    /// Power dissipated by the support friction for `body_twist` (W, non-negative):
    /// `−(F · v + T ω)`.
    pub fn power(&self, part: &Part, body_twist: &Twist2) -> f64 {
        -self.load(part, body_twist).power(body_twist)
    }
}

impl SupportPressure {
    /// A pressure field given in the part file's coordinates, positive over the part.
    pub fn new(part: &Part, field: &ScalarField) -> Result<Self, GeometryError> {
        let regions: Vec<Region> = field
            .regions(part.file_boundary())?
            .iter()
            .map(|r| r.recentred(part.com()))
            .collect();
        Self::from_regions(regions)
    }

    /// A uniform pressure carrying a total normal load `normal_force` (N).
    pub fn uniform(part: &Part, normal_force: f64) -> Result<Self, GeometryError> {
        let f = Positive::named("normal force", normal_force)?.get();
        let area = part.integrate_area(|_| 1.0);
        Self::new(part, &ScalarField::Uniform(f / area))
    }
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
    cor_fan_with(region, c, sign, scale, |_, _, _, _| {})
}

/// [`cor_fan`], calling `node(d, |d|, area · weight, ∫ ρ(c + s d) ds)` at every node of its
/// graded boundary rule as well (the load's Jacobian sums its own terms on the same nodes).
pub(super) fn cor_fan_with(
    region: &Region,
    c: Vector2<f64>,
    sign: f64,
    scale: f64,
    mut node: impl FnMut(Vector2<f64>, f64, f64, f64),
) -> Wrench2 {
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
            node(d, dn, jac * wt, rho_c + beta / 2.0);
        };
        for (a, b) in piece.intervals(std::f64::consts::FRAC_PI_8) {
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
pub(super) fn graded(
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
