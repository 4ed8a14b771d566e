//! Initial guesses: the bounds (4.63)–(4.65), the energy-balance guess and the default guess
//! on a four-point model of the part.

use crate::body::BodyScales;
use graspless_core_types::{Pose2, Twist2};
use graspless_geometry::SupportModel;
use nalgebra::{Matrix3, SMatrix, SVector, Vector3};
use serde::{Deserialize, Serialize};
use std::ops::Neg;

/// The bounds (4.63)–(4.65) on the release velocity for a displacement (ΔX, ΔY, Δθ).
///
/// `vx = sqrt(2μg|ΔX|)`, `vy = sqrt(2μg|ΔY|)` (4.63, per axis: ERRATA 10) and
/// `omega = sqrt(2μg|Δθ| ∫∫ r ρ dA / I₀)` (4.64 with the integral inside the root, ERRATA 9).
/// The thesis picks guesses with `0 < guess ≤ bound` (4.65), with the displacement's signs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct VelocityBounds {
    /// Bound on |Ẋ| (m/s), eq. (4.63).
    pub vx: f64,
    /// Bound on |Ẏ| (m/s), eq. (4.63).
    pub vy: f64,
    /// Bound on |θ̇| (rad/s), eq. (4.64) with ERRATA 9.
    pub omega: f64,
}

impl VelocityBounds {
    /// The bounds for the displacement from `start` to `goal` (world frame).
    pub fn new(props: &BodyScales, support: &SupportModel, start: &Pose2, goal: &Pose2) -> Self {
        let two_mug = 2.0 * support.deceleration();
        let dth = goal.theta - start.theta;
        Self {
            vx: (two_mug * (goal.x - start.x).abs()).sqrt(),
            vy: (two_mug * (goal.y - start.y).abs()).sqrt(),
            omega: (two_mug * dth.abs() * props.mean_radius * props.mass() / props.inertia())
                .sqrt(),
        }
    }

    /// The corner of the box (4.65) scaled by `fraction`, with the displacement's signs.
    pub fn corner(&self, start: &Pose2, goal: &Pose2, fraction: f64) -> Twist2 {
        let sgn = |d: f64| if d < 0.0 { -1.0 } else { 1.0 };
        Twist2::new(
            fraction * self.vx * sgn(goal.x - start.x),
            fraction * self.vy * sgn(goal.y - start.y),
            fraction * self.omega * sgn(goal.theta - start.theta),
        )
    }
}

/// The energy-balance guess `w₀ = 2μg (ΔX, ΔY, r̄ Δθ)`, `q = w/sqrt|w|`, `θ̇ = q₃/k`.
///
/// A translation by d needs `|q|² = 2μg d` and a spin in place by Δθ of a symmetric part
/// needs `k²θ̇² = 2μg r̄ Δθ`; the guess combines the two work budgets in quadrature, which lies
/// between the largest one and their sum (the friction work of the composite motion).
pub(crate) fn energy_guess(
    props: &BodyScales,
    support: &SupportModel,
    start: &Pose2,
    goal: &Pose2,
) -> Twist2 {
    let two_mug = 2.0 * support.deceleration();
    let w = [
        two_mug * (goal.x - start.x),
        two_mug * (goal.y - start.y),
        two_mug * props.mean_radius * (goal.theta - start.theta),
    ];
    let q = from_w(&w);
    Twist2::new(q[0], q[1], q[2] / props.gyration_radius)
}

