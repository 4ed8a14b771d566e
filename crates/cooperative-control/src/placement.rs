//! Beyond the thesis: where to push (§6.4 names choosing the contacts as future work).
//!
//! Given a part, its support, a trajectory and candidate contacts (boundary samples), choose the
//! N that minimise the peak normal force over the trajectory while every tick stays feasible.
//! The wrench each tick must produce is the feed-forward one on the desired trajectory,
//! `ū = M (q̈_d − f(q_d, q̇_d))` turned into the body frame at θ_d (the law's output at zero error);
//! each tick's forces are the min-max LP (6.32), so a set's cost is
//! `max_k min_u max_i Fᵢⁿ`. The search enumerates the N-subsets with branch and bound: the
//! ticks are visited hardest first and a subset is dropped as soon as one tick is infeasible or
//! already costs more than the best subsets so far. Then the best few subsets are refined
//! continuously: each contact slides along the boundary (its boundary parameter), by a compass
//! search on the peak force (the cost is a convex program in the forces for fixed points; the
//! points are a small smooth search), accepting only improvements.
//!
//! Contacts a caller would otherwise use (the thesis's, say) belong among the candidates: the
//! result is then never worse than them, since the discrete search sees them and the
//! refinement only improves.

use crate::distribution::{DistributionSettings, ForceDistributor, Objective};
use crate::error::ControlError;
use crate::trajectory::Trajectory;
use crate::{PlantState, PointContact, PushedPlant};
use graspless_core_types::Wrench2;
use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

/// Settings of the contact search. Every field has a documented default.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct PlacementSettings {
    /// Number of agents N (2 or 3). Default 3.
    pub agents: usize,
    /// Trajectory samples over the duration. Default 41.
    pub samples: usize,
    /// Duration of the trajectory considered (s). Default 10.
    pub duration: f64,
    /// How many of the best subsets the continuous refinement starts from (0: none; the
    /// peak force is not convex in the points, so several starts find a better minimum).
    /// Default 8, at most [`MAX_REFINED_SUBSETS`].
    pub refine_subsets: usize,
    /// Cost evaluations (each `samples` LPs) the refinement may spend on one subset.
    /// Default 300, at most [`MAX_REFINE_EVALUATIONS`].
    pub refine_evaluations: usize,
}

impl Default for PlacementSettings {
    fn default() -> Self {
        Self {
            agents: 3,
            samples: 41,
            duration: 10.0,
            refine_subsets: 8,
            refine_evaluations: 300,
        }
    }
}

/// The most subsets one search refines.
pub const MAX_REFINED_SUBSETS: usize = 16;
/// The most cost evaluations the refinement spends on one subset.
pub const MAX_REFINE_EVALUATIONS: usize = 10_000;
/// The refinement stops once its step along the boundary is below this share of the
/// perimeter.
const REFINE_STEP: f64 = 1e-5;

impl PlacementSettings {
    /// Checks every field's range.
    pub fn validate(&self) -> Result<Self, ControlError> {
        if !(2..=3).contains(&self.agents) {
            return Err(ControlError::setting(
                "agents",
                format!("must be 2 or 3, got {}", self.agents),
            ));
        }
        ControlError::count("samples", self.samples, 1, MAX_PLACEMENT_SAMPLES)?;
        if !(self.duration.is_finite() && self.duration > 0.0) {
            return Err(ControlError::setting(
                "duration",
                "must be finite and positive",
            ));
        }
        ControlError::count(
            "refine_subsets",
            self.refine_subsets,
            0,
            MAX_REFINED_SUBSETS,
        )?;
        ControlError::count(
            "refine_evaluations",
            self.refine_evaluations,
            0,
            MAX_REFINE_EVALUATIONS,
        )?;
        Ok(*self)
    }
}

/// The most trajectory samples a search may take (each costs one LP per subset).
pub const MAX_PLACEMENT_SAMPLES: usize = 10_000;

/// How a contact search ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PlacementStatus {
    /// A subset produces every tick's wrench in its friction cones.
    Found,
    /// No subset of the candidates does.
    NoFeasibleSubset,
}

