//! A reference for the fence thrower's swing (§4.3.2): a part seated on a rotor (the fence)
//! turning about a fixed axis O, on a level support with Coulomb friction, sharing no code
//! with `graspless-sliding-dynamics`' `PivotedPart` or `graspless_geometry::support`.
//!
//! - **Its own cell cloud and friction sum about the pivot.** A [`CellCloud::clipped`] cloud
//!   of the part (area and centre of mass exact for a uniform density), placed at its seat
//!   in the rotor frame. Turning at θ̇ about O, the cell at `q_i` from O moves at `θ̇ |q_i|`
//!   across `q_i` and is braked by `μ g m_i` against it: the support's torque about O is
//!   `−sgn(θ̇) μ g Σ m_i ⟨|q|⟩_i`, each cell's mean distance taken to second order over the
//!   cell (`|q_i| + s_i / (2 |q_i|)`, `s_i` the cell's spread per axis), and its force
//!   `−sgn(θ̇) μ g Σ m_i ẑ × q̂_i`.
//! - **Its own dynamics.** `(J + Σ m_i (|q_i|² + 2 s_i)) θ̈ = τ − b θ̇ − sgn(θ̇) T_f` while
//!   turning (J, b the rotor's inertia and viscous damping); at rest the part and rotor stick
//!   while `|τ| ≤ T_f` and start the other way than they would otherwise.
//! - **Its own integrator: the exact solution.** Over a servo period the torque is held, and
//!   between sign changes of θ̇ the equation is linear with constant coefficients:
//!   `θ̇(t) = θ̇₀ + a₀ t φ(t/T)`, `θ(t) = θ₀ + θ̇₀ t + a₀ t² ψ(t/T)` with `T = I/b`,
//!   `a₀` the acceleration at the start, `φ(x) = (1 − e^{−x})/x`, `ψ(x) = (x − 1 + e^{−x})/x²`
//!   (series below x = 1e-3; `φ = 1`, `ψ = ½` without damping). A stop inside the period is
//!   found in closed form (`t* = −T ln(1 + θ̇₀/(a₀ T))`, or `−θ̇₀/a₀` undamped) and the rest of the period starts at
//!   rest.
//! - **Its own release rule.** The fence and stopper can only push: the push they give the
//!   part along its centre of mass's motion `t̂ = σ ẑ × q̂_o` is the tangential part of
//!   `m a_o − F_support`, `N = σ (m θ̈ |q_o| + sgn(θ̇) μ g Σ m_i q̂_i · q̂_o)` (the centripetal
//!   acceleration is normal to `t̂`); the part leaves once N turns negative.
//!
//! Accuracy: the closed forms of a disk pivoted at its centre (`T_f = (2/3) μ m g R`;
//! spin-up under a constant torque, spin-down, stick) to the cloud's quadrature, 1e-5 of
//! `T_f` (`tests/tests/thrower_swing_reference.rs`); the integrator is exact for a held
//! torque.

use crate::cell_cloud::CellCloud;
use crate::outline::Outline;
use graspless_core_types::Pose2;
use graspless_geometry::Part;
use nalgebra::Vector2;

/// The swing's state: rotor angle (rad) and speed (rad/s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Swing {
    /// Angle θ (rad).
    pub angle: f64,
    /// Speed θ̇ (rad/s).
    pub speed: f64,
}

/// The reference for a part seated on a rotor (see the module docs).
#[derive(Debug, Clone)]
pub struct PivotedReference {
    /// Cells relative to the axis (rotor frame), with masses and spreads.
    cells: Vec<(Vector2<f64>, f64, f64)>,
    mass: f64,
    /// The part's centre of mass from the axis (rotor frame).
    offset: Vector2<f64>,
    /// Total inertia about the axis (kg·m²).
    inertia: f64,
    damping: f64,
    mu_g: f64,
    /// `μ g Σ m_i ⟨|q|⟩_i` (N·m).
    friction_torque: f64,
    /// `Σ m_i q̂_i · q̂_o` (kg).
    along: f64,
}

impl PivotedReference {
    /// The reference for `part` seated at `seat` (its centre of mass pose in the rotor
    /// frame, origin on the axis) on a rotor of inertia `rotor_inertia` and viscous damping
    /// `damping`, on a support of friction `mu` under gravity `g` (pressure ∝ the part's
    /// density): a 60 × 60 clipped cloud refined twice at density jumps.
    pub fn new(
        part: &Part,
        seat: &Pose2,
        rotor_inertia: f64,
        damping: f64,
        mu: f64,
        g: f64,
    ) -> Self {
        let outline = Outline::new(part, 0.0).expect("a convex part");
        let cloud = CellCloud::clipped(part, &outline, 60, 2);
        let cells: Vec<(Vector2<f64>, f64, f64)> = cloud
            .points
            .iter()
            .zip(&cloud.masses)
            .zip(&cloud.spreads)
            .map(|((p, m), s)| (seat.transform_point(p + cloud.com), *m, *s))
            .collect();
        let mass = cloud.mass;
        let offset = cells.iter().map(|(q, m, _)| q * *m).sum::<Vector2<f64>>() / mass;
        let inertia = rotor_inertia
            + cells
                .iter()
                .map(|(q, m, s)| m * (q.norm_squared() + 2.0 * s))
                .sum::<f64>();
        let mean_distance = |q: &Vector2<f64>, s: f64| {
            let r = q.norm();
            if r > 0.0 {
                r + s / (2.0 * r)
            } else {
                0.0
            }
        };
        let friction_torque = mu
            * g
            * cells
                .iter()
                .map(|(q, m, s)| m * mean_distance(q, *s))
                .sum::<f64>();
        let o = offset / offset.norm();
        let along = cells
            .iter()
            .filter(|(q, _, _)| q.norm() > 0.0)
            .map(|(q, m, _)| m * q.dot(&o) / q.norm())
            .sum();
        Self {
            cells,
            mass,
            offset,
            inertia,
            damping,
            mu_g: mu * g,
            friction_torque,
            along,
        }
    }

