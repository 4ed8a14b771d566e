//! A part carried by a rotor about a fixed axis: the fence thrower of §4.3.2 while the part
//! rides the fence against its stopper.
//!
//! The part sits at a fixed pose `seat` in the rotor's frame (origin on the axis O), so part
//! and rotor turn together: `(J + I₀ + m |Oo|²) θ̈ = τ − b θ̇ + T_O(θ̇)`, with `J` the rotor's
//! inertia, `b` its viscous damping, and `T_O` the support friction's torque about O for a
//! rotation about O. For a rotation about a fixed point the velocity directions over the part
//! are fixed in the rotor's frame, so the friction load (eqs. (4.13)–(4.17)) depends only on
//! the sign of θ̇: it is computed once for each sign. At rest the part sticks while
//! `|τ| ≤ |T_O|`.
//!
//! The rotor can only push the part forward: the push it must give along the centre of mass's
//! direction of motion is the tangential part of the plant's inverse dynamics
//! ([`PushedPlant::required_wrench_against`]), `N = (m a_o − F_support) · t̂`; a negative `N`
//! means the part leaves the rotor.

use super::PushedPlant;
use crate::SlidingError;
use graspless_core_types::{Pose2, Twist2, Wrench2};
use nalgebra::Vector2;

/// The part on its rotor.
#[derive(Debug, Clone)]
pub struct PivotedPart {
    plant: PushedPlant,
    /// The part's COM relative to the axis, rotor frame (m).
    offset: Vector2<f64>,
    /// The support's (force in the rotor frame, torque about O) for θ̇ > 0 and θ̇ < 0.
    loads: [(Vector2<f64>, f64); 2],
    /// J + I₀ + m |Oo|² (kg·m²).
    inertia: f64,
    rotor_inertia: f64,
    damping: f64,
}

/// The rotor's angle and speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RotorState {
    /// Angle θ (rad).
    pub angle: f64,
    /// Speed θ̇ (rad/s).
    pub speed: f64,
}

impl PivotedPart {
    /// The part of `plant` seated at `seat` (its COM pose in the rotor frame, origin on the
    /// axis) on a rotor of inertia `rotor_inertia` (kg·m², > 0) and viscous damping `damping`
    /// (N·m·s, ≥ 0).
    pub fn new(
        plant: PushedPlant,
        seat: Pose2,
        rotor_inertia: f64,
        damping: f64,
    ) -> Result<Self, SlidingError> {
        seat.validate()?;
        if !(rotor_inertia.is_finite() && rotor_inertia > 0.0) {
            return Err(SlidingError::setting(
                "rotor_inertia",
                format!("must be finite and positive, got {rotor_inertia}"),
            ));
        }
        if !(damping.is_finite() && damping >= 0.0) {
            return Err(SlidingError::setting(
                "damping",
                format!("must be finite and ≥ 0, got {damping}"),
            ));
        }
        let offset = seat.position();
        let in_body = Pose2::new(0.0, 0.0, seat.theta).inverse_rotate(offset);
        let load = |s: f64| {
            let tw = Twist2::new(-s * in_body.y, s * in_body.x, s);
            let w = plant.support().load(plant.part(), &tw);
            let f = Pose2::new(0.0, 0.0, seat.theta).rotate(w.force());
            (f, w.torque + offset.x * f.y - offset.y * f.x)
        };
        let loads = [load(1.0), load(-1.0)];
        let m = plant.mass_properties();
        let inertia = rotor_inertia + m.inertia() + m.mass() * offset.norm_squared();
        Ok(Self {
            plant,
            offset,
            loads,
            inertia,
            rotor_inertia,
            damping,
        })
    }

    /// The part's plant.
    pub fn plant(&self) -> &PushedPlant {
        &self.plant
    }

    /// The support's torque about the axis for a turn in the direction of `speed` (zero at
    /// rest): `T_O`.
    pub fn support_torque(&self, speed: f64) -> f64 {
        self.load(speed).map_or(0.0, |l| l.1)
    }

