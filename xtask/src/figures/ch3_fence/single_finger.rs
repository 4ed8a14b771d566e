//! Issue 19: the planner with single-finger-first pushes against the planner with two-point
//! starts only (`SingleFingerSettings::enabled = false`, the planner before them) and the
//! thesis's plans for C_g1 and C_g2 (§3.6), and over 1000 random goals.

use super::super::{Report, Verdict};
use crate::DynResult;
use graspless_core_types::{angle::wrap_pi, Pose2};
use graspless_geometry::{Part, SupportModel};
use graspless_quasistatic_push::virtual_fence::{
    FencePlan, FencePlanner, FenceRequest, FenceSettings, FenceStatus, FirstContact, PushKind,
    SequenceKind, SingleFingerSettings, Turn,
};

/// A plan's pushes as the thesis writes them: "CCW: 3 non-equilibrium + 2 equilibrium",
/// "CW-CCW: 1 CW + 4 CCW non-equilibrium + 2 equilibrium".
pub fn sequence_text(plan: &FencePlan) -> String {
    let count = |t: Turn| plan.pushes.iter().filter(|p| p.direction == t).count();
    let (ccw, cw) = (count(Turn::Ccw), count(Turn::Cw));
    let eq = plan.equilibrium_distances().len();
    match plan.sequence {
        SequenceKind::None => format!("none: {eq} equilibrium"),
        SequenceKind::Ccw => format!("CCW: {ccw} non-equilibrium + {eq} equilibrium"),
        SequenceKind::Cw => format!("CW: {cw} non-equilibrium + {eq} equilibrium"),
        SequenceKind::CwCcw => {
            format!("CW-CCW: {cw} CW + {ccw} CCW non-equilibrium + {eq} equilibrium")
        }
        SequenceKind::CcwCw => {
            format!("CCW-CW: {ccw} CCW + {cw} CW non-equilibrium + {eq} equilibrium")
        }
    }
}

/// The value at quantile `q` of `v` (nearest rank).
fn quantile(v: &[f64], q: f64) -> f64 {
    let mut v = v.to_vec();
    v.sort_by(f64::total_cmp);
    let k = ((q * v.len() as f64).ceil() as usize).clamp(1, v.len()) - 1;
    v[k]
}

