//! The derivative of the support friction (4.13)–(4.17) with respect to the twist, and on two
//! platforms with respect to the pose (the boundary term along the cut chord of a straddling
//! part, [`cut_pose_jacobian`]), for the forward sensitivities of the sliding simulator.
//!
//! With `v(r) = v + ω × r` and `v̂ = v/|v|`, the derivative of the direction along the twist
//! component ξ_j is `∂v̂/∂ξ_j = n̂ (n̂ · b_j) / |v|`, `n̂ = v̂⊥`, `b = (e_x, e_y, r⊥)`, so
//!
//! ```text
//! ∂F/∂ξ_j = −∫ p n̂ (n̂·b_j)/|v| dA,   ∂T/∂ξ_j = −∫ p (r × n̂)(n̂·b_j)/|v| dA.
//! ```
//!
//! The integrand has a `1/|r − c|` singularity at the centre of rotation c, integrable in
//! the plane. On the fan from c (the same fans as the load) a ray `r = c + s d` has a constant
//! direction, `n̂ = −sign(ω) d/|d|` is radial, `|v| = |ω| s |d|` and `n̂·b_j` and `r × n̂ = c × n̂`
//! do not depend on s: the radial integral is `∫ p(c + s d) ds / (|ω||d|)` in closed form. Far
//! from c the plain fan rule integrates the smooth integrand, node by node with the load.
//! Since `n̂·b_j = (n̂, r × n̂)_j`, every node adds a symmetric `k v vᵀ` (the Jacobian of a
//! gradient: the load is `−∇_ξ` of the dissipated power). On the fan the sum is `A S Aᵀ` with
//! a 2 × 2 moment S, which a straight boundary piece gives in closed form (`segment_moment`):
//! a polygon's Jacobian then costs its load (the plain load's own code) and a few terms per
//! edge; an arc sums S node by node with the load.

use super::on_part::{cor_fan, cor_fan_with, for_each_graded, smooth_nodes, FanNodeSum};
use super::{Footprint, SupportModel, COR_FAN_RANGE};
use crate::boundary::Piece;
use crate::density::Region;
use crate::math::{cross, perp};
use crate::part::Part;
use graspless_core_types::{Pose2, Twist2, Wrench2};
use nalgebra::{Matrix3, Vector2, Vector3};

impl SupportModel {
    /// The load [`SupportModel::load`] on one level platform and its Jacobian with respect
    /// to the body twist: `jacobian[i][j] = ∂(F_x, F_y, T)_i / ∂(v_x, v_y, ω)_j` (body
    /// frame). A zero or non-finite twist gives a zero or NaN Jacobian.
    pub fn load_and_jacobian(&self, part: &Part, body_twist: &Twist2) -> (Wrench2, [[f64; 3]; 3]) {
        let (w, j) = friction_wrench_jacobian(self.regions_of(part), body_twist, part.radius());
        let k = self.mu() * self.load_unit();
        let jac = j * k;
        (
            w * k,
            std::array::from_fn(|i| std::array::from_fn(|c| jac[(i, c)])),
        )
    }
}

/// The derivatives of a load on a support whose friction varies over the plane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoadJacobian {
    /// The load: body-frame force and torque about the centre of mass.
    pub load: Wrench2,
    /// `twist[i][j] = ∂(F_x, F_y, T)_i/∂(v_x, v_y, ω)_j` (body frame), the pose held.
    pub twist: [[f64; 3]; 3],
    /// `pose[i][j] = ∂(F_x, F_y, T)_i/∂(x, y, θ)_j` (world position and orientation), the
    /// body twist held: zero unless the part straddles the boundary line, where the cut moves.
    pub pose: [[f64; 3]; 3],
}

