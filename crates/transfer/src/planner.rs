//! The transfer planner: [`TransferPlanner::new`]`(settings)?.`[`plan`](TransferPlanner::plan)`(&request)`.
//!
//! It lists the release options (fractions of the reach, at the start's and at the goal's
//! orientation), plans each candidate ([`crate::candidate`]), prepares the acceleration
//! stage for it (contacts chosen, law designed, release corrected: [`crate::tracking`]), and
//! with a Monte Carlo chooses the release whose worst final error over the corners of the
//! friction box (each platform's μ at ±`friction_error`, in the request's feedback mode) is
//! smallest — a screening of a few runs per candidate, in parallel; the Monte Carlo itself
//! then runs for the chosen candidate and the thesis's choice only (with
//! [`Feedback::IdentifyTilt`], the worst error in units of the tolerances ranks them: the
//! tilt fixes the position, not the orientation). Without a Monte Carlo the
//! choice is the shortest slide, known before planning, so the options are planned in that
//! order until one is feasible (at one distance the start's orientation first, the goal's
//! for a goal within the reach: the nearest releases then leave sub-millimetre slides that
//! turn only by a near-pure spin). A candidate whose acceleration stage would exceed
//! [`crate::settings::MAX_ACCELERATION_TIME`] is refused, so no candidate costs more than a
//! bounded tracking. The choice is reported beside the
//! thesis's: the earliest release at the start's orientation, the slide doing the whole turn,
//! as in Tables 4.1–4.3. A refused candidate is an outcome recorded on its summary
//! ([`CandidateStatus`]); errors are for invalid input and faults of the crates below.

use crate::candidate::{Planned, ReleaseCandidates, ReleaseOrientation, TransferCandidate};
use crate::error::{Refusal, TransferError};
use crate::monte_carlo::{
    execute_with, monte_carlo_with, MonteCarlo, RunMode, Spread, TransferRun,
};
use crate::request::{Feedback, StageChoice, TransferRequest};
use crate::sensors::SensorSettings;
use crate::settings::TransferSettings;
use crate::stage::{AccelerationStage, IdealRelease, Prepared, PreparedStage};
use crate::tracking::TrackedRelease;
use rayon::prelude::*;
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

/// What became of one release option.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CandidateStatus {
    /// Planned and prepared by the acceleration stage.
    Feasible,
    /// Refused by the planner or the stage (see `refused`).
    Refused,
    /// Not planned: without Monte Carlo the choice is the shortest slide, and a release with
    /// a shorter slide was feasible.
    Unplanned,
}

/// A candidate's summary for the report.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CandidateSummary {
    /// Release distance from the start (m).
    pub distance: f64,
    /// Release orientation rule.
    pub orientation: ReleaseOrientation,
    /// Feasible, refused or not planned.
    pub status: CandidateStatus,
    /// The slide length (m) of a feasible candidate.
    pub slide_length: Option<f64>,
    /// Why it was refused.
    pub refused: Option<Refusal>,
    /// Its worst final errors on the corners of the friction box (the screening of a
    /// request with a Monte Carlo).
    pub worst_case: Option<WorstCase>,
    /// Its Monte Carlo position-error spread, when one was run (the chosen candidate and the
    /// thesis's choice).
    pub position_spread: Option<Spread>,
}

/// A candidate's worst final errors over the corners of the friction box.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WorstCase {
    /// Largest position error (m).
    pub position_error: f64,
    /// Largest orientation error (rad).
    pub orientation_error: f64,
}