    /// The same reference with the support friction scaled by `factor` (a mutated model).
    pub fn with_friction_scaled(mut self, factor: f64) -> Self {
        self.mu_g *= factor;
        self.friction_torque *= factor;
        self
    }

    /// The same reference with the part's inertia about its own centre of mass only (the
    /// parallel-axis term `m |Oo|²` dropped: a mutated model).
    pub fn without_parallel_axis(mut self) -> Self {
        self.inertia -= self.mass * self.offset.norm_squared();
        self
    }

    /// The support's friction torque about the axis while turning (N·m, ≥ 0).
    pub fn friction_torque(&self) -> f64 {
        self.friction_torque
    }

    /// The total inertia about the axis (kg·m²).
    pub fn inertia(&self) -> f64 {
        self.inertia
    }

    /// The cloud's mass (kg) and its centre of mass from the axis (rotor frame).
    pub fn mass_and_offset(&self) -> (f64, Vector2<f64>) {
        (self.mass, self.offset)
    }

    /// Number of cells.
    pub fn cells(&self) -> usize {
        self.cells.len()
    }

    /// The acceleration while turning with sign `sign` (±1) at `speed` under `torque`.
    fn accel(&self, torque: f64, speed: f64, sign: f64) -> f64 {
        (torque - self.damping * speed - sign * self.friction_torque) / self.inertia
    }

    /// The rotor's angular acceleration at `state` under `torque` (0 while it sticks).
    pub fn acceleration(&self, state: &Swing, torque: f64) -> f64 {
        if state.speed != 0.0 {
            self.accel(torque, state.speed, state.speed.signum())
        } else if torque.abs() <= self.friction_torque {
            0.0
        } else {
            self.accel(torque, 0.0, torque.signum())
        }
    }

    /// The push N the fence gives the part along its motion `σ` (±1) at `state` under
    /// `torque` (N; see the module docs).
    pub fn push(&self, state: &Swing, torque: f64, sigma: f64) -> f64 {
        let a = self.acceleration(state, torque);
        let sign = if state.speed != 0.0 {
            state.speed.signum()
        } else {
            0.0
        };
        sigma * (self.mass * a * self.offset.norm() + sign * self.mu_g * self.along)
    }

    /// The state after `h` seconds from `state` under the held `torque` (exact).
    pub fn advance(&self, state: &Swing, torque: f64, h: f64) -> Swing {
        let mut s = *state;
        let mut left = h;
        for _ in 0..3 {
            if left <= 0.0 {
                break;
            }
            let sign = if s.speed != 0.0 {
                s.speed.signum()
            } else if torque.abs() <= self.friction_torque {
                return s; // sticks for the rest of the period
            } else {
                torque.signum()
            };
            let a0 = self.accel(torque, s.speed, sign);
            // A stop within the period?
            let stop = if s.speed * a0 < 0.0 {
                if self.damping > 0.0 {
                    let tt = self.inertia / self.damping;
                    let z = s.speed / (a0 * tt);
                    (z > -1.0).then(|| -tt * z.ln_1p())
                } else {
                    Some(-s.speed / a0)
                }
            } else {
                None
            };
            match stop {
                Some(t) if t < left => {
                    s.angle += self.angle_gain(s.speed, a0, t);
                    s.speed = 0.0;
                    left -= t;
                }
                _ => {
                    let x = self.damping * left / self.inertia;
                    s.angle += self.angle_gain(s.speed, a0, left);
                    s.speed += a0 * left * phi(x);
                    return s;
                }
            }
        }
        s
    }

    fn angle_gain(&self, w0: f64, a0: f64, t: f64) -> f64 {
        let x = self.damping * t / self.inertia;
        w0 * t + a0 * t * t * psi(x)
    }
}

/// `(1 − e^{−x})/x`.
fn phi(x: f64) -> f64 {
    if x < 1e-3 {
        1.0 - x / 2.0 + x * x / 6.0 - x * x * x / 24.0
    } else {
        -(-x).exp_m1() / x
    }
}

/// `(x − 1 + e^{−x})/x²`.
fn psi(x: f64) -> f64 {
    if x < 1e-3 {
        0.5 - x / 6.0 + x * x / 24.0 - x * x * x / 120.0
    } else {
        (x + (-x).exp_m1()) / (x * x)
    }
}