/// The default guess: the release velocity that brings a four-point stand-in for the part
/// ([`PointModel`]) to rest at the goal, or the model's start (below) where the model's
/// slide fails.
///
/// The model's slide starts from the first-order fast translation: while `k|ω| ≪ |v|` the
/// friction force is `−μ m g v̂`, so the part slides straight with `v = μg (T − t)`,
/// `T = sqrt(2 d/(μg))`, and the torque is `−μg ω J_∥/|v|` with `J_∥ = ∫∫ ρ (r·v̂)² dA` (the
/// second moment along the motion), which for a constant ratio `a = J_∥/I₀` turns the part by
/// `ω₀ T/(1 + a)` (when that spin would not be small, k|ω₀| > |v|/2, the start is
/// [`energy_guess`]). A Newton step on the model (its Jacobian by forward differences)
/// corrects that start to second order in the spin and through the stop, where the
/// expansion fails.
pub(crate) fn default_guess(
    props: &BodyScales,
    support: &SupportModel,
    start: &Pose2,
    goal: &Pose2,
) -> Twist2 {
    let fallback = energy_guess(props, support, start, goal);
    let (dx, dy) = (goal.x - start.x, goal.y - start.y);
    let dist = dx.hypot(dy);
    let dth = goal.theta - start.theta;
    let mug = support.deceleration();
    if !(dist > 0.0 && dist.is_finite() && dth.is_finite()) {
        return fallback;
    }
    let v0 = (2.0 * mug * dist).sqrt();
    let t_f = v0 / mug;
    let psi = dy.atan2(dx);
    // The first-order start, with J_∥ at the half turn.
    let [jxx, jxy, jyy] = props.second_moments;
    let (sn, cs) = (psi - start.theta - 0.5 * dth).sin_cos();
    let a = (jxx * cs * cs + 2.0 * jxy * cs * sn + jyy * sn * sn) / props.inertia();
    let omega = dth * (1.0 + a) / t_f;
    let first = if props.gyration_radius * omega.abs() > 0.5 * v0 {
        fallback
    } else {
        Twist2::new(v0 * dx / dist, v0 * dy / dist, omega)
    };
    if dth == 0.0 {
        // A translation: exact (no torque about the centre of mass).
        return first;
    }
    PointModel::of(props)
        .solve(mug, start, goal, &first)
        .unwrap_or(first)
}

/// Newton steps on the point model in [`default_guess`] (each but the last one slide of the
/// model, after the slide at the start and three for its Jacobian).
const MODEL_STEPS: usize = 1;
/// The model's fixed RK4 step in the dissipation time τ (see [`crate::simulator`]): the speed
/// falls by e^{−τ} at most, so 0.3 takes about 17 steps to the closing speed. Against a step
/// of 0.01 it moves the model's pose at rest by at most 1.5e-4 m and 5e-4 rad at the Table
/// 4.1 velocities, below the model's own error there (up to 5e-4 m and 1.3e-2 rad).
const MODEL_STEP: f64 = 0.3;
/// The model's slide is closed with the direction frozen (as the simulator's) once the speed
/// has fallen to this fraction of the release speed.
const MODEL_CLOSING: f64 = 1e-2;

/// A stand-in for the part on the support: four point masses (body frame about the centre
/// of mass, lengths in units of the radius of gyration k, weights summing to one) with the
/// part's mass, centre of mass and second moments and, where four positive weights can
/// carry them, its third moments.
///
/// With `ε = k|ω|/|v|`, the load of a fast translation in coordinates along (a) and across
/// (b) the motion is, to second order,
/// `F_a = −μg [m − ω² J_aa/(2v²)]`, `F_b = −μg ω² J_ab/v²`,
/// `T = −μg [ω J_aa/v + (3/2)(ω²/v²) K_aab]` (`J`, `K` the second and third moments; the
/// spin lightens the braking, the path curves, and the torque depends on the part's
/// asymmetry along the motion): any point set with the same moments to order three has the
/// same expansion, and unlike the expansion its load stays a Coulomb load (dissipative,
/// bounded) to the stop, where the centre of rotation nears the part.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct PointModel {
    /// `(x/k, y/k, w/m)` per point.
    points: [[f64; 3]; 4],
    /// The radius of gyration k (m).
    k: f64,
}

