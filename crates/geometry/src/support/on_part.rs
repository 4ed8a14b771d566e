//! What a support does to a part resting on it: the friction load of eqs. (4.13)–(4.17)
//! (force and torque for a rigid twist) and the power it dissipates, and a pressure field
//! over the part. The integrals are fans (see the parent module).

use super::{SupportModel, SupportPressure, COR_FAN_RANGE};
use crate::boundary::Piece;
use crate::density::{FanNodes, Region, ScalarField};
use crate::mass::for_each_fan_ray;
use crate::math::{cross, perp};
use crate::part::Part;
use crate::quadrature::{gauss12, gauss6, gauss8, GaussRule};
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
/// components, over the region's kept nodes ([`smooth_nodes`]).
fn smooth_fan(region: &Region, twist: &Twist2) -> Wrench2 {
    let (vx, vy, om) = (twist.vx, twist.vy, twist.omega);
    let (mut fx, mut fy, mut t) = (0.0, 0.0, 0.0);
    smooth_nodes(region, |p, q| {
        // v + ω × p, as `Twist2::point_velocity`.
        let v = Vector2::new(vx - om * p.y, vy + om * p.x);
        let n = v.norm();
        if n > 0.0 {
            let k = -q / n;
            fx += v.x * k;
            fy += v.y * k;
            t += cross(p, v) * k;
        }
    });
    Wrench2::new(fx, fy, t)
}

/// Visits the nodes of the smooth fan rule over `region` — 8 × 8 Gauss points on the fan
/// from its interior point, pieces cut to π/4 — with their weights, the field folded in, and
/// the rule's own weights: `f(p, w, g)` with `∫ h ρ dA ≈ Σ w h(p)`, `w = g ρ(p)`.
fn for_each_smooth_node(region: &Region, mut f: impl FnMut(Vector2<f64>, f64, f64)) {
    let centre = region.boundary.interior_point();
    let rs = gauss8();
    for_each_fan_ray(
        region,
        centre,
        gauss8(),
        std::f64::consts::FRAC_PI_4,
        |d, wz| {
            for (sn, sw) in rs.nodes.iter().zip(&rs.weights) {
                let p = centre + d * *sn;
                let g = wz * sw * sn;
                f(p, g * region.value(p), g);
            }
        },
    );
}

/// [`for_each_smooth_node`] from the nodes the region keeps after its first use, or from the
/// points and geometric weights of the region it was made from with another field (the
/// platform's moving load: [`Region::with_field`]) — the same numbers in the same order, so
/// the sums are bit-identical; see [`Region::kept_fan_nodes`].
pub(super) fn smooth_nodes(region: &Region, mut f: impl FnMut(Vector2<f64>, f64)) {
    let kept = region.kept_fan_nodes(smooth_rule_nodes);
    match (kept, region.borrowed_fan_nodes()) {
        (Some(nodes), _) => {
            for (p, w) in nodes.points.iter().zip(&nodes.weights) {
                f(*p, *w);
            }
        }
        (None, Some(nodes)) => {
            for (p, g) in nodes.points.iter().zip(&nodes.geometric) {
                f(*p, g * region.value(*p));
            }
        }
        (None, None) => for_each_smooth_node(region, |p, w, _| f(p, w)),
    }
}

/// The nodes of [`for_each_smooth_node`] over `region`, to keep.
pub(super) fn smooth_rule_nodes(region: &Region) -> FanNodes {
    let mut nodes = FanNodes::default();
    for_each_smooth_node(region, |p, w, g| {
        nodes.points.push(p);
        nodes.weights.push(w);
        nodes.geometric.push(g);
    });
    nodes
}

/// The fan from the centre of rotation `c` over one region; `sign` is the sign of ω.
pub(super) fn cor_fan(region: &Region, c: Vector2<f64>, sign: f64, scale: f64) -> Wrench2 {
    cor_fan_with(region, c, sign, scale, &mut ())
}

/// What [`cor_fan_with`] sums at each node besides the load (the load's twist Jacobian); `()`
/// for the load alone. A `Copy` value, so that each interval of the rule sums into a local
/// copy (kept in registers) and writes it back: the same additions in the same order.
pub(super) trait FanNodeSum: Copy {
    /// The fan over one boundary piece (not skipped by the load) from the centre of rotation
    /// `c` on a region with field `ρ_c + grad · (r − c)`: whether its nodes are to be
    /// [added](FanNodeSum::add) (else the sum took the piece whole, in closed form).
    fn piece(&mut self, piece: &Piece, c: Vector2<f64>, rho_c: f64, grad: Vector2<f64>) -> bool;
    /// One node: `d` (from the centre of rotation to the boundary point), `|d|`, the fan
    /// triangle's area times the rule's weight, and `∫ ρ(c + s d) ds`.
    fn add(&mut self, d: Vector2<f64>, dn: f64, area_wt: f64, m: f64);
}