    fn load(&self, speed: f64) -> Option<(Vector2<f64>, f64)> {
        if speed > 0.0 {
            Some(self.loads[0])
        } else if speed < 0.0 {
            Some(self.loads[1])
        } else {
            None
        }
    }

    /// The rotor's angular acceleration under the torque `torque` at `speed`, with the part
    /// on it (`carrying`) or after it left (the rotor alone).
    pub fn acceleration(&self, torque: f64, speed: f64, carrying: bool) -> f64 {
        if !carrying {
            return (torque - self.damping * speed) / self.rotor_inertia;
        }
        match self.load(speed) {
            Some(l) => (torque - self.damping * speed + l.1) / self.inertia,
            None => {
                // At rest: stick while the torque is within the static friction about O.
                let hold = self.loads[0].1.abs();
                if torque.abs() <= hold {
                    0.0
                } else {
                    let l = if torque > 0.0 {
                        self.loads[0]
                    } else {
                        self.loads[1]
                    };
                    (torque + l.1) / self.inertia
                }
            }
        }
    }

    /// One step of length `h` of the carried part under the torque `torque` held, exact.
    ///
    /// For one sign of θ̇ the equation is affine, `I θ̈ = c − b θ̇` with `c = τ + T_O`, so
    /// with `x = b t / I`: `θ̇(t) = θ̇₀ e^{−x} + (c/I) t φ₁(x)` and
    /// `θ(t) = θ₀ + θ̇₀ t φ₁(x) + (c/I) t² φ₂(x)`, `φ₁ = (1 − e^{−x})/x`,
    /// `φ₂ = (x − 1 + e^{−x})/x²`. When `c` opposes the motion the speed reaches zero at
    /// `t* = (I/b) ln(1 − b θ̇₀/c)` (`−θ̇₀ I/c` undamped): the stop is located there, and
    /// from rest the part sticks while `|τ| ≤ |T_O|` or starts the other way. (A fixed-step
    /// RK4 smeared the friction's sign flip over the step and left the speed off by up to
    /// `T_O/I` times the step.)
    pub fn advance(&self, state: RotorState, torque: f64, h: f64) -> RotorState {
        let (i, b) = (self.inertia, self.damping);
        let (mut th, mut w, mut left) = (state.angle, state.speed, h);
        // At most a stop and a start from rest.
        for _ in 0..3 {
            if !(left > 0.0) {
                break;
            }
            let sign = if w != 0.0 {
                w.signum()
            } else if torque.abs() > self.loads[0].1.abs() {
                torque.signum()
            } else {
                break; // sticks for the rest of the step
            };
            let c = torque + self.load(sign).map_or(0.0, |l| l.1);
            // The time to the stop, if the motion decelerates to zero within the step.
            let stop = if w != 0.0 && c * sign < 0.0 {
                if b > 0.0 {
                    (i / b) * (-b * w / c).ln_1p()
                } else {
                    -w * i / c
                }
            } else {
                f64::INFINITY
            };
            let dt = stop.min(left);
            let x = b * dt / i;
            let (phi1, phi2) = phis(x);
            th += w * dt * phi1 + c / i * dt * dt * phi2;
            w = if dt == stop {
                0.0
            } else {
                w * (-x).exp() + c / i * dt * phi1
            };
            left -= dt;
        }
        RotorState {
            angle: th,
            speed: w,
        }
    }

    /// The push the rotor must give the part along the direction `sigma` (±1) of its motion
    /// at `speed` and angular acceleration `accel`: the tangential component of the inverse
    /// dynamics of the part's COM motion on the circle about the axis (rotor frame).
    pub fn push(&self, speed: f64, accel: f64, sigma: f64) -> f64 {
        let r = self.offset;
        let a = Vector2::new(-accel * r.y, accel * r.x) - speed * speed * r;
        let support = self
            .load(speed)
            .map_or(Wrench2::ZERO, |(f, _)| Wrench2::new(f.x, f.y, 0.0));
        let w = self
            .plant
            .required_wrench_against(&Twist2::new(a.x, a.y, accel), &support);
        let tangent = sigma * Vector2::new(-r.y, r.x) / r.norm();
        w.force().dot(&tangent)
    }
}

