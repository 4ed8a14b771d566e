//! The whole parts transfer of Fig. 1.2 on the example task (`docs/data/tasks/`): the
//! pushers track the acceleration trajectory on the plant, release, the part slides; and the
//! Monte Carlo of the final poses under ±10 % support-friction error, our release choice
//! against the thesis's.

use super::plot::{self, bounds, outline_at};
use super::{Report, Verdict};
use crate::DynResult;
use graspless_sliding_dynamics::{SimulationSettings, SlideSimulator};
use graspless_transfer::{
    monte_carlo, LoadedTask, MonteCarlo, MonteCarloRequest, TrackedRelease, TransferCandidate,
    TransferOutcome, TransferPlanner, TransferTask,
};
use plotters::prelude::*;
use std::path::Path;

const TASK: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../docs/data/tasks/rectangle_transfer.json"
);

/// Draws the transfer figures into `out` and appends the rows.
pub fn run(out: &Path, report: &mut Report) -> DynResult<()> {
    let mut loaded = TransferTask::load(TASK)?;
    let r = &mut loaded.request;
    let mc = r.monte_carlo.get_or_insert(MonteCarloRequest {
        friction_error: 0.1,
        runs: 100,
        seed: 0,
    });
    mc.runs = mc.runs.max(1);
    let outcome = TransferPlanner::new(loaded.settings.clone())?.plan(&loaded.request)?;
    let r = &loaded.request;
    let stage = TrackedRelease::new(
        r.controller,
        r.pushers,
        r.support.clone(),
        loaded.settings.tracking,
    )?;
    whole_transfer(out, &loaded, &stage, &outcome)?;
    scatter(out, &outcome)?;
    rows(report, &loaded, &stage, &outcome)?;
    Ok(())
}

/// The Monte Carlo seed of the report's comparison of the two release choices: not the
/// request's, with which the planner chose (minimising p95 over candidates that include the
/// thesis's choice, so that on those seeds ours cannot spread more by construction).
const FRESH_SEED: u64 = 0x5EED_F0E5;

fn rows(
    report: &mut Report,
    loaded: &LoadedTask,
    stage: &TrackedRelease,
    o: &TransferOutcome,
) -> DynResult<()> {
    let r = &loaded.request;
    let max_force = r.pushers.max_force;
    let note = "issue 11 acceptance, 1 mm and 0.01 rad (the thesis describes Fig. 1.2 but never closes it): tracked by the pushers on the plant, slid by the ch. 4 simulator";
    report.checks_at_most(
        "Fig. 1.2",
        "nominal transfer: final position error",
        1e-3,
        o.nominal.position_error,
        "m",
        note,
    );
    report.checks_at_most(
        "Fig. 1.2",
        "nominal transfer: final orientation error",
        0.01,
        o.nominal.orientation_error,
        "rad",
        note,
    );
    let peak = o.nominal.delivered.peak_force.unwrap_or(f64::NAN);
    report.checks_at_most(
        "Fig. 1.2",
        "largest normal force of one pusher (tracked)",
        max_force * (1.0 + 1e-9),
        peak,
        "N",
        &format!("the thesis prints no transfer forces; the bound is our limit max_force = {max_force} N"),
    );
    let spread = |m: &MonteCarlo| {
        format!(
            "median {:.2}, p95 {:.2}, max {:.2} mm; θ p95 {:.3} rad",
            1e3 * m.position_error.median,
            1e3 * m.position_error.p95,
            1e3 * m.position_error.max,
            m.orientation_error.p95
        )
    };
    let (Some(mc), Some(tc)) = (r.monte_carlo, &o.thesis) else {
        report.fail("transfer: no Monte Carlo request or the thesis's choice is infeasible");
        return Ok(());
    };
    // Both choices again on fresh seeds: the comparison is then not the planner's own score.
    let fresh = |c: &TransferCandidate| {
        monte_carlo(
            &r.part,
            c,
            stage,
            &r.support,
            mc.friction_error,
            mc.runs,
            FRESH_SEED,
        )
    };
    let (ours, th) = (fresh(&o.chosen)?, fresh(tc)?);
    report.row(
        Verdict::Beyond,
        "Fig. 1.2",
        "Monte Carlo final position spread, ±10 % support μ, fresh seeds: ours / the thesis's release choice",
        format!(
            "release as early as possible (ours: {:.3} m), start orientation; no spread printed",
            tc.distance
        ),
        format!("ours {} / thesis's choice {}", spread(&ours), spread(&th)),
        "",
        &format!(
            "ours: release at {:.3} m, {:?} orientation, chosen by p95 on seed {}; both re-run here on seed {FRESH_SEED:#x}, {} runs each, through our tracking stage; figures fails if ours spreads more (p95)",
            o.chosen.distance, o.chosen.orientation, mc.seed, ours.runs
        ),
    );
    if !(ours.position_error.p95 <= th.position_error.p95) {
        report.fail(format!(
            "transfer: on fresh seeds our release choice spreads more than the thesis's (p95 {} vs {} m)",
            ours.position_error.p95, th.position_error.p95
        ));
    }
    Ok(())
}

