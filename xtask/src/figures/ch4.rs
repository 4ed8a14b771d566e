//! Figures and report rows of thesis chapter 4 (free sliding): the reconstructed parts of
//! Fig. 4.2, Tables 4.1 and 4.2 (thesis beside ours, for every method), Fig. 4.3 (the
//! rectangle's iterates and velocity components per iteration), a trajectory plot of one
//! slide, and the known-physics checks of ERRATA 14.

use super::plot::{self, outline_at};
use super::{Report, Verdict};
use crate::DynResult;
use graspless_core_types::{Pose2, Twist2};
use graspless_geometry::Part;
use graspless_sliding_dynamics::{
    Method, PlanRequest, PlannerSettings, ReleasePlan, ReleasePlanner, SlideSimulator, SupportModel,
};
use graspless_thesis_data::ch4 as thesis;
use plotters::prelude::*;
use std::path::Path;

/// One of the six parts, read from the shared data folder (the files the CLI reads).
pub fn ch4_part(name: &str) -> DynResult<Part> {
    Ok(Part::from_file(graspless_thesis_data::data_path(format!(
        "parts/{name}.json"
    )))?)
}

fn support() -> DynResult<SupportModel> {
    Ok(SupportModel::new(thesis::MU, thesis::G)?)
}

fn v3(v: [f64; 3]) -> String {
    format!("{}, {}, {}", v[0], v[1], v[2])
}

fn t3(t: &Twist2) -> String {
    format!("{:.4}, {:.4}, {:.4}", t.vx, t.vy, t.omega)
}

fn p3(p: &Pose2) -> String {
    format!("{:.6}, {:.6}, {:.6}", p.x, p.y, p.theta)
}

/// A velocity component to plot.
type Component = fn(&Twist2) -> f64;

fn status_word(plan: &ReleasePlan) -> String {
    format!("{:?}", plan.status).to_lowercase()
}

/// Draws the chapter 4 figures into `out` and appends the report rows.
pub fn run(out: &Path, report: &mut Report) -> DynResult<()> {
    let support = support()?;
    let parts: Vec<(&str, Part)> = thesis::PART_NAMES
        .iter()
        .map(|n| ch4_part(n).map(|p| (*n, p)))
        .collect::<DynResult<_>>()?;
    fig_4_2(out, &parts)?;
    parts_rows(report, &parts, &support)?;
    table_4_1(report, &parts, &support)?;
    table_4_2(report, &parts, &support)?;
    fig_4_3(out, report, &parts, &support)?;
    slide_trajectory(out, &parts, &support)?;
    physics_rows(report, &support)?;
    Ok(())
}

/// Fig. 4.2 (reconstructed, ERRATA 12): the six parts' outlines in their body frames.
fn fig_4_2(out: &Path, parts: &[(&str, Part)]) -> DynResult<()> {
    let path = out.join("fig4_2_parts.svg");
    let root = SVGBackend::new(&path, (960, 560)).into_drawing_area();
    root.fill(&WHITE)?;
    let (title, body) = root.split_vertically(40);
    title.titled(
        "Fig. 4.2 (reconstructed): the six aluminium parts, body frames (cm), COM at the origin",
        ("sans-serif", 18),
    )?;
    let cells = body.split_evenly((2, 3));
    for ((name, part), cell) in parts.iter().zip(cells.iter()) {
        let mut chart = ChartBuilder::on(cell)
            .caption(
                format!(
                    "{name}: m = {:.4} kg, I₀ = {:.3e} kg·m²",
                    part.mass(),
                    part.inertia()
                ),
                ("sans-serif", 13),
            )
            .margin(8)
            .x_label_area_size(24)
            .y_label_area_size(30)
            .build_cartesian_2d(-6.0..6.0, -4.0..4.0)?;
        chart.configure_mesh().x_labels(7).y_labels(5).draw()?;
        let pts: Vec<(f64, f64)> = outline_at(part, &Pose2::IDENTITY, 96)
            .iter()
            .map(|(x, y)| (100.0 * x, 100.0 * y))
            .collect();
        chart.draw_series(std::iter::once(Polygon::new(
            pts.clone(),
            RGBColor(200, 210, 235).filled(),
        )))?;
        chart.draw_series(LineSeries::new(pts, BLUE.stroke_width(2)))?;
        chart.draw_series(std::iter::once(Cross::new(
            (0.0, 0.0),
            5,
            RED.stroke_width(2),
        )))?;
    }
    root.present()?;
    Ok(())
}

