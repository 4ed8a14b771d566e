//! Per-part precomputation: the spacing (given or the library's choice), the equilibria, the
//! basins and the minimum push distances M_n by the referee (ERRATA 8).

use super::capture;
use crate::virtual_fence::model::{
    branch_of, FirstContact, MinPushTable, PushFamily, PushStart, VirtualEdge,
};
use crate::virtual_fence::{FenceError, FenceReferee, FenceSettings};
use graspless_core_types::Pose2;
use graspless_geometry::contact::equilibria;
use graspless_geometry::{Equilibrium, FingerSpacing, Part};
use nalgebra::Vector2;

/// The part's smallest width over 360 directions (m): `h(d) + h(−d)` of its support function.
pub fn min_width(part: &Part) -> f64 {
    let b = part.boundary();
    (0..180)
        .map(|k| {
            let a = std::f64::consts::PI * k as f64 / 180.0;
            let d = Vector2::new(a.cos(), a.sin());
            b.support(d).1.dot(&d) - b.support(-d).1.dot(&d)
        })
        .fold(f64::INFINITY, f64::min)
}

/// The basin-only edge (no M_n yet): equilibrium, branch, and θ₊, θ₋ of the branch.
fn basin_edge(part: &Part, spacing: &FingerSpacing, eq: &Equilibrium) -> VirtualEdge {
    let branch = branch_of(part, spacing, eq);
    let th = eq.contact.pose.theta;
    let lo = branch.first().map_or(th, |p| p.pose.theta);
    let hi = branch.last().map_or(th, |p| p.pose.theta);
    let (plus, minus) = ((th - lo).max(0.0), (th - hi).min(0.0));
    VirtualEdge {
        equilibrium: *eq,
        pose: eq.contact.pose,
        theta_plus: plus,
        theta_minus: minus,
        branch_plus: plus,
        branch_minus: minus,
        branch,
        min_push_ccw: MinPushTable::default(),
        min_push_cw: MinPushTable::default(),
    }
}

/// Every equilibrium of the part at the spacing with its basin (M_n tables empty), sorted
/// best first: largest `min(θ₊, −θ₋)`, then largest `θ₊ − θ₋`.
pub fn basins(part: &Part, spacing: &FingerSpacing) -> Vec<VirtualEdge> {
    let mut edges: Vec<VirtualEdge> = equilibria(part, spacing)
        .iter()
        .map(|e| basin_edge(part, spacing, e))
        // A flat depth function (a disk) has no orienting minimum.
        .filter(|e| {
            let rise = e
                .branch
                .iter()
                .map(|b| b.pose.y - e.pose.y)
                .fold(0.0, f64::max);
            rise > 1e-9 * part.radius()
        })
        .collect();
    let key = |e: &VirtualEdge| {
        (
            e.theta_plus.min(-e.theta_minus),
            e.theta_plus - e.theta_minus,
        )
    };
    edges.sort_by(|a, b| {
        let (ka, kb) = (key(a), key(b));
        kb.0.total_cmp(&ka.0).then(kb.1.total_cmp(&ka.1))
    });
    edges
}

/// The library's spacings when none is given, best first: `y_a2 = 0` and `x_a2 = k · w_min`
/// for `k ∈ {0.30, 0.35, …, 0.95}` (`w_min` the part's smallest width) that have an
/// equilibrium, ordered by their best equilibrium's `min(θ₊, −θ₋)` (fewest non-equilibrium
/// pushes in either direction), ties by the larger basin.
pub fn spacing_candidates(part: &Part) -> Result<Vec<FingerSpacing>, FenceError> {
    let w = min_width(part);
    let mut found: Vec<((f64, f64), FingerSpacing)> = Vec::new();
    for k in 0..14 {
        let s = FingerSpacing::new((0.30 + 0.05 * k as f64) * w, 0.0)?;
        if let Some(e) = basins(part, &s).first() {
            let key = (
                e.theta_plus.min(-e.theta_minus),
                e.theta_plus - e.theta_minus,
            );
            found.push((key, s));
        }
    }
    // Stable sort: among equal keys the smaller spacing stays first.
    found.sort_by(|(a, _), (b, _)| {
        let first = if (a.0 - b.0).abs() <= 1e-9 {
            std::cmp::Ordering::Equal
        } else {
            b.0.total_cmp(&a.0)
        };
        first.then(b.1.total_cmp(&a.1))
    });
    if found.is_empty() {
        return Err(FenceError::NoEquilibrium {
            x_a2: 0.3 * w,
            y_a2: 0.0,
        });
    }
    Ok(found.into_iter().map(|(_, s)| s).collect())
}

/// The library's first choice of spacing ([`spacing_candidates`]); the planner falls back to
/// the next candidates when the referee leaves this one too small a usable basin.
pub fn choose_spacing(part: &Part) -> Result<FingerSpacing, FenceError> {
    Ok(spacing_candidates(part)?[0])
}

