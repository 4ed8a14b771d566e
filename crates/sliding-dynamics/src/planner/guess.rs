//! Initial guesses: the bounds (4.63)–(4.65) and the default energy-balance guess.

use crate::body::BodyScales;
use graspless_core_types::{Pose2, Twist2};
use graspless_geometry::SupportModel;
use serde::{Deserialize, Serialize};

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

/// The default guess: a fast translation with the spin that its asymptotics predict,
/// falling back to [`energy_guess`] when the spin would not be small.
///
/// While `k|ω| ≪ |v|` the friction force is `−μ m g v̂` to first order, so the part slides
/// straight with `v = μg (T − t)`, `T = sqrt(2 d/(μg))`, and the torque is
/// `−μg ω J_∥/|v|` with `J_∥ = ∫∫ ρ (r·v̂)² dA` (the second moment along the motion, which
/// turns with the part). With `s = ln(T/(T − t))` this gives `d ln ω/ds = −J_∥(θ)/I₀`,
/// `dθ/ds = ω T e^{−s}`; for a constant ratio `a = J_∥/I₀` the turn is `ω₀ T/(1 + a)`.
/// The spin ω₀ that turns the part by Δθ is found by a secant search on this
/// one-dimensional model (no support-load evaluations).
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
    let Some(omega) = fast_translation_spin(props, psi, start.theta, dth, t_f) else {
        return fallback;
    };
    // Valid while the centre of rotation stays well outside the part.
    if props.gyration_radius * omega.abs() > 0.5 * v0 {
        return fallback;
    }
    Twist2::new(v0 * dx / dist, v0 * dy / dist, omega)
}

/// The turn of the fast-translation model (see [`default_guess`]) for a spin `omega0`.
fn fast_translation_turn(props: &BodyScales, psi: f64, theta0: f64, omega0: f64, t_f: f64) -> f64 {
    let [jxx, jxy, jyy] = props.second_moments;
    let a = |theta: f64| {
        let (s, c) = (psi - theta).sin_cos();
        (jxx * c * c + 2.0 * jxy * c * s + jyy * s * s) / props.inertia()
    };
    // y = (θ − θ₀, ln(ω/ω₀)); RK4 in s on [0, 12], then the tail at a frozen ratio. The
    // step h = 0.2 leaves a relative error of about 1e-5 in the turn, far below the model's
    // own (a few per cent at kω/|v| ≈ 0.15), at a hundredth of a slide's work; e^{−s} at the
    // nodes by products (one exp per evaluation, not two).
    let f = |decay: f64, y: [f64; 2]| [omega0 * y[1].exp() * t_f * decay, -a(theta0 + y[0])];
    let (h, n): (f64, usize) = (0.2, 60);
    let (half, full) = ((-0.5 * h).exp(), (-h).exp());
    let mut decay = 1.0;
    let mut y = [0.0, 0.0];
    for _ in 0..n {
        let k1 = f(decay, y);
        let k2 = f(
            decay * half,
            [y[0] + 0.5 * h * k1[0], y[1] + 0.5 * h * k1[1]],
        );
        let k3 = f(
            decay * half,
            [y[0] + 0.5 * h * k2[0], y[1] + 0.5 * h * k2[1]],
        );
        let k4 = f(decay * full, [y[0] + h * k3[0], y[1] + h * k3[1]]);
        for j in 0..2 {
            y[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
        }
        decay *= full;
    }
    y[0] + omega0 * y[1].exp() * t_f * decay / (1.0 + a(theta0 + y[0]))
}

/// The spin that turns the part by `dth` in the fast-translation model (secant search).
fn fast_translation_spin(
    props: &BodyScales,
    psi: f64,
    theta0: f64,
    dth: f64,
    t_f: f64,
) -> Option<f64> {
    if dth == 0.0 {
        return Some(0.0);
    }
    let g = |w: f64| fast_translation_turn(props, psi, theta0, w, t_f) - dth;
    let mut w0 = 1.5 * dth / t_f;
    let mut w1 = 1.2 * w0;
    let (mut g0, mut g1) = (g(w0), g(w1));
    for _ in 0..40 {
        if g1.abs() <= 1e-7 * dth.abs() {
            break;
        }
        let denom = g1 - g0;
        if !(denom.abs() > 0.0) {
            break;
        }
        let w2 = w1 - g1 * (w1 - w0) / denom;
        (w0, g0) = (w1, g1);
        w1 = w2;
        g1 = g(w1);
    }
    (w1.is_finite() && g1.abs() <= 1e-6 * dth.abs().max(1e-12)).then_some(w1)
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

    /// For a constant ratio a = J_∥/I₀ the fast-translation model turns ω₀ T/(1 + a):
    /// a uniform disk has a = 1/2. The RK4 step 0.2 in s leaves about 3e-6 of it (relative;
    /// the model itself is off by per cents on a real slide): 1e-5 relative is the bar.
    #[test]
    fn fast_translation_spin_of_a_disk() {
        let props = disk_props(0.05);
        let t_f = 0.6;
        let w = fast_translation_spin(&props, 0.3, 0.0, 1.2, t_f).unwrap();
        assert!((w - 1.2 * 1.5 / t_f).abs() < 3e-5, "{w}");
        assert_eq!(fast_translation_spin(&props, 0.3, 0.0, 0.0, t_f), Some(0.0));
        let w = fast_translation_spin(&props, 0.3, 0.0, -1.2, t_f).unwrap();
        assert!((w + 1.2 * 1.5 / t_f).abs() < 3e-5, "{w}");
    }
}