fn parts_rows(
    report: &mut Report,
    parts: &[(&str, Part)],
    support: &SupportModel,
) -> DynResult<()> {
    for (name, part) in parts {
        if *name == "curved" {
            let note = "ERRATA 12: the outline's size fitted to the thesis's m, I₀ and the mean radius its bound 10.885 rad/s implies (the thesis computed them on a pentagon approximation)";
            report.row(
                Verdict::Fitted,
                "Fig. 4.2",
                "curved: mass m",
                thesis::CURVED_MASS,
                format!("{:.5}", part.mass()),
                "kg",
                note,
            );
            report.row(
                Verdict::Fitted,
                "Fig. 4.2",
                "curved: inertia I₀ about the COM",
                thesis::CURVED_INERTIA,
                format!("{:.4e}", part.inertia()),
                "kg·m²",
                note,
            );
        } else {
            report.row(
                Verdict::Fitted,
                "Fig. 4.2",
                &format!("{name}: mass m, inertia I₀ about the COM"),
                "not given",
                format!("{:.5} kg, {:.4e} kg·m²", part.mass(), part.inertia()),
                "",
                "ERRATA 12: geometry only in the missing Fig. 4.2; our reconstruction's proportions were fitted so that the planned spin to the Table 4.1 goal matches the thesis's (docs/sliding.md)",
            );
        }
    }
    let curved = &parts
        .iter()
        .find(|(n, _)| *n == "curved")
        .ok_or("no curved part")?
        .1;
    let planner = ReleasePlanner::new(curved, support.clone(), PlannerSettings::default())?;
    let b = planner.bounds(&Pose2::IDENTITY, &Pose2::from(thesis::table_4_2_goal()));
    let [bx, by, bw] = thesis::CURVED_BOUNDS;
    report.matches(
        "Eq. (4.66)",
        "curved part: bound on Ẋ",
        bx,
        b.vx,
        5e-5,
        "m/s",
        "(4.63) per axis (ERRATA 10), printed to 4 digits",
    );
    report.matches(
        "Eq. (4.66)",
        "curved part: bound on Ẏ",
        by,
        b.vy,
        5e-5,
        "m/s",
        "(4.63) per axis (ERRATA 10), printed to 4 digits",
    );
    report.row(
        Verdict::Fitted,
        "Eq. (4.66)",
        "curved part: bound on θ̇",
        bw,
        format!("{:.3}", b.omega),
        "rad/s",
        "(4.64) with the integral inside the root (ERRATA 9); our curved part's mean contact radius was fitted to this bound",
    );
    Ok(())
}

fn planner_for(
    part: &Part,
    support: SupportModel,
    method: Method,
) -> DynResult<ReleasePlanner<'_, Part>> {
    Ok(ReleasePlanner::new(
        part,
        support,
        PlannerSettings::with_method(method),
    )?)
}

