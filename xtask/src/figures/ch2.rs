//! Figures and report rows of thesis chapter 2: time-optimal stable pushing by a two-mode
//! robot.
//!
//! - Fig. 2.2: the RPRP trajectory with switches at 2, 5 and 8 s (the forward problem).
//! - Figs. 2.6–2.8, 2.10: the triangle drawn along the planned trajectories for the §2.4
//!   goals (2.6 is the non-optimal RPR candidate for (5, 0, 3π/2)).
//! - Report rows for every number the chapter prints (with ERRATA 1–5), and the stable
//!   radius range of R for a triangle on a sand-papered pusher edge (the §2.4 assumption).

use super::plot::{self, outline_at};
use super::{Report, Verdict};
use crate::DynResult;
use graspless_core_types::Pose2;
use graspless_geometry::Part;
use graspless_quasistatic_push::stable_push::{
    plan, plan_family, Family, Motion, PushPrimitives, PusherEdge, StabilityCheck, StablePushPlan,
    SwitchedTrajectory,
};
use nalgebra::Vector2;
use plotters::prelude::*;
use std::f64::consts::PI;
use std::path::Path;

/// The triangle drawn in the figures, in units of the R radius (the thesis gives no size).
fn drawing_triangle() -> DynResult<Part> {
    Ok(Part::polygon(
        &[[-0.35, -0.25], [0.35, -0.25], [0.0, 0.45]],
        1.0,
    )?)
}

/// Expands `(x0, x1, y0, y1)` so that one unit is the same length on both axes in a
/// `w × h` plot area.
fn equal_aspect(b: (f64, f64, f64, f64), w: f64, h: f64) -> (f64, f64, f64, f64) {
    let (mut x0, mut x1, mut y0, mut y1) = b;
    let (dx, dy) = (x1 - x0, y1 - y0);
    if dx / w > dy / h {
        let extra = dx / w * h - dy;
        y0 -= extra / 2.0;
        y1 += extra / 2.0;
    } else {
        let extra = dy / h * w - dx;
        x0 -= extra / 2.0;
        x1 += extra / 2.0;
    }
    (x0, x1, y0, y1)
}

/// The part drawn along a plan: the path of its centre of mass, the part at `n` times
/// (outlined), at the start and the goal (grey), and the switch poses (red dots).
fn draw_trajectory(
    path: &Path,
    caption: &str,
    part: &Part,
    plan: &StablePushPlan,
    n: usize,
) -> DynResult<()> {
    let samples = plan.sample(400);
    let drawn: Vec<Pose2> = plan.sample(n.max(1)).into_iter().map(|(_, q)| q).collect();
    let mut bbox = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for q in samples.iter().map(|(_, q)| q).chain(&drawn) {
        for (x, y) in outline_at(part, q, 3) {
            bbox = (bbox.0.min(x), bbox.1.max(x), bbox.2.min(y), bbox.3.max(y));
        }
    }
    let pad = 0.5;
    let (w, h) = (760u32, 760u32);
    let (x0, x1, y0, y1) = equal_aspect(
        (bbox.0 - pad, bbox.1 + pad, bbox.2 - pad, bbox.3 + pad),
        f64::from(w - 70),
        f64::from(h - 80),
    );
    let root = SVGBackend::new(path, (w, h)).into_drawing_area();
    root.fill(&WHITE)?;
    let mut chart = ChartBuilder::on(&root)
        .caption(caption, ("sans-serif", 18))
        .margin(10)
        .x_label_area_size(35)
        .y_label_area_size(45)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    chart
        .configure_mesh()
        .x_desc("x (units of r)")
        .y_desc("y (units of r)")
        .draw()?;
    let grey = RGBColor(170, 170, 170);
    for q in [plan.start(), plan.goal] {
        chart.draw_series(std::iter::once(Polygon::new(
            outline_at(part, &q, 3),
            grey.mix(0.8).filled(),
        )))?;
    }
    for q in &drawn {
        let pts = outline_at(part, q, 3);
        chart.draw_series(std::iter::once(PathElement::new(pts, BLUE.mix(0.6))))?;
    }
    chart.draw_series(LineSeries::new(
        samples.iter().map(|(_, q)| (q.x, q.y)),
        BLACK.stroke_width(2),
    ))?;
    chart.draw_series(
        plan.switch_poses()
            .iter()
            .map(|q| Circle::new((q.x, q.y), 4, RED.filled())),
    )?;
    root.present()?;
    Ok(())
}

