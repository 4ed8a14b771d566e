//! Desired trajectories q_d(t) with their velocity and acceleration (§5.1.2, §6.1.2).
//!
//! [`Trajectory`] is the one interface the control laws read; the thesis's trajectories are
//! [`Polynomial`] (the constant-acceleration translations and turns (5.26)–(5.28), (6.39)–(6.40))
//! and [`Harmonic`] (the circle (6.38)). A user's own trajectory (an acceleration-to-release
//! profile, a spline) implements the trait.

use graspless_core_types::{Pose2, Twist2};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// The desired state at one instant, world frame: the part's COM pose and its derivatives.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DesiredState {
    /// q_d = (X_or, Y_or, θ_r) (m, m, rad).
    pub pose: Pose2,
    /// q̇_d (m/s, m/s, rad/s).
    pub velocity: Twist2,
    /// q̈_d (m/s², m/s², rad/s²).
    pub acceleration: Twist2,
}

impl DesiredState {
    /// The state from per-coordinate `(x, y, θ)` vectors of pose, velocity and acceleration.
    pub fn from_coordinates(q: Vector3<f64>, qd: Vector3<f64>, qdd: Vector3<f64>) -> Self {
        Self {
            pose: Pose2::from(q),
            velocity: Twist2::from(qd),
            acceleration: Twist2::from(qdd),
        }
    }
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
    /// Constant terms c₀ per coordinate (x, y, θ).
    pub c0: Vector3<f64>,
    /// Linear terms c₁.
    pub c1: Vector3<f64>,
    /// Quadratic terms c₂.
    pub c2: Vector3<f64>,
}

impl Trajectory for Polynomial {
    fn desired(&self, t: f64) -> DesiredState {
        DesiredState::from_coordinates(
            self.c0 + self.c1 * t + self.c2 * t * t,
            self.c1 + self.c2 * 2.0 * t,
            self.c2 * 2.0,
        )
    }
}

/// Per coordinate `q(t) = offset + a sin(ω t) + b cos(ω t)`.
///
/// Eq. (6.38): X = sin t, Y = cos t, θ = ½ sin t, i.e. `sin = (1, 0, ½)`, `cos = (0, 1, 0)`, ω = 1.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Harmonic {
    /// Constant offsets per coordinate (x, y, θ).
    pub offset: Vector3<f64>,
    /// Amplitudes of sin(ω t).
    pub sin: Vector3<f64>,
    /// Amplitudes of cos(ω t).
    pub cos: Vector3<f64>,
    /// Angular frequency ω (rad/s).
    pub omega: f64,
}

impl Trajectory for Harmonic {
    fn desired(&self, t: f64) -> DesiredState {
        let (s, c) = (self.omega * t).sin_cos();
        let w = self.omega;
        DesiredState::from_coordinates(
            self.offset + self.sin * s + self.cos * c,
            (self.sin * c - self.cos * s) * w,
            (self.sin * s + self.cos * c) * (-w * w),
        )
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
        let fin = |a: &Vector3<f64>| a.iter().all(|v| v.is_finite());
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
            let (pq, mq) = (Vector3::from(p.pose), Vector3::from(m.pose));
            let (pv, mv) = (Vector3::from(p.velocity), Vector3::from(m.velocity));
            let (v, a) = (Vector3::from(d.velocity), Vector3::from(d.acceleration));
            assert!(((pq - mq) / (2.0 * h) - v).amax() < 1e-8);
            assert!(((pv - mv) / (2.0 * h) - a).amax() < 1e-8);
        }
    }

    #[test]
    fn derivatives_are_consistent() {
        check_derivatives(&Polynomial {
            c0: Vector3::new(0.1, 0.0, 0.2),
            c1: Vector3::new(0.0, 1.0, 0.0),
            c2: Vector3::new(-0.1, -0.2, -0.1),
        });
        check_derivatives(&Harmonic {
            offset: Vector3::zeros(),
            sin: Vector3::new(1.0, 0.0, 0.5),
            cos: Vector3::new(0.0, 1.0, 0.0),
            omega: 1.0,
        });
    }
}
