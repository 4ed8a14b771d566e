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
use crate::{wrench_matrix, PointContact, SupportModel};
use graspless_core_types::{Pose2, Twist2};
use graspless_geometry::Part;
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

/// The chosen contacts.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Placement {
    /// Indices of the chosen candidates.
    pub indices: Vec<usize>,
    /// The chosen points (body frame) and inward normals.
    pub points: Vec<[f64; 2]>,
    /// Their inward normals.
    pub normals: Vec<[f64; 2]>,
    /// The peak normal force over the trajectory (N).
    pub peak_normal_force: f64,
    /// Subsets examined.
    pub subsets: usize,
    /// Subsets feasible on every tick.
    pub feasible_subsets: usize,
}

/// The body-frame feed-forward wrenches along the trajectory (see the module docs).
pub fn feedforward_wrenches(
    part: &Part,
    support: &SupportModel,
    trajectory: &dyn Trajectory,
    settings: &PlacementSettings,
) -> Result<Vec<[f64; 3]>, ControlError> {
    if settings.samples < 1 {
        return Err(ControlError::setting("samples", "must be at least 1"));
    }
    if !(settings.duration.is_finite() && settings.duration > 0.0) {
        return Err(ControlError::setting(
            "duration",
            "must be finite and positive",
        ));
    }
    let (m, i0) = (part.mass(), part.inertia());
    let mut out = Vec::with_capacity(settings.samples);
    for k in 0..settings.samples {
        let t = settings.duration * k as f64 / (settings.samples.max(2) - 1) as f64;
        let d = trajectory.desired(t);
        let pose = Pose2::new(d.pose[0], d.pose[1], d.pose[2]);
        let tw = Twist2::new(d.velocity[0], d.velocity[1], d.velocity[2]).world_to_body(&pose);
        let load = support.load(part, &tw);
        // Body frame: M q̈ rotated into the body, minus the body-frame friction.
        let acc = pose.inverse_rotate(nalgebra::Vector2::new(d.acceleration[0], d.acceleration[1]));
        out.push([
            m * acc.x - load.fx,
            m * acc.y - load.fy,
            i0 * d.acceleration[2] - load.torque,
        ]);
    }
    Ok(out)
}

/// The peak min-max normal force of `contacts` over `wrenches`, or `None` if a tick is
/// infeasible or (with `bound`) the peak reaches `bound`.
pub fn peak_normal_force(
    contacts: &[PointContact],
    wrenches: &[[f64; 3]],
    torque_scale: f64,
    bound: Option<f64>,
) -> Result<Option<f64>, ControlError> {
    let dist = ForceDistributor::new(
        wrench_matrix(contacts),
        contacts.iter().map(|c| c.mu).collect(),
        torque_scale,
        DistributionSettings {
            objective: Objective::MinMax,
            ..DistributionSettings::default()
        },
    )?;
    let mut peak = 0.0f64;
    for w in wrenches {
        match dist.distribute(*w, None) {
            Ok(f) => peak = peak.max(f.max_normal),
            Err(ControlError::Infeasible { .. }) => return Ok(None),
            Err(e) => return Err(e),
        }
        if bound.is_some_and(|b| peak >= b) {
            return Ok(None);
        }
    }
    Ok(Some(peak))
}

/// Chooses `settings.agents` of `candidates` minimising the peak normal force.
pub fn choose_contacts(
    part: &Part,
    support: &SupportModel,
    candidates: &[PointContact],
    trajectory: &dyn Trajectory,
    settings: &PlacementSettings,
) -> Result<Option<Placement>, ControlError> {
    let n = settings.agents;
    if !(2..=3).contains(&n) {
        return Err(ControlError::setting(
            "agents",
            format!("must be 2 or 3, got {n}"),
        ));
    }
    if candidates.len() < n {
        return Err(ControlError::setting(
            "candidates",
            format!("need at least {n}, got {}", candidates.len()),
        ));
    }
    let mut wrenches = feedforward_wrenches(part, support, trajectory, settings)?;
    // Hardest ticks first: the largest force magnitude.
    wrenches.sort_by(|a, b| b[0].hypot(b[1]).total_cmp(&a[0].hypot(a[1])));
    let mut best: Option<(f64, Vec<usize>)> = None;
    let (mut subsets, mut feasible) = (0, 0);
    let m = candidates.len();
    let mut visit = |idx: Vec<usize>| -> Result<(), ControlError> {
        subsets += 1;
        let cs: Vec<PointContact> = idx.iter().map(|&i| candidates[i]).collect();
        let bound = best.as_ref().map(|b| b.0);
        if let Some(p) = peak_normal_force(&cs, &wrenches, part.radius(), bound)? {
            feasible += 1;
            best = Some((p, idx));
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
    Ok(best.map(|(peak, indices)| Placement {
        points: indices
            .iter()
            .map(|&i| [candidates[i].point.x, candidates[i].point.y])
            .collect(),
        normals: indices
            .iter()
            .map(|&i| [candidates[i].normal.x, candidates[i].normal.y])
            .collect(),
        indices,
        peak_normal_force: peak,
        subsets,
        feasible_subsets: feasible,
    }))
}