/// Fig. 2.2: x, y, θ and u₁ against time for u₁ = 1, 0, 1, 0 switching at 2, 5, 8 s.
fn fig_2_2(out: &Path, report: &mut Report) -> DynResult<()> {
    let t_end = 10.0;
    let traj = SwitchedTrajectory::new(
        Pose2::IDENTITY,
        PushPrimitives::UNIT,
        &[
            (Motion::R, 2.0),
            (Motion::P, 3.0),
            (Motion::R, 3.0),
            (Motion::P, t_end - 8.0),
        ],
    )?;
    let samples = traj.sample(500);
    let (lo, hi) = samples
        .iter()
        .flat_map(|(_, q)| [q.x, q.y, q.theta, 0.0, 1.0])
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    let file = out.join("fig2_2_rprp.svg");
    let root = SVGBackend::new(&file, (1100, 520)).into_drawing_area();
    root.fill(&WHITE)?;
    let (left, right) = root.split_horizontally(620);
    let mut chart = ChartBuilder::on(&left)
        .caption(
            "Fig. 2.2: RPRP, switches at 2, 5, 8 s (r = ω = v = 1)",
            ("sans-serif", 18),
        )
        .margin(10)
        .x_label_area_size(35)
        .y_label_area_size(45)
        .build_cartesian_2d(0.0..t_end, lo - 0.5..hi + 0.5)?;
    chart.configure_mesh().x_desc("t (s)").draw()?;
    type Component = fn(&Pose2) -> f64;
    let series: [(&str, RGBColor, Component); 3] = [
        ("x", RED, |q| q.x),
        ("y", BLUE, |q| q.y),
        ("θ (rad)", GREEN, |q| q.theta),
    ];
    for (name, color, f) in series {
        plot::labelled_line(
            &mut chart,
            samples.iter().map(|(t, q)| (*t, f(q))),
            color.stroke_width(2),
            name,
        )?;
    }
    let u1: Vec<(f64, f64)> = samples
        .iter()
        .map(|(t, _)| (*t, traj.motion_at(*t).map_or(0.0, Motion::u1)))
        .collect();
    plot::labelled_line(&mut chart, u1, BLACK.into(), "u₁")?;
    plot::legend(&mut chart)?;
    // The path in the plane.
    let part = drawing_triangle()?;
    let mut bbox = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for (_, q) in &samples {
        bbox = (
            bbox.0.min(q.x),
            bbox.1.max(q.x),
            bbox.2.min(q.y),
            bbox.3.max(q.y),
        );
    }
    let (x0, x1, y0, y1) = equal_aspect(
        (bbox.0 - 1.0, bbox.1 + 1.0, bbox.2 - 1.0, bbox.3 + 1.0),
        400.0,
        420.0,
    );
    let mut plane = ChartBuilder::on(&right)
        .caption("path of the part", ("sans-serif", 16))
        .margin(10)
        .x_label_area_size(35)
        .y_label_area_size(40)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    plane.configure_mesh().x_desc("x").y_desc("y").draw()?;
    for (_, q) in traj.sample(10) {
        let pts = outline_at(&part, &q, 3);
        plane.draw_series(std::iter::once(PathElement::new(pts, BLUE.mix(0.6))))?;
    }
    plane.draw_series(LineSeries::new(
        samples.iter().map(|(_, q)| (q.x, q.y)),
        BLACK.stroke_width(2),
    ))?;
    root.present()?;
    // The pose at t = 10 s is only plotted in the thesis (no number to compare): it is in
    // the figure, not the report.
    report.row(
        Verdict::Input,
        "Fig. 2.2",
        "switching times of the RPRP example",
        "2, 5, 8",
        fmt_list(&traj.switching_times()),
        "s",
        "the example's given; forward integration of eq. (2.7), stopped at 10 s (the thesis gives no end time)",
    );
    Ok(())
}

fn fmt_list(v: &[f64]) -> String {
    v.iter()
        .map(|x| format!("{x:.3}"))
        .collect::<Vec<_>>()
        .join(", ")
}

