//! Desired trajectories q_d(t) with their velocity and acceleration (§5.1.2, §6.1.2).
//!
//! [`Trajectory`] is the one interface the control laws read; the thesis's trajectories are
//! [`Polynomial`] (the constant-acceleration translations and turns (5.26)–(5.28), (6.39)–(6.40))
//! and [`Harmonic`] (the circle (6.38)). A user's own trajectory (an acceleration-to-release
//! profile, a spline) implements the trait.

use serde::{Deserialize, Serialize};

/// The desired state at one instant, world frame (x, y, θ) of the part's COM.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DesiredState {
    /// q_d = (X_or, Y_or, θ_r) (m, m, rad).
    pub pose: [f64; 3],
    /// q̇_d (m/s, m/s, rad/s).
    pub velocity: [f64; 3],
    /// q̈_d (m/s², m/s², rad/s²).
    pub acceleration: [f64; 3],
}

/// A twice-differentiable desired trajectory.
pub trait Trajectory {
    /// The desired pose, velocity and acceleration at time `t` (s).
    fn desired(&self, t: f64) -> DesiredState;
}

impl<T: Trajectory + ?Sized> Trajectory for &T {
    fn desired(&self, t: f64) -> DesiredState {
        (**self).desired(t)
    }
}

impl<T: Trajectory + ?Sized> Trajectory for Box<T> {
    fn desired(&self, t: f64) -> DesiredState {
        (**self).desired(t)
    }
}

/// Per coordinate `q(t) = c₀ + c₁ t + c₂ t²` (a constant acceleration 2c₂).
///
/// Eq. (5.26)–(5.27): `c₂ = (−1/10, −1/5, 0)`; eq. (5.28): `c₂ = (−1/10, −1/5, −1/10)`;
/// eq. (6.39)–(6.40) equals (5.26).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Polynomial {
    /// Constant terms c₀ per coordinate.
    pub c0: [f64; 3],
    /// Linear terms c₁.
    pub c1: [f64; 3],
    /// Quadratic terms c₂.
    pub c2: [f64; 3],
}

impl Trajectory for Polynomial {
    fn desired(&self, t: f64) -> DesiredState {
        let f = |k: usize| self.c0[k] + self.c1[k] * t + self.c2[k] * t * t;
        let v = |k: usize| self.c1[k] + 2.0 * self.c2[k] * t;
        DesiredState {
            pose: [f(0), f(1), f(2)],
            velocity: [v(0), v(1), v(2)],
            acceleration: [2.0 * self.c2[0], 2.0 * self.c2[1], 2.0 * self.c2[2]],
        }
    }
}

/// Per coordinate `q(t) = offset + a sin(ω t) + b cos(ω t)`.
///
/// Eq. (6.38): X = sin t, Y = cos t, θ = ½ sin t, i.e. `sin = (1, 0, ½)`, `cos = (0, 1, 0)`, ω = 1.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Harmonic {
    /// Constant offsets.
    pub offset: [f64; 3],
    /// Amplitudes of sin(ω t).
    pub sin: [f64; 3],
    /// Amplitudes of cos(ω t).
    pub cos: [f64; 3],
    /// Angular frequency ω (rad/s).
    pub omega: f64,
}

impl Trajectory for Harmonic {
    fn desired(&self, t: f64) -> DesiredState {
        let (s, c) = (self.omega * t).sin_cos();
        let w = self.omega;
        let p = |k: usize| self.offset[k] + self.sin[k] * s + self.cos[k] * c;
        let v = |k: usize| w * (self.sin[k] * c - self.cos[k] * s);
        let a = |k: usize| -w * w * (self.sin[k] * s + self.cos[k] * c);
        DesiredState {
            pose: [p(0), p(1), p(2)],
            velocity: [v(0), v(1), v(2)],
            acceleration: [a(0), a(1), a(2)],
        }
    }
}

/// A trajectory given in a scenario file (serde, tagged by `kind`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum TrajectorySpec {
    /// A [`Polynomial`].
    Polynomial(Polynomial),
    /// A [`Harmonic`].
    Harmonic(Harmonic),
}

impl TrajectorySpec {
    /// Whether every coefficient is finite (and ω finite).
    pub fn is_finite(&self) -> bool {
        let fin = |a: &[f64; 3]| a.iter().all(|v| v.is_finite());
        match self {
            TrajectorySpec::Polynomial(p) => fin(&p.c0) && fin(&p.c1) && fin(&p.c2),
            TrajectorySpec::Harmonic(h) => {
                fin(&h.offset) && fin(&h.sin) && fin(&h.cos) && h.omega.is_finite()
            }
        }
    }
}

impl Trajectory for TrajectorySpec {
    fn desired(&self, t: f64) -> DesiredState {
        match self {
            TrajectorySpec::Polynomial(p) => p.desired(t),
            TrajectorySpec::Harmonic(h) => h.desired(t),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Central differences of pose and velocity reproduce velocity and acceleration.
    fn check_derivatives(tr: &dyn Trajectory) {
        let h = 1e-5;
        for t in [0.0, 0.3, 1.7, 4.0] {
            let (m, p, d) = (tr.desired(t - h), tr.desired(t + h), tr.desired(t));
            for k in 0..3 {
                assert!(((p.pose[k] - m.pose[k]) / (2.0 * h) - d.velocity[k]).abs() < 1e-8);
                assert!(
                    ((p.velocity[k] - m.velocity[k]) / (2.0 * h) - d.acceleration[k]).abs() < 1e-8
                );
            }
        }
    }

    #[test]
    fn derivatives_are_consistent() {
        check_derivatives(&Polynomial {
            c0: [0.1, 0.0, 0.2],
            c1: [0.0, 1.0, 0.0],
            c2: [-0.1, -0.2, -0.1],
        });
        check_derivatives(&Harmonic {
            offset: [0.0; 3],
            sin: [1.0, 0.0, 0.5],
            cos: [0.0, 1.0, 0.0],
            omega: 1.0,
        });
    }
}
