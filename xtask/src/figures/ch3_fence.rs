//! Chapter 3 virtual-fence pushing: Figs. 3.15–3.23 (pushes with fingers, reachable cones,
//! goals, plans) and the referee's trajectory of one whole plan, with report rows for the
//! §3.6 triangle (basins, M_n, plans for C_g1 and C_g2, savings of the search), and the
//! single-finger-first pushes against the planner with two-point starts only
//! ([`single_finger`]).

mod drawing;
mod single_finger;

use drawing::{draw, plan_drawing, pt, Drawing};

use super::plot;
use super::{Report, Verdict};
use crate::DynResult;
use graspless_core_types::{angle::wrap_pi, Pose2};
use graspless_geometry::{FingerSpacing, SupportModel};
use graspless_quasistatic_push::virtual_fence::{
    FencePlanner, FenceRequest, FenceSettings, FenceStatus, PushKind, RefereeSettings, SequenceKind,
};
use nalgebra::Vector2;
use std::path::Path;

/// Draws the chapter's figures and adds its rows.
pub fn run(out: &Path, report: &mut Report) -> DynResult<()> {
    let part = super::ch3::ch3_triangle()?;
    let spacing = FingerSpacing::new(0.06, 0.0)?;
    let support = SupportModel::with_friction(0.3)?;
    let settings = FenceSettings {
        spacing: Some(spacing),
        ..FenceSettings::default()
    };
    let planner = FencePlanner::new(part.clone(), support.clone(), settings)?;
    let e = planner.edge().clone();
    let (lo, hi) = e.usable();
    let deg = f64::to_degrees;

    report.matches(
        "§3.6",
        "equilibrium θ_o (planner's edge)",
        53.0,
        deg(e.theta_o()),
        0.5,
        "deg",
        "geometry's depth minimum; ERRATA 6 (caption's 57° is wrong)",
    );
    report.matches("§3.6", "x_e", 0.021, e.pose.x, 1e-3, "m", "");
    report.row(Verdict::Differs, "§3.6", "y_e", "0.003", format!("{:.4}", e.pose.y), "m", "exact COM-to-fence distance of our geometry; the thesis's 0.003 is 1.5 mm lower (likely read off its plot)");
    report.row(Verdict::Differs, "§3.6", "θ₊ (CCW basin)", "53", format!("{:.2}", deg(e.theta_plus)), "deg",
        "the reach the referee confirms for single-finger-first pushes (A₂ touches first and turns the part on to θ_o, where A₁ catches it), for the uniform support pressure, the first contact robust to one lateral cell (1/16 of the part's width) either way; the thesis's basin ends where an edge lies parallel to the fence (θ₊ − θ₋ = 90°, ERRATA 6), which the one-finger phase carries the part past for this known pressure (the thesis assumes none, ERRATA 8)");
    report.row(Verdict::Differs, "§3.6", "θ₋ (CW basin)", "-37", format!("{:.2}", deg(e.theta_minus)), "deg",
        "as θ₊, with A₁ touching first: the reach the referee confirms beyond the thesis's end at θ = 90° (edge AB parallel to the fence)");
    report.row(Verdict::Differs, "§3.6", "θ₊ of pushes starting in two-point contact (3.11)", "53", format!("{:.2}", deg(e.branch_plus)), "deg",
        "the equilibrium's branch of complete two-point contacts (3.11) ends at θ_o − θ₊ ≈ 33.6° where A₂'s contact leaves edge BC at C; the thesis's 53° needs the pushes begun by one finger (Fig. 3.15a, the row above)");
    report.matches(
        "§3.6",
        "θ₋ of pushes starting in two-point contact (3.11)",
        -37.0,
        deg(e.branch_minus),
        1.5,
        "deg",
        "branch end near θ = 90° (edge AB parallel to the fence)",
    );
    report.row(Verdict::Differs, "§3.6", "usable reorientation range", "[-37, 53]", format!("[{:.2}, {:.2}]", deg(lo), deg(hi)), "deg",
        "the referee-confirmed basin (θ₋, θ₊) minus the planner's margin (0.02 rad); wider than the thesis's for the reasons of the θ₊ and θ₋ rows");
    report.row(Verdict::Differs, "§3.6", "M_n at the CCW limit", "0.15 (at 53°)", format!("{:.4} (at {:.1}°)", e.min_push(hi), deg(hi)), "m",
        "ERRATA 8: the thesis estimates Peshkin–Sanderson's worst case over unknown pressures; ours is the referee's travel (one-finger phase, capture and slide) to within 1e-4 rad of θ_o for the uniform pressure (times 1.1 in plans), at our wider θ₊");
    report.row(
        Verdict::Differs,
        "§3.6",
        "M_n at the CW limit",
        "0.12 (at -37°)",
        format!("{:.4} (at {:.1}°)", e.min_push(lo), deg(lo)),
        "m",
        "as above (known pressure, referee, at our wider θ₋)",
    );

    // Figs. 3.15 / 3.16: one CCW and one CW non-equilibrium push from the origin.
    for (fig, theta_n, name) in [("3.15", hi, "ccw"), ("3.16", lo, "cw")] {
        let push = e.push_from(
            &Pose2::IDENTITY,
            theta_n,
            settings.min_push_factor * e.min_push(theta_n),
            settings.approach_clearance,
            Some((&part, &spacing)),
        );
        let mut d = Drawing::default();
        if let Some(p) = Some(&push).filter(|p| p.kind == PushKind::NonEquilibrium) {
            let before = Pose2::IDENTITY;
            let run = planner
                .referee()
                .push(before, &p.agent_pose, &spacing, p.distance)?;
            d.outlines
                .push((plot::outline_at(&part, &before, 3), false));
            d.outlines
                .push((plot::outline_at(&part, &run.final_pose, 3), true));
            let a1 = p.agent_pose.position();
            let a2 = p
                .agent_pose
                .transform_point(Vector2::new(spacing.x_a2, spacing.y_a2));
            let dv = p.agent_pose.rotate(Vector2::new(0.0, 1.0)) * p.distance;
            d.fingers.extend([pt(a1), pt(a2), pt(a1 + dv), pt(a2 + dv)]);
            d.arrows.push((pt(a1), pt(a1 + dv)));
            d.arrows.push((pt(a2), pt(a2 + dv)));
            d.path = run.samples.iter().map(|s| (s.pose.x, s.pose.y)).collect();
            let err = wrap_pi(run.final_pose.theta - p.part_pose_after.theta).abs();
            if !run.complete || err > 1e-3 {
                report.fail(format!(
                    "Fig. {fig}: referee push incomplete or off ({err} rad)"
                ));
            }
        }
        draw(
            &out.join(format!("fig3_{}_{name}_push.svg", &fig[2..])),
            &format!(
                "Fig. {fig}: {} non-equilibrium push, θ_n = {:.1}°",
                name.to_uppercase(),
                deg(theta_n)
            ),
            &d,
        )?;
    }

    // Plans for the two goals: thesis procedure, CCW / CW-CCW / CW as in Figs. 3.17–3.23, and ours.
    let th = 171f64.to_radians();
    let goals = [
        ("C_g1", Pose2::new(-0.2, 0.25, th)),
        ("C_g2", Pose2::new(-0.15, 0.0, th)),
    ];
    let mut verified = Vec::new();
    for (gname, goal) in goals {
        let thesis = planner.thesis_plan(&FenceRequest::new(Pose2::IDENTITY, goal))?;
        let ours = planner.plan(&FenceRequest::new(Pose2::IDENTITY, goal))?;
        for (label, plan) in [("thesis procedure", &thesis), ("search", &ours)] {
            let run = planner
                .referee()
                .execute(plan.start, &plan.spacing, &plan.pushes)?;
            let pe = (run.final_pose.position() - goal.position()).norm();
            let oe = wrap_pi(run.final_pose.theta - goal.theta).abs();
            if plan.status != FenceStatus::Planned || pe > 1e-3 || oe > 1e-2 {
                report.fail(format!(
                    "{gname} {label}: referee ends {pe} m, {oe} rad from the goal"
                ));
            }
            verified.push((gname, label, pe, oe, plan.clone(), run));
        }
        let eqd: Vec<String> = thesis
            .equilibrium_distances()
            .iter()
            .map(|m| format!("{m:.4}"))
            .collect();
        let (thesis_seq, thesis_me) = if gname == "C_g1" {
            ("CCW: 3 non-equilibrium + 2 equilibrium", "0.0371, 0.094")
        } else {
            (
                "CW-CCW: 1 CW + 4 CCW non-equilibrium + 2 equilibrium",
                "0.6366, 0.7634",
            )
        };
        let ours_seq = single_finger::sequence_text(&thesis);
        // The verdict is fixed per goal, not chosen by the comparison: C_g1's sequence must
        // match; C_g2's differs for the reason given (our CW side is the wider one).
        if gname == "C_g1" {
            report.matches_text("§3.6", &format!("{gname} plan (thesis procedure)"), thesis_seq, &ours_seq,
                "the thesis's procedure (fewest pushes for the orientation first, (3.35)–(3.37), then Theorem 3.4) on our basin");
        } else {
            report.row(Verdict::Differs, "§3.6", &format!("{gname} plan (thesis procedure)"), thesis_seq, ours_seq, "",
                "the thesis's procedure on our basin: our CW side (θ₋ ≈ −87°) is wider than the CCW side (θ₊ ≈ 80°), so the mixed sequence of 171° + 360° k turns one push CCW and the rest CW instead of one CW and the rest CCW (with the thesis's 53°/−37° it is the other way)");
        }
        report.row(Verdict::Differs, "§3.6", &format!("{gname} equilibrium push distances m_e (thesis procedure)"), thesis_me, eqd.join(", "), "m",
            "follow from the net motions of the non-equilibrium pushes (our basin and referee M_n differ from the thesis's), so they cannot agree");
        report.row(Verdict::Beyond, "§3.6", &format!("{gname} cost: thesis procedure → search"), "not computed", format!("{:.4} → {:.4} ({:?}, saves {:.1}%)", thesis.cost, ours.cost, ours.sequence, 100.0 * (1.0 - ours.cost / thesis.cost)), "m",
            "both ours: cost = total finger travel + 0.05 m per push of the thesis's procedure run on our basin, and of our search; the thesis's procedure is one member of our search family, so the search cannot cost more");
    }
    for (gname, label, pe, oe, ..) in &verified {
        report.checks_at_most("§3.6", &format!("{gname} {label}: referee final position error"), 1e-3, *pe, "m",
            "every push executed in the quasi-static referee (minimum power, active-set Newton); bound 1 mm (the plan's acceptance)");
        report.checks_at_most(
            "§3.6",
            &format!("{gname} {label}: referee final orientation error"),
            1e-2,
            *oe,
            "rad",
            "as above; bound 0.01 rad",
        );
    }

    // The thesis's own arithmetic: three CCW pushes of θ₊ with the net motion (3.62),
    // Δ = R(θ_a)(−0.014, 0.12) with θ_a = θ(k) (3.59), θ_o = 53°, then Theorem 3.4.
    {
        let rot = |a: f64, v: Vector2<f64>| {
            Vector2::new(a.cos() * v.x - a.sin() * v.y, a.sin() * v.x + a.cos() * v.y)
        };
        let (thp, tho) = (57f64.to_radians(), 53f64.to_radians());
        let (mut th, mut pos, mut dirs) = (0.0f64, Vector2::zeros(), Vec::new());
        for _ in 0..3 {
            dirs.push(Vector2::new(-(th - tho).sin(), (th - tho).cos()));
            pos += rot(th, Vector2::new(-0.014, 0.12));
            th += thp;
        }
        dirs.push(Vector2::new(-(th - tho).sin(), (th - tho).cos()));
        let b = Vector2::new(-0.2, 0.25) - pos;
        let sol = graspless_quasistatic_push::virtual_fence::planner::position::optimal_equilibrium_pushes(&dirs, b);
        let txt = sol.map_or("outside the cone".to_string(), |v| {
            v.iter()
                .map(|(k, m)| format!("v{k}: {m:.4}"))
                .collect::<Vec<_>>()
                .join(", ")
        });
        report.row(Verdict::Differs, "§3.6", "C_g1 m_e from the thesis's own (3.59)–(3.62), θ₊ = 57°", "v0: 0.0371, v1: 0.094", txt, "m",
            "the thesis's net motion and Theorem 3.4 give the same pair of directions (v₀, v₁) but other distances; with θ₊ = 53° the three pushes of §3.6 do not reach 171°, so 57° (the Fig. 3.14 caption) is what its example must have used");
    }

    // Figs. 3.17–3.23: sequences with their reachable cones and plans.
    let u = (hi, -lo);
    let seqs = |kind: SequenceKind| -> Vec<f64> {
        let total_ccw = th;
        let total_cw = std::f64::consts::TAU - th;
        let split = |total: f64, max: f64, sign: f64| -> Vec<f64> {
            let j = (total / max - 1e-9).ceil() as usize;
            let mut v = vec![sign * max; j - 1];
            v.push(sign * (total - (j - 1) as f64 * max));
            v
        };
        match kind {
            SequenceKind::Ccw => split(total_ccw, u.0, 1.0),
            SequenceKind::Cw => split(total_cw, u.1, -1.0),
            _ => {
                let mut v = vec![-u.1];
                v.extend(split(total_ccw + u.1, u.0, 1.0));
                v
            }
        }
    };
    for (fig_cone, fig_plans, kind) in [
        ("3.17", ["3.18", ""], SequenceKind::Ccw),
        ("3.19", ["", "3.20"], SequenceKind::CwCcw),
        ("3.21", ["3.22", "3.23"], SequenceKind::Cw),
    ] {
        let angles = seqs(kind);
        let (dirs, origin) = planner.reachable_cone(&Pose2::IDENTITY, &angles);
        let mut d = Drawing {
            cone: Some((pt(origin), dirs.iter().map(|v| pt(*v)).collect())),
            ..Drawing::default()
        };
        let mut pose = Pose2::IDENTITY;
        d.outlines.push((plot::outline_at(&part, &pose, 3), false));
        for &a in &angles {
            let p = e.push_from(&pose, a, 1.1 * e.min_push(a), 1e-3, Some((&part, &spacing)));
            pose = p.part_pose_after;
            d.outlines.push((plot::outline_at(&part, &pose, 3), false));
        }
        d.goals = goals
            .iter()
            .map(|g| ((g.1.x, g.1.y), g.0.to_string()))
            .collect();
        draw(
            &out.join(format!("fig3_{}_{:?}_cone.svg", &fig_cone[2..], kind).to_lowercase()),
            &format!(
                "Fig. {fig_cone}: {kind:?} sequence ({} pushes) and reachable cone",
                angles.len()
            ),
            &d,
        )?;
        for (k, fig) in fig_plans.iter().enumerate() {
            if fig.is_empty() {
                continue;
            }
            let plan = planner
                .plan_with_angles(&FenceRequest::new(Pose2::IDENTITY, goals[k].1), &angles)?;
            if plan.status == FenceStatus::Planned {
                draw(
                    &out.join(format!("fig3_{}_plan_{}.svg", &fig[2..], goals[k].0).to_lowercase()),
                    &format!(
                        "Fig. {fig}: {kind:?} plan for {} ({} pushes)",
                        goals[k].0,
                        plan.pushes.len()
                    ),
                    &plan_drawing(&part, &plan),
                )?;
            } else {
                report.row(
                    Verdict::Differs,
                    &format!("Fig. {fig}"),
                    &format!("{kind:?} plan for {}", goals[k].0),
                    "reachable",
                    "outside the cone",
                    "",
                    "the sequence of the thesis's figure split with our usable basin (whole pushes of the basin's edge, the rest last): its cone does not contain this goal",
                );
            }
        }
    }

    // The referee's trajectory of one whole plan (ours for C_g1).
    if let Some((_, _, _, _, plan, run)) =
        verified.iter().find(|v| v.0 == "C_g1" && v.1 == "search")
    {
        let mut d = plan_drawing(&part, plan);
        d.path = run
            .pushes
            .iter()
            .flat_map(|r| r.samples.iter().map(|s| (s.pose.x, s.pose.y)))
            .collect();
        draw(
            &out.join("fig3_referee_trajectory_cg1.svg"),
            "Referee trajectory (COM, red) of the searched plan for C_g1",
            &d,
        )?;
    }

    // Savings of the search over the thesis's procedure on 1000 random tasks.
    let mut rng = 0x2545_F491_4F6C_DD1Du64;
    let mut uni = |lo: f64, hi: f64| {
        rng ^= rng >> 12;
        rng ^= rng << 25;
        rng ^= rng >> 27;
        lo + (hi - lo)
            * ((rng.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64)
    };
    let (mut n, mut saved, mut thesis_infeasible, mut ours_infeasible, mut best) =
        (0, 0.0, 0, 0, 0.0f64);
    for _ in 0..1000 {
        let g = Pose2::new(
            uni(-0.5, 0.5),
            uni(-0.5, 0.5),
            uni(-std::f64::consts::PI, std::f64::consts::PI),
        );
        let o = planner.plan(&FenceRequest::new(Pose2::IDENTITY, g))?;
        let t = planner.thesis_plan(&FenceRequest::new(Pose2::IDENTITY, g))?;
        if o.status != FenceStatus::Planned {
            ours_infeasible += 1;
            continue;
        }
        if t.status != FenceStatus::Planned {
            thesis_infeasible += 1;
            continue;
        }
        let s = 1.0 - o.cost / t.cost;
        saved += s;
        best = best.max(s);
        n += 1;
    }
    if ours_infeasible > 0 {
        report.fail(format!(
            "search infeasible on {ours_infeasible} of 1000 random tasks"
        ));
    }
    report.row(Verdict::Beyond, "§3.7", "search vs thesis procedure, 1000 random goals in [-0.5, 0.5]² × [-π, π]", "not optimised jointly (§3.7)",
        format!("mean saving {:.1}%, largest {:.1}%, thesis procedure infeasible on {thesis_infeasible}", 100.0 * saved / n.max(1) as f64, 100.0 * best), "",
        "same cost for both (finger travel + 0.05 m per push); savings over the tasks both solve");

    single_finger::rows(&planner, &part, support.clone(), settings, &goals, report)?;

    // Finger friction: where the triangle settles from 20° (the frictionless equilibrium is 53.04°).
    for mu_f in [0.1, 0.3] {
        let rs = RefereeSettings {
            finger_friction: mu_f,
            ..RefereeSettings::default()
        };
        let referee = graspless_quasistatic_push::virtual_fence::FenceReferee::new(
            part.clone(),
            support.clone(),
            rs,
        )?;
        let run = referee.push(
            Pose2::new(0.03, 0.08, 20f64.to_radians()),
            &Pose2::IDENTITY,
            &spacing,
            0.4,
        )?;
        let p = FencePlanner::new(
            part.clone(),
            support.clone(),
            FenceSettings {
                spacing: Some(spacing),
                referee: rs,
                ..FenceSettings::default()
            },
        );
        let basin = match &p {
            Ok(p) => {
                let (l, h) = p.edge().usable();
                format!("usable [{:.1}, {:.1}]°", deg(l), deg(h))
            }
            Err(e) => format!("planner: {e}"),
        };
        report.row(Verdict::Beyond, "§3.6 (beyond)", &format!("finger friction μ_f = {mu_f}: settled orientation from 20°, usable basin"), "frictionless (assumption 4)",
            format!("{:.2}°, {basin}", deg(run.final_pose.theta)), "",
            "referee with Coulomb finger contacts (stick/slide modes): the part jams before the depth minimum, so the equilibrium becomes a range");
    }
    Ok(())
}