fn durations(p: &StablePushPlan) -> String {
    p.segments()
        .iter()
        .map(|s| format!("{} {:.4}", s.motion, s.duration))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Figs. 2.6–2.8 and 2.10 with their report rows.
fn trajectories(out: &Path, report: &mut Report) -> DynResult<()> {
    let part = drawing_triangle()?;
    let u = PushPrimitives::UNIT;
    let o = Pose2::IDENTITY;

    // First example: q_f = (5, 0, 3π/2).
    let g1 = Pose2::new(5.0, 0.0, 1.5 * PI);
    let p1 = plan(&o, &g1, &u)?;
    let rpr1 = plan_family(&o, &g1, &u, Family::Rpr)?.ok_or("RPR always exists")?;
    let prp1 = plan_family(&o, &g1, &u, Family::Prp)?.ok_or("PRP exists for (5, 0, 3π/2)")?;
    draw_trajectory(
        &out.join("fig2_6_rpr_5_0.svg"),
        &format!(
            "Fig. 2.6: RPR candidate to (5, 0, 3π/2), {:.3} s",
            rpr1.total_time
        ),
        &part,
        &rpr1,
        24,
    )?;
    draw_trajectory(
        &out.join("fig2_7_prp_5_0.svg"),
        &format!(
            "Fig. 2.7: optimal PRP to (5, 0, 3π/2), {:.3} s",
            prp1.total_time
        ),
        &part,
        &prp1,
        18,
    )?;
    report.matches_text(
        "§2.4 / Fig. 2.7",
        "optimal sequence to (5, 0, 3π/2)",
        "PRP",
        &p1.sequence.to_string(),
        "both candidates exist (Theorem 2.5 case (b))",
    );
    report.matches(
        "§2.4 / Fig. 2.7",
        "PRP total time t₃",
        11.71,
        prp1.total_time,
        0.005,
        "s",
        &format!(
            "printed to 2 decimals; ours P 1.0, R 3π/2, P 6.0 ({}) (ERRATA 2, 3)",
            durations(&prp1)
        ),
    );
    report.row(
        Verdict::Differs,
        "§2.4 / Fig. 2.7",
        "PRP rotation (length of the R motion)",
        "π/2",
        format!("{:.4} (= 3π/2)", prp1.segments()[1].rotation),
        "rad",
        "ERRATA 3: a turn of π/2 cannot reach θ_f = 3π/2 from θ = 0; the thesis's own total 11.71 s needs 3π/2",
    );
    report.matches(
        "§2.4 / Fig. 2.7",
        "PRP first push t₁ = y_cu (eq. 2.45)",
        1.0,
        prp1.segments()[0].duration,
        1e-9,
        "s",
        "ERRATA 4: y_cu = y_D + tan(π − θ_f/2) = 1",
    );
    report.row(
        Verdict::Differs,
        "§2.4 / Fig. 2.6",
        "RPR candidate total time t₃",
        "17.05",
        format!("{:.3}", rpr1.total_time),
        "s",
        &format!(
            "ERRATA 1: eq. (2.43) as printed drops the +1 in the push length |COR₂ − COR₁| = √37; corrected, {} (ᾱ = atan2(−6, 1) mod 2π, last turn (3π/2 − ᾱ) mod 2π)",
            durations(&rpr1)
        ),
    );

    // Second example: q_f = (5, 5, π/2).
    let g2 = Pose2::new(5.0, 5.0, PI / 2.0);
    let p2 = plan(&o, &g2, &u)?;
    draw_trajectory(
        &out.join("fig2_8_rpr_5_5.svg"),
        &format!(
            "Fig. 2.8: optimal RPR to (5, 5, π/2), {:.3} s",
            p2.total_time
        ),
        &part,
        &p2,
        24,
    )?;
    report.matches_text(
        "§2.4 / Fig. 2.8",
        "PRP exists for (5, 5, π/2)",
        "no",
        yes_no(p2.candidate(Family::Prp).is_some()),
        "Theorem 2.5 (a) fails: ℓ₂ = −D_x / sin θ_f < 0",
    );
    report.matches_text(
        "§2.4 / Fig. 2.8",
        "optimal sequence to (5, 5, π/2)",
        "RPR",
        &p2.sequence.to_string(),
        &format!(
            "ours {:.3} s ({}); the thesis only plots it",
            p2.total_time,
            durations(&p2)
        ),
    );

    // Experiment: q_f = (−2.3, −2.7, 7π/4), executed at r = 15 cm.
    let g3 = Pose2::new(-2.3, -2.7, 1.75 * PI);
    let p3 = plan(&o, &g3, &u)?;
    draw_trajectory(
        &out.join("fig2_10_rpr_experiment.svg"),
        &format!(
            "Fig. 2.10: optimal RPR to (−2.3, −2.7, 7π/4), {:.3} s",
            p3.total_time
        ),
        &part,
        &p3,
        20,
    )?;
    report.matches_text(
        "§2.4 / Fig. 2.10",
        "PRP exists for (−2.3, −2.7, 7π/4)",
        "no",
        yes_no(p3.candidate(Family::Prp).is_some()),
        "",
    );
    report.matches_text(
        "§2.4 / Fig. 2.10",
        "optimal sequence (experiment)",
        "RPR",
        &p3.sequence.to_string(),
        &format!(
            "ours {:.3} s ({}), only plotted in the thesis; in units of r = 15 cm at ω = 1 rad/s, v = 0.15 m/s the times are the same",
            p3.total_time,
            durations(&p3)
        ),
    );
    Ok(())
}

fn yes_no(b: bool) -> &'static str {
    if b {
        "yes"
    } else {
        "no"
    }
}