/// Table 4.1: from the thesis's guesses, every method; the pose at rest by simulation.
fn table_4_1(report: &mut Report, parts: &[(&str, Part)], support: &SupportModel) -> DynResult<()> {
    for row in thesis::table_4_1() {
        let part = &parts
            .iter()
            .find(|(n, _)| *n == row.part)
            .ok_or("missing part")?
            .1;
        let goal = Pose2::from(row.goal);
        let guess = Twist2::new(row.guess[0], row.guess[1], row.guess[2]);
        let item = format!("Table 4.1 {}", row.part);
        report.row(
            Verdict::Input,
            &item,
            "goal displacement Go",
            v3(row.goal),
            v3(row.goal),
            "m, m, rad",
            "from (0, 0, 0)",
        );
        report.row(
            Verdict::Input,
            &item,
            "initial guess G",
            v3(row.guess),
            v3(row.guess),
            "m/s, m/s, rad/s",
            "the thesis's guess, used for every method below",
        );
        let mut iterations = Vec::new();
        for method in Method::ALL {
            let plan = planner_for(part, support.clone(), method)?
                .plan(&PlanRequest::from_origin(goal).with_guess(guess))?;
            let name = match method.thesis_algorithm() {
                Some(k) => format!("Alg. {k} ({method})"),
                None => format!("ours ({method})"),
            };
            if !plan.converged() {
                report.fail(format!("{item} {name}: {:?}", plan.status));
            }
            if method == Method::LineSearch || method == Method::TrustRegion {
                let v = plan.release_velocity;
                // Pure translation to the goal's position, v = √(2μg|d|) along d: what the
                // goal and μg alone give, whatever the part (ERRATA 14's closed form).
                let d = (row.goal[0], row.goal[1]);
                let len = d.0.hypot(d.1);
                let speed = (2.0 * support.deceleration() * len).sqrt();
                let pure = [speed * d.0 / len, speed * d.1 / len];
                for (k, (comp, ours, tol)) in [("Ẋ", v.vx, 0.02), ("Ẏ", v.vy, 0.02)]
                    .into_iter()
                    .enumerate()
                {
                    report.matches(
                        &item,
                        &format!("planned {comp}, {name} (set by the goal and μg: no check of the part)"),
                        row.planned[k],
                        ours,
                        tol,
                        "m/s",
                        &format!(
                            "pure translation √(2μg|d|) gives {:.4}, within this tolerance of both, so the row checks the planner's translation only; the part's spin moves ours by {:+.4}, the thesis's by {:+.4}, of the size of the thesis's own residual (its A misses the goal by up to 8 mm), so the part cannot be told apart here (it enters the fitted θ̇ row)",
                            pure[k],
                            ours - pure[k],
                            row.planned[k] - pure[k]
                        ),
                    );
                }
                report.row(
                    Verdict::Fitted,
                    &item,
                    &format!("planned θ̇, {name}"),
                    row.planned[2],
                    format!("{:.4}", v.omega),
                    "rad/s",
                    "our reconstructed part's proportions were fitted to this spin (ERRATA 12)",
                );
                report.row(
                    Verdict::Differs,
                    &item,
                    &format!("achieved displacement A, {name}"),
                    v3(row.achieved),
                    p3(&plan.final_pose),
                    "m, m, rad",
                    &format!(
                        "ours is the pose at rest (event stop, ERRATA 13) and misses the goal by {:.1e} m, {:.1e} rad; the thesis's A misses it by up to 8 mm (its residual, ERRATA 12)",
                        plan.position_error(),
                        plan.angle_error()
                    ),
                );
            }
            iterations.push(format!(
                "{name}: {} ({})",
                plan.iterations,
                status_word(&plan)
            ));
        }
        let ours_default = planner_for(part, support.clone(), Method::TrustRegion)?
            .plan(&PlanRequest::from_origin(goal))?;
        iterations.push(format!(
            "ours from its default guess ({}): {}",
            t3(&ours_default.initial_guess),
            ours_default.iterations
        ));
        report.row(
            Verdict::Differs,
            &item,
            "iterations per algorithm",
            format!("{} (Alg. 3)", row.iterations),
            iterations.join("; "),
            "",
            "ours meet 1e-9 m / 1e-9 rad on the pose at rest on reconstructed parts; the thesis stops at v_f ≤ ε with an unstated step rule (docs/errata.md), so counts are not comparable",
        );
    }
    Ok(())
}

/// Table 4.2: the eight guesses for the curved part, every method.
fn table_4_2(report: &mut Report, parts: &[(&str, Part)], support: &SupportModel) -> DynResult<()> {
    let part = &parts
        .iter()
        .find(|(n, _)| *n == "curved")
        .ok_or("missing curved part")?
        .1;
    let goal = Pose2::from(thesis::table_4_2_goal());
    for row in thesis::table_4_2() {
        let guess = Twist2::new(row.guess[0], row.guess[1], row.guess[2]);
        let mut cells = Vec::new();
        let mut ours_velocity = String::new();
        for method in Method::ALL {
            let plan = planner_for(part, support.clone(), method)?
                .plan(&PlanRequest::from_origin(goal).with_guess(guess))?;
            let ok = plan.converged() && plan.position_error() < 1e-6 && plan.angle_error() < 1e-6;
            cells.push(format!(
                "{method}: {} {}",
                plan.iterations,
                if ok { "ok" } else { "FAILED" }
            ));
            if method == Method::TrustRegion {
                ours_velocity = t3(&plan.release_velocity);
                if !ok {
                    report.fail(format!(
                        "Table 4.2 case {}: ours did not converge",
                        row.case
                    ));
                }
            }
        }
        let item = format!("Table 4.2 case {}", row.case);
        report.row(
            Verdict::Differs,
            &item,
            &format!("iterations and success from guess ({})", v3(row.guess)),
            format!("{} (Alg. 3), converged", row.iterations),
            cells.join("; "),
            "",
            "curved part, goal (0.16, 0.057, 1.6572); iteration counts differ with the stop rule and the reconstructed part (docs/errata.md)",
        );
        report.row(
            Verdict::Differs,
            &item,
            "planned velocity",
            v3(row.planned),
            ours_velocity,
            "m/s, m/s, rad/s",
            "ours: every method from every guess converges to the same velocity (to 1e-9 on the pose at rest); the thesis's vary with the guess because it stops at v_f ≤ ε, with up to 8 mm residual (ERRATA 12); the curved part's proportions were fitted to Table 4.1's planned spin",
        );
    }
    Ok(())
}