impl FanNodeSum for () {
    #[inline(always)]
    fn piece(&mut self, _: &Piece, _: Vector2<f64>, _: f64, _: Vector2<f64>) -> bool {
        false
    }
    #[inline(always)]
    fn add(&mut self, _: Vector2<f64>, _: f64, _: f64, _: f64) {}
}

/// [`cor_fan`], adding every node of its graded boundary rule to `sums` as well (the load's
/// Jacobian sums its own terms on the same nodes). The load, the loop invariants and the sums
/// are copied into locals for each interval and written back after it (the closure's
/// captures would otherwise be reloaded and stored through pointers at every node); the
/// arithmetic and its order are the load's own, so the load is the same to the bit.
pub(super) fn cor_fan_with<S: FanNodeSum>(
    region: &Region,
    c: Vector2<f64>,
    sign: f64,
    scale: f64,
    sums: &mut S,
) -> Wrench2 {
    let rho_c = region.value(c);
    let grad = region.b;
    let mut f = Vector2::zeros();
    let mut t = 0.0;
    for piece in region.boundary.pieces() {
        let (u_star, h) = piece.nearest(c);
        if piece.is_straight() && h <= 1e-14 * scale {
            // c on the line of a segment and on it: the fan triangle has no area.
            continue;
        }
        let nodes = sums.piece(piece, c, rho_c, grad);
        // An elliptic arc can come close to `c` twice (both long sides of a thin ellipse,
        // about its centre): each interval is graded toward the nearer of the two. Graded
        // toward one only, the other side's fan carried a relative error of 7e-5 in the
        // force of a 92:1 needle spun about its centre, which jumped as `c` crossed the long
        // axis and the nearest side changed (the slide's step control chattered on it).
        let other = piece.other_nearest(c, u_star);
        for (a, b) in piece.intervals(std::f64::consts::FRAC_PI_8) {
            let (u_star, h) = match other {
                Some((u2, h2))
                    if (piece.point(u2.clamp(a, b)) - c).norm()
                        < (piece.point(u_star.clamp(a, b)) - c).norm() =>
                {
                    (u2, h2)
                }
                _ => (u_star, h),
            };
            for_each_graded(a, b, u_star, h, piece, scale, |lo, hi, rule| {
                let (piece, c, sign, rho_c, grad) = (piece, c, sign, rho_c, grad);
                let (mut fl, mut tl, mut sl) = (f, t, *sums);
                let len = hi - lo;
                for (zn, zw) in rule.nodes.iter().zip(&rule.weights) {
                    let (u, wt) = (lo + len * zn, zw * len);
                    let d = piece.point(u) - c;
                    let dn = d.norm();
                    if dn == 0.0 {
                        continue;
                    }
                    let jac = cross(d, piece.derivative(u));
                    let beta = grad.dot(&d);
                    let m0 = rho_c / 2.0 + beta / 3.0; // ∫ ρ(c + s d) s ds
                    let m1 = rho_c / 3.0 + beta / 4.0; // ∫ ρ(c + s d) s² ds
                    let uhat = perp(d) * (sign / dn);
                    fl -= uhat * (jac * m0 * wt);
                    // r × û with r = c + s d; d × û = sign |d|.
                    tl -= (cross(c, uhat) * m0 + sign * dn * m1) * jac * wt;
                    if nodes {
                        sl.add(d, dn, jac * wt, rho_c + beta / 2.0);
                    }
                }
                (f, t, *sums) = (fl, tl, sl);
            });
        }
    }
    Wrench2::new(f.x, f.y, t)
}