fn whole_transfer(
    out: &Path,
    loaded: &LoadedTask,
    stage: &TrackedRelease,
    o: &TransferOutcome,
) -> DynResult<()> {
    let part = &loaded.request.part;
    let support = &loaded.request.support;
    let prepared = stage
        .prepare_tracking(part, &o.chosen)?
        .map_err(|r| format!("the chosen candidate is refused: {r}"))?;
    let tracked = prepared.track(support, true)?;
    let slide = SlideSimulator::new(part, support.clone())?
        .with_settings(SimulationSettings {
            sample_interval: Some(0.01),
            ..Default::default()
        })?
        .simulate(&tracked.delivered.pose, &tracked.delivered.velocity)?;
    let samples = &tracked.run.samples;
    let t_release = tracked.run.duration;
    // The recorded ticks, and the release state at the end of the last tick.
    let pushed: Vec<(f64, f64)> = samples
        .iter()
        .map(|s| (s.pose.x, s.pose.y))
        .chain(std::iter::once((
            tracked.delivered.pose.x,
            tracked.delivered.pose.y,
        )))
        .collect();
    let desired: Vec<(f64, f64)> = samples
        .iter()
        .map(|s| s.desired.pose)
        .chain(std::iter::once(prepared.commanded().release))
        .map(|p| (p.x, p.y))
        .collect();
    let path = out.join("transfer_whole.svg");
    let root = SVGBackend::new(&path, (1100, 460)).into_drawing_area();
    root.fill(&WHITE)?;
    let (left, right) = root.split_horizontally(560);
    let goal = o.chosen.release_plan.goal;
    {
        let pts: Vec<(f64, f64)> = pushed
            .iter()
            .copied()
            .chain(slide.trajectory.iter().map(|s| (s.pose.x, s.pose.y)))
            .chain(std::iter::once((goal.x, goal.y)))
            .collect();
        let pad = 2.0 * part.radius();
        let (x0, x1) = bounds(pts.iter().map(|p| p.0), pad);
        let (y0, y1) = bounds(pts.iter().map(|p| p.1), pad);
        let mut chart = ChartBuilder::on(&left)
            .caption(
                format!(
                    "Transfer: tracked {:.2} s, released at {:.3} m, slide {:.2} s; stops {:.2} mm, {:.1} mrad off",
                    t_release,
                    o.chosen.distance,
                    slide.travel_time,
                    1e3 * o.nominal.position_error,
                    1e3 * o.nominal.orientation_error
                ),
                ("sans-serif", 13),
            )
            .margin(10)
            .x_label_area_size(30)
            .y_label_area_size(45)
            .build_cartesian_2d(x0..x1, y0..y1)?;
        chart
            .configure_mesh()
            .x_desc("X (m)")
            .y_desc("Y (m)")
            .draw()?;
        let grey = RGBColor(150, 150, 150);
        for pose in [
            o.chosen.trajectory.start,
            tracked.delivered.pose,
            slide.final_pose,
        ] {
            chart.draw_series(LineSeries::new(outline_at(part, &pose, 96), grey))?;
        }
        chart.draw_series(LineSeries::new(
            outline_at(part, &goal, 96),
            GREEN.stroke_width(1),
        ))?;
        plot::labelled_line(
            &mut chart,
            desired,
            BLACK.stroke_width(1),
            "desired (acceleration)",
        )?;
        plot::labelled_line(
            &mut chart,
            pushed.clone(),
            BLUE.stroke_width(2),
            "pushed (tracked on the plant)",
        )?;
        plot::labelled_line(
            &mut chart,
            slide.trajectory.iter().map(|s| (s.pose.x, s.pose.y)),
            RED.stroke_width(2),
            "free slide after release",
        )?;
        plot::legend_at(&mut chart, SeriesLabelPosition::LowerRight)?;
    }
    {
        let t_end = t_release + slide.travel_time;
        let limit = loaded.request.pushers.max_force;
        let fmax = samples
            .iter()
            .flat_map(|s| s.forces.forces.iter())
            .fold(limit, |a, b| a.max(b.abs()));
        let mut chart = ChartBuilder::on(&right)
            .caption(
                "pusher forces (normal solid, tangential thin); release at the dashed line",
                ("sans-serif", 13),
            )
            .margin(10)
            .x_label_area_size(30)
            .y_label_area_size(45)
            .build_cartesian_2d(0.0..t_end.max(1e-3), (-0.2 * fmax)..(1.1 * fmax))?;
        chart
            .configure_mesh()
            .x_desc("t (s)")
            .y_desc("force (N)")
            .draw()?;
        let n = tracked.contacts.len();
        // Forces held over each tick, then zero from the release on.
        let force = |i: usize, normal: bool| -> Vec<(f64, f64)> {
            samples
                .iter()
                .map(|s| {
                    let (f_n, f_t) = s.forces.agent(i);
                    (s.t, if normal { f_n } else { f_t })
                })
                .chain([(t_release, 0.0)])
                .collect()
        };
        for i in 0..n {
            let colour = Palette99::pick(i).to_rgba();
            plot::labelled_line(
                &mut chart,
                force(i, true),
                colour.stroke_width(2),
                format!("pusher {} F_n", i + 1),
            )?;
            chart.draw_series(LineSeries::new(force(i, false), colour.stroke_width(1)))?;
        }
        plot::labelled_line(
            &mut chart,
            [(0.0, limit), (t_end, limit)],
            BLACK.stroke_width(1),
            "max_force",
        )?;
        chart.draw_series(DashedLineSeries::new(
            [(t_release, -0.2 * fmax), (t_release, 1.1 * fmax)],
            4,
            4,
            BLACK.stroke_width(1),
        ))?;
        plot::legend(&mut chart)?;
    }
    root.present()?;
    Ok(())
}