/// How one subset fared over the trajectory.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "outcome")]
pub enum SubsetPeak {
    /// Every tick feasible; the peak normal force (N).
    Feasible {
        /// The peak min-max normal force over the ticks (N).
        peak: f64,
    },
    /// Some tick's wrench is outside the subset's wrench cone.
    Infeasible,
    /// The peak reached the bound before the last tick (a better subset is known).
    Bounded,
}

/// The chosen contacts.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Placement {
    /// Whether a feasible subset was found (the fields below are empty otherwise).
    pub status: PlacementStatus,
    /// Indices of the chosen candidates.
    pub indices: Vec<usize>,
    /// The chosen points (body frame).
    pub points: Vec<Vector2<f64>>,
    /// Their inward normals.
    pub normals: Vec<Vector2<f64>>,
    /// The peak normal force over the trajectory (N; infinite when none was found).
    pub peak_normal_force: f64,
    /// The best peak among the candidates as given, before the refinement (N).
    pub discrete_peak_normal_force: f64,
    /// Cost evaluations the refinement spent.
    pub refine_evaluations: usize,
    /// Subsets examined.
    pub subsets: usize,
    /// Subsets feasible on every tick.
    pub feasible_subsets: usize,
}

/// The body-frame feed-forward wrenches along the trajectory (see the module docs): the
/// `model` plant's inverse dynamics of the desired motion at each sample.
pub fn feedforward_wrenches(
    model: &PushedPlant,
    trajectory: &dyn Trajectory,
    settings: &PlacementSettings,
) -> Result<Vec<Wrench2>, ControlError> {
    let settings = settings.validate()?;
    let mut out = Vec::with_capacity(settings.samples);
    for k in 0..settings.samples {
        let t = settings.duration * k as f64 / (settings.samples.max(2) - 1) as f64;
        let d = trajectory.desired(t);
        let state = PlantState {
            pose: d.pose,
            twist: d.velocity,
        };
        out.push(
            model
                .required_wrench(&state, &d.acceleration)
                .world_to_body(&d.pose),
        );
    }
    Ok(out)
}

/// The peak min-max normal force of `contacts` over `wrenches`: infeasible if a tick is,
/// bounded once (with `bound`) the peak reaches `bound`.
pub fn peak_normal_force(
    contacts: &[PointContact],
    wrenches: &[Wrench2],
    torque_scale: f64,
    bound: Option<f64>,
) -> Result<SubsetPeak, ControlError> {
    let dist = ForceDistributor::new(
        contacts,
        torque_scale,
        DistributionSettings {
            objective: Objective::MinMax,
            ..DistributionSettings::default()
        },
    )?;
    let mut peak = 0.0f64;
    for w in wrenches {
        match dist.try_distribute(w, None)? {
            Some(f) => peak = peak.max(f.max_normal),
            None => return Ok(SubsetPeak::Infeasible),
        }
        if bound.is_some_and(|b| peak >= b) {
            return Ok(SubsetPeak::Bounded);
        }
    }
    Ok(SubsetPeak::Feasible { peak })
}

