//! Mass properties and area quadrature (appendix A, eqs. (A.1)–(A.14)).
//!
//! Integrals over a convex region are taken as fans from an interior point (see
//! [`crate::quadrature`]): Gauss–Legendre in the radial coordinate `s` and along each
//! boundary piece. Polynomial integrands over straight-edged regions are integrated exactly
//! (up to degree 13); on arcs the rule converges exponentially (pieces are cut to at most
//! π/8 of angle).

use crate::density::Region;
use crate::math::cross;
use crate::quadrature::{gauss8, GaussRule};
use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

/// Mass, centre of mass and moment of inertia about the centre of mass.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MassProperties {
    /// Mass (kg), eq. (A.1).
    pub mass: f64,
    /// Centre of mass in the part file's frame (m), eq. (A.2).
    pub com: Vector2<f64>,
    /// Moment of inertia about the centre of mass (kg·m²), eq. (A.6).
    pub inertia: f64,
}

/// Visits the boundary nodes of the fan from `centre`: for each Gauss node of rule `rz` on
/// each piece (arcs cut to at most `max_angle`), calls `f(d, w)` with `d = γ(z) − centre`
/// and `w` the node's weight times the Jacobian `d × γ'(z)`, so that
/// `∫ g dA = Σ w ∫₀¹ g(centre + s d) s ds`.
pub(crate) fn for_each_fan_ray(
    region: &Region,
    centre: Vector2<f64>,
    rz: &GaussRule,
    max_angle: f64,
    mut f: impl FnMut(Vector2<f64>, f64),
) {
    for piece in region.boundary.pieces() {
        for (a, b) in piece.intervals(max_angle) {
            let h = b - a;
            for (zn, zw) in rz.nodes.iter().zip(&rz.weights) {
                let u = a + h * zn;
                let d = piece.point(u) - centre;
                let jac = cross(d, piece.derivative(u));
                if jac != 0.0 {
                    f(d, zw * h * jac);
                }
            }
        }
    }
}

/// ∫ f(p) ρ(p) dA over `region` by the fan from `centre`, with radial rule `rs` and
/// boundary rule `rz`.
pub fn fan_integrate(
    region: &Region,
    centre: Vector2<f64>,
    rs: &GaussRule,
    rz: &GaussRule,
    mut f: impl FnMut(Vector2<f64>) -> f64,
) -> f64 {
    let mut total = 0.0;
    for_each_fan_ray(region, centre, rz, std::f64::consts::FRAC_PI_8, |d, w| {
        let mut inner = 0.0;
        for (sn, sw) in rs.nodes.iter().zip(&rs.weights) {
            let p = centre + d * *sn;
            inner += sw * f(p) * region.value(p) * sn;
        }
        total += w * inner;
    });
    total
}

/// ∫ f ρ dA over several regions, each from its own interior point.
pub fn integrate_regions(regions: &[Region], mut f: impl FnMut(Vector2<f64>) -> f64) -> f64 {
    regions
        .iter()
        .map(|r| {
            let c = r.boundary.interior_point();
            fan_integrate(r, c, gauss8(), gauss8(), &mut f)
        })
        .sum()
}

/// The zeroth and first moments `[∫ ρ dA, ∫ x ρ dA, ∫ y ρ dA]` over several regions in one
/// pass: the same numbers, bit for bit, as three calls of [`integrate_regions`] with `1`,
/// `x` and `y` (the same nodes, products and sums in the same order).
pub(crate) fn moments(regions: &[Region]) -> [f64; 3] {
    moments_and_second(regions).0
}

/// `∫ ρ (1, x, y, x², x y, y²) dA` over `regions` in one pass of the fan rule of
/// [`integrate_regions`] (the same nodes and weights; unlike [`moments`], not bit for bit
/// the same sums: the platform motion's pull needs the second moments too).
pub(crate) fn second_moments(regions: &[Region]) -> [f64; 6] {
    moments_and_second(regions).1
}