/// Fig. 4.3: the rectangle's pose after each iteration and the velocity components per
/// iteration, for Alg. 3 (the thesis's figure) and ours, from the thesis's guess.
fn fig_4_3(
    out: &Path,
    report: &mut Report,
    parts: &[(&str, Part)],
    support: &SupportModel,
) -> DynResult<()> {
    let part = &parts
        .iter()
        .find(|(n, _)| *n == "rectangle")
        .ok_or("missing rectangle")?
        .1;
    let row = thesis::table_4_1_row("rectangle").ok_or("no Table 4.1 row")?;
    let goal = Pose2::from(row.goal);
    let guess = Twist2::new(row.guess[0], row.guess[1], row.guess[2]);
    let sim = SlideSimulator::new(part, support.clone())?;
    let mut runs = Vec::new();
    for method in [Method::LineSearch, Method::TrustRegion] {
        let plan = planner_for(part, support.clone(), method)?
            .plan(&PlanRequest::from_origin(goal).with_guess(guess))?;
        // The pose at rest of every iterate (the thesis's methods see the pose at T_f).
        let rests: Vec<Pose2> = plan
            .history
            .iter()
            .map(|h| {
                sim.final_pose(&Pose2::IDENTITY, &h.release_velocity)
                    .map(|r| r.0)
            })
            .collect::<Result<_, _>>()?;
        runs.push((method, plan, rests));
    }
    // (a) poses after each iteration.
    let path = out.join("fig4_3a_rectangle_iterates.svg");
    {
        let root = SVGBackend::new(&path, (1000, 480)).into_drawing_area();
        root.fill(&WHITE)?;
        let panels = root.split_evenly((1, 2));
        for ((method, plan, rests), panel) in runs.iter().zip(panels.iter()) {
            let mut chart = ChartBuilder::on(panel)
                .caption(
                    format!(
                        "Fig. 4.3(a): pose at rest after each iteration, {} ({} iterations)",
                        method, plan.iterations
                    ),
                    ("sans-serif", 14),
                )
                .margin(10)
                .x_label_area_size(30)
                .y_label_area_size(40)
                .build_cartesian_2d(-0.05..0.32, -0.05..0.22)?;
            chart
                .configure_mesh()
                .x_desc("X (m)")
                .y_desc("Y (m)")
                .draw()?;
            chart.draw_series(LineSeries::new(
                outline_at(part, &goal, 96),
                RED.stroke_width(3),
            ))?;
            chart.draw_series(std::iter::once(Text::new(
                "G",
                (goal.x, goal.y),
                ("sans-serif", 14).into_font().color(&RED),
            )))?;
            // Iterates closer than 8 mm to a labelled one (or to the goal) share its label,
            // written as a range ("6–12"), so the cluster at the goal stays legible.
            let mut labels: Vec<(Pose2, usize, usize)> = Vec::new();
            for (i, p) in rests.iter().enumerate() {
                let shade = 60 + (150 * i / rests.len().max(1)) as u8;
                chart.draw_series(LineSeries::new(
                    outline_at(part, p, 96),
                    RGBColor(0, 0, shade).stroke_width(1),
                ))?;
                let near = |a: &Pose2, b: &Pose2| (a.x - b.x).hypot(a.y - b.y) < 6e-3;
                let anchor = if near(p, &goal) { goal } else { *p };
                match labels.iter_mut().find(|l| near(&l.0, &anchor)) {
                    Some(l) => l.2 = i,
                    None => labels.push((anchor, i, i)),
                }
            }
            for (p, first, last) in &labels {
                let text = if first == last {
                    format!("{first}")
                } else {
                    format!("{first}–{last}")
                };
                // Labels of iterates at the goal go below it, clear of its "G".
                let at_goal = (p.x - goal.x).hypot(p.y - goal.y) < 6e-3;
                let y = if at_goal { goal.y - 0.012 } else { p.y };
                chart.draw_series(std::iter::once(Text::new(
                    text,
                    (p.x, y),
                    ("sans-serif", 11),
                )))?;
            }
            chart.draw_series(std::iter::once(Circle::new((0.0, 0.0), 3, BLACK.filled())))?;
        }
        root.present()?;
    }
    // (b)–(d) velocity components per iteration.
    let path = out.join("fig4_3bcd_velocity_per_iteration.svg");
    {
        let root = SVGBackend::new(&path, (1000, 360)).into_drawing_area();
        root.fill(&WHITE)?;
        let panels = root.split_evenly((1, 3));
        let comps: [(&str, Component); 3] = [
            ("(b) Ẋ₀ (m/s)", |t| t.vx),
            ("(c) Ẏ₀ (m/s)", |t| t.vy),
            ("(d) θ̇₀ (rad/s)", |t| t.omega),
        ];
        for ((label, get), panel) in comps.iter().zip(panels.iter()) {
            let values: Vec<f64> = runs
                .iter()
                .flat_map(|(_, p, _)| p.history.iter().map(|h| get(&h.release_velocity)))
                .collect();
            let lo = values.iter().cloned().fold(f64::INFINITY, f64::min);
            let hi = values.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
            let pad = 0.1 * (hi - lo).max(1e-3);
            let n = runs
                .iter()
                .map(|(_, p, _)| p.history.len())
                .max()
                .unwrap_or(1);
            let mut chart = ChartBuilder::on(panel)
                .caption(format!("Fig. 4.3{label}"), ("sans-serif", 14))
                .margin(10)
                .x_label_area_size(30)
                .y_label_area_size(50)
                .build_cartesian_2d(0.0..(n as f64 - 0.5).max(1.0), (lo - pad)..(hi + pad))?;
            chart.configure_mesh().x_desc("iteration").draw()?;
            for ((method, plan, _), colour) in runs.iter().zip([BLUE, RED]) {
                let pts: Vec<(f64, f64)> = plan
                    .history
                    .iter()
                    .enumerate()
                    .map(|(i, h)| (i as f64, get(&h.release_velocity)))
                    .collect();
                plot::labelled_line(
                    &mut chart,
                    pts.clone(),
                    colour.stroke_width(2),
                    method.name(),
                )?;
                chart.draw_series(pts.iter().map(|p| Circle::new(*p, 3, colour.filled())))?;
            }
            plot::legend(&mut chart)?;
        }
        root.present()?;
    }
    for (method, plan, _) in &runs {
        report.row(
            Verdict::Differs,
            "Fig. 4.3",
            &format!("rectangle: iterations to the goal, {method}"),
            "7 (Alg. 3)",
            plan.iterations.to_string(),
            "",
            "from the thesis's Table 4.1 guess; counts differ with the stop rule (v_f ≤ ε vs our 1e-9 on the pose at rest) and the reconstructed part",
        );
    }
    Ok(())
}