impl SupportModel {
    /// [`SupportModel::load_at`] on a level support and its Jacobians with respect to the
    /// body twist (analytic, per platform) and to the pose (zero off the boundary line; while
    /// the part straddles it, the exact boundary term of `jacobian::cut_pose_jacobian`: the line
    /// integral along the cut chord).
    pub fn load_at_and_jacobian(
        &self,
        part: &Part,
        pose: &Pose2,
        body_twist: &Twist2,
    ) -> LoadJacobian {
        let matrix = |m: Matrix3<f64>| -> [[f64; 3]; 3] {
            std::array::from_fn(|i| std::array::from_fn(|c| m[(i, c)]))
        };
        let Some(second) = &self.second else {
            let (load, twist) = self.load_and_jacobian(part, body_twist);
            return LoadJacobian {
                load,
                twist,
                pose: [[0.0; 3]; 3],
            };
        };
        let unit = self.load_unit();
        let scale = part.radius();
        let (k1, k2) = (self.mu() * unit, second.mu() * unit);
        let (load, twist, dpose) = match self.footprint(part, pose) {
            Footprint::First => {
                let (w, j) = friction_wrench_jacobian(self.regions_of(part), body_twist, scale);
                (w * k1, j * k1, Matrix3::zeros())
            }
            Footprint::Second => {
                let (w, j) = friction_wrench_jacobian(self.regions_of(part), body_twist, scale);
                (w * k2, j * k2, Matrix3::zeros())
            }
            Footprint::Straddling {
                first,
                second: beyond,
            } => {
                let (w1, j1) = friction_wrench_jacobian(&first, body_twist, scale);
                let (w2, j2) = friction_wrench_jacobian(&beyond, body_twist, scale);
                let n = second.normal();
                let line = CutLine {
                    normal: n,
                    body_normal: Pose2::new(0.0, 0.0, pose.theta).inverse_rotate(n),
                    body_offset: -second.distance(pose.position()),
                };
                let dp = cut_pose_jacobian(&beyond, &line, body_twist, scale);
                (w1 * k1 + w2 * k2, j1 * k1 + j2 * k2, dp * (k2 - k1))
            }
        };
        LoadJacobian {
            load,
            twist: matrix(twist),
            pose: matrix(dpose),
        }
    }
}

/// The boundary line between the platforms as a part at some pose sees it.
pub(crate) struct CutLine {
    /// Its unit normal into the second platform (world frame).
    pub(crate) normal: Vector2<f64>,
    /// The same normal in the body frame, `n_b = R(θ)ᵀ n`.
    pub(crate) body_normal: Vector2<f64>,
    /// The line in the body frame is `n_b · r = d_b`, `d_b = −(n · P − n · p₀)` for the centre
    /// of mass P and a point p₀ of the line.
    pub(crate) body_offset: f64,
}