/// Fills the M_n tables of `edge` with the referee's push families, per side:
///
/// - **two-point**: one push from the edge of the branch (`basin_margin` inside it) to
///   within `settle_tolerance` of θ_o; M_n(θ_n) for every smaller reorientation is read off
///   the same trajectory (the two-contact motion is autonomous in the orientation). If that
///   push is not complete or settles elsewhere, the margin is doubled (up to five times);
/// - **single-finger-first** (unless [`crate::virtual_fence::SingleFingerSettings::enabled`]
///   is off): the capture scan of [`capture`] and the referee's push from its outermost
///   robust row.
///
/// θ₊ and θ₋ become the reach the referee confirmed (the families' farthest first
/// contacts); a family that would leave a gap in the reorientations is dropped.
pub fn fill_min_push(
    edge: &mut VirtualEdge,
    referee: &FenceReferee,
    spacing: &FingerSpacing,
    settings: &FenceSettings,
) -> Result<(), FenceError> {
    let th_o = edge.theta_o();
    // The scout of the single-finger capture scan (built once for both sides).
    let scout = if settings.single_finger.enabled {
        let steps = capture::scout_steps(referee.part().radius());
        Some(referee.scout(capture::SCOUT_RESOLUTION, steps)?)
    } else {
        None
    };
    for side in [1.0, -1.0] {
        let full = if side > 0.0 {
            edge.branch_plus
        } else {
            -edge.branch_minus
        };
        let mut table = MinPushTable::default();
        if let Some(s) = &scout {
            if let Some(f) =
                capture::single_finger_family(edge, referee, s, spacing, settings, side)?
            {
                table.families.push(f);
            }
        }
        let mut margin = settings.basin_margin.max(1e-3);
        for _ in 0..6 {
            let amax = full - margin;
            if amax <= 1e-3 {
                break;
            }
            if let Some(f) = branch_family(edge, referee, spacing, settings, side * amax, th_o)? {
                table.families.push(f);
                break;
            }
            margin *= 2.0;
        }
        // A single-finger family may start a little off θ_o (its last one-finger state).
        table.keep_contiguous(0.5 * settings.basin_margin, settings.settle_tolerance);
        let reach = table.reach();
        if side > 0.0 {
            edge.min_push_ccw = table;
            edge.theta_plus = reach;
        } else {
            edge.min_push_cw = table;
            edge.theta_minus = -reach;
        }
    }
    Ok(())
}

/// The two-point family from a referee push of reorientation `theta_n` started on the
/// branch, or `None` if that push does not settle at θ_o.
fn branch_family(
    edge: &VirtualEdge,
    referee: &FenceReferee,
    spacing: &FingerSpacing,
    settings: &FenceSettings,
    theta_n: f64,
    th_o: f64,
) -> Result<Option<PushFamily>, FenceError> {
    let c = settings.approach_clearance;
    let tol = settings.settle_tolerance;
    let start_local = edge.start_pose(theta_n, c, Some((referee.part(), spacing)));
    // The agent frame is the world frame here: the part starts at `start_local`.
    let scale = referee.part().radius();
    let mut travel = 8.0 * scale;
    for _ in 0..5 {
        let run = referee.push(start_local, &Pose2::IDENTITY, spacing, c + travel)?;
        let settled = run
            .samples
            .iter()
            .position(|s| (s.pose.theta - th_o).abs() <= tol && s.touching[0] && s.touching[1]);
        let Some(end) = settled else {
            if run.both_touching_at_end && (run.final_pose.theta - th_o).abs() > 10.0 * tol {
                // It settled but not at the equilibrium.
                let still = run.settled_at.is_some();
                if still {
                    return Ok(None);
                }
            }
            if !run.both_touching_at_end {
                return Ok(None);
            }
            travel *= 2.0;
            continue;
        };
        if run.events.iter().any(|e| !e.made) {
            return Ok(None);
        }
        let s_end = run.samples[end].travel;
        // Offsets reached with both fingers touching read their travel off the trajectory
        // (the two-contact motion is autonomous in the orientation). Offsets the part passes
        // on one finger only (it turns about A₁ until A₂ touches) are charged the whole
        // travel from the first contact: a push from such an offset starts on one finger too,
        // and reading its travel off the later two-contact samples would stop it early.
        let s_first = run.first_contact.unwrap_or(0.0);
        let both: Vec<(f64, f64)> = run.samples[..=end]
            .iter()
            .filter(|s| s.touching[0] && s.touching[1])
            .map(|s| ((th_o - s.pose.theta).abs(), s_end - s.travel))
            .collect();
        if both.len() < 2 {
            return Ok(None);
        }
        let both_from = both[0].0;
        let mut table: Vec<(f64, f64)> = Vec::new();
        let n = 48;
        let amax = theta_n.abs();
        for k in 0..=n {
            let a = amax * k as f64 / n as f64;
            // Travel from orientation offset a to the settle point: the first two-contact
            // sample at or below offset a (samples go from large offset to small).
            let m = if a > both_from + 1e-15 {
                s_end - s_first
            } else {
                both.iter().find(|p| p.0 <= a + 1e-15).map_or(0.0, |p| p.1)
            };
            table.push((a, m));
        }
        // Monotone envelope.
        let mut run_max: f64 = 0.0;
        for p in &mut table {
            run_max = run_max.max(p.1);
            p.1 = run_max;
        }
        let starts = table
            .into_iter()
            .map(|(a, m)| PushStart {
                theta: a,
                min_push: m,
                pose: edge.contact_pose(th_o - theta_n.signum() * a),
                two_point: true,
            })
            .collect();
        return Ok(Some(PushFamily {
            first_contact: FirstContact::TwoPoint,
            reach: amax,
            starts,
        }));
    }
    Err(FenceError::MinimumPush {
        reason: "the push from the basin edge did not settle at the equilibrium",
    })
}
