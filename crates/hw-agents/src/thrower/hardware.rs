//! The 1-DoF fence thrower's hardware (§4.3.2, Fig. 4.4): a 0.5 m fence on a direct-drive
//! actuator under a PD position/speed loop, read by a 2000-count-per-revolution encoder.

use crate::error::positive;
use crate::AgentError;
use serde::{Deserialize, Serialize};

/// The thrower's mechanics and limits.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct FenceThrower {
    /// Fence length from the axis (m, default 0.5, §4.3.2).
    pub fence_length: f64,
    /// Moment of inertia of the fence and rotor about the axis (kg·m², default 0.02: a
    /// 0.24 kg, 0.5 m bar, `m L² / 3`).
    pub inertia: f64,
    /// Viscous friction of the drive (N·m·s/rad, default 1e-3).
    pub viscous: f64,
    /// Largest actuator speed (rad/s, default 20).
    pub max_speed: f64,
    /// Largest actuator torque (N·m, default 5).
    pub max_torque: f64,
    /// Smallest |ω| the thrower accepts (rad/s, default 0.1): v = ω l needs spin.
    pub min_speed: f64,
}

impl Default for FenceThrower {
    fn default() -> Self {
        Self {
            fence_length: 0.5,
            inertia: 0.02,
            viscous: 1e-3,
            max_speed: 20.0,
            max_torque: 5.0,
            min_speed: 0.1,
        }
    }
}

impl FenceThrower {
    /// Checks every field.
    pub fn validate(&self) -> Result<Self, AgentError> {
        positive("fence_length", self.fence_length)?;
        positive("inertia", self.inertia)?;
        if !(self.viscous.is_finite() && self.viscous >= 0.0) {
            return Err(AgentError::setting("viscous", "must be finite and ≥ 0"));
        }
        positive("max_speed", self.max_speed)?;
        positive("max_torque", self.max_torque)?;
        positive("min_speed", self.min_speed)?;
        Ok(*self)
    }
}

/// The PD loop, its encoder and its reference profile (§4.3.2: "a PD controller is
/// implemented for the position and speed control of the actuator, and an encoder with
/// resolution of 2000 counts per revolution").
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct PdLoop {
    /// Proportional gain K_p (N·m/rad, default 20).
    pub kp: f64,
    /// Derivative gain K_d (N·m·s/rad, default 1).
    pub kd: f64,
    /// Servo rate (Hz, default 1000).
    pub servo_rate: f64,
    /// Encoder counts per revolution (default 2000).
    pub encoder_counts: u32,
    /// Encoder samples the speed estimate differences over (default 10).
    pub velocity_window: usize,
    /// Reference acceleration of the speed ramp (rad/s², default 50).
    pub ramp_acceleration: f64,
    /// Swing reserved after the ramp for the loop to settle at speed (rad, default 0.3).
    pub settle_angle: f64,
}

impl Default for PdLoop {
    fn default() -> Self {
        Self {
            kp: 20.0,
            kd: 1.0,
            servo_rate: 1000.0,
            encoder_counts: 2000,
            velocity_window: 10,
            ramp_acceleration: 50.0,
            settle_angle: 0.3,
        }
    }
}

impl PdLoop {
    /// Checks every field.
    pub fn validate(&self) -> Result<Self, AgentError> {
        positive("kp", self.kp)?;
        if !(self.kd.is_finite() && self.kd >= 0.0) {
            return Err(AgentError::setting("kd", "must be finite and ≥ 0"));
        }
        positive("servo_rate", self.servo_rate)?;
        if self.encoder_counts == 0 {
            return Err(AgentError::setting("encoder_counts", "must be ≥ 1"));
        }
        if self.velocity_window == 0 {
            return Err(AgentError::setting("velocity_window", "must be ≥ 1"));
        }
        positive("ramp_acceleration", self.ramp_acceleration)?;
        if !(self.settle_angle.is_finite() && self.settle_angle >= 0.0) {
            return Err(AgentError::setting(
                "settle_angle",
                "must be finite and ≥ 0",
            ));
        }
        Ok(*self)
    }

    /// The encoder's angular resolution `2π / counts` (rad).
    pub fn resolution(&self) -> f64 {
        std::f64::consts::TAU / f64::from(self.encoder_counts)
    }
}