/// The derivative of the friction integral per unit μ over the cells beyond the line,
/// `W₂ = −∫_{A₂} p (v̂, r × v̂) dA`, with respect to the pose `(X, Y, θ)` (world position,
/// orientation), the body twist held: `∂W/∂pose = (μ₂ − μ₁) ∂W₂/∂pose` for the whole load
/// (per unit of the normal load's factor).
///
/// # Derivation
///
/// In the body frame the friction density of eqs. (4.13)–(4.14), `w(r) = −p(r) (v̂(r),
/// r × v̂(r))` with `v(r) = v + ω × r`, does not depend on the pose (the twist is a body
/// twist, the pressure is the part's); only the cut moves. The load is
/// `W = μ₁ ∫_A w dA + (μ₂ − μ₁) ∫_{A₂} w dA` with `A₂ = {r ∈ A : φ(r) ≥ 0}`,
/// `φ(r) = n_b · r − d_b`, `n_b = R(θ)ᵀ n`, `d_b = n · p₀ − n · P`. Moving a level set
/// (Reynolds' transport theorem on the domain `φ ≥ 0`, `|∇φ| = 1`) gives
///
/// ```text
/// ∂/∂q ∫_{A₂} w dA = ∫_chord w(r) ∂φ/∂q(r) ds,
/// ∂φ/∂X = n_x,  ∂φ/∂Y = n_y,  ∂φ/∂θ = (∂n_b/∂θ) · r = −n_b⊥ · r = −n_b × r,
/// ```
///
/// the line integral along the cut chord `A ∩ {φ = 0}` of the bounded friction density times
/// the chord's normal velocity under the pose change; the rest of `∂A₂` (the part's own
/// boundary) does not move in the body frame. The chord is made of the segments of the
/// clipped regions that lie on the line (one per density region it crosses, each with its
/// region's field). The density is bounded but turns with the direction of `v(r)`: when the
/// centre of rotation `c` is within [`COR_FAN_RANGE`] part radii, the chord's Gauss rule is
/// graded toward the point nearest to `c` as the load's fan is (`on_part::for_each_graded`;
/// a centre on the chord, where `v̂` flips, is a cut of the rule), else one 12-point rule.
/// The thesis states the load (ch. 4, eqs. (4.13)–(4.17)) for one support; the cut and its
/// transport term are ours (issue 17's two platforms). On a level support only: the normal
/// load of a tilted or moving platform is not covered (no caller asks).
pub(crate) fn cut_pose_jacobian(
    beyond: &[Region],
    line: &CutLine,
    twist: &Twist2,
    scale: f64,
) -> Matrix3<f64> {
    let (vx, vy, om) = (twist.vx, twist.vy, twist.omega);
    let cor = (om != 0.0)
        .then(|| Vector2::new(-vy / om, vx / om))
        .filter(|c| c.norm() <= COR_FAN_RANGE * scale);
    let nb = line.body_normal;
    let on_line = |p: Vector2<f64>| (nb.dot(&p) - line.body_offset).abs() <= 1e-10 * scale;
    let mut jac = Matrix3::zeros();
    for region in beyond {
        for piece in region.boundary.pieces() {
            let Piece::Segment { a, b } = *piece else {
                continue;
            };
            if !(on_line(a) && on_line(b)) {
                continue;
            }
            let length = (b - a).norm();
            let (u_star, h) = match cor {
                Some(c) => piece.nearest(c),
                None => (0.5, f64::INFINITY),
            };
            for_each_graded(0.0, 1.0, u_star, h, piece, scale, |lo, hi, rule| {
                let len = hi - lo;
                for (zn, zw) in rule.nodes.iter().zip(&rule.weights) {
                    let r = piece.point(lo + len * zn);
                    let v = Vector2::new(vx - om * r.y, vy + om * r.x);
                    let vn = v.norm();
                    if vn == 0.0 {
                        continue;
                    }
                    let q = -region.value(r) * zw * len * length / vn;
                    let f = Vector3::new(v.x * q, v.y * q, cross(r, v) * q);
                    let g = Vector3::new(line.normal.x, line.normal.y, -cross(nb, r));
                    jac += f * g.transpose();
                }
            });
        }
    }
    jac
}

/// The friction wrench per unit μ (as `on_part::friction_wrench`) and its twist Jacobian.
pub(crate) fn friction_wrench_jacobian(
    regions: &[Region],
    twist: &Twist2,
    scale: f64,
) -> (Wrench2, Matrix3<f64>) {
    let v = twist.linear();
    let w = twist.omega;
    let vn = v.norm();
    if !(vn.is_finite() && w.is_finite()) {
        return (
            Wrench2::new(f64::NAN, f64::NAN, f64::NAN),
            Matrix3::from_element(f64::NAN),
        );
    }
    if vn == 0.0 && w == 0.0 {
        return (Wrench2::ZERO, Matrix3::zeros());
    }
    let near_cor = (w != 0.0)
        .then(|| Vector2::new(-v.y / w, v.x / w))
        .filter(|c| c.norm() <= COR_FAN_RANGE * scale);
    let mut load = Wrench2::ZERO;
    let mut jac = Matrix3::zeros();
    for r in regions {
        let (l, j) = match near_cor {
            Some(c) => cor_fan_jacobian(r, c, w, scale),
            None => smooth_fan_jacobian(r, twist),
        };
        load += l;
        jac += j;
    }
    (load, jac)
}

/// Adds `k v vᵀ` to the symmetric Jacobian (the load is the negative gradient of the
/// dissipated power, so its twist Jacobian is symmetric: `(n̂·b_j)` is the same vector as
/// `(n̂, r × n̂)`).
#[inline]
fn add_outer(jac: &mut [f64; 6], v: Vector3<f64>, k: f64) {
    let (a, b, c) = (v[0] * k, v[1] * k, v[2] * k);
    jac[0] += a * v[0];
    jac[1] += a * v[1];
    jac[2] += a * v[2];
    jac[3] += b * v[1];
    jac[4] += b * v[2];
    jac[5] += c * v[2];
}