/// The worst (position, orientation) error of `candidate` over the corners of the friction
/// box: every platform's μ at (1 ± `error`) of its nominal value (4 supports with a second
/// platform, else 2), sensor noise seeded by `seed`.
fn screen(
    part: &graspless_geometry::Part,
    candidate: &TransferCandidate,
    prepared: &dyn PreparedStage,
    mode: &RunMode<'_>,
    error: f64,
    seed: u64,
) -> Result<(f64, f64), TransferError> {
    let n = mode.nominal;
    let mut corners = Vec::new();
    for a in [-1.0, 1.0] {
        let first = n.with_mu(n.mu() * (1.0 + a * error))?;
        match n.second_platform() {
            None => corners.push(first),
            Some(s) => {
                for b in [-1.0, 1.0] {
                    corners.push(first.with_second_mu(s.mu() * (1.0 + b * error))?);
                }
            }
        }
    }
    let mut worst = (0.0f64, 0.0f64);
    for (k, truth) in corners.iter().enumerate() {
        let run = execute_with(
            part,
            candidate,
            prepared,
            mode,
            truth,
            crate::monte_carlo::sensor_seed(seed, usize::MAX - k),
            false,
        )?;
        worst = (
            worst.0.max(run.position_error),
            worst.1.max(run.orientation_error),
        );
    }
    Ok(worst)
}

/// The planned and executed transfer.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TransferOutcome {
    /// Whether the nominal run reached the goal.
    pub status: TransferStatus,
    /// The feedback the runs used.
    pub feedback: Feedback,
    /// The chosen candidate.
    pub chosen: TransferCandidate,
    /// The thesis's choice (earliest release, start orientation), if feasible.
    pub thesis: Option<TransferCandidate>,
    /// The nominal run of the chosen candidate (nominal support; with feedback, noise-free
    /// sensors).
    pub nominal: TransferRun,
    /// With feedback, the chosen candidate run on the nominal support with the stated sensor
    /// noise (its identification and correction are what `graspless run` reports).
    pub sensed: Option<TransferRun>,
    /// Monte Carlo of the chosen candidate.
    pub monte_carlo: Option<MonteCarlo>,
    /// Monte Carlo of the thesis's choice.
    pub thesis_monte_carlo: Option<MonteCarlo>,
    /// Every candidate considered.
    pub candidates: Vec<CandidateSummary>,
}

/// Plans and runs transfers (see the module docs).
#[derive(Debug, Clone)]
pub struct TransferPlanner {
    settings: TransferSettings,
}

impl TransferPlanner {
    /// The planner with validated `settings`.
    pub fn new(settings: TransferSettings) -> Result<Self, TransferError> {
        Ok(Self {
            settings: settings.validate()?,
        })
    }

    /// The settings.
    pub fn settings(&self) -> &TransferSettings {
        &self.settings
    }

    /// The request's acceleration stage: [`StageChoice::Tracking`] designed on the nominal
    /// support with the request's pushers, controller and the tracking settings, or
    /// [`IdealRelease`].
    pub fn stage(
        &self,
        request: &TransferRequest,
    ) -> Result<Box<dyn AccelerationStage>, TransferError> {
        Ok(match request.stage {
            StageChoice::Tracking => Box::new(TrackedRelease::new(
                request.controller,
                request.pushers,
                request.support.clone(),
                self.settings.tracking,
            )?),
            StageChoice::IdealRelease => Box::new(IdealRelease),
        })
    }

    /// The candidate releasing at `distance` (m) along the line from the request's start to
    /// its goal, at `orientation`, or why it is refused (the acceleration stage is not
    /// prepared here).
    pub fn candidate(
        &self,
        request: &TransferRequest,
        distance: f64,
        orientation: ReleaseOrientation,
    ) -> Result<Planned, TransferError> {
        request.validate()?;
        ReleaseCandidates::new(
            &request.part,
            &request.support,
            request.pushers,
            request.reach,
            &self.settings,
        )?
        .candidate(&request.start, &request.goal, distance, orientation)
    }

