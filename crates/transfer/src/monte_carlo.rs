//! Executing a planned transfer and its Monte Carlo under support-friction error: the
//! prepared acceleration stage delivers the part on the *true* support (sensing and
//! correcting with [`Feedback::Identify`]), and the ch. 4 simulator slides it there to rest
//! (forward simulation, never a planner formula); with [`Feedback::IdentifyTilt`] the slide
//! is stage 3 ([`crate::stage3`]): the tilt controller on the pushed-body plant of the true
//! support.
//!
//! In a Monte Carlo each platform's μ is drawn independently, uniform in ±`friction_error`
//! around its nominal value, and every run's sensor noise has its own seed.

use crate::candidate::TransferCandidate;
use crate::correction::{ReleaseCorrection, Replan, SensedDelivery, Sensing};
use crate::error::TransferError;
use crate::identify::Identification;
use crate::planner::{ORIENTATION_TOLERANCE, POSITION_TOLERANCE};
use crate::request::{Feedback, FeedbackRequest};
use crate::stage::{AccelerationStage, Delivered, PreparedStage};
use crate::stage3::{TiltController, TiltRequest, TiltRun};
use graspless_cooperative_control::PlantState;
use graspless_core_types::noise::GaussianNoise;
use graspless_core_types::{angle::wrap_pi, Pose2};
use graspless_geometry::{Part, SupportModel};
use graspless_sliding_dynamics::{PlanStatus, PlannerSettings, SlideSimulator, WarmStart};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// The most Monte Carlo runs one request may ask for (each is a tracked acceleration and a
/// slide, some 10–50 ms on one core with feedback: 10 000 runs take minutes, not hours).
pub const MAX_RUNS: usize = 10_000;

/// Mixed into a run's sensor seed for the camera of stage 3.
const STAGE3_SEED: u64 = 0x5EED_0003_7117_0003;

/// One executed transfer.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TransferRun {
    /// The true support friction of the first platform.
    pub friction: f64,
    /// The true friction of the second platform, if there is one.
    pub friction2: Option<f64>,
    /// What the acceleration stage delivered.
    pub delivered: Delivered,
    /// The first platform's μ identified while pushing (with feedback).
    pub identification: Option<Identification>,
    /// The release correction made with it (with feedback).
    pub correction: Option<ReleaseCorrection>,
    /// Time from the release to rest (s; the duration of the slide, stage 3 included).
    pub slide_time: f64,
    /// Stage 3, with [`Feedback::IdentifyTilt`]: the slide steered by the second platform's
    /// tilt (its ticks and the μ₂ history only in a detailed run).
    pub stage3: Option<TiltRun>,
    /// Where the part stopped.
    pub final_pose: Pose2,
    /// Distance to the goal (m).
    pub position_error: f64,
    /// Orientation error wrapped to [0, π] (rad).
    pub orientation_error: f64,
}

impl TransferRun {
    /// Whether the run stopped within [`POSITION_TOLERANCE`] and [`ORIENTATION_TOLERANCE`].
    pub fn within(&self) -> bool {
        self.position_error <= POSITION_TOLERANCE && self.orientation_error <= ORIENTATION_TOLERANCE
    }
}

/// How runs sense and correct: the request's feedback, the planner for the correction, and
/// the nominal support the plans were made on.
#[derive(Debug, Clone, Copy)]
pub struct RunMode<'a> {
    /// The feedback.
    pub feedback: FeedbackRequest,
    /// The ch. 4 planner's settings (for the release correction).
    pub planner: PlannerSettings,
    /// The share of the acceleration at which the release is corrected.
    pub correct_at: f64,
    /// The prior on μ relative to the nominal (see [`crate::identify::PushSensing`]).
    pub mu_prior: f64,
    /// The nominal support (both platforms).
    pub nominal: &'a SupportModel,
    /// With [`Feedback::IdentifyTilt`], whether the release is also corrected (default
    /// false: stage 3 fixes the position, and the re-plan's slides over two platforms are
    /// most of a run's time).
    pub correct_before_tilt: bool,
}

impl RunMode<'_> {
    /// Whether runs in this mode re-plan the release on the identified μ.
    pub fn corrects(&self) -> bool {
        let m = self.feedback.mode;
        m.identifies() && (self.correct_before_tilt || !m.tilts())
    }
}

/// The warm start the release corrections of `mode` re-plan `candidate` from
/// ([`crate::correction::warm_start`]; `None` when the mode does not correct): made once per
/// candidate, before a Monte Carlo's runs.
pub fn correction_warm_start(
    part: &Part,
    candidate: &TransferCandidate,
    mode: &RunMode<'_>,
) -> Result<Option<WarmStart>, TransferError> {
    if !mode.corrects() {
        return Ok(None);
    }
    crate::correction::warm_start(
        part,
        mode.nominal,
        mode.planner,
        &candidate.release_pose,
        &candidate.release_plan,
    )
    .map(Some)
}