/// The full matrix of a symmetric Jacobian accumulated by [`add_outer`].
fn full(j: &[f64; 6]) -> Matrix3<f64> {
    Matrix3::new(j[0], j[1], j[2], j[1], j[3], j[4], j[2], j[4], j[5])
}

/// The smooth fan rule (centre of rotation far away): load and Jacobian node by node, on
/// the load's own nodes (`on_part::smooth_nodes`).
fn smooth_fan_jacobian(region: &Region, twist: &Twist2) -> (Wrench2, Matrix3<f64>) {
    let (vx, vy, om) = (twist.vx, twist.vy, twist.omega);
    let (mut fx, mut fy, mut t) = (0.0, 0.0, 0.0);
    let mut jac = [0.0; 6];
    smooth_nodes(region, |p, q| {
        let v = Vector2::new(vx - om * p.y, vy + om * p.x);
        let n = v.norm();
        if n > 0.0 {
            // The load exactly as `on_part::smooth_fan` sums it.
            let k = -q / n;
            fx += v.x * k;
            fy += v.y * k;
            t += cross(p, v) * k;
            let nh = perp(v / n);
            add_outer(&mut jac, Vector3::new(nh.x, nh.y, cross(p, nh)), k);
        }
    });
    (Wrench2::new(fx, fy, t), full(&jac))
}

/// The moment `S = Σ k d dᵀ/|d|²`, `k = −area·m/(|ω||d|)`, of [`cor_fan_jacobian`], summed
/// node by node by `on_part::cor_fan_with`.
#[derive(Debug, Clone, Copy, Default)]
struct CorMoments {
    /// |ω|.
    wabs: f64,
    sxx: f64,
    sxy: f64,
    syy: f64,
}

impl FanNodeSum for CorMoments {
    /// A segment in closed form ([`segment_moment`]); an arc node by node.
    fn piece(&mut self, piece: &Piece, c: Vector2<f64>, rho_c: f64, grad: Vector2<f64>) -> bool {
        let Piece::Segment { a, b } = *piece else {
            return true;
        };
        let [xx, xy, yy] = segment_moment(a, b, c, rho_c, grad);
        self.sxx += xx / self.wabs;
        self.sxy += xy / self.wabs;
        self.syy += yy / self.wabs;
        false
    }

    #[inline(always)]
    fn add(&mut self, d: Vector2<f64>, dn: f64, area_wt: f64, m: f64) {
        let k = -area_wt * m / (self.wabs * dn * dn * dn);
        let kx = k * d.x;
        self.sxx += kx * d.x;
        self.sxy += kx * d.y;
        self.syy += k * d.y * d.y;
    }
}