/// The stable-push assumption of §2.1/§2.4 checked for a triangle on a sand-papered edge.
fn stability(report: &mut Report) -> DynResult<()> {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../docs/data/parts/ch3_triangle.json"
    );
    let part = Part::from_file(path)?;
    let com = part.com();
    let support = graspless_geometry::SupportModel::with_friction(0.3)?;
    // The edge BC runs from (0, 0) to (0.05, 0) in the file frame.
    let at = |x: f64| Vector2::new(x, 0.0) - com;
    let contacts = [
        (
            "whole edge BC, μ_c = 0.8 (sand paper)",
            PusherEdge::new(&part, at(0.0), at(0.05), 0.8)?,
        ),
        (
            "whole edge BC, μ_c = 0.05",
            PusherEdge::new(&part, at(0.0), at(0.05), 0.05)?,
        ),
        (
            "5 mm of BC under the COM, μ_c = 0.8",
            PusherEdge::new(&part, at(com.x - 0.0025), at(com.x + 0.0025), 0.8)?,
        ),
        (
            "point contact under the COM, μ_c = 0.8",
            PusherEdge::point(&part, at(com.x), 0.8)?,
        ),
    ];
    // The thesis assumes (STABLE [65]) that its robot's R motion (r = 0.15 m) and P motion
    // are stable pushes on the sand-papered edge: that is the row. The other contacts are
    // for contrast, in its note.
    let mut contrast = Vec::new();
    let mut claim = None;
    for (i, (what, edge)) in contacts.into_iter().enumerate() {
        let check = StabilityCheck::new(&part, edge, &support)?;
        let radii = check.stable_radii(1e-3, 10.0, 80)?;
        let range = match radii.intervals.as_slice() {
            [] => "none".to_string(),
            ivs => ivs
                .iter()
                .map(|i| {
                    if i.open_above {
                        format!("r ≥ {:.4}", i.from)
                    } else {
                        format!("{:.4} ≤ r ≤ {:.4}", i.from, i.to)
                    }
                })
                .collect::<Vec<_>>()
                .join("; "),
        };
        let robot = check.rotation(0.15);
        let word = |b: bool| if b { "stable" } else { "not stable" };
        if i == 0 {
            claim = Some((
                format!("R {}, P {}", word(robot.stable), word(radii.push.stable)),
                range,
            ));
        } else {
            contrast.push(format!(
                "{what}: stable R for {range}, P {}",
                word(radii.push.stable)
            ));
        }
    }
    let (ours, range) = claim.ok_or("no contact")?;
    report.matches_text(
        "§2.1 / §2.4",
        "R (r = 0.15 m) and P are stable pushes on edge BC, μ_c = 0.8 (sand paper)",
        "R stable, P stable",
        &ours,
        &format!(
            "assumed in the thesis (STABLE [65]); ours by the wrench-cone check, ch. 3 triangle (AB 0.1 m, BC 0.05 m) pushed on BC, uniform support; stable R for {range} (scanned 0.001–10 m). For contrast: {}",
            contrast.join("; ")
        ),
    );
    Ok(())
}

/// Draws this chapter's figures into `out` and appends its report rows.
pub fn run(out: &Path, report: &mut Report) -> DynResult<()> {
    fig_2_2(out, report)?;
    trajectories(out, report)?;
    stability(report)?;
    Ok(())
}