impl PointModel {
    /// The model of `props`: its [`BodyScales::mass_points`] in units of k.
    pub(crate) fn of(props: &BodyScales) -> Self {
        let k = props.gyration_radius;
        Self {
            points: props.mass_points.map(|[x, y, w]| [x / k, y / k, w]),
            k,
        }
    }

    /// The scaled acceleration `ã = (F_X/m, F_Y/m, k T/I₀)/(μg)` for the direction `u` of
    /// `q = (Ẋ, Ẏ, kθ̇)` (world frame) at the orientation `(cos θ, sin θ)`.
    fn acceleration(&self, u: &[f64; 3], cs: f64, sn: f64) -> [f64; 3] {
        let (vx, vy) = (cs * u[0] + sn * u[1], cs * u[1] - sn * u[0]);
        let (mut fx, mut fy, mut t) = (0.0, 0.0, 0.0);
        for [px, py, w] in self.points {
            let (ux, uy) = (vx - u[2] * py, vy + u[2] * px);
            let n2 = ux * ux + uy * uy;
            if n2 > 0.0 {
                let f = w / n2.sqrt();
                fx -= f * ux;
                fy -= f * uy;
                t -= f * (px * uy - py * ux);
            }
        }
        [cs * fx - sn * fy, sn * fx + cs * fy, t]
    }

    /// The model's pose at rest for the release `velocity` at `start`: the simulator's
    /// dissipation-time equations (see [`crate::simulator`]) by RK4 at the fixed step
    /// [`MODEL_STEP`], with the orientation's cosine and sine as two more states (no sin in
    /// the steps), closed at [`MODEL_CLOSING`] of the release speed. `None` when the release
    /// is at rest or the model does not stop in 400 steps.
    pub(crate) fn final_pose(&self, mug: f64, start: &Pose2, velocity: &Twist2) -> Option<Pose2> {
        let k = self.k;
        let q = [velocity.vx, velocity.vy, k * velocity.omega];
        let s0 = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2]).sqrt();
        if !(s0 > 0.0 && s0.is_finite()) {
            return None;
        }
        let length = s0 * s0 / mug;
        let turn = length / k;
        // (û, ln(s/s₀), (X, Y, kθ) − start in units of s₀²/(μg), cos θ, sin θ).
        let rhs = |y: &[f64; 9]| -> [f64; 9] {
            let n = (y[0] * y[0] + y[1] * y[1] + y[2] * y[2]).sqrt();
            let u = [y[0] / n, y[1] / n, y[2] / n];
            let a = self.acceleration(&u, y[7], y[8]);
            let ua = u[0] * a[0] + u[1] * a[1] + u[2] * a[2];
            let s2 = (2.0 * y[3]).exp();
            let spin = turn * s2 * u[2];
            [
                a[0] - ua * u[0],
                a[1] - ua * u[1],
                a[2] - ua * u[2],
                ua,
                s2 * u[0],
                s2 * u[1],
                s2 * u[2],
                -spin * y[8],
                spin * y[7],
            ]
        };
        let (sn, cs) = start.theta.sin_cos();
        let mut y = [q[0] / s0, q[1] / s0, q[2] / s0, 0.0, 0.0, 0.0, 0.0, cs, sn];
        let h = MODEL_STEP;
        let closing = MODEL_CLOSING.ln();
        let mut steps = 0;
        let end = loop {
            let k1 = rhs(&y);
            if y[3] <= closing {
                break k1;
            }
            steps += 1;
            if steps > 400 || !y.iter().all(|v| v.is_finite()) {
                return None;
            }
            let at = |k: &[f64; 9], c: f64| std::array::from_fn(|j| y[j] + c * k[j]);
            let k2 = rhs(&at(&k1, 0.5 * h));
            let k3 = rhs(&at(&k2, 0.5 * h));
            let k4 = rhs(&at(&k3, h));
            for j in 0..9 {
                y[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
            }
        };
        // The rest with the direction frozen: s² û/(2|ṡ|) in the same units.
        let n = (y[0] * y[0] + y[1] * y[1] + y[2] * y[2]).sqrt();
        let rest = (2.0 * y[3]).exp() / (2.0 * end[3].abs() * n);
        let pose = Pose2::new(
            start.x + length * (y[4] + rest * y[0]),
            start.y + length * (y[5] + rest * y[1]),
            start.theta + turn * (y[6] + rest * y[2]),
        );
        pose.validate().is_ok().then_some(pose)
    }

    /// Newton steps on the model from `first` towards `goal`, in the planner's unknown
    /// `w = q|q|` (in which the stopping displacement is nearly linear) and its residual
    /// `(X − X_f, Y − Y_f, k(θ − θ_f))`: a forward-difference Jacobian at `first`, then
    /// Broyden's update; each step is kept only if it lowers the residual. `None` when the
    /// model's slide from `first` fails.
    fn solve(&self, mug: f64, start: &Pose2, goal: &Pose2, first: &Twist2) -> Option<Twist2> {
        let k = self.k;
        let velocity_of = |x: &Vector3<f64>| {
            let q = from_w(&[x[0], x[1], x[2]]);
            Twist2::new(q[0], q[1], q[2] / k)
        };
        let residual = |x: &Vector3<f64>| {
            let p = self.final_pose(mug, start, &velocity_of(x))?;
            Some(Vector3::new(
                p.x - goal.x,
                p.y - goal.y,
                k * (p.theta - goal.theta),
            ))
        };
        let mut x = Vector3::from(to_w(&[first.vx, first.vy, k * first.omega]));
        let mut r = residual(&x)?;
        let step = 1e-6 * x.norm();
        let mut jac = Matrix3::zeros();
        for j in 0..3 {
            let mut xj = x;
            xj[j] += step;
            jac.set_column(j, &((residual(&xj)? - r) / step));
        }
        for step in 1..=MODEL_STEPS {
            let Some(d) = jac.lu().solve(&(-r)) else {
                break;
            };
            if step == MODEL_STEPS {
                // The last step is taken without its slide (none longer than the unknown).
                if d.norm() <= x.norm() {
                    x += d;
                }
                break;
            }
            let xn = x + d;
            let Some(rn) = residual(&xn) else {
                break;
            };
            if !(rn.norm() < r.norm()) {
                break;
            }
            super::broyden_update(&mut jac, &d, &(rn - r));
            (x, r) = (xn, rn);
        }
        Some(velocity_of(&x))
    }
}