/// `|ω| S` of [`CorMoments`] over the fan from `c` to the segment `a → b` in closed form:
/// `−∫₀¹ (d × e) m d dᵀ/|d|³ du`, `d = a − c + u e`, `e = b − a`, `m = ρ_c + grad · d/2`
/// (the nodes' sum is its Gauss rule). With the unit direction `ê`, its normal `n̂ = ê⊥`, the
/// signed distance `h = n̂ · (a − c)` of the line from `c` and `d = h n̂ + t ê`,
/// `d × e = −h |e|`, `m = m₀ + m₁ t` (`m₀ = ρ_c + h grad · n̂/2`, `m₁ = grad · ê/2`) and
///
/// ```text
/// |ω| S = h ∫ (m₀ + m₁ t)(h² n̂n̂ᵀ + h t (n̂êᵀ + ên̂ᵀ) + t² êêᵀ)/r³ dt,   r = √(t² + h²),
/// ∫ dt/r³ = t/(h² r),  ∫ t/r³ = −1/r,  ∫ t²/r³ = asinh(t/|h|) − t/r,  ∫ t³/r³ = r + h²/r.
/// ```
///
/// Zero when `c` lies on the segment's line (`|h|` ≤ 1e-14 of the segment's distance scale:
/// the fan triangle has no area).
fn segment_moment(
    a: Vector2<f64>,
    b: Vector2<f64>,
    c: Vector2<f64>,
    rho_c: f64,
    grad: Vector2<f64>,
) -> [f64; 3] {
    let e = b - a;
    let len = e.norm();
    let ac = a - c;
    if !(len > 0.0) {
        return [0.0; 3];
    }
    let eh = e / len;
    let nh = perp(eh);
    let h = nh.dot(&ac);
    let (t0, t1) = (eh.dot(&ac), eh.dot(&ac) + len);
    if !(h.abs() > 1e-14 * t0.abs().max(t1.abs())) {
        return [0.0; 3];
    }
    let (r0, r1) = ((t0 * t0 + h * h).sqrt(), (t1 * t1 + h * h).sqrt());
    // h² ∫ dt/r³, ∫ t/r³, ∫ t²/r³, ∫ t³/r³ over [t0, t1].
    let k0 = t1 / r1 - t0 / r0;
    let j1 = 1.0 / r0 - 1.0 / r1;
    // asinh(t/|h|) = ln((t + r)/|h|); t + r = h²/(r − t) without cancellation for t < 0.
    let q = |t: f64, r: f64| if t >= 0.0 { t + r } else { h * h / (r - t) };
    let j2 = (q(t1, r1) / q(t0, r0)).ln() - k0;
    let j3 = (r1 - r0) - h * h * j1;
    let m0 = rho_c + 0.5 * h * grad.dot(&nh);
    let m1 = 0.5 * grad.dot(&eh);
    // h × (the n̂n̂ᵀ, n̂êᵀ + ên̂ᵀ and êêᵀ weights).
    let wn = h * (m0 * k0 + m1 * h * h * j1);
    let wm = h * h * (m0 * j1 + m1 * j2);
    let we = h * (m0 * j2 + m1 * j3);
    [
        wn * nh.x * nh.x + 2.0 * wm * nh.x * eh.x + we * eh.x * eh.x,
        wn * nh.x * nh.y + wm * (nh.x * eh.y + eh.x * nh.y) + we * eh.x * eh.y,
        wn * nh.y * nh.y + 2.0 * wm * nh.y * eh.y + we * eh.y * eh.y,
    ]
}

