//! Errors of predictions against the measured poses, and their summaries.

use graspless_core_types::{angle::wrap_pi, Pose2};
use serde::Serialize;

/// Position (mm) and orientation (deg) error of a predicted pose against the measured one.
pub fn error(predicted: &Pose2, measured: &Pose2) -> (f64, f64) {
    (
        (predicted.position() - measured.position()).norm() * 1e3,
        wrap_pi(predicted.theta - measured.theta).abs().to_degrees(),
    )
}

/// The summary of one column over a set of pushes (the issue's `summary.json` object).
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Summary {
    /// Pushes summarised.
    pub pushes: usize,
    /// Mean position error (mm).
    pub position_mean_mm: f64,
    /// Median position error (mm).
    pub position_median_mm: f64,
    /// Mean orientation error (deg).
    pub orientation_mean_deg: f64,
    /// Median orientation error (deg).
    pub orientation_median_deg: f64,
}

fn median(v: &mut [f64]) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

impl Summary {
    /// Summarises `(position mm, orientation deg)` errors.
    pub fn of(errors: &[(f64, f64)]) -> Self {
        let n = errors.len();
        let mut p: Vec<f64> = errors.iter().map(|e| e.0).collect();
        let mut o: Vec<f64> = errors.iter().map(|e| e.1).collect();
        let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len().max(1) as f64;
        Self {
            pushes: n,
            position_mean_mm: mean(&p),
            orientation_mean_deg: mean(&o),
            position_median_mm: median(&mut p),
            orientation_median_deg: median(&mut o),
        }
    }
}