/// Chooses `settings.agents` contacts minimising the peak normal force of the `model`
/// plant's feed-forward along `trajectory`: the best `agents`-subset of `candidates`, then
/// refined along the boundary of the model's part (see the module docs). The chosen contacts
/// are in `points`/`normals`; `indices` names the candidates the refinement started from.
pub fn choose_contacts(
    model: &PushedPlant,
    candidates: &[PointContact],
    trajectory: &dyn Trajectory,
    settings: &PlacementSettings,
) -> Result<Placement, ControlError> {
    let settings = settings.validate()?;
    let n = settings.agents;
    if candidates.len() < n {
        return Err(ControlError::setting(
            "candidates",
            format!("need at least {n}, got {}", candidates.len()),
        ));
    }
    let mut wrenches = feedforward_wrenches(model, trajectory, &settings)?;
    // Hardest ticks first: the largest force magnitude.
    wrenches.sort_by(|a, b| b.force().norm().total_cmp(&a.force().norm()));
    let radius = model.part().radius();
    let keep = settings.refine_subsets.max(1);
    // The `keep` best subsets so far, cheapest first.
    let mut best: Vec<(f64, Vec<usize>)> = Vec::new();
    let (mut subsets, mut feasible) = (0, 0);
    let m = candidates.len();
    let mut visit = |idx: Vec<usize>| -> Result<(), ControlError> {
        subsets += 1;
        let cs: Vec<PointContact> = idx.iter().map(|&i| candidates[i]).collect();
        let bound = (best.len() == keep).then(|| best[keep - 1].0);
        if let SubsetPeak::Feasible { peak } = peak_normal_force(&cs, &wrenches, radius, bound)? {
            feasible += 1;
            let at = best.partition_point(|b| b.0 <= peak);
            best.insert(at, (peak, idx));
            best.truncate(keep);
        }
        Ok(())
    };
    for i in 0..m {
        for j in i + 1..m {
            if n == 2 {
                visit(vec![i, j])?;
            } else {
                for k in j + 1..m {
                    visit(vec![i, j, k])?;
                }
            }
        }
    }
    let Some((discrete, _)) = best.first().cloned() else {
        return Ok(Placement {
            status: PlacementStatus::NoFeasibleSubset,
            indices: Vec::new(),
            points: Vec::new(),
            normals: Vec::new(),
            peak_normal_force: f64::INFINITY,
            discrete_peak_normal_force: f64::INFINITY,
            refine_evaluations: 0,
            subsets,
            feasible_subsets: 0,
        });
    };
    let part = model.part();
    let mut chosen: (f64, Vec<PointContact>, Vec<usize>) = (
        discrete,
        best[0].1.iter().map(|&i| candidates[i]).collect(),
        best[0].1.clone(),
    );
    let mut evaluations = 0;
    if settings.refine_subsets > 0 {
        for (peak, idx) in &best {
            let start: Vec<PointContact> = idx.iter().map(|&i| candidates[i]).collect();
            let (p, cs, used) = refine(
                part,
                &start,
                *peak,
                &wrenches,
                radius,
                0.5 / m as f64,
                settings.refine_evaluations,
            )?;
            evaluations += used;
            if p < chosen.0 {
                chosen = (p, cs, idx.clone());
            }
        }
    }
    let (peak, contacts, indices) = chosen;
    Ok(Placement {
        status: PlacementStatus::Found,
        points: contacts.iter().map(|c| c.point).collect(),
        normals: contacts.iter().map(|c| c.normal).collect(),
        indices,
        peak_normal_force: peak,
        discrete_peak_normal_force: discrete,
        refine_evaluations: evaluations,
        subsets,
        feasible_subsets: feasible,
    })
}

/// Compass search on the contacts' boundary parameters from `start` (peak `peak`): each
/// contact in turn moves by ±`step` of the perimeter, an improvement is kept, the step halves
/// when none is found, until it is below [`REFINE_STEP`] or `budget` evaluations are spent.
/// Returns the best peak, its contacts and the evaluations used.
fn refine(
    part: &graspless_geometry::Part,
    start: &[PointContact],
    peak: f64,
    wrenches: &[Wrench2],
    radius: f64,
    mut step: f64,
    budget: usize,
) -> Result<(f64, Vec<PointContact>, usize), ControlError> {
    let boundary = part.boundary();
    let mut t: Vec<f64> = Vec::with_capacity(start.len());
    for c in start {
        t.push(boundary.nearest(c.point).0);
    }
    let mut best = (peak, start.to_vec());
    let mut used = 0;
    while step >= REFINE_STEP && used < budget {
        let mut improved = false;
        for i in 0..t.len() {
            for dir in [1.0, -1.0] {
                if used >= budget {
                    break;
                }
                let mut trial_t = t.clone();
                trial_t[i] = (t[i] + dir * step).rem_euclid(1.0);
                let mut trial = best.1.clone();
                trial[i] = PointContact::at_parameter(part, trial_t[i], start[i].mu)?;
                used += 1;
                if let SubsetPeak::Feasible { peak } =
                    peak_normal_force(&trial, wrenches, radius, Some(best.0))?
                {
                    if peak < best.0 {
                        best = (peak, trial);
                        t = trial_t;
                        improved = true;
                        break;
                    }
                }
            }
        }
        if !improved {
            step *= 0.5;
        }
    }
    Ok((best.0, best.1, used))
}