/// `φ₁(x) = (1 − e^{−x})/x` and `φ₂(x) = (x − 1 + e^{−x})/x²` for `x ≥ 0` (series below
/// 1e-3, where the closed forms cancel).
fn phis(x: f64) -> (f64, f64) {
    if x < 1e-3 {
        (
            1.0 - x / 2.0 + x * x / 6.0 - x * x * x / 24.0,
            0.5 - x / 6.0 + x * x / 24.0 - x * x * x / 120.0,
        )
    } else {
        let e = (-x).exp_m1();
        (-e / x, (x + e) / (x * x))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::SimulationSettings;
    use graspless_geometry::{Part, SupportModel};

    fn pivot(seat: Pose2) -> PivotedPart {
        let part = Part::disk(0.03, 10.0).unwrap();
        let plant = PushedPlant::new(
            part,
            SupportModel::new(0.3, 9.8).unwrap(),
            SimulationSettings::default(),
        )
        .unwrap();
        PivotedPart::new(plant, seat, 1e-3, 0.0).unwrap()
    }

    #[test]
    fn friction_torque_of_a_disk_carried_far_out_is_mu_m_g_r() {
        // A disk 0.5 m out: the friction is nearly μ m g against the motion at the COM.
        let p = pivot(Pose2::new(0.5, 0.0, 0.3));
        let m = p.plant().part().mass();
        let t = p.support_torque(1.0);
        assert!(
            (t + 0.3 * m * 9.8 * 0.5).abs() < 2e-3 * 0.3 * m * 9.8 * 0.5,
            "{t}"
        );
        assert_eq!(p.support_torque(-1.0), -t);
        // At rest a small torque does not move it; a large one does.
        assert_eq!(p.acceleration(0.5 * t.abs(), 0.0, true), 0.0);
        assert!(p.acceleration(2.0 * t.abs(), 0.0, true) > 0.0);
    }

    #[test]
    fn push_at_constant_speed_balances_friction_and_refuses_bad_rotors() {
        let p = pivot(Pose2::new(0.5, 0.0, 0.0));
        let m = p.plant().part().mass();
        // Turning at constant speed the push along the motion is the friction's magnitude.
        let n = p.push(2.0, 0.0, 1.0);
        assert!((n - 0.3 * m * 9.8).abs() < 2e-3 * 0.3 * m * 9.8, "{n}");
        // Braking harder than friction alone would needs a pull: negative.
        assert!(p.push(2.0, -100.0, 1.0) < 0.0);
        let plant = p.plant().clone();
        assert!(PivotedPart::new(plant.clone(), Pose2::IDENTITY, 0.0, 0.0).is_err());
        assert!(PivotedPart::new(plant, Pose2::IDENTITY, 1.0, -1.0).is_err());
    }

    /// A carried part coasting to a stop inside one step: it stops after `ω₀ I/|T_O|`
    /// having turned `ω₀² I/(2|T_O|)` (undamped) and stays (no torque); with damping the
    /// stop is `(I/b) ln(1 + b ω₀/|T_O|)`; a torque beyond the hold turns it back the other
    /// way with `(τ + |T_O|)/I`. RK4 over the same step (its stages straddling the stop, the
    /// friction's sign flipping between them) ended it still at ω₀.
    #[test]
    fn a_stop_inside_a_step_is_located() {
        let p = pivot(Pose2::new(0.5, 0.0, 0.0));
        let tf = p.support_torque(1.0).abs();
        let i = p.inertia;
        let w0 = 0.1;
        let t_stop = w0 * i / tf;
        let h = 3.0 * t_stop;
        let s = p.advance(
            RotorState {
                angle: 0.2,
                speed: w0,
            },
            0.0,
            h,
        );
        assert_eq!(s.speed, 0.0);
        let turned = w0 * w0 * i / (2.0 * tf);
        assert!(
            (s.angle - 0.2 - turned).abs() < 1e-12 * turned,
            "{s:?} vs {turned}"
        );
        // Split into steps: the same.
        let mut q = RotorState {
            angle: 0.2,
            speed: w0,
        };
        for _ in 0..7 {
            q = p.advance(q, 0.0, h / 7.0);
        }
        assert_eq!(q.speed, 0.0);
        assert!((q.angle - s.angle).abs() < 1e-14, "{q:?} vs {s:?}");
        // A torque 1.5 |T_O| against the motion: stops at ω₀ I/(2.5 |T_O|), then turns
        // back at 0.5 |T_O|/I.
        let tau = -1.5 * tf;
        let ts = w0 * i / (2.5 * tf);
        let back = p.advance(
            RotorState {
                angle: 0.0,
                speed: w0,
            },
            tau,
            h,
        );
        let a = 0.5 * tf / i;
        let w_end = -a * (h - ts);
        let th_end = 0.5 * w0 * ts - 0.5 * a * (h - ts).powi(2);
        assert!(
            (back.speed - w_end).abs() < 1e-12 * w_end.abs(),
            "{back:?} vs {w_end}"
        );
        assert!((back.angle - th_end).abs() < 1e-12, "{back:?} vs {th_end}");
        // Damped: the stop is (I/b) ln(1 + b ω₀/|T_O|), the speed exactly zero after it.
        let part = p.plant().clone();
        let b = 0.5 * tf / w0;
        let damped = PivotedPart::new(part, Pose2::new(0.5, 0.0, 0.0), 1e-3, b).unwrap();
        let stop = (damped.inertia / b) * (b * w0 / tf).ln_1p();
        let before = damped.advance(
            RotorState {
                angle: 0.0,
                speed: w0,
            },
            0.0,
            0.999 * stop,
        );
        let after = damped.advance(
            RotorState {
                angle: 0.0,
                speed: w0,
            },
            0.0,
            1.001 * stop,
        );
        assert!(
            before.speed > 0.0 && after.speed == 0.0,
            "{before:?} {after:?}"
        );
    }

    /// Away from a stop the exact step agrees with a fine RK4 of `I θ̈ = τ − b θ̇ + T_O`.
    #[test]
    fn the_exact_step_matches_a_fine_rk4() {
        let part = pivot(Pose2::IDENTITY).plant().clone();
        let p = PivotedPart::new(part, Pose2::new(0.3, 0.1, 0.4), 2e-3, 1e-3).unwrap();
        let tau = 3.0 * p.support_torque(1.0).abs();
        let f = |w: f64| p.acceleration(tau, w, true);
        for x in [1e-6, 0.3] {
            let h = x * p.inertia / 1e-3;
            let (mut th, mut w) = (0.0, 0.5);
            let n = 20_000;
            let dt = h / n as f64;
            for _ in 0..n {
                let (k1t, k1w) = (w, f(w));
                let (k2t, k2w) = (w + 0.5 * dt * k1w, f(w + 0.5 * dt * k1w));
                let (k3t, k3w) = (w + 0.5 * dt * k2w, f(w + 0.5 * dt * k2w));
                let (k4t, k4w) = (w + dt * k3w, f(w + dt * k3w));
                th += dt / 6.0 * (k1t + 2.0 * k2t + 2.0 * k3t + k4t);
                w += dt / 6.0 * (k1w + 2.0 * k2w + 2.0 * k3w + k4w);
            }
            let s = p.advance(
                RotorState {
                    angle: 0.0,
                    speed: 0.5,
                },
                tau,
                h,
            );
            assert!((s.speed - w).abs() < 1e-12 * w.abs(), "x {x}: {s:?} vs {w}");
            assert!(
                (s.angle - th).abs() < 1e-12 * th.abs(),
                "x {x}: {s:?} vs {th}"
            );
        }
    }
}
