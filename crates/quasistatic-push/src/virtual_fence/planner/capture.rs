//! Single-finger-first pushes (§3.3.2, Fig. 3.15a): the capture scan that finds how far
//! beyond the branch a push begun by one finger still turns the part to θ_o and ends with
//! both fingers on it, and the push family read off the referee's push from there.
//!
//! **First contact.** At orientation `φ = θ_o ∓ θ_n` in the agent frame the part spans
//! `[x_min, x_max]` across the push; the *lead* finger (A₂ for CCW turns, A₁ for CW ones, by
//! Mason's voting theorem as in §3.3.2) is placed at `x_min + λ (x_max − x_min)` for
//! `λ = (j + ½)/n`, `j = 0 … n − 1` ([`lateral_cells`]), and the part
//! `approach_clearance` ahead of the first finger to reach it (which may be the other one:
//! the referee decides what happens).
//!
//! **Scan.** Rows `θ_n = θ_b + k Δ` (`θ_b` the branch's extent, `Δ` = [`scan_step`], up
//! to [`max_turn`]), each pushed in a *scout*: the referee on a table of the support's exact
//! load ([`FenceReferee::scout`], resolution 8, steps of at most 0.15 part radii and
//! 0.05 rad) over 4 part radii of travel. A cell is captured when the scout's push is complete, breaks no
//! contact and ends within 0.02 rad of θ_o. A row is *robust* when three or more adjacent
//! cells are captured: the first contact may move by one cell (1/n of the part's width)
//! either way and the push still captures. The scan walks outward while rows are robust,
//! following the window's centre from row to row (only cells near it are pushed).
//!
//! **Family.** The centre of the outermost robust row is pushed in the referee itself
//! (exact limit surface, the planner's settings); if it settles at θ_o (within
//! `settle_tolerance`, both fingers touching, no contact broken), its trajectory is the
//! family: every state from the first contact while the orientation moves monotonically to
//! θ_o, with M_n the travel left to the settle. Its usable range ends `basin_margin` short
//! of its first contact. The push runs 4 part radii, doubled (twice at most) while the part
//! still turns at its end. If the referee does not confirm the row, the next row in is
//! tried (at most three).
//!
//! [`lateral_cells`]: crate::virtual_fence::SingleFingerSettings::lateral_cells
//! [`scan_step`]: crate::virtual_fence::SingleFingerSettings::scan_step
//! [`max_turn`]: crate::virtual_fence::SingleFingerSettings::max_turn

use crate::pusher::{PushSettings, TabulatedLimitSurface};
use crate::virtual_fence::model::{FirstContact, PushFamily, PushStart, VirtualEdge};
use crate::virtual_fence::referee::PushRun;
use crate::virtual_fence::{FenceError, FenceReferee, FenceSettings, Finger};
use graspless_core_types::Pose2;
use graspless_geometry::{FingerSpacing, Part};
use nalgebra::Vector2;

/// Resolution of the scout's table of the support load (cells per face side).
pub const SCOUT_RESOLUTION: usize = 8;
/// The scout's largest step (part radii) and turn per step (rad).
const SCOUT_STEP: f64 = 0.15;
const SCOUT_TURN: f64 = 0.05;
/// The scout's travel beyond the clearance (part radii).
const SCOUT_TRAVEL: f64 = 4.0;
/// A scout push captures when it ends this close to θ_o (rad).
const SCOUT_ANGLE: f64 = 0.02;
/// Rows tried in the referee, outermost first.
const REFEREE_TRIES: usize = 3;

/// The scout's step settings for a part of radius `r`.
pub fn scout_steps(r: f64) -> PushSettings {
    PushSettings {
        max_step: SCOUT_STEP * r,
        max_turn_step: SCOUT_TURN,
        record_samples: false,
        ..PushSettings::default()
    }
}