/// Cuts `[a, b]` into intervals graded geometrically toward `u_star` (the parameter nearest
/// to the centre of rotation, at distance `h`), so that each interval sees a smooth
/// direction field, and calls `f(lo, hi, rule)` on each in increasing order: one 12-point
/// interval when the centre is far from the piece, else 6-point intervals between the cuts
/// `u* ± δ₀ 2.5ʲ` (and `u*`). The cuts are made in order on the stack (no sort, no
/// allocation up to 64 grading steps, which covers every ratio `len / h` below 10²⁵).
pub(super) fn for_each_graded(
    a: f64,
    b: f64,
    u_star: f64,
    h: f64,
    piece: &Piece,
    scale: f64,
    mut f: impl FnMut(f64, f64, &'static GaussRule),
) {
    let speed = piece
        .derivative(u_star.clamp(a, b))
        .norm()
        .max(f64::MIN_POSITIVE);
    let len = (b - a) * speed;
    if h >= 0.5 * len {
        f(a, b, gauss12());
        return;
    }
    let delta0 = h.max(1e-10 * scale) / speed;
    let centre = u_star.clamp(a, b);
    // The grading steps δ₀ 2.5ʲ < b − a.
    let mut steps = 0;
    let mut k = delta0;
    while k < (b - a) {
        steps += 1;
        k *= 2.5;
    }
    const STACK: usize = 64;
    let (mut ks_stack, mut cuts_stack) = ([0.0; STACK], [0.0; 2 * STACK + 3]);
    let (mut ks_heap, mut cuts_heap);
    let (ks, cuts): (&mut [f64], &mut [f64]) = if steps <= STACK {
        (&mut ks_stack[..steps], &mut cuts_stack[..])
    } else {
        ks_heap = vec![0.0; steps];
        cuts_heap = vec![0.0; 2 * steps + 3];
        (&mut ks_heap[..], &mut cuts_heap[..])
    };
    let mut k = delta0;
    for s in ks.iter_mut() {
        *s = k;
        k *= 2.5;
    }
    // a, then u* − k from the largest step down, u*, u* + k up, b: already in increasing
    // order (u* − k falls and u* + k rises with k), repeats dropped as they come.
    let mut n = 0;
    let mut push = |s: f64| {
        if n == 0 || cuts[n - 1] != s {
            cuts[n] = s;
            n += 1;
        }
    };
    push(a);
    for k in ks.iter().rev() {
        let s = centre - k;
        if s > a && s < b {
            push(s);
        }
    }
    if centre > a && centre < b {
        push(centre);
    }
    for k in ks.iter() {
        let s = centre + k;
        if s > a && s < b {
            push(s);
        }
    }
    push(b);
    for w in cuts[..n].windows(2) {
        if w[1] > w[0] {
            f(w[0], w[1], gauss6());
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The sort-based grading `for_each_graded` replaced (cuts collected, sorted, deduplicated):
    /// the reference its in-order cuts must reproduce exactly.
    fn graded_by_sorting(
        a: f64,
        b: f64,
        u_star: f64,
        h: f64,
        piece: &Piece,
        scale: f64,
    ) -> Vec<(f64, f64, usize)> {
        let speed = piece
            .derivative(u_star.clamp(a, b))
            .norm()
            .max(f64::MIN_POSITIVE);
        if h >= 0.5 * (b - a) * speed {
            return vec![(a, b, 12)];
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
            .map(|w| (w[0], w[1], 6))
            .collect()
    }

    #[test]
    fn in_order_grading_equals_sorted_cuts() {
        let seg = Piece::Segment {
            a: Vector2::new(0.0, 0.0),
            b: Vector2::new(0.07, 0.01),
        };
        let arc = Part::disk(0.04, 10.0).unwrap().boundary().pieces()[0];
        let mut count = 0;
        for piece in [&seg, &arc] {
            let (u0, u1) = piece.range();
            for (a, b) in [(u0, u1), (u0, 0.5 * (u0 + u1))] {
                for t in [-0.3, 0.0, 1e-17, 0.2, 0.5, 0.999_999, 1.0, 1.7] {
                    for h in [0.0, 1e-300, 1e-14, 1e-9, 1e-5, 3e-3, 0.02, 1.0] {
                        let u = a + t * (b - a);
                        let mut got = Vec::new();
                        for_each_graded(a, b, u, h, piece, 0.04, |lo, hi, r| {
                            got.push((lo, hi, r.nodes.len()))
                        });
                        assert_eq!(got, graded_by_sorting(a, b, u, h, piece, 0.04));
                        count += got.len();
                    }
                }
            }
        }
        assert!(count > 1000, "{count}");
    }

    /// A 92:1 ellipse spun about (and just off) its centre: no force to 1e-15 of the
    /// friction μmg, the torque the closed form μmg ∫∫ r dA / A (= 0.068928631817720 m,
    /// adaptive quadrature of ∫ R(φ)³/3 dφ) to 1e-10, and the force continuous as the
    /// centre of rotation crosses the long axis (graded toward one long side only, it was
    /// 7e-5 off and jumped by 1.4e-4 there).
    #[test]
    fn a_thin_ellipse_is_graded_toward_both_long_sides() {
        let (a, b) = (0.16235698632504042, 0.0017723284758832507);
        let json = format!(r#"{{"ellipse": {{"a": {a}, "b": {b}}}, "areal_density": 1.0}}"#);
        let part = Part::from_json_str(&json).unwrap();
        let mg = part.mass();
        let w = friction_wrench(part.regions(), &Twist2::new(0.0, 0.0, -1.0), part.radius())
            * (1.0 / mg);
        assert!(w.fx.abs() < 1e-15 && w.fy.abs() < 1e-15, "{w:?}");
        assert!(
            (w.torque / 0.068_928_631_817_720 - 1.0).abs() < 1e-10,
            "{w:?}"
        );
        // The centre of rotation at (0, ∓1e-9): vx = ±1e-9 at ω = −1.
        let f = |vx: f64| {
            friction_wrench(part.regions(), &Twist2::new(vx, 0.0, -1.0), part.radius()).fx / mg
        };
        let (lo, hi) = (f(-1e-9), f(1e-9));
        let slope = (f(1e-7) - f(-1e-7)) / 2e-7;
        assert!(
            (hi - lo - 2e-9 * slope).abs() < 1e-12,
            "{lo:e} {hi:e} {slope:e}"
        );
    }

    /// The kept nodes give the same bits as the direct rule (first call), and a region
    /// changed after its nodes were kept is integrated as a fresh one.
    #[test]
    fn kept_nodes_are_bit_identical_and_never_stale() {
        let json = r#"{"polygon": [[0,0],[0.072,0],[0.072,0.042],[0,0.042]], "areal_density": {"linear": {"at_origin": 13.5, "gradient": [700, 0]}}}"#;
        let part = Part::from_json_str(json).unwrap();
        let twists = [
            Twist2::new(0.3, 0.1, 0.0),
            Twist2::new(0.3, -0.2, 0.5),
            Twist2::new(0.0, 0.0, -1.5),
            Twist2::new(0.01, 0.02, 3.0),
        ];
        let fresh = || part.regions().to_vec();
        for xi in &twists {
            let regions = fresh();
            let first = friction_wrench(&regions, xi, part.radius());
            for _ in 0..3 {
                assert_eq!(friction_wrench(&regions, xi, part.radius()), first);
            }
            let (jw, _) =
                super::super::jacobian::friction_wrench_jacobian(&regions, xi, part.radius());
            assert_eq!(jw, first);
        }
        let mut regions = fresh();
        let xi = twists[0];
        friction_wrench(&regions, &xi, part.radius());
        friction_wrench(&regions, &xi, part.radius());
        regions[0].a *= 2.0;
        regions[0].b.x += 50.0;
        let changed = friction_wrench(&regions, &xi, part.radius());
        let mut again = fresh();
        again[0].a *= 2.0;
        again[0].b.x += 50.0;
        assert_eq!(changed, friction_wrench(&again, &xi, part.radius()));
        assert_ne!(changed, friction_wrench(&fresh(), &xi, part.radius()));
    }

    /// A region made from a kept one with another field (`Region::with_field`, the moving
    /// platform's load) integrates to the bits of a fresh region with that boundary and
    /// field, on uniform and graded fields; once its boundary changes it no longer uses the
    /// borrowed nodes.
    #[test]
    fn borrowed_nodes_are_bit_identical_and_never_stale() {
        let json = r#"{"polygon": [[0,0],[0.072,0],[0.072,0.042],[0,0.042]], "areal_density": {"linear": {"at_origin": 13.5, "gradient": [700, 0]}}}"#;
        let graded = Part::from_json_str(json).unwrap();
        let disk = Part::disk(0.04, 20.0).unwrap();
        // Far (smooth rule) and near (fan from the centre of rotation) twists.
        let twists = [
            Twist2::new(0.3, 0.1, 0.0),
            Twist2::new(0.3, -0.2, 0.5),
            Twist2::new(0.01, 0.02, 3.0),
        ];
        let mut borrowed_uses = 0;
        for part in [&graded, &disk] {
            let r0 = &part.regions()[0];
            for (a, b) in [(20.0, Vector2::zeros()), (9.0, Vector2::new(-80.0, 150.0))] {
                let made = [r0.with_field(a, b, smooth_rule_nodes)];
                assert!(made[0].borrowed_fan_nodes().is_some());
                borrowed_uses += 1;
                let fresh = [Region::new(r0.boundary.clone(), a, b)];
                for xi in &twists {
                    assert_eq!(
                        friction_wrench(&made, xi, part.radius()),
                        friction_wrench(&fresh, xi, part.radius())
                    );
                }
                // A changed boundary integrates as a fresh region.
                let mut moved = made.clone();
                let other = Part::disk(0.03, 20.0).unwrap();
                moved[0].boundary = other.regions()[0].boundary.clone();
                assert!(moved[0].borrowed_fan_nodes().is_none());
                let fresh = [Region::new(moved[0].boundary.clone(), a, b)];
                assert_eq!(
                    friction_wrench(&moved, &twists[0], part.radius()),
                    friction_wrench(&fresh, &twists[0], part.radius())
                );
            }
        }
        assert_eq!(borrowed_uses, 4);
    }
}