/// One slide of the rectangle at its planned Table 4.1 velocity: COM path with outlines,
/// and the velocity components against time.
fn slide_trajectory(out: &Path, parts: &[(&str, Part)], support: &SupportModel) -> DynResult<()> {
    let part = &parts
        .iter()
        .find(|(n, _)| *n == "rectangle")
        .ok_or("missing rectangle")?
        .1;
    let row = thesis::table_4_1_row("rectangle").ok_or("no Table 4.1 row")?;
    let plan = planner_for(part, support.clone(), Method::TrustRegion)?
        .plan(&PlanRequest::from_origin(Pose2::from(row.goal)))?;
    let sim = SlideSimulator::new(part, support.clone())?.with_settings(
        graspless_sliding_dynamics::SimulationSettings {
            sample_interval: Some(0.005),
            ..Default::default()
        },
    )?;
    let slide = sim.simulate(&Pose2::IDENTITY, &plan.release_velocity)?;
    let path = out.join("fig4_slide_trajectory.svg");
    let root = SVGBackend::new(&path, (1000, 440)).into_drawing_area();
    root.fill(&WHITE)?;
    let (left, right) = root.split_horizontally(520);
    {
        let mut chart = ChartBuilder::on(&left)
            .caption(
                format!(
                    "Rectangle released at ({:.3}, {:.3}, {:.3}): stops at t = {:.3} s",
                    plan.release_velocity.vx,
                    plan.release_velocity.vy,
                    plan.release_velocity.omega,
                    slide.travel_time
                ),
                ("sans-serif", 14),
            )
            .margin(10)
            .x_label_area_size(30)
            .y_label_area_size(40)
            .build_cartesian_2d(-0.05..0.3, -0.05..0.2)?;
        chart
            .configure_mesh()
            .x_desc("X (m)")
            .y_desc("Y (m)")
            .draw()?;
        let every = (slide.trajectory.len() / 10).max(1);
        for s in slide
            .trajectory
            .iter()
            .step_by(every)
            .chain(slide.trajectory.last())
        {
            chart.draw_series(LineSeries::new(
                outline_at(part, &s.pose, 96),
                RGBColor(120, 120, 200),
            ))?;
        }
        chart.draw_series(LineSeries::new(
            slide.trajectory.iter().map(|s| (s.pose.x, s.pose.y)),
            BLUE.stroke_width(2),
        ))?;
    }
    {
        let wmax = plan.release_velocity.omega.abs().max(1.0);
        let mut chart = ChartBuilder::on(&right)
            .caption(
                "velocity against time (θ̇ scaled by 0.1)",
                ("sans-serif", 14),
            )
            .margin(10)
            .x_label_area_size(30)
            .y_label_area_size(40)
            .build_cartesian_2d(0.0..slide.travel_time * 1.05, -0.05..(0.1 * wmax).max(0.8))?;
        chart.configure_mesh().x_desc("t (s)").draw()?;
        let series: [(&str, RGBColor, Component); 3] = [
            ("Ẋ (m/s)", BLUE, |t| t.vx),
            ("Ẏ (m/s)", GREEN, |t| t.vy),
            ("0.1 θ̇ (rad/s)", RED, |t| 0.1 * t.omega),
        ];
        for (label, colour, get) in series {
            plot::labelled_line(
                &mut chart,
                slide.trajectory.iter().map(|s| (s.time, get(&s.velocity))),
                colour.stroke_width(2),
                label,
            )?;
        }
        plot::legend(&mut chart)?;
    }
    root.present()?;
    Ok(())
}