/// The four point masses of [`BodyScales::mass_points`] for a body of mass `m` and radius of
/// gyration `k` with these second and third moments (kg·m², kg·m³): the principal-axes rule
/// `(±sqrt(2 j₁), 0)`, `(0, ±sqrt(2 j₂))` (in units of k, weights ¼, j the principal second
/// moments over m k², which matches the moments to order two), moved by minimum-norm Newton
/// steps until it also matches the third moments, if that converges with positive weights
/// (else the rule as it was). Positions in m, weights as fractions of m.
pub(crate) fn four_point_rule(
    m: f64,
    k: f64,
    second: &[f64; 3],
    third: &[f64; 4],
) -> [[f64; 3]; 4] {
    let [jxx, jxy, jyy] = second.map(|j| j / (m * k * k));
    let third = third.map(|t| t / (m * k * k * k));
    let phi = 0.5 * (2.0 * jxy).atan2(jxx - jyy);
    let (s, c) = phi.sin_cos();
    let j1 = (c * c * jxx + 2.0 * s * c * jxy + s * s * jyy).max(0.0);
    let j2 = (s * s * jxx - 2.0 * s * c * jxy + c * c * jyy).max(0.0);
    let (c1, c2) = ((2.0 * j1).sqrt(), (2.0 * j2).sqrt());
    let rule = [
        [c1 * c, c1 * s, 0.25],
        [-c1 * c, -c1 * s, 0.25],
        [-c2 * s, c2 * c, 0.25],
        [c2 * s, -c2 * c, 0.25],
    ];
    let target = [
        1.0, 0.0, 0.0, jxx, jxy, jyy, third[0], third[1], third[2], third[3],
    ];
    match_moments(rule, &target)
        .unwrap_or(rule)
        .map(|[x, y, w]| [x * k, y * k, w])
}

