//! Integration settings of the simulator (and of the pushed-body plant), with documented
//! defaults and ranges.

use crate::SlidingError;
use serde::{Deserialize, Serialize};

/// Integration settings of the simulator. Every field has a documented default.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SimulationSettings {
    /// Absolute and relative tolerance of the Dormand–Prince step control on the scaled
    /// state (lengths in units of s₀²/(μg)): the pose at rest of a thesis part is then within
    /// about τ m and 3 τ rad of the exact one. Default `1e-10`; range (0, 1e-2].
    pub tolerance: f64,
    /// A fixed step in the dissipation time τ instead of step control (for convergence
    /// studies). Default `None` (adaptive); range (0, 10].
    pub fixed_step: Option<f64>,
    /// The speed ratio s/s₀ below which the rest of the slide is closed analytically.
    /// The closing leaves a relative error of this order in the travel time and of its
    /// square in the displacement. Default `1e-9`; range (0, 1e-3].
    pub closing_speed_ratio: f64,
    /// Largest number of accepted plus rejected steps. Default `20_000`; range
    /// 1 ..= [`SimulationSettings::MAX_STEPS`].
    pub max_steps: usize,
    /// Sample the trajectory every this many seconds (plus the start and the stop).
    /// Default `None`: one sample per integration step. A slide that would record more than
    /// [`SimulationSettings::MAX_SAMPLES`] samples is refused.
    pub sample_interval: Option<f64>,
}

impl Default for SimulationSettings {
    fn default() -> Self {
        Self {
            tolerance: 1e-10,
            fixed_step: None,
            closing_speed_ratio: 1e-9,
            max_steps: 20_000,
            sample_interval: None,
        }
    }
}

impl SimulationSettings {
    /// Ceiling of [`SimulationSettings::max_steps`] (a step costs a few µs).
    pub const MAX_STEPS: usize = 1_000_000;
    /// The most samples one slide may record at a
    /// [`sample_interval`](SimulationSettings::sample_interval).
    pub const MAX_SAMPLES: usize = 1_000_000;

    /// Checks every field against its documented range.
    pub fn validate(&self) -> Result<Self, SlidingError> {
        let in_range = |v: f64, hi: f64| v.is_finite() && v > 0.0 && v <= hi;
        if !in_range(self.tolerance, 1e-2) {
            return Err(SlidingError::setting(
                "tolerance",
                format!("must be in (0, 1e-2], got {}", self.tolerance),
            ));
        }
        if let Some(h) = self.fixed_step {
            if !in_range(h, 10.0) {
                return Err(SlidingError::setting(
                    "fixed_step",
                    format!("must be in (0, 10], got {h}"),
                ));
            }
        }
        if !in_range(self.closing_speed_ratio, 1e-3) {
            return Err(SlidingError::setting(
                "closing_speed_ratio",
                format!("must be in (0, 1e-3], got {}", self.closing_speed_ratio),
            ));
        }
        SlidingError::count("max_steps", self.max_steps, 1, Self::MAX_STEPS)?;
        if let Some(dt) = self.sample_interval {
            if !(dt.is_finite() && dt > 0.0) {
                return Err(SlidingError::setting(
                    "sample_interval",
                    format!("must be finite and positive, got {dt}"),
                ));
            }
        }
        Ok(*self)
    }
}