/// The load and its Jacobian on the fan from the centre of rotation `c` (spin `omega`), in
/// one pass over the load's graded boundary rule: `on_part::cor_fan_with` sums the load
/// (the same code as the load itself) and hands each node to the Jacobian's term.
fn cor_fan_jacobian(
    region: &Region,
    c: Vector2<f64>,
    omega: f64,
    scale: f64,
) -> (Wrench2, Matrix3<f64>) {
    let sign = omega.signum();
    let wabs = omega.abs();
    // Each node adds `k v vᵀ` with `v = (n̂, c × n̂)`, `n̂ = −sign d/|d|` and
    // `k = −area·m/(|ω||d|)`; since `(d, c × d) = A d` with the constant
    // `A = [[1, 0], [0, 1], [−c_y, c_x]]`, the sum is `A S Aᵀ` with the 2 × 2 moment
    // `S = Σ k d dᵀ/|d|²`: three sums per node instead of the 3 × 3 outer product.
    let mut s = CorMoments {
        wabs,
        ..CorMoments::default()
    };
    let w = if region.boundary.pieces().iter().all(Piece::is_straight) {
        // A polygon: the load's own fan (the plain load's code) and the moment segment by
        // segment in closed form.
        let rho_c = region.value(c);
        for piece in region.boundary.pieces() {
            s.piece(piece, c, rho_c, region.b);
        }
        cor_fan(region, c, sign, scale)
    } else {
        cor_fan_with(region, c, sign, scale, &mut s)
    };
    let CorMoments { sxx, sxy, syy, .. } = s;
    // A S: its third row, then A S Aᵀ.
    let (tx, ty) = (-c.y * sxx + c.x * sxy, -c.y * sxy + c.x * syy);
    let jac = [sxx, sxy, tx, syy, ty, -c.y * tx + c.x * ty];
    (w, full(&jac))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The Jacobian agrees with central differences of the load, near and far from the
    /// centre of rotation, on a polygon, a step and a slope density and a disk.
    #[test]
    fn jacobian_matches_central_differences() {
        let json = |field: &str| {
            Part::from_json_str(&format!(
                r#"{{"polygon": [[0,0],[0.072,0],[0.072,0.042],[0,0.042]], "areal_density": {field}}}"#
            ))
            .unwrap()
        };
        let parts = [
            Part::polygon(&[[0.0, 0.0], [0.06, 0.0], [0.07, 0.04], [0.0, 0.05]], 30.0).unwrap(),
            Part::disk(0.04, 20.0).unwrap(),
            json(r#"{"step": {"normal": [1, 0], "offset": 0.036, "below": 27, "above": 54}}"#),
            json(r#"{"linear": {"at_origin": 13.5, "gradient": [700, 0]}}"#),
        ];
        let support = SupportModel::new(0.3, 9.8).unwrap();
        let twists = [
            Twist2::new(0.3, 0.1, 0.0),
            Twist2::new(0.3, -0.2, 2.0),
            Twist2::new(0.01, 0.02, 3.0),
            Twist2::new(0.0, 0.0, -1.5),
            Twist2::new(0.2, 0.05, 40.0),
        ];
        for part in &parts {
            for xi in &twists {
                let (w, j) = support.load_and_jacobian(part, xi);
                assert_eq!(w, support.load(part, xi));
                let x = [xi.vx, xi.vy, xi.omega];
                let scale = xi.linear().norm() + part.radius() * xi.omega.abs();
                for c in 0..3 {
                    let h = 1e-6 * scale / if c == 2 { part.radius() } else { 1.0 };
                    let (mut a, mut b) = (x, x);
                    a[c] -= h;
                    b[c] += h;
                    let wa = support.load(part, &Twist2::new(a[0], a[1], a[2]));
                    let wb = support.load(part, &Twist2::new(b[0], b[1], b[2]));
                    let fd = [
                        (wb.fx - wa.fx) / (2.0 * h),
                        (wb.fy - wa.fy) / (2.0 * h),
                        (wb.torque - wa.torque) / (2.0 * h),
                    ];
                    let size = part.mass() * 9.8 * 0.3 / scale;
                    for i in 0..3 {
                        let unit = if i == 2 { part.radius() } else { 1.0 };
                        let unit = unit * if c == 2 { part.radius() } else { 1.0 };
                        assert!(
                            (j[i][c] - fd[i]).abs() <= 1e-5 * size * unit,
                            "{xi:?} [{i}][{c}]: {} vs {}",
                            j[i][c],
                            fd[i]
                        );
                    }
                }
            }
        }
    }

    /// A small deterministic generator for the random straddles.
    struct Lcg(u64);

    impl Lcg {
        /// Uniform in [lo, hi).
        fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
            self.0 = self
                .0
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            lo + (hi - lo) * ((self.0 >> 11) as f64 / (1u64 << 53) as f64)
        }
    }

    /// The largest difference between the straddle's exact pose Jacobian and central
    /// differences of `load_at` (steps 1e-6 part radii and 1e-6 rad), each entry relative
    /// to its scale `(μ₂ − μ₁) m g / R · R^[i = T] · R^[j = θ]`, for a cut through the body
    /// point `r0` along the body direction at angle `phi`, the part at `theta`. `None` when
    /// the part does not straddle.
    fn straddle_error(
        base: &SupportModel,
        part: &Part,
        r0: Vector2<f64>,
        phi: f64,
        theta: f64,
        twist: &Twist2,
    ) -> Option<f64> {
        let (mu1, mu2) = (0.1, 0.25);
        let pose = Pose2::new(0.03, -0.02, theta);
        let p0 = pose.transform_point(r0);
        let dir = pose.rotate(Vector2::new(phi.cos(), phi.sin()));
        let support = base
            .with_mu(mu1)
            .unwrap()
            .with_second_platform([(p0 - dir).into(), (p0 + dir).into()], mu2)
            .unwrap();
        if !matches!(support.footprint(part, &pose), Footprint::Straddling { .. }) {
            return None;
        }
        let lj = support.load_at_and_jacobian(part, &pose, twist);
        let level = crate::support::Tilt::LEVEL;
        assert_eq!(lj.load, support.load_at(part, &pose, twist, &level));
        let radius = part.radius();
        let total = support.regions_of(part);
        let weight = crate::mass::integrate_regions(total, |_| 1.0) * support.load_unit();
        let size = (mu2 - mu1) * weight / radius;
        let mut worst = 0.0f64;
        for c in 0..3 {
            let h = if c == 2 { 1e-6 } else { 1e-6 * radius };
            let at = |sign: f64| {
                let mut p = [pose.x, pose.y, pose.theta];
                p[c] += sign * h;
                support.load_at(part, &Pose2::new(p[0], p[1], p[2]), twist, &level)
            };
            let d = (at(1.0) - at(-1.0)) * (0.5 / h);
            for (i, fd) in [d.fx, d.fy, d.torque].into_iter().enumerate() {
                let unit =
                    size * if i == 2 { radius } else { 1.0 } * if c == 2 { radius } else { 1.0 };
                worst = worst.max((lj.pose[i][c] - fd).abs() / unit);
            }
        }
        Some(worst)
    }

    /// The exact pose Jacobian of a straddling part (the boundary term along the cut chord)
    /// agrees with central differences of the load on random straddles of a polygon, a disk
    /// (the chord between two arcs), a step density (the chord across two regions), a slope
    /// density and a given pressure, with random twists, a centre of rotation on the chord
    /// and just off it, pure translations, and cuts that shave a vertex.
    #[test]
    fn straddle_pose_jacobian_matches_central_differences() {
        let json = |field: &str| {
            Part::from_json_str(&format!(
                r#"{{"polygon": [[0,0],[0.072,0],[0.072,0.042],[0,0.042]], "areal_density": {field}}}"#
            ))
            .unwrap()
        };
        let quad = Part::polygon(&[[0.0, 0.0], [0.06, 0.0], [0.07, 0.04], [0.0, 0.05]], 30.0);
        let parts = [
            quad.unwrap(),
            Part::disk(0.04, 20.0).unwrap(),
            json(r#"{"step": {"normal": [1, 0], "offset": 0.036, "below": 27, "above": 54}}"#),
            json(r#"{"linear": {"at_origin": 13.5, "gradient": [700, 0]}}"#),
        ];
        let weight = SupportModel::new(0.3, 9.8).unwrap();
        let pressed = |part: &Part| {
            let p = super::super::SupportPressure::uniform(part, 3.0).unwrap();
            SupportModel::with_pressure(0.3, p).unwrap()
        };
        let mut rng = Lcg(17);
        let (mut worst, mut cases) = (0.0f64, 0usize);
        for (k, part) in parts.iter().enumerate() {
            let support = if k == 3 {
                pressed(part)
            } else {
                weight.clone()
            };
            let radius = part.radius();
            let boundary = part.regions()[0].boundary.clone();
            let mut corners: Vec<Vector2<f64>> =
                boundary.pieces().iter().map(|p| p.start()).collect();
            if k == 2 {
                corners = part
                    .regions()
                    .iter()
                    .flat_map(|r| r.boundary.pieces().iter().map(|p| p.start()))
                    .collect();
            }
            for case in 0..40 {
                let phi = rng.uniform(-3.2, 3.2);
                let theta = rng.uniform(-3.2, 3.2);
                // A body point inside (the convex hull of the centre of mass and the
                // boundary), or just inside a vertex.
                let r0 = if case % 4 == 3 {
                    let v = corners[case % corners.len()];
                    v * (1.0 - rng.uniform(1e-4, 1e-2))
                } else {
                    let regions = part.regions();
                    let b = &regions[case % regions.len()].boundary;
                    let t = rng.uniform(0.0, b.pieces().len() as f64);
                    b.point(t) * rng.uniform(0.0, 0.95)
                };
                let om = rng.uniform(-6.0, 6.0);
                let twist = match case % 5 {
                    // The centre of rotation on the chord, then just off it.
                    0 => Twist2::new(om * r0.y, -om * r0.x, om),
                    1 => {
                        let c0 = r0 + Vector2::new(-phi.sin(), phi.cos()) * (1e-3 * radius);
                        Twist2::new(om * c0.y, -om * c0.x, om)
                    }
                    2 => Twist2::new(rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5), 0.0),
                    _ => Twist2::new(rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5), om),
                };
                if let Some(e) = straddle_error(&support, part, r0, phi, theta, &twist) {
                    assert!(e <= 1e-7, "part {k} case {case}: {e:e} ({twist:?})");
                    worst = worst.max(e);
                    cases += 1;
                }
            }
        }
        eprintln!("straddle pose Jacobian: {cases} cases, worst {worst:e}");
        assert!(cases >= 120, "{cases}");
    }

    /// The closed-form fan moment of a segment equals a fine graded Gauss sum of the per-node
    /// form it replaced to 1e-12 of its size (plus the rounding of the line's distance from
    /// c, for a centre 1e-9 lengths off the line), for centres of rotation near the segment,
    /// just off its line, beyond its ends and a few lengths away, on graded fields. (The
    /// load's own nodes gave this kernel to 1e-8 only; the closed form agrees with a 30-digit
    /// adaptive quadrature, mpmath, to 1e-13 a 1e-4 length off the line, 1e-16 farther.)
    #[test]
    fn segment_moment_matches_its_node_sum() {
        let mut rng = Lcg(5);
        let mut worst = 0.0f64;
        for case in 0..400 {
            let a = Vector2::new(rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05));
            let b = Vector2::new(rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05));
            let e = b - a;
            let n = perp(e.normalize());
            let along = rng.uniform(-0.5, 1.5);
            let off = match case % 4 {
                0 => 1e-9,
                1 => 1e-4,
                2 => 0.01,
                _ => 0.2,
            } * e.norm()
                * if rng.uniform(0.0, 1.0) < 0.5 {
                    -1.0
                } else {
                    1.0
                };
            let c = a + e * along + n * off;
            let grad = Vector2::new(rng.uniform(-300.0, 300.0), rng.uniform(-300.0, 300.0));
            let rho_c = 30.0;
            let piece = Piece::Segment { a, b };
            let (u_star, h) = piece.nearest(c);
            let mut sum = CorMoments {
                wabs: 1.0,
                ..CorMoments::default()
            };
            // The load's graded intervals, each cut in 8 with 12 points (the load's own 6
            // points leave 1e-8 of this kernel, `d dᵀ/|d|³`, near the centre).
            let fine = crate::quadrature::gauss12();
            for_each_graded(0.0, 1.0, u_star, h, &piece, 0.05, |lo, hi, _| {
                for k in 0..8 {
                    let (lo, hi) = (
                        lo + (hi - lo) * k as f64 / 8.0,
                        lo + (hi - lo) * (k + 1) as f64 / 8.0,
                    );
                    for (zn, zw) in fine.nodes.iter().zip(&fine.weights) {
                        let u = lo + (hi - lo) * zn;
                        let d = piece.point(u) - c;
                        let area = cross(d, piece.derivative(u)) * zw * (hi - lo);
                        sum.add(d, d.norm(), area, rho_c + grad.dot(&d) / 2.0);
                    }
                }
            });
            let closed = segment_moment(a, b, c, rho_c, grad);
            let nodes = [sum.sxx, sum.sxy, sum.syy];
            let size = nodes
                .iter()
                .chain(&closed)
                .fold(1e-300f64, |m, x| m.max(x.abs()));
            // Both take the distance h of the line from c as a difference: its rounding,
            // ε |a − c| / |h| relative, bounds how well the two can agree.
            let conditioning = 1e-15 * ((a - c).norm() + e.norm()) / off.abs();
            for (x, y) in closed.iter().zip(&nodes) {
                let err = (x - y).abs() / size;
                assert!(
                    err <= 1e-12 + conditioning,
                    "case {case}: {closed:?} vs {nodes:?}"
                );
                if conditioning < 1e-12 {
                    worst = worst.max(err);
                }
            }
        }
        eprintln!("segment moment: worst {worst:e}");
    }
}
