//! The whole parts transfer of Fig. 1.2: accelerate the part from rest with the pushers,
//! release it within their reach, let it slide to the goal.
//!
//! - [`trajectory`]: the rest-to-release acceleration trajectory (quintic) and the wrench
//!   it needs;
//! - [`planner`]: release candidates within reach, the ch. 4 release velocity of each, the
//!   trajectory and its force pre-check;
//! - [`tracking`]: the default acceleration stage, [`TrackedRelease`]: contacts chosen for
//!   the pushers, the trajectory tracked by cooperative pushing (ch. 5 backstepping or ch. 6
//!   H∞) on the true pushed-body plant within the pushers' force limit, then release;
//! - [`monte_carlo()`]: executing a candidate (an [`AccelerationStage`] delivers the part,
//!   the ch. 4 simulator slides it on the true support) and the seeded, parallel Monte Carlo
//!   under support-friction error.
//!
//! [`plan_transfer`] chooses the release that makes the Monte Carlo spread small (a shorter
//! slide forgives more) and reports it beside the thesis's choice: the earliest release at
//! the start's orientation, the slide doing the whole turn, as in Tables 4.1–4.3.

pub mod monte_carlo;
pub mod planner;
pub mod task;
pub mod tracking;
pub mod trajectory;

pub use monte_carlo::{
    execute, execute_prepared, monte_carlo, monte_carlo_prepared, AccelerationStage, Delivered,
    IdealRelease, MonteCarlo, PreparedStage, Spread, TransferRun,
};
pub use planner::{
    Pushers, ReleaseOrientation, TransferCandidate, TransferPlanner, TransferSettings,
};
pub use task::{ControllerChoice, LoadedTask, PartSource, StageChoice, TransferTask};
pub use tracking::{
    PreparedTracking, ReleaseMiss, TrackSample, TrackedRelease, TrackedRun, TrackingSettings,
};
pub use trajectory::{AccelerationTrajectory, Desired};

use crate::AgentError;
use graspless_core_types::Pose2;
use serde::{Deserialize, Serialize};

/// Position tolerance of a nominal transfer (m).
pub const POSITION_TOLERANCE: f64 = 1e-3;
/// Orientation tolerance of a nominal transfer (rad).
pub const ORIENTATION_TOLERANCE: f64 = 1e-2;

/// Whether the nominal transfer reached the goal.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TransferStatus {
    /// Within [`POSITION_TOLERANCE`] and [`ORIENTATION_TOLERANCE`].
    Reached,
    /// The plan ran and stopped outside the tolerances.
    Missed,
}

/// A candidate's summary for the report.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CandidateSummary {
    /// Release distance from the start (m).
    pub distance: f64,
    /// Release orientation rule.
    pub orientation: ReleaseOrientation,
    /// Feasible, with its slide length (m), or why not.
    pub slide_length: Option<f64>,
    /// Why it was refused (`None` when feasible). Without Monte Carlo only the shortest
    /// feasible slide is prepared by the acceleration stage; the longer ones are listed
    /// planned (`None`) but unchecked by it.
    pub refused: Option<String>,
    /// Its Monte Carlo position-error spread, when one was run.
    pub position_spread: Option<Spread>,
}

/// The planned and executed transfer.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TransferOutcome {
    /// Whether the nominal run reached the goal.
    pub status: TransferStatus,
    /// The chosen candidate.
    pub chosen: TransferCandidate,
    /// The thesis's choice (earliest release, start orientation), if feasible.
    pub thesis: Option<TransferCandidate>,
    /// The nominal run of the chosen candidate.
    pub nominal: TransferRun,
    /// Monte Carlo of the chosen candidate.
    pub monte_carlo: Option<MonteCarlo>,
    /// Monte Carlo of the thesis's choice.
    pub thesis_monte_carlo: Option<MonteCarlo>,
    /// Every candidate considered.
    pub candidates: Vec<CandidateSummary>,
}

/// Monte Carlo request: `runs` seeded runs with friction off by up to ±`friction_error`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MonteCarloRequest {
    /// Largest relative friction error (e.g. 0.1).
    pub friction_error: f64,
    /// Number of runs.
    pub runs: usize,
    /// Seed.
    pub seed: u64,
}

