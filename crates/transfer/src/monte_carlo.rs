//! Executing a planned transfer and its Monte Carlo under support-friction error: the
//! prepared acceleration stage delivers the part on the *true* support, and the ch. 4
//! simulator slides it there to rest (forward simulation, never a planner formula).

use crate::candidate::TransferCandidate;
use crate::error::TransferError;
use crate::stage::{AccelerationStage, Delivered, PreparedStage};
use graspless_core_types::noise::GaussianNoise;
use graspless_core_types::{angle::wrap_pi, Pose2};
use graspless_geometry::{Part, SupportModel};
use graspless_sliding_dynamics::SlideSimulator;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// The most Monte Carlo runs one request may ask for (each is a tracked acceleration and a
/// slide, some 10 ms on one core).
pub const MAX_RUNS: usize = 100_000;

/// One executed transfer.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TransferRun {
    /// The true support friction used.
    pub friction: f64,
    /// What the acceleration stage delivered.
    pub delivered: Delivered,
    /// Where the part stopped.
    pub final_pose: Pose2,
    /// Distance to the goal (m).
    pub position_error: f64,
    /// Orientation error wrapped to [0, π] (rad).
    pub orientation_error: f64,
}

/// Runs one transfer on a support of friction `mu` (gravity of `nominal`).
pub fn execute(
    part: &Part,
    candidate: &TransferCandidate,
    stage: &dyn AccelerationStage,
    nominal: &SupportModel,
    mu: f64,
) -> Result<TransferRun, TransferError> {
    let prepared = stage.prepare(part, candidate)??;
    execute_prepared(part, candidate, prepared.as_ref(), nominal, mu)
}

/// Runs one transfer with a prepared stage: deliver on the true support of friction `mu`,
/// then slide there with the ch. 4 simulator (forward simulation, not a planner formula).
pub fn execute_prepared(
    part: &Part,
    candidate: &TransferCandidate,
    prepared: &dyn PreparedStage,
    nominal: &SupportModel,
    mu: f64,
) -> Result<TransferRun, TransferError> {
    let support = nominal.with_mu(mu)?;
    let delivered = prepared.deliver(&support)?;
    let (slide, _) =
        SlideSimulator::new(part, support)?.final_pose(&delivered.pose, &delivered.velocity)?;
    let goal = candidate.release_plan.goal;
    Ok(TransferRun {
        friction: mu,
        delivered,
        final_pose: slide,
        position_error: (slide.position() - goal.position()).norm(),
        orientation_error: wrap_pi(slide.theta - goal.theta).abs(),
    })
}

/// Median, 95th percentile and maximum of a sample.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Spread {
    /// Median.
    pub median: f64,
    /// 95th percentile (nearest rank).
    pub p95: f64,
    /// Maximum.
    pub max: f64,
}

impl Spread {
    /// The spread of `values` (NaN for an empty sample).
    pub fn of(values: &[f64]) -> Self {
        if values.is_empty() {
            return Self {
                median: f64::NAN,
                p95: f64::NAN,
                max: f64::NAN,
            };
        }
        let mut v = values.to_vec();
        v.sort_by(f64::total_cmp);
        let rank = |q: f64| v[((q * v.len() as f64).ceil() as usize).clamp(1, v.len()) - 1];
        Self {
            median: rank(0.5),
            p95: rank(0.95),
            max: v[v.len() - 1],
        }
    }
}

/// A Monte Carlo of one candidate under friction error.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MonteCarlo {
    /// Number of runs.
    pub runs: usize,
    /// Largest relative friction error drawn (uniform in ±this).
    pub friction_error: f64,
    /// The seed.
    pub seed: u64,
    /// Position error spread (m).
    pub position_error: Spread,
    /// Orientation error spread (rad).
    pub orientation_error: Spread,
    /// Every run.
    pub samples: Vec<TransferRun>,
}

/// The true friction of run `k`: `μ (1 + δ)`, δ uniform in ±`error`, from `seed` and `k`
/// alone (so parallel runs are reproducible).
pub fn friction_of_run(mu: f64, error: f64, seed: u64, k: usize) -> f64 {
    let mut g = GaussianNoise::new(seed ^ (k as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15));
    mu * (1.0 + g.uniform(-error, error))
}

/// Runs `runs` transfers in parallel (rayon) with friction errors up to ±`friction_error`.
pub fn monte_carlo(
    part: &Part,
    candidate: &TransferCandidate,
    stage: &dyn AccelerationStage,
    nominal: &SupportModel,
    friction_error: f64,
    runs: usize,
    seed: u64,
) -> Result<MonteCarlo, TransferError> {
    let prepared = stage.prepare(part, candidate)??;
    monte_carlo_prepared(
        part,
        candidate,
        prepared.as_ref(),
        nominal,
        friction_error,
        runs,
        seed,
    )
}

/// [`monte_carlo()`] with the stage already prepared for `candidate`.
pub fn monte_carlo_prepared(
    part: &Part,
    candidate: &TransferCandidate,
    prepared: &dyn PreparedStage,
    nominal: &SupportModel,
    friction_error: f64,
    runs: usize,
    seed: u64,
) -> Result<MonteCarlo, TransferError> {
    if !(friction_error.is_finite() && (0.0..1.0).contains(&friction_error)) {
        return Err(TransferError::setting(
            "friction_error",
            "must be in [0, 1)",
        ));
    }
    if !(1..=MAX_RUNS).contains(&runs) {
        return Err(TransferError::setting(
            "runs",
            format!("must be in 1..={MAX_RUNS}, got {runs}"),
        ));
    }
    let samples: Vec<TransferRun> = (0..runs)
        .into_par_iter()
        .map(|k| {
            let mu = friction_of_run(nominal.mu(), friction_error, seed, k);
            execute_prepared(part, candidate, prepared, nominal, mu)
        })
        .collect::<Result<_, _>>()?;
    let pos: Vec<f64> = samples.iter().map(|s| s.position_error).collect();
    let ang: Vec<f64> = samples.iter().map(|s| s.orientation_error).collect();
    Ok(MonteCarlo {
        runs,
        friction_error,
        seed,
        position_error: Spread::of(&pos),
        orientation_error: Spread::of(&ang),
        samples,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spread_by_rank() {
        let v: Vec<f64> = (1..=100).map(f64::from).collect();
        let s = Spread::of(&v);
        assert_eq!((s.median, s.p95, s.max), (50.0, 95.0, 100.0));
        assert!(Spread::of(&[]).median.is_nan());
        let a = friction_of_run(0.3, 0.1, 9, 4);
        assert_eq!(a, friction_of_run(0.3, 0.1, 9, 4));
        assert!((a - 0.3).abs() <= 0.03);
    }
}