/// Adds the rows: C_g1 and C_g2 planned (pushes, push distance) against the thesis and the
/// two-point planner, each replayed in the referee; the savings over 1000 random goals.
pub fn rows(
    planner: &FencePlanner,
    part: &Part,
    support: SupportModel,
    settings: FenceSettings,
    goals: &[(&str, Pose2)],
    report: &mut Report,
) -> DynResult<()> {
    let two_point = FencePlanner::new(
        part.clone(),
        support,
        FenceSettings {
            single_finger: SingleFingerSettings {
                enabled: false,
                ..settings.single_finger
            },
            ..settings
        },
    )?;
    let e = planner.edge();
    for &(gname, goal) in goals {
        let req = FenceRequest::new(Pose2::IDENTITY, goal);
        let (ours, before) = (planner.plan(&req)?, two_point.plan(&req)?);
        let thesis_pushes = if gname == "C_g1" { 5 } else { 7 };
        let run = planner
            .referee()
            .execute(ours.start, &ours.spacing, &ours.pushes)?;
        let pe = (run.final_pose.position() - goal.position()).norm();
        let oe = wrap_pi(run.final_pose.theta - goal.theta).abs();
        if ours.status != FenceStatus::Planned || pe > 1e-3 || oe > 1e-2 {
            report.fail(format!(
                "{gname} search (single finger): referee ends {pe} m, {oe} rad from the goal"
            ));
        }
        let n = ours.pushes.len();
        if n > thesis_pushes || ours.total_push_distance >= before.total_push_distance {
            report.fail(format!(
                "{gname}: {n} pushes, {:.4} m against the thesis's {thesis_pushes} pushes and \
                 the two-point planner's {:.4} m",
                ours.total_push_distance, before.total_push_distance
            ));
        }
        let one_finger = ours
            .pushes
            .iter()
            .filter(|p| {
                p.kind == PushKind::NonEquilibrium
                    && e.first_contact_kind(p.reorientation) != FirstContact::TwoPoint
            })
            .count();
        let note = format!(
            "issue 19's goal: no more pushes than the thesis and less push distance than the planner with two-point starts only (figures fails otherwise); {}, {one_finger} of them begun by one finger; replayed in the referee, it ends within 1 mm and 0.01 rad of the goal",
            sequence_text(&ours)
        );
        // The claim is "no more pushes than the thesis's plan" (printed: 5 for C_g1, 7 for
        // C_g2), a bound, so the row is a check whatever the count (not a match when equal).
        report.checks_at_most(
            "§3.6",
            &format!("{gname} pushes (search), at most the thesis's plan's"),
            thesis_pushes as f64,
            n as f64,
            "",
            &format!("{note}; fewer than the thesis's where our basin is wider (θ₊, θ₋ rows) and the search weighs push distance against pushes"),
        );
        report.row(Verdict::Beyond, "§3.6", &format!("{gname} push distance (search): two-point starts only → with single-finger-first pushes"), "—",
            format!("{:.4} ({} pushes) → {:.4}", before.total_push_distance, before.pushes.len(), ours.total_push_distance), "m",
            "total finger travel of the searched plan, before and after issue 19 (the thesis gives no distances for its plans)");
    }

    // 1000 random goals (the heavy test `fence_single_finger::random_tasks_…` replays the
    // plans of the same goals in the referee).
    let mut rng = 0x9E37_79B9_7F4A_7C15u64;
    let mut uni = |lo: f64, hi: f64| {
        rng ^= rng >> 12;
        rng ^= rng << 25;
        rng ^= rng >> 27;
        lo + (hi - lo)
            * ((rng.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64)
    };
    let (mut pushes, mut dist) = (Vec::new(), Vec::new());
    for _ in 0..1000 {
        let g = Pose2::new(
            uni(-0.5, 0.5),
            uni(-0.5, 0.5),
            uni(-std::f64::consts::PI, std::f64::consts::PI),
        );
        let req = FenceRequest::new(Pose2::IDENTITY, g);
        let (o, b) = (planner.plan(&req)?, two_point.plan(&req)?);
        if o.status != FenceStatus::Planned || b.status != FenceStatus::Planned {
            report.fail(format!(
                "random goal {g:?}: {:?} / {:?}",
                o.status, b.status
            ));
            continue;
        }
        pushes.push(b.pushes.len() as f64 - o.pushes.len() as f64);
        dist.push(1.0 - o.total_push_distance / b.total_push_distance);
    }
    if quantile(&dist, 0.5) <= 0.0 {
        report.fail("single-finger-first pushes do not save push distance on the median");
    }
    report.row(Verdict::Beyond, "§3.6 (beyond)", "single-finger-first vs two-point starts only, 1000 random goals in [-0.5, 0.5]² × [-π, π]: pushes saved", "—",
        format!("median {}, p95 {}, least {}", quantile(&pushes, 0.5), quantile(&pushes, 0.95), quantile(&pushes, 0.0)), "",
        "per goal, the two-point planner's pushes minus ours; every plan of these goals is replayed in the referee within 1 mm and 0.01 rad by the heavy test (cargo xtask proptest)");
    report.row(
        Verdict::Beyond,
        "§3.6 (beyond)",
        "single-finger-first vs two-point starts only, 1000 random goals: push distance saved",
        "—",
        format!(
            "median {:.1}%, p95 {:.1}%, least {:.1}%",
            100.0 * quantile(&dist, 0.5),
            100.0 * quantile(&dist, 0.95),
            100.0 * quantile(&dist, 0.0)
        ),
        "",
        "per goal, 1 − ours / the two-point planner's total push distance; both searches minimise distance + 0.05 m per push, so on a few goals ours trades push distance for fewer pushes (the least)",
    );
    Ok(())
}
