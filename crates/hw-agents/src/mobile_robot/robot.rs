//! The two-mode robot itself (§1.1, §2.4): two driven wheels, the right one always at the
//! constant motor speed, the left one at full or at a reduced ("half") speed, and what its
//! two modes make of it — the R radius, the angular speed and the push speed.

use crate::error::positive;
use crate::AgentError;
use graspless_core_types::Twist2;
use graspless_quasistatic_push::stable_push::{Motion, PushPrimitives};
use serde::{Deserialize, Serialize};

/// A differential-drive robot that can only run both wheels at the same speed (P) or the left
/// wheel at a fraction of the right one's (R).
///
/// Robot frame: origin at the middle of the wheel axle, heading along its `+y` axis (the
/// push direction of the planner's P motion), left wheel at `(−b/2, 0)`, right wheel at
/// `(b/2, 0)`. With the right wheel's rim speed `v = ω_m ρ` and the left one's `k v`:
///
/// - **P**: both at `v` — the robot moves straight at `v`;
/// - **R**: the left at `k v` — the robot turns CCW at `Ω = (1 − k) v / b` about the point
///   `R = b (1 + k) / (2 (1 − k))` to its left, its axle centre moving at `R Ω = (1 + k) v / 2`.
///
/// With the thesis's half speed, `k = ½`: `R = 1.5 b`, `Ω = v / (2b)`. Defaults: a
/// 10 cm wheel base, so that `R = 15 cm`, the thesis's unit (§2.4); 2 cm wheels at 5 rad/s
/// (`v = 0.1 m/s`, `Ω = 0.5 rad/s`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct TwoModeRobot {
    /// Distance between the wheels' contact points, b (m, default 0.1).
    pub wheel_base: f64,
    /// Wheel radius ρ (m, default 0.02).
    pub wheel_radius: f64,
    /// Speed of the constant motor, ω_m (wheel rad/s, default 5).
    pub motor_speed: f64,
    /// The left wheel's speed in the R mode as a fraction k of the full speed (default 0.5,
    /// "half voltage"); in (0, 1).
    pub slow_ratio: f64,
}

impl Default for TwoModeRobot {
    fn default() -> Self {
        Self {
            wheel_base: 0.1,
            wheel_radius: 0.02,
            motor_speed: 5.0,
            slow_ratio: 0.5,
        }
    }
}

impl TwoModeRobot {
    /// Checks every field.
    pub fn validate(&self) -> Result<Self, AgentError> {
        positive("wheel_base", self.wheel_base)?;
        positive("wheel_radius", self.wheel_radius)?;
        positive("motor_speed", self.motor_speed)?;
        if !(self.slow_ratio > 0.0 && self.slow_ratio < 1.0) {
            return Err(AgentError::setting(
                "slow_ratio",
                format!("must be in (0, 1), got {}", self.slow_ratio),
            ));
        }
        // Valid inputs can still derive an unusable robot: 1e-308 m wheels turn at 0 rad/s.
        for (name, value) in [
            ("push speed (motor_speed × wheel_radius)", self.push_speed()),
            ("angular speed (1 − k) v / b", self.angular_speed()),
            ("R radius b (1 + k) / (2 (1 − k))", self.r_radius()),
        ] {
            if !(value > 0.0 && value.is_finite()) {
                return Err(AgentError::setting(
                    "wheel_base, wheel_radius, motor_speed",
                    format!("give a {name} of {value}, not a positive finite number"),
                ));
            }
        }
        Ok(*self)
    }

    /// The rim speed of a wheel at full speed, `v = ω_m ρ` (m/s): the P push speed.
    pub fn push_speed(&self) -> f64 {
        self.motor_speed * self.wheel_radius
    }

    /// The R mode's angular speed `Ω = (1 − k) v / b` (rad/s, CCW).
    pub fn angular_speed(&self) -> f64 {
        (1.0 - self.slow_ratio) * self.push_speed() / self.wheel_base
    }

    /// The R mode's radius, from the centre of rotation to the axle centre,
    /// `R = b (1 + k) / (2 (1 − k))` (m).
    pub fn r_radius(&self) -> f64 {
        self.wheel_base * (1.0 + self.slow_ratio) / (2.0 * (1.0 - self.slow_ratio))
    }

    /// The robot's primitives for the ch. 2 planner, in metres: radius R, angular speed Ω,
    /// push speed v (the planner's model (2.52) for the robot's own frame).
    pub fn primitives(&self) -> Result<PushPrimitives, AgentError> {
        Ok(PushPrimitives::new(
            self.r_radius(),
            self.angular_speed(),
            self.push_speed(),
        )?)
    }

    /// Wheel speeds (left, right) in rad/s for a mode.
    pub fn wheel_speeds(&self, motion: Motion) -> (f64, f64) {
        match motion {
            Motion::P => (self.motor_speed, self.motor_speed),
            Motion::R => (self.slow_ratio * self.motor_speed, self.motor_speed),
        }
    }

    /// The robot's twist in its own frame for wheel speeds (left, right) in rad/s: the
    /// differential-drive kinematics `v = ρ (ω_l + ω_r)/2` along `+y`, `Ω = ρ (ω_r − ω_l)/b`.
    pub fn body_twist(&self, left: f64, right: f64) -> Twist2 {
        let (vl, vr) = (left * self.wheel_radius, right * self.wheel_radius);
        Twist2::new(0.0, 0.5 * (vl + vr), (vr - vl) / self.wheel_base)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thesis_robot_turns_on_fifteen_centimetres() {
        let r = TwoModeRobot::default().validate().unwrap();
        assert!((r.r_radius() - 0.15).abs() < 1e-15);
        assert!((r.push_speed() - 0.1).abs() < 1e-15);
        assert!((r.angular_speed() - 0.5).abs() < 1e-15);
        // The kinematics agree with the derived R: the axle centre moves at R Ω.
        let (l, rr) = r.wheel_speeds(Motion::R);
        let t = r.body_twist(l, rr);
        assert!((t.vy - r.r_radius() * t.omega).abs() < 1e-15);
        assert_eq!(r.body_twist(5.0, 5.0).omega, 0.0);
    }

    #[test]
    fn refuses_bad_settings() {
        for bad in [
            TwoModeRobot {
                wheel_base: 0.0,
                ..Default::default()
            },
            TwoModeRobot {
                wheel_radius: f64::NAN,
                ..Default::default()
            },
            TwoModeRobot {
                motor_speed: -1.0,
                ..Default::default()
            },
            TwoModeRobot {
                slow_ratio: 1.0,
                ..Default::default()
            },
        ] {
            assert!(bad.validate().is_err(), "{bad:?}");
        }
    }
}