impl<'a> RunMode<'a> {
    /// Open loop on `nominal`.
    pub fn open_loop(nominal: &'a SupportModel) -> Self {
        Self {
            feedback: FeedbackRequest::default(),
            planner: PlannerSettings::default(),
            correct_at: crate::correction::CORRECT_AT,
            mu_prior: crate::identify::MU_PRIOR,
            nominal,
            correct_before_tilt: false,
        }
    }
}

/// Runs one transfer on a support of friction `mu` (gravity of `nominal`), open loop.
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

/// Runs one transfer with a prepared stage, open loop: deliver on the true support of
/// friction `mu` (the second platform, if any, nominal), then slide there with the ch. 4
/// simulator (forward simulation, not a planner formula).
pub fn execute_prepared(
    part: &Part,
    candidate: &TransferCandidate,
    prepared: &dyn PreparedStage,
    nominal: &SupportModel,
    mu: f64,
) -> Result<TransferRun, TransferError> {
    execute_with(
        part,
        candidate,
        prepared,
        &RunMode::open_loop(nominal),
        &nominal.with_mu(mu)?,
        0,
        true,
    )
}

/// Runs one transfer in `mode` on the `truth` support, the sensors seeded by `seed`; with
/// `detail`, the identification keeps its history (the estimate at every camera frame). A
/// release correction re-plans from the planned velocity alone ([`execute_warm`] with
/// `None`; a Monte Carlo makes the planner's warm start once for all its runs).
pub fn execute_with(
    part: &Part,
    candidate: &TransferCandidate,
    prepared: &dyn PreparedStage,
    mode: &RunMode<'_>,
    truth: &SupportModel,
    seed: u64,
    detail: bool,
) -> Result<TransferRun, TransferError> {
    execute_warm(part, candidate, prepared, mode, truth, seed, detail, None)
}