/// The monomials of the moments [`match_moments`] matches, in its order:
/// `1, x, y, x², xy, y², x³, x²y, xy², y³`.
fn monomials(x: f64, y: f64) -> [f64; 10] {
    [
        1.0,
        x,
        y,
        x * x,
        x * y,
        y * y,
        x * x * x,
        x * x * y,
        x * y * y,
        y * y * y,
    ]
}

/// Minimum-norm Newton steps on the positions and weights of `rule` until its moments
/// `[Σw, Σwx, Σwy, Σwx², Σwxy, Σwy², Σwx³, Σwx²y, Σwxy², Σwy³]` are `target` (to 1e-12);
/// `None` if they do not converge in 20 steps or a weight ends below 1 %.
fn match_moments(rule: [[f64; 3]; 4], target: &[f64; 10]) -> Option<[[f64; 3]; 4]> {
    let mut pts = rule;
    for _ in 0..20 {
        let mut res = SVector::<f64, 10>::from_column_slice(target).neg();
        let mut jac = SMatrix::<f64, 10, 12>::zeros();
        for (i, &[x, y, w]) in pts.iter().enumerate() {
            let mono = monomials(x, y);
            let dx = [
                0.0,
                1.0,
                0.0,
                2.0 * x,
                y,
                0.0,
                3.0 * x * x,
                2.0 * x * y,
                y * y,
                0.0,
            ];
            let dy = [
                0.0,
                0.0,
                1.0,
                0.0,
                x,
                2.0 * y,
                0.0,
                x * x,
                2.0 * x * y,
                3.0 * y * y,
            ];
            for r in 0..10 {
                res[r] += w * mono[r];
                jac[(r, 3 * i)] = w * dx[r];
                jac[(r, 3 * i + 1)] = w * dy[r];
                jac[(r, 3 * i + 2)] = mono[r];
            }
        }
        if res.norm() <= 1e-12 {
            return pts.iter().all(|p| p[2] >= 0.01).then_some(pts);
        }
        let y = (jac * jac.transpose()).lu().solve(&res)?;
        let d = jac.transpose() * y;
        for (i, p) in pts.iter_mut().enumerate() {
            for j in 0..3 {
                p[j] -= d[3 * i + j];
            }
        }
        if !pts.iter().flatten().all(|v| v.is_finite()) {
            return None;
        }
    }
    None
}

/// `q = w / sqrt|w|` (the inverse of `w = q|q|`).
pub(crate) fn from_w(w: &[f64; 3]) -> [f64; 3] {
    let n = (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]).sqrt();
    if n == 0.0 {
        return [0.0; 3];
    }
    let r = n.sqrt();
    [w[0] / r, w[1] / r, w[2] / r]
}

