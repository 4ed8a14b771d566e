//! Settings of the quasi-static pusher simulator, with documented defaults.

use super::PushError;
use serde::{Deserialize, Serialize};

/// Settings of [`super::PushSimulator`] (`Default` + `validate`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct PushSettings {
    /// Largest finger travel per integration step (m, > 0; default 2.5e-3).
    pub max_step: f64,
    /// Largest part turn per integration step (rad, > 0; default 5e-3).
    pub max_turn_step: f64,
    /// A finger touches the part when its gap is below this (m, > 0; default 1e-9).
    pub contact_tolerance: f64,
    /// Newton stops when the quasi-static residual (force balance relative to the support's
    /// friction limit μ N, velocity constraints relative to the finger speed) is below this
    /// (> 0; default 1e-10).
    pub newton_tolerance: f64,
    /// Newton iteration budget per solve (1 ..= [`PushSettings::MAX_NEWTON_ITERATIONS`];
    /// default 40).
    pub max_newton_iterations: usize,
    /// Integration step budget per push (1 ..= [`PushSettings::MAX_STEPS`]; default
    /// 200 000): the work ceiling. A push that needs more is refused
    /// ([`PushError::StepBudget`]).
    pub max_steps: usize,
    /// Spin below which a part touched by two or more fingers counts as translating with
    /// them (rad per metre of finger travel, > 0; default 1e-5); the rest of the straight
    /// segment is then one rigid translation.
    pub settled_spin: f64,
    /// Whether to record the pose and contact modes after every step (default `true`);
    /// without, only the start, the segment ends and the end are recorded.
    pub record_samples: bool,
}

impl PushSettings {
    /// Ceiling of [`PushSettings::max_steps`]: a push may take at most this many integration
    /// steps (about 5 s of one core at ~5 µs a step), whatever the settings ask.
    pub const MAX_STEPS: usize = 1_000_000;
    /// Ceiling of [`PushSettings::max_newton_iterations`] per quasi-static solve.
    pub const MAX_NEWTON_ITERATIONS: usize = 1_000;

    /// Checks every field against its documented range; returns the checked copy.
    pub fn validate(&self) -> Result<Self, PushError> {
        let pos = |name, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(PushError::setting(
                    name,
                    format!("must be finite and > 0, got {v}"),
                ))
            }
        };
        pos("max_step", self.max_step)?;
        pos("max_turn_step", self.max_turn_step)?;
        pos("contact_tolerance", self.contact_tolerance)?;
        pos("newton_tolerance", self.newton_tolerance)?;
        pos("settled_spin", self.settled_spin)?;
        for (name, v, hi) in [
            (
                "max_newton_iterations",
                self.max_newton_iterations,
                Self::MAX_NEWTON_ITERATIONS,
            ),
            ("max_steps", self.max_steps, Self::MAX_STEPS),
        ] {
            if v == 0 {
                return Err(PushError::setting(name, "must be at least 1".to_string()));
            }
            if v > hi {
                return Err(PushError::Ceiling {
                    what: name,
                    max: hi,
                    got: v,
                });
            }
        }
        Ok(*self)
    }
}

impl Default for PushSettings {
    fn default() -> Self {
        Self {
            max_step: 2.5e-3,
            max_turn_step: 5e-3,
            contact_tolerance: 1e-9,
            newton_tolerance: 1e-10,
            max_newton_iterations: 40,
            max_steps: 200_000,
            settled_spin: 1e-5,
            record_samples: true,
        }
    }
}