/// [`execute_with`], the release correction re-planning from `warm`
/// ([`correction_warm_start`]; `None`: from the planned velocity alone).
#[allow(clippy::too_many_arguments)]
pub fn execute_warm(
    part: &Part,
    candidate: &TransferCandidate,
    prepared: &dyn PreparedStage,
    mode: &RunMode<'_>,
    truth: &SupportModel,
    seed: u64,
    detail: bool,
    warm: Option<&WarmStart>,
) -> Result<TransferRun, TransferError> {
    let fb = &mode.feedback;
    let sensed = if fb.mode.identifies() {
        prepared.deliver_sensed(
            truth,
            &Sensing {
                sensors: fb.sensors,
                seed,
                mu_prior: mode.mu_prior,
                correction: mode.corrects().then_some(Replan {
                    part,
                    nominal: mode.nominal,
                    release: candidate.release_pose,
                    goal: candidate.release_plan.goal,
                    planned: candidate.release_velocity(),
                    planner: mode.planner,
                    at: mode.correct_at,
                    warm,
                }),
            },
        )?
    } else {
        SensedDelivery {
            delivered: prepared.deliver(truth)?,
            identification: None,
            correction: None,
        }
    };
    let goal = candidate.release_plan.goal;
    let delivered = &sensed.delivered;
    let (final_pose, slide_time, stage3) = if fb.mode.tilts() {
        // Stage 3: the model takes the identified μ₁ (the nominal without an
        // identification), the controller believes the velocity the tracking was asked to
        // deliver (the corrected one when a correction converged).
        let mu1 = sensed
            .identification
            .as_ref()
            .map_or(mode.nominal.mu(), |i| i.mu);
        let model = mode.nominal.with_mu(mu1)?;
        let believed = match &sensed.correction {
            Some(c) if c.status == PlanStatus::Converged => c.velocity,
            _ => candidate.release_velocity(),
        };
        let run = TiltController::new(fb.tilt)?.run(
            &TiltRequest {
                part,
                model: &model,
                truth,
                goal,
                release: PlantState {
                    pose: delivered.pose,
                    twist: delivered.velocity,
                },
                believed_velocity: believed,
                sensors: fb.sensors,
                seed: seed ^ STAGE3_SEED,
                first_mu_sigma: sensed.identification.as_ref().map(|i| i.sigma),
            },
            detail,
        )?;
        (run.final_pose, run.duration, Some(run))
    } else {
        let (pose, time) = SlideSimulator::new(part, truth.clone())?
            .final_pose(&delivered.pose, &delivered.velocity)?;
        (pose, time, None)
    };
    let mut identification = sensed.identification;
    if !detail {
        if let Some(i) = &mut identification {
            i.history = Vec::new();
        }
    }
    Ok(TransferRun {
        friction: truth.mu(),
        friction2: truth.second_platform().map(|s| s.mu()),
        delivered: sensed.delivered,
        identification,
        correction: sensed.correction,
        slide_time,
        stage3,
        final_pose,
        position_error: (final_pose.position() - goal.position()).norm(),
        orientation_error: wrap_pi(final_pose.theta - goal.theta).abs(),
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
    /// Largest relative friction error drawn (uniform in ±this, each platform on its own).
    pub friction_error: f64,
    /// The seed.
    pub seed: u64,
    /// The feedback the runs used.
    pub feedback: Feedback,
    /// Position error spread (m).
    pub position_error: Spread,
    /// Orientation error spread (rad).
    pub orientation_error: Spread,
    /// The share of runs within [`POSITION_TOLERANCE`] and [`ORIENTATION_TOLERANCE`].
    pub share_within: f64,
    /// Every run.
    pub samples: Vec<TransferRun>,
}

/// The true friction of run `k`: `μ (1 + δ)`, δ uniform in ±`error`, from `seed` and `k`
/// alone (so parallel runs are reproducible).
pub fn friction_of_run(mu: f64, error: f64, seed: u64, k: usize) -> f64 {
    let mut g = GaussianNoise::new(seed ^ (k as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15));
    mu * (1.0 + g.uniform(-error, error))
}

/// The true support of run `k`: each platform's μ from [`friction_of_run`] on its own
/// stream.
pub fn support_of_run(
    nominal: &SupportModel,
    error: f64,
    seed: u64,
    k: usize,
) -> Result<SupportModel, TransferError> {
    let first = nominal.with_mu(friction_of_run(nominal.mu(), error, seed, k))?;
    Ok(match nominal.second_platform() {
        None => first,
        Some(s) => first.with_second_mu(friction_of_run(
            s.mu(),
            error,
            seed ^ 0xD1B5_4A32_D192_ED03,
            k,
        ))?,
    })
}

/// The sensor seed of run `k`.
pub fn sensor_seed(seed: u64, k: usize) -> u64 {
    (seed ^ 0x2545_F491_4F6C_DD1D).wrapping_add((k as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15))
}

/// Runs `runs` transfers in parallel (rayon) with friction errors up to ±`friction_error`,
/// open loop.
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
    monte_carlo_with(
        part,
        candidate,
        prepared,
        &RunMode::open_loop(nominal),
        friction_error,
        runs,
        seed,
    )
}

/// Runs `runs` transfers in `mode` in parallel (rayon): run k on [`support_of_run`] with the
/// sensors seeded by [`sensor_seed`], the release corrections (if any) re-planning from the
/// candidate's [`correction_warm_start`], made once before the runs.
pub fn monte_carlo_with(
    part: &Part,
    candidate: &TransferCandidate,
    prepared: &dyn PreparedStage,
    mode: &RunMode<'_>,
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
    // The corrections' warm start, once for all runs.
    let warm = correction_warm_start(part, candidate, mode)?;
    let samples: Vec<TransferRun> = (0..runs)
        .into_par_iter()
        .map(|k| {
            let truth = support_of_run(mode.nominal, friction_error, seed, k)?;
            execute_warm(
                part,
                candidate,
                prepared,
                mode,
                &truth,
                sensor_seed(seed, k),
                false,
                warm.as_ref(),
            )
        })
        .collect::<Result<_, _>>()?;
    let pos: Vec<f64> = samples.iter().map(|s| s.position_error).collect();
    let ang: Vec<f64> = samples.iter().map(|s| s.orientation_error).collect();
    let within = samples.iter().filter(|s| s.within()).count();
    Ok(MonteCarlo {
        runs,
        friction_error,
        seed,
        feedback: mode.feedback.mode,
        position_error: Spread::of(&pos),
        orientation_error: Spread::of(&ang),
        share_within: within as f64 / runs as f64,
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

    #[test]
    fn each_platform_draws_its_own_friction() {
        let two = SupportModel::new(0.1, 9.8)
            .unwrap()
            .with_second_platform([[0.5, 1.0], [0.5, -1.0]], 0.2)
            .unwrap();
        let (mut a, mut b) = (Vec::new(), Vec::new());
        for k in 0..200 {
            let s = support_of_run(&two, 0.1, 3, k).unwrap();
            a.push(s.mu() / 0.1 - 1.0);
            b.push(s.second_platform().unwrap().mu() / 0.2 - 1.0);
        }
        assert!(a.iter().chain(&b).all(|d| d.abs() <= 0.1));
        let corr = a.iter().zip(&b).map(|(x, y)| x * y).sum::<f64>() / 200.0 / (0.1f64 * 0.1 / 3.0);
        assert!(corr.abs() < 0.2, "{corr}");
        assert_ne!(sensor_seed(3, 0), sensor_seed(3, 1));
    }
}