/// `w = q |q|`.
pub(crate) fn to_w(q: &[f64; 3]) -> [f64; 3] {
    let n = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2]).sqrt();
    [q[0] * n, q[1] * n, q[2] * n]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn disk_props(r: f64) -> BodyScales {
        // Uniform disk of unit mass: I = r²/2, r̄ = 2r/3, J_xx = J_yy = r²/4.
        BodyScales {
            mass_properties: graspless_geometry::MassProperties {
                mass: 1.0,
                com: nalgebra::Vector2::zeros(),
                inertia: 0.5 * r * r,
            },
            gyration_radius: r / 2f64.sqrt(),
            mean_radius: 2.0 * r / 3.0,
            second_moments: [0.25 * r * r, 0.0, 0.25 * r * r],
            third_moments: [0.0; 4],
            mass_points: four_point_rule(
                1.0,
                r / 2f64.sqrt(),
                &[0.25 * r * r, 0.0, 0.25 * r * r],
                &[0.0; 4],
            ),
        }
    }

    #[test]
    fn w_round_trips() {
        for q in [[0.3, -0.2, 0.05], [0.0, 0.0, 1.0], [1e-8, 2e-8, 0.0]] {
            let back = from_w(&to_w(&q));
            for i in 0..3 {
                assert!((back[i] - q[i]).abs() < 1e-15);
            }
        }
        assert_eq!(from_w(&[0.0; 3]), [0.0; 3]);
    }

    #[test]
    fn guesses_are_exact_for_a_translation_and_inside_the_box() {
        let props = disk_props(0.05);
        let support = SupportModel::new(0.2, 9.8).unwrap();
        let support = &support;
        let goal = Pose2::new(0.3, -0.4, 0.0);
        for g in [
            default_guess(&props, support, &Pose2::IDENTITY, &goal),
            energy_guess(&props, support, &Pose2::IDENTITY, &goal),
        ] {
            let v = (2.0 * 0.2 * 9.8 * 0.5f64).sqrt();
            assert!((g.vx - 0.6 * v).abs() < 1e-12 && (g.vy + 0.8 * v).abs() < 1e-12);
            assert!(g.omega.abs() < 1e-12);
        }
        let goal = Pose2::new(0.3, 0.1, 1.5);
        let b = VelocityBounds::new(&props, support, &Pose2::IDENTITY, &goal);
        for g in [
            default_guess(&props, support, &Pose2::IDENTITY, &goal),
            energy_guess(&props, support, &Pose2::IDENTITY, &goal),
        ] {
            assert!(g.vx > 0.0 && g.vx <= b.vx && g.vy > 0.0 && g.vy <= b.vy);
            assert!(g.omega > 0.0 && g.omega <= b.omega);
        }
        let c = b.corner(&Pose2::IDENTITY, &Pose2::new(-0.3, 0.1, -1.5), 0.5);
        assert!(c.vx < 0.0 && c.vy > 0.0 && c.omega < 0.0);
    }

    fn thesis_part(name: &str) -> graspless_geometry::Part {
        graspless_thesis_data::ch4::part(name).unwrap().unwrap()
    }

    /// The four points carry the part's moments to order three (the Newton steps converged
    /// with positive weights on all six thesis parts, none fell back to the order-two rule).
    #[test]
    fn four_points_match_the_moments_to_order_three() {
        for name in graspless_thesis_data::ch4::PART_NAMES {
            let part = thesis_part(name);
            let props = BodyScales::of(&part).unwrap();
            let (m, k) = (props.mass(), props.gyration_radius);
            let mut got = [0.0; 10];
            for [x, y, w] in props.mass_points {
                assert!(w > 0.01, "{name}: weight {w}");
                for (g, t) in got.iter_mut().zip(monomials(x, y)) {
                    *g += w * m * t;
                }
            }
            let [jxx, jxy, jyy] = props.second_moments;
            let want = [m, 0.0, 0.0, jxx, jxy, jyy];
            let want: Vec<f64> = want
                .iter()
                .chain(props.third_moments.iter())
                .copied()
                .collect();
            for (i, (g, w)) in got.iter().zip(&want).enumerate() {
                let order = [0, 1, 1, 2, 2, 2, 3, 3, 3, 3][i];
                let scale = m * k.powi(order);
                assert!(
                    (g - w).abs() <= 1e-9 * scale,
                    "{name}: moment {i}: {g} vs {w}"
                );
            }
        }
    }

    /// The model's load is the part's to second order in ε = kω/|v| (geometry's
    /// `SupportModel::load`): its error falls as ε³ (halving ε divides it by 6.5–9 on the
    /// triangle, an asymmetric part), where the order-two rule (the same points before the
    /// Newton steps, third moments zero) leaves a torque error that falls only as ε².
    #[test]
    fn point_load_has_the_parts_second_order_expansion() {
        let part = thesis_part("triangle");
        let props = BodyScales::of(&part).unwrap();
        let support = SupportModel::new(0.11, 9.8).unwrap();
        let (m, k, i0) = (props.mass(), props.gyration_radius, props.inertia());
        let mug = support.deceleration();
        let matched = PointModel::of(&props);
        let plain = PointModel {
            points: four_point_rule(m, k, &props.second_moments, &[0.0; 4])
                .map(|[x, y, w]| [x / k, y / k, w]),
            k,
        };
        let error = |model: &PointModel, eps: f64| {
            let (sn, cs) = 0.7f64.sin_cos();
            let twist = Twist2::new(cs, sn, eps / k);
            let w = support.load(&part, &twist);
            let exact = [
                w.fx / (m * mug),
                w.fy / (m * mug),
                k * w.torque / (i0 * mug),
            ];
            let n = (1.0 + eps * eps).sqrt();
            let a = model.acceleration(&[cs / n, sn / n, eps / n], 1.0, 0.0);
            // ã of the direction û: the load of the twist, the same for any speed.
            [0, 1, 2].map(|j| (a[j] - exact[j]).abs())
        };
        // Torque (the third moments' term): ε³ or faster (ratio 10.6 here) against ε² (3.8).
        let (big, small) = (error(&matched, 0.04), error(&matched, 0.02));
        assert!(big[2] < 3e-6 && small[2] < 3e-7, "{big:?} {small:?}");
        assert!(big[2] / small[2] > 7.0, "ratio {}", big[2] / small[2]);
        let (pbig, psmall) = (error(&plain, 0.04), error(&plain, 0.02));
        let ratio = pbig[2] / psmall[2];
        assert!(
            ratio > 3.0 && ratio < 5.0,
            "order-two torque: ratio {ratio}"
        );
        assert!(psmall[2] > 30.0 * small[2], "{psmall:?} {small:?}");
        // Force: both rules have it to second order (ε³ errors, 1e-5 at ε = 0.04 for the
        // order-two rule); the matched one's, 1e-9–8e-8 there, meets the load's own rounding.
        assert!(big[0] < 1e-7 && big[1] < 1e-7, "{big:?}");
        let ratio = pbig[0] / psmall[0];
        assert!(ratio > 6.5 && ratio < 9.5, "order-two force: ratio {ratio}");
    }

    /// The model's slide from the Table 4.1 velocity against the simulator's: within 0.5 mm
    /// and 0.015 rad on the six parts (its error; the 1-D fast-translation model that this
    /// guess replaced missed the curved part's goal by 3.7 mm and 0.029 rad).
    #[test]
    fn point_model_slides_near_the_simulator() {
        let support = SupportModel::new(0.11, 9.8).unwrap();
        for name in graspless_thesis_data::ch4::PART_NAMES {
            let part = thesis_part(name);
            let row = graspless_thesis_data::ch4::table_4_1_row(name).unwrap();
            let [vx, vy, omega] = row.planned;
            let v = Twist2::new(vx, vy, omega);
            let sim = crate::SlideSimulator::new(&part, support.clone()).unwrap();
            let (p, _) = sim.final_pose(&Pose2::IDENTITY, &v).unwrap();
            let model = PointModel::of(sim.mass_properties());
            let q = model
                .final_pose(support.deceleration(), &Pose2::IDENTITY, &v)
                .unwrap();
            let (dp, dth) = ((q.x - p.x).hypot(q.y - p.y), q.theta - p.theta);
            assert!(
                dp < 5e-4 && dth.abs() < 1.5e-2,
                "{name}: {dp:e} m, {dth:e} rad"
            );
        }
    }
}