/// The part's pose in the agent frame at orientation `phi` with the lead finger (`lead`:
/// 0 = A₁, 1 = A₂) at fraction `lambda` of the part's extent across the push, `clearance`
/// ahead of the first finger to touch it; `None` if no finger would touch it.
pub fn lead_start(
    part: &Part,
    spacing: &FingerSpacing,
    finger_radius: f64,
    phi: f64,
    lambda: f64,
    lead: usize,
    clearance: f64,
) -> Option<Pose2> {
    let b = part.boundary();
    // The agent's X axis in the body frame; the extent is the support function's.
    let d = Pose2::new(0.0, 0.0, phi).inverse_rotate(Vector2::new(1.0, 0.0));
    let x_max = b.support(d).1.dot(&d);
    let x_min = b.support(-d).1.dot(&d);
    let lead_x = if lead == 0 { 0.0 } else { spacing.x_a2 };
    let px = lead_x - x_min - lambda * (x_max - x_min);
    let r = part.radius() + finger_radius;
    let py0 = 3.0 * r + spacing.y_a2.abs();
    let pose = Pose2::new(px, py0, phi);
    let up = Vector2::new(0.0, 1.0);
    let reach = 2.0 * py0 + 4.0 * r;
    let first = [Vector2::zeros(), Vector2::new(spacing.x_a2, spacing.y_a2)]
        .iter()
        .filter_map(|&a| {
            graspless_geometry::query::cast_finger(part, &pose, a, up, finger_radius, reach)
        })
        .map(|h| h.distance)
        .fold(None, |m: Option<f64>, h| Some(m.map_or(h, |m| m.min(h))))?;
    Some(Pose2::new(px, py0 - first + clearance, phi))
}

/// Whether a scout push from `start` is captured at θ_o (see the module doc).
fn scout_captures(
    scout: &FenceReferee<TabulatedLimitSurface>,
    spacing: &FingerSpacing,
    start: Pose2,
    clearance: f64,
    th_o: f64,
) -> Result<bool, FenceError> {
    let travel = clearance + SCOUT_TRAVEL * scout.part().radius();
    let run = match scout.push(start, &Pose2::IDENTITY, spacing, travel) {
        Ok(r) => r,
        // The scout only suggests: a push it cannot follow is not a candidate.
        Err(FenceError::QuasiStatic { .. } | FenceError::StepBudget { .. }) => return Ok(false),
        Err(e) => return Err(e),
    };
    Ok(run.complete
        && run.events.iter().all(|e| e.made)
        && (run.final_pose.theta - th_o).abs() < SCOUT_ANGLE)
}

/// One scanned reorientation: its captured window of lateral cells.
struct Row {
    theta_n: f64,
    centre: usize,
}

/// The single-finger-first family of `side` (+1 CCW, −1 CW), or `None` when no row beyond
/// the branch is robust or the referee confirms none of the outermost rows.
pub fn single_finger_family(
    edge: &VirtualEdge,
    referee: &FenceReferee,
    scout: &FenceReferee<TabulatedLimitSurface>,
    spacing: &FingerSpacing,
    settings: &FenceSettings,
    side: f64,
) -> Result<Option<PushFamily>, FenceError> {
    let sf = &settings.single_finger;
    let th_o = edge.theta_o();
    let c = settings.approach_clearance;
    let part = referee.part();
    let radius = referee.settings().effective_radius();
    let lead = if side > 0.0 { 1 } else { 0 };
    let branch = if side > 0.0 {
        edge.branch_plus
    } else {
        -edge.branch_minus
    };
    let n = sf.lateral_cells;
    let start_of = |theta_n: f64, j: usize| {
        let lambda = (j as f64 + 0.5) / n as f64;
        lead_start(
            part,
            spacing,
            radius,
            th_o - side * theta_n,
            lambda,
            lead,
            c,
        )
    };
    let mut rows: Vec<Row> = Vec::new();
    let mut hint = n / 2;
    let mut k = 1;
    loop {
        let theta_n = branch + k as f64 * sf.scan_step;
        if theta_n > sf.max_turn {
            break;
        }
        let mut cache: Vec<Option<bool>> = vec![None; n];
        let mut captured = |j: usize| -> Result<bool, FenceError> {
            if let Some(v) = cache[j] {
                return Ok(v);
            }
            let v = match start_of(theta_n, j) {
                Some(s) => scout_captures(scout, spacing, s, c, th_o)?,
                None => false,
            };
            cache[j] = Some(v);
            Ok(v)
        };
        // The robust cell (captured, and both its neighbours) nearest the previous row's:
        // cells are pushed lazily, nearest first.
        let mut found = None;
        for d in 0..=(n / 4).max(1) {
            let (lo, hi) = (hint as isize - d as isize, hint as isize + d as isize);
            for j in if d == 0 { vec![lo] } else { vec![lo, hi] } {
                if j < 1 || j + 1 >= n as isize {
                    continue;
                }
                let j = j as usize;
                if captured(j)? && captured(j - 1)? && captured(j + 1)? {
                    found = Some(j);
                    break;
                }
            }
            if found.is_some() {
                break;
            }
        }
        let Some(centre) = found else { break };
        rows.push(Row { theta_n, centre });
        hint = centre;
        k += 1;
    }
    for row in rows.iter().rev().take(REFEREE_TRIES) {
        let Some(start) = start_of(row.theta_n, row.centre) else {
            continue;
        };
        if let Some(f) = family_from(referee, spacing, settings, start, th_o, side, row.theta_n)? {
            return Ok(Some(f));
        }
    }
    Ok(None)
}