/// Plans the transfer from `start` to `goal`, runs it nominally and, with `mc`, under
/// friction error; chooses the candidate with the smallest 95th-percentile position error
/// (without `mc`: the shortest slide).
pub fn plan_transfer(
    planner: &TransferPlanner<'_>,
    start: &Pose2,
    goal: &Pose2,
    stage: &dyn AccelerationStage,
    mc: Option<MonteCarloRequest>,
) -> Result<TransferOutcome, AgentError> {
    let part = planner.part();
    let nominal_support = planner.support();
    let monte_carlo_runs = mc.is_some_and(|r| r.runs > 0);
    let mut summaries = Vec::new();
    let mut reasons = Vec::new();
    // The stage's own refusals (contacts that cannot produce the acceleration within the
    // force limit) drop a candidate; other errors are the caller's.
    let mut feasible: Vec<TransferCandidate> = Vec::new();
    let mut prepared = Vec::new();
    // Prepares a planned candidate: `Ok(true)` when feasible, `Ok(false)` when it (or its
    // plan) is refused, with the refusal listed.
    let mut admit = |distance: f64,
                     orientation: ReleaseOrientation,
                     planned: Result<TransferCandidate, AgentError>|
     -> Result<bool, AgentError> {
        let refused = match planned {
            Ok(c) => match stage.prepare(part, &c) {
                Ok(p) => {
                    feasible.push(c);
                    prepared.push(p);
                    return Ok(true);
                }
                Err(e @ AgentError::TransferInfeasible { .. }) => e,
                Err(e) => return Err(e),
            },
            Err(e) => e,
        };
        reasons.push(refused.to_string());
        summaries.push(CandidateSummary {
            distance,
            orientation,
            slide_length: None,
            refused: Some(refused.to_string()),
            position_spread: None,
        });
        Ok(false)
    };
    let mut thesis_unchecked = None;
    let mut thesis_option = None;
    if monte_carlo_runs {
        // Every candidate planned (in parallel), prepared and, below, run under friction error.
        for (distance, orientation, c) in planner.candidates(start, goal) {
            admit(distance, orientation, c)?;
        }
    } else {
        // The choice is the shortest slide, known before planning: plan and prepare in that
        // order until one is feasible; the rest are listed unplanned (no slide length, not
        // refused). The thesis's choice is planned for the report, on a second thread.
        let options = planner.release_options(start, goal);
        thesis_option = options
            .iter()
            .filter(|o| o.1 == ReleaseOrientation::Start)
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .copied();
        let mut by_slide = options;
        by_slide.sort_by(|a, b| b.0.total_cmp(&a.0)); // farther release, shorter slide
        let (thesis_plan, unplanned) = std::thread::scope(|scope| {
            let thesis = scope.spawn(|| {
                thesis_option.and_then(|(d, o)| planner.candidate(start, goal, d, o).ok())
            });
            let mut rest = by_slide.into_iter();
            for (distance, orientation) in rest.by_ref() {
                let planned = planner.candidate(start, goal, distance, orientation);
                if admit(distance, orientation, planned)? {
                    break;
                }
            }
            Ok::<_, AgentError>((thesis.join().ok().flatten(), rest.collect::<Vec<_>>()))
        })?;
        for (distance, orientation) in unplanned {
            summaries.push(CandidateSummary {
                distance,
                orientation,
                slide_length: None,
                refused: None,
                position_spread: None,
            });
        }
        // The thesis's candidate, unless it is the chosen one (reported from `feasible`).
        thesis_unchecked = thesis_plan.filter(|t| {
            !feasible
                .iter()
                .any(|c| c.distance == t.distance && c.orientation == t.orientation)
        });
    }
    if feasible.is_empty() {
        return Err(AgentError::TransferInfeasible {
            reason: format!("no release candidate is feasible: {}", reasons.join("; ")),
        });
    }
    let mut mcs: Vec<Option<MonteCarlo>> = Vec::with_capacity(feasible.len());
    for (c, p) in feasible.iter().zip(&prepared) {
        mcs.push(match mc {
            Some(r) if r.runs > 0 => Some(monte_carlo_prepared(
                part,
                c,
                p.as_ref(),
                &nominal_support,
                r.friction_error,
                r.runs,
                r.seed,
            )?),
            _ => None,
        });
    }
    for (c, m) in feasible.iter().zip(&mcs) {
        summaries.push(CandidateSummary {
            distance: c.distance,
            orientation: c.orientation,
            slide_length: Some(c.slide_length),
            refused: None,
            position_spread: m.as_ref().map(|m| m.position_error),
        });
    }
    summaries.sort_by(|a, b| {
        (a.distance, a.orientation == ReleaseOrientation::Goal)
            .partial_cmp(&(b.distance, b.orientation == ReleaseOrientation::Goal))
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    let score = |i: usize| -> (f64, f64) {
        match &mcs[i] {
            Some(m) => (m.position_error.p95, m.orientation_error.p95),
            None => (feasible[i].slide_length, 0.0),
        }
    };
    let best = (0..feasible.len())
        .min_by(|&a, &b| {
            score(a)
                .partial_cmp(&score(b))
                .unwrap_or(std::cmp::Ordering::Equal)
        })
        .unwrap_or(0);
    let thesis = if monte_carlo_runs {
        (0..feasible.len())
            .filter(|&i| feasible[i].orientation == ReleaseOrientation::Start)
            .min_by(|&a, &b| feasible[a].distance.total_cmp(&feasible[b].distance))
    } else {
        (0..feasible.len())
            .find(|&i| Some((feasible[i].distance, feasible[i].orientation)) == thesis_option)
    };
    // Without Monte Carlo the thesis's choice is planned but not prepared, unless chosen.
    let thesis_candidate = thesis.map(|i| feasible[i].clone()).or(thesis_unchecked);
    let chosen = feasible[best].clone();
    let nominal = execute_prepared(
        part,
        &chosen,
        prepared[best].as_ref(),
        &nominal_support,
        nominal_support.mu(),
    )?;
    let status = if nominal.position_error <= POSITION_TOLERANCE
        && nominal.orientation_error <= ORIENTATION_TOLERANCE
    {
        TransferStatus::Reached
    } else {
        TransferStatus::Missed
    };
    Ok(TransferOutcome {
        status,
        monte_carlo: mcs[best].clone(),
        thesis_monte_carlo: thesis.and_then(|i| mcs[i].clone()),
        thesis: thesis_candidate,
        chosen,
        nominal,
        candidates: summaries,
    })
}