/// ERRATA 14: the known-physics checks, as report rows.
fn physics_rows(report: &mut Report, support: &SupportModel) -> DynResult<()> {
    let r = 0.05;
    let disk = Part::from_json_str(&format!(
        r#"{{"disk": {{"radius": {r}}}, "areal_density": 27.0}}"#
    ))?;
    let sim = SlideSimulator::new(&disk, support.clone())?;
    let mug = support.deceleration();
    let v = 0.6;
    let s = sim.simulate(&Pose2::IDENTITY, &Twist2::new(v, 0.0, 0.0))?;
    report.checks(
        "ERRATA 14",
        "pure translation: distance v²/(2μg), v = 0.6 m/s",
        "closed form",
        v * v / (2.0 * mug),
        s.final_pose.x,
        1e-9,
        "m",
        "closed form; stop detected as an event (ERRATA 13)",
    );
    report.checks(
        "ERRATA 14",
        "pure translation: time v/(μg)",
        "closed form",
        v / mug,
        s.travel_time,
        1e-9,
        "s",
        "closed form",
    );
    let w = 10.0;
    let s = sim.simulate(&Pose2::IDENTITY, &Twist2::new(0.0, 0.0, w))?;
    report.checks(
        "ERRATA 14",
        "disk (R = 5 cm) spun in place at 10 rad/s: turn 3ω²R/(8μg)",
        "closed form",
        3.0 * w * w * r / (8.0 * mug),
        s.final_pose.theta,
        1e-6,
        "rad",
        "closed form",
    );
    let s = sim.simulate(&Pose2::IDENTITY, &Twist2::new(0.3, 0.0, 10.0))?;
    let k = r / 2f64.sqrt();
    report.checks(
        "ERRATA 14",
        "sliding and spinning disk: v/(Rω) just before the stop",
        "Farkas et al. 2003",
        0.653,
        s.final_motion.speed_ratio.unwrap_or(f64::NAN) * k / r,
        0.005,
        "",
        "Farkas et al. 2003 (printed to 3 digits); both motions stop at the same instant",
    );
    Ok(())
}