    /// Plans the transfer, runs it nominally and, with the request's Monte Carlo, under
    /// friction error; chooses the candidate with the smallest worst-case error on the
    /// corners of the friction box (without Monte Carlo: the shortest slide).
    pub fn plan(&self, request: &TransferRequest) -> Result<TransferOutcome, TransferError> {
        request.validate()?;
        let stage = self.stage(request)?;
        let stage = stage.as_ref();
        let part = &request.part;
        let (start, goal) = (&request.start, &request.goal);
        let nominal_support = &request.support;
        let planner = ReleaseCandidates::new(
            part,
            nominal_support,
            request.pushers,
            request.reach,
            &self.settings,
        )?;
        let mc = request.monte_carlo;
        let monte_carlo_runs = mc.is_some();
        let mut summaries = Vec::new();
        let mut refusals = Vec::new();
        let mut feasible: Vec<TransferCandidate> = Vec::new();
        let mut prepared: Vec<Box<dyn PreparedStage + '_>> = Vec::new();
        // Prepares a planned candidate: `Ok(true)` when feasible, `Ok(false)` when it (or its
        // plan) is refused, with the refusal listed.
        let mut admit = |distance: f64,
                         orientation: ReleaseOrientation,
                         planned: Result<Planned, TransferError>,
                         ready: Option<Result<Prepared<_>, TransferError>>|
         -> Result<bool, TransferError> {
            let refusal = match planned? {
                Ok(c) => match ready.unwrap_or_else(|| stage.prepare(part, &c))? {
                    Ok(p) => {
                        feasible.push(c);
                        prepared.push(p);
                        return Ok(true);
                    }
                    Err(r) => r,
                },
                Err(r) => r,
            };
            summaries.push(CandidateSummary {
                distance,
                orientation,
                status: CandidateStatus::Refused,
                slide_length: None,
                refused: Some(refusal.clone()),
                worst_case: None,
                position_spread: None,
            });
            refusals.push(refusal);
            Ok(false)
        };
        let mut thesis_unchecked = None;
        let mut thesis_option = None;
        if monte_carlo_runs {
            // Every candidate planned and prepared (in parallel) and, below, screened under
            // friction error.
            let planned: Vec<_> = planner
                .candidates(start, goal)
                .into_par_iter()
                .map(|(d, o, c)| {
                    let prep = match &c {
                        Ok(Ok(cand)) => Some(stage.prepare(part, cand)),
                        _ => None,
                    };
                    (d, o, c, prep)
                })
                .collect();
            for (distance, orientation, c, prep) in planned {
                admit(distance, orientation, c, prep)?;
            }
        } else {
            // The choice is the shortest slide, known before planning: plan and prepare in that
            // order until one is feasible; the rest are listed unplanned. The thesis's choice is
            // planned for the report, on a second thread.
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
                    thesis_option.and_then(|(d, o)| match planner.candidate(start, goal, d, o) {
                        Ok(Ok(c)) => Some(c),
                        _ => None,
                    })
                });
                let mut rest = by_slide.into_iter();
                for (distance, orientation) in rest.by_ref() {
                    let planned = planner.candidate(start, goal, distance, orientation);
                    if admit(distance, orientation, planned, None)? {
                        break;
                    }
                }
                Ok::<_, TransferError>((thesis.join().ok().flatten(), rest.collect::<Vec<_>>()))
            })?;
            for (distance, orientation) in unplanned {
                summaries.push(CandidateSummary {
                    distance,
                    orientation,
                    status: CandidateStatus::Unplanned,
                    slide_length: None,
                    refused: None,
                    worst_case: None,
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
            return Err(TransferError::NoFeasibleRelease { refusals });
        }
        let mode = RunMode {
            feedback: request.feedback,
            planner: self.settings.planner,
            correct_at: self.settings.correct_at,
            mu_prior: self.settings.mu_prior,
            nominal: nominal_support,
            correct_before_tilt: false,
        };
        // With a Monte Carlo, each feasible candidate is screened by its worst final error on
        // the corners of the friction box (every platform's μ at ±friction_error, the same
        // sensor seed), in parallel; the Monte Carlo then runs for the chosen candidate and
        // for the thesis's choice only.
        let screened: Vec<Option<(f64, f64)>> = match mc {
            Some(r) => feasible
                .par_iter()
                .zip(&prepared)
                .map(|(c, p)| {
                    screen(part, c, p.as_ref(), &mode, r.friction_error, r.seed).map(Some)
                })
                .collect::<Result<_, TransferError>>()?,
            None => vec![None; feasible.len()],
        };
        for (c, sc) in feasible.iter().zip(&screened) {
            summaries.push(CandidateSummary {
                distance: c.distance,
                orientation: c.orientation,
                status: CandidateStatus::Feasible,
                slide_length: Some(c.slide_length),
                refused: None,
                worst_case: sc.map(|(p, o)| WorstCase {
                    position_error: p,
                    orientation_error: o,
                }),
                position_spread: None,
            });
        }
        // With stage 3 the tilt fixes the position but not the orientation: the worst error
        // in units of the tolerances ranks the candidates (else position, then orientation).
        let tilts = request.feedback.mode.tilts();
        let score = |i: usize| -> (f64, f64) {
            match screened[i] {
                Some((p, o)) if tilts => {
                    ((p / POSITION_TOLERANCE).max(o / ORIENTATION_TOLERANCE), p)
                }
                Some(s) => s,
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
        let run_mc = |i: usize| -> Result<Option<MonteCarlo>, TransferError> {
            match mc {
                Some(r) => Ok(Some(monte_carlo_with(
                    part,
                    &feasible[i],
                    prepared[i].as_ref(),
                    &mode,
                    r.friction_error,
                    r.runs,
                    r.seed,
                )?)),
                None => Ok(None),
            }
        };
        let chosen_mc = run_mc(best)?;
        let thesis_mc = match thesis {
            Some(i) if i == best => chosen_mc.clone(),
            Some(i) => run_mc(i)?,
            None => None,
        };
        for (i, m) in [(Some(best), &chosen_mc), (thesis, &thesis_mc)] {
            let (Some(i), Some(m)) = (i, m) else { continue };
            let c = &feasible[i];
            if let Some(sm) = summaries.iter_mut().find(|s| {
                s.status == CandidateStatus::Feasible
                    && s.distance == c.distance
                    && s.orientation == c.orientation
            }) {
                sm.position_spread = Some(m.position_error);
            }
        }
        summaries.sort_by(|a, b| {
            (a.distance, a.orientation == ReleaseOrientation::Goal)
                .partial_cmp(&(b.distance, b.orientation == ReleaseOrientation::Goal))
                .unwrap_or(std::cmp::Ordering::Equal)
        });
        // Without Monte Carlo the thesis's choice is planned but not prepared, unless chosen.
        let thesis_candidate = thesis.map(|i| feasible[i].clone()).or(thesis_unchecked);
        let chosen = feasible[best].clone();
        // The nominal run: nominal support, noise-free sensors (what the plan does when
        // nothing is off); with feedback, a second run on the nominal support with the stated
        // sensor noise shows what the identification makes of it.
        let mut ideal = mode;
        ideal.feedback.sensors = SensorSettings::ideal();
        let seed = mc.map_or(0, |r| r.seed);
        let nominal = execute_with(
            part,
            &chosen,
            prepared[best].as_ref(),
            &ideal,
            nominal_support,
            seed,
            true,
        )?;
        let sensed = if mode.feedback.mode.identifies() {
            Some(execute_with(
                part,
                &chosen,
                prepared[best].as_ref(),
                &mode,
                nominal_support,
                crate::monte_carlo::sensor_seed(seed, usize::MAX - 8),
                true,
            )?)
        } else {
            None
        };
        let status = if nominal.position_error <= POSITION_TOLERANCE
            && nominal.orientation_error <= ORIENTATION_TOLERANCE
        {
            TransferStatus::Reached
        } else {
            TransferStatus::Missed
        };
        Ok(TransferOutcome {
            status,
            feedback: request.feedback.mode,
            monte_carlo: chosen_mc,
            thesis_monte_carlo: thesis_mc,
            thesis: thesis_candidate,
            chosen,
            nominal,
            sensed,
            candidates: summaries,
        })
    }
}