fn scatter(out: &Path, o: &TransferOutcome) -> DynResult<()> {
    let goal = o.chosen.release_plan.goal;
    let sets: Vec<(&str, &MonteCarlo, RGBColor)> = [
        ("ours", o.monte_carlo.as_ref(), BLUE),
        ("thesis's choice", o.thesis_monte_carlo.as_ref(), RED),
    ]
    .into_iter()
    .filter_map(|(l, m, c)| m.map(|m| (l, m, c)))
    .collect();
    let mm = |v: f64| 1e3 * v;
    let pts: Vec<Vec<(f64, f64)>> = sets
        .iter()
        .map(|(_, m, _)| {
            m.samples
                .iter()
                .map(|s| (mm(s.final_pose.x - goal.x), mm(s.final_pose.y - goal.y)))
                .collect()
        })
        .collect();
    let r = pts
        .iter()
        .flatten()
        .fold(1.0f64, |a, p| a.max(p.0.abs()).max(p.1.abs()))
        * 1.1;
    let path = out.join("transfer_monte_carlo.svg");
    let root = SVGBackend::new(&path, (620, 560)).into_drawing_area();
    root.fill(&WHITE)?;
    let runs = sets.first().map_or(0, |s| s.1.runs);
    let mut chart = ChartBuilder::on(&root)
        .caption(
            format!(
                "Final poses of {runs} transfers, support μ ±10 % (goal at 0), the planner's seeds"
            ),
            ("sans-serif", 14),
        )
        .margin(10)
        .x_label_area_size(35)
        .y_label_area_size(45)
        .build_cartesian_2d(-r..r, -r..r)?;
    chart
        .configure_mesh()
        .x_desc("X − X_goal (mm)")
        .y_desc("Y − Y_goal (mm)")
        .draw()?;
    for ((label, m, colour), p) in sets.iter().zip(&pts) {
        let colour = *colour;
        chart
            .draw_series(
                p.iter()
                    .map(|q| Circle::new(*q, 3, colour.mix(0.6).filled())),
            )?
            .label(format!("{label}: p95 {:.1} mm", 1e3 * m.position_error.p95))
            .legend(move |(x, y)| Circle::new((x + 8, y), 3, colour.filled()));
    }
    chart.draw_series(std::iter::once(Cross::new((0.0, 0.0), 6, BLACK)))?;
    plot::legend_at(&mut chart, SeriesLabelPosition::UpperLeft)?;
    root.present()?;
    Ok(())
}
