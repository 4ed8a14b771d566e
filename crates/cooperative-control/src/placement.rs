//! Beyond the thesis: where to push (§6.4 names choosing the contacts as future work).
//!
//! Given a part, its support, a trajectory and candidate contacts (boundary samples), choose the
//! N that minimise the peak normal force over the trajectory while every tick stays feasible.
//! The wrench each tick must produce is the feed-forward one on the desired trajectory,
//! `ū = M (q̈_d − f(q_d, q̇_d))` turned into the body frame at θ_d (the law's output at zero error);
//! each tick's forces are the min-max LP (6.32), so a set's cost is
//! `max_k min_u max_i Fᵢⁿ`. The search enumerates the N-subsets with branch and bound: the
//! ticks are visited hardest first and a subset is dropped as soon as one tick is infeasible or
//! already costs more than the best subset so far.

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
}

impl Default for PlacementSettings {
    fn default() -> Self {
        Self {
            agents: 3,
            samples: 41,
            duration: 10.0,
        }
    }
}

impl PlacementSettings {
    /// Checks every field's range.
    pub fn validate(&self) -> Result<Self, ControlError> {
        if !(2..=3).contains(&self.agents) {
            return Err(ControlError::setting(
                "agents",
                format!("must be 2 or 3, got {}", self.agents),
            ));
        }
        if !(1..=MAX_PLACEMENT_SAMPLES).contains(&self.samples) {
            return Err(ControlError::setting(
                "samples",
                format!(
                    "must be in 1..={MAX_PLACEMENT_SAMPLES}, got {}",
                    self.samples
                ),
            ));
        }
        if !(self.duration.is_finite() && self.duration > 0.0) {
            return Err(ControlError::setting(
                "duration",
                "must be finite and positive",
            ));
        }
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

/// Chooses `settings.agents` of `candidates` minimising the peak normal force of the
/// `model` plant's feed-forward along `trajectory`.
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
    let mut best: Option<(f64, Vec<usize>)> = None;
    let (mut subsets, mut feasible) = (0, 0);
    let m = candidates.len();
    let mut visit = |idx: Vec<usize>| -> Result<(), ControlError> {
        subsets += 1;
        let cs: Vec<PointContact> = idx.iter().map(|&i| candidates[i]).collect();
        let bound = best.as_ref().map(|b| b.0);
        if let SubsetPeak::Feasible { peak } = peak_normal_force(&cs, &wrenches, radius, bound)? {
            feasible += 1;
            best = Some((peak, idx));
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
    Ok(match best {
        Some((peak, indices)) => Placement {
            status: PlacementStatus::Found,
            points: indices.iter().map(|&i| candidates[i].point).collect(),
            normals: indices.iter().map(|&i| candidates[i].normal).collect(),
            indices,
            peak_normal_force: peak,
            subsets,
            feasible_subsets: feasible,
        },
        None => Placement {
            status: PlacementStatus::NoFeasibleSubset,
            indices: Vec::new(),
            points: Vec::new(),
            normals: Vec::new(),
            peak_normal_force: f64::INFINITY,
            subsets,
            feasible_subsets: 0,
        },
    })
}