/// The referee's push from `start` (the part's pose in the agent frame, `clearance` ahead of
/// the fingers) read as a family of `side`, or `None` if it does not settle at θ_o.
fn family_from(
    referee: &FenceReferee,
    spacing: &FingerSpacing,
    settings: &FenceSettings,
    start: Pose2,
    th_o: f64,
    side: f64,
    reach: f64,
) -> Result<Option<PushFamily>, FenceError> {
    let c = settings.approach_clearance;
    let tol = settings.settle_tolerance;
    // Doubled while the part is still turning at the end (the referee's push is the
    // precomputation's largest cost: start short).
    let mut travel = 4.0 * referee.part().radius();
    for _ in 0..3 {
        let run = referee.push(start, &Pose2::IDENTITY, spacing, c + travel)?;
        match read_family(&run, th_o, tol, side, reach, settings.basin_margin) {
            Read::Family(f) => return Ok(Some(f)),
            Read::Refused => return Ok(None),
            Read::Longer => travel *= 2.0,
        }
    }
    Ok(None)
}

/// What a referee push says about a family.
enum Read {
    Family(PushFamily),
    /// It does not capture (or not monotonically).
    Refused,
    /// Still turning at the end: push farther.
    Longer,
}

fn read_family(run: &PushRun, th_o: f64, tol: f64, side: f64, reach: f64, margin: f64) -> Read {
    if run.events.iter().any(|e| !e.made) || !run.both_touching_at_end {
        return Read::Refused;
    }
    let Some(end) = run
        .samples
        .iter()
        .position(|s| (s.pose.theta - th_o).abs() <= tol && s.touching[0] && s.touching[1])
    else {
        return if run.settled_at.is_some() {
            Read::Refused
        } else {
            Read::Longer
        };
    };
    let (Some(s_first), Some(first)) = (run.first_contact, run.events.first()) else {
        return Read::Refused;
    };
    let s_end = run.samples[end].travel;
    let from = run
        .samples
        .iter()
        .position(|s| s.travel >= s_first - 1e-15)
        .unwrap_or(0);
    let mut starts: Vec<PushStart> = Vec::new();
    let mut last = f64::INFINITY;
    for s in &run.samples[from..=end] {
        let offset = side * (th_o - s.pose.theta);
        // The monotone stretch towards θ_o on this side (a part that overshoots θ_o on one
        // finger comes back on the branch of the other side: those states are not ours).
        if offset <= 0.0 || offset > last {
            break;
        }
        if offset == last {
            continue;
        }
        last = offset;
        if offset <= reach - margin {
            starts.push(PushStart {
                theta: offset,
                min_push: s_end - s.travel,
                pose: Pose2::new(s.pose.x, s.pose.y - s.travel, s.pose.theta),
                two_point: s.touching[0] && s.touching[1],
            });
        }
    }
    if starts.len() < 2 {
        return Read::Refused;
    }
    starts.reverse();
    Read::Family(PushFamily {
        first_contact: FirstContact::SingleFinger(match first.finger {
            Finger::A1 => 0,
            Finger::A2 => 1,
        }),
        reach,
        starts,
    })
}