/// [`moments`] and [`second_moments`] from one walk over the fan rule's nodes (each with its
/// own sums, so both keep their bits): what a pull needs of the cells beyond a line, whose
/// nodes are not kept.
pub(crate) fn moments_and_second(regions: &[Region]) -> ([f64; 3], [f64; 6]) {
    let rs = gauss8();
    let mut m = [0.0; 6];
    let per_region: Vec<[f64; 3]> = regions
        .iter()
        .map(|r| {
            let centre = r.boundary.interior_point();
            let mut total = [0.0; 3];
            for_each_fan_ray(r, centre, gauss8(), std::f64::consts::FRAC_PI_8, |d, w| {
                let mut inner = [0.0; 3];
                for (sn, sw) in rs.nodes.iter().zip(&rs.weights) {
                    let p = centre + d * *sn;
                    let rho = r.value(p);
                    // `sw * 1.0 * ρ * sn` in `fan_integrate`: the factor 1 is exact.
                    inner[0] += sw * rho * sn;
                    inner[1] += sw * p.x * rho * sn;
                    inner[2] += sw * p.y * rho * sn;
                    let k = w * sw * sn * rho;
                    let (kx, ky) = (k * p.x, k * p.y);
                    m[0] += k;
                    m[1] += kx;
                    m[2] += ky;
                    m[3] += kx * p.x;
                    m[4] += kx * p.y;
                    m[5] += ky * p.y;
                }
                for (t, i) in total.iter_mut().zip(inner) {
                    *t += w * i;
                }
            });
            total
        })
        .collect();
    (
        std::array::from_fn(|k| per_region.iter().map(|m| m[k]).sum()),
        m,
    )
}

/// Mass properties of a part made of `regions` (file coordinates).
pub fn mass_properties(regions: &[Region]) -> MassProperties {
    let mass = integrate_regions(regions, |_| 1.0);
    let mx = integrate_regions(regions, |p| p.x);
    let my = integrate_regions(regions, |p| p.y);
    let com = Vector2::new(mx, my) / mass;
    let inertia = integrate_regions(regions, |p| (p - com).norm_squared());
    MassProperties { mass, com, inertia }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Part;

    /// One pass gives the three integrals' exact bits (a step part: two regions).
    #[test]
    fn moments_equal_three_integrals() {
        let part = Part::from_json_str(
            r#"{"polygon": [[0,0],[0.072,0],[0.072,0.042],[0,0.042]], "areal_density": {"step": {"normal": [1, 0.3], "offset": 0.036, "below": 27, "above": 54}}}"#,
        )
        .unwrap();
        let regions = part.regions();
        assert_eq!(regions.len(), 2);
        let three = [
            integrate_regions(regions, |_| 1.0),
            integrate_regions(regions, |p| p.x),
            integrate_regions(regions, |p| p.y),
        ];
        assert_eq!(moments(regions), three);
        assert!((three[0] - part.mass()).abs() < 1e-12 && three[1].abs() < 1e-14);
    }

    /// The second moments `moments_and_second` sums beside the first: the bits of the
    /// walk of their own it replaced (kept here as the reference), on a step part (two
    /// regions) and a disk (arcs).
    #[test]
    fn second_moments_keep_their_bits() {
        fn alone(regions: &[Region]) -> [f64; 6] {
            let rs = gauss8();
            let mut m = [0.0; 6];
            for r in regions {
                let c = r.boundary.interior_point();
                for_each_fan_ray(r, c, gauss8(), std::f64::consts::FRAC_PI_8, |d, w| {
                    for (sn, sw) in rs.nodes.iter().zip(&rs.weights) {
                        let p = c + d * *sn;
                        let k = w * sw * sn * r.value(p);
                        let (kx, ky) = (k * p.x, k * p.y);
                        m[0] += k;
                        m[1] += kx;
                        m[2] += ky;
                        m[3] += kx * p.x;
                        m[4] += kx * p.y;
                        m[5] += ky * p.y;
                    }
                });
            }
            m
        }
        let step = Part::from_json_str(
            r#"{"polygon": [[0,0],[0.072,0],[0.072,0.042],[0,0.042]], "areal_density": {"step": {"normal": [1, 0.3], "offset": 0.036, "below": 27, "above": 54}}}"#,
        )
        .unwrap();
        let disk = Part::disk(0.04, 20.0).unwrap();
        for part in [&step, &disk] {
            let (first, second) = moments_and_second(part.regions());
            assert_eq!(second, alone(part.regions()));
            assert_eq!(second, second_moments(part.regions()));
            assert_eq!(first, moments(part.regions()));
            assert!(second[3] > 0.0 && second[5] > 0.0);
        }
    }
}
