//! Stage 3 of the transfer (issue 17) on the example task with a second platform
//! (`docs/data/tasks/rectangle_two_platforms.json`): the Monte Carlo under ±10 % friction
//! error on each platform independently, sensor noise on, for open loop, identify + correct
//! and identify + tilt (rows, with the goal as a `check`), and one figure: the three
//! scatters of final positions, the μ estimates of one run over time, that run's tilt
//! commands and its trajectory.

use super::plot::{self, bounds};
use super::{Report, Verdict};
use crate::DynResult;
use graspless_transfer::{
    execute_with, monte_carlo_with, Feedback, LoadedTask, MonteCarlo, ReleaseOrientation, RunMode,
    TrackedRelease, TransferPlanner, TransferRun, TransferTask,
};
use plotters::prelude::*;
use std::path::Path;

const TASK: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../docs/data/tasks/rectangle_two_platforms.json"
);

/// Runs per mode: 100, 1000 with `GRASPLESS_HEAVY=1` (the table; also
/// `cargo run --release -p graspless-transfer --example stage3 -- 1000`). 100 keep `figures`,
/// which CI runs, to seconds.
fn runs() -> usize {
    if std::env::var_os("GRASPLESS_HEAVY").is_some_and(|v| v == "1") {
        1000
    } else {
        100
    }
}
/// A seed the planner's screening never used.
const FRESH_SEED: u64 = 0x5EED_0017_0003;
/// The goal: identify + tilt lands at least this share within 1 mm and 0.01 rad.
const GOAL_SHARE: f64 = 0.99;

/// Draws the stage-3 figure into `out` and appends the rows.
pub fn run(out: &Path, report: &mut Report) -> DynResult<()> {
    let loaded = TransferTask::load(TASK)?;
    let r = &loaded.request;
    let planner = TransferPlanner::new(loaded.settings.clone())?;
    // The release every mode's screening chooses on this task (at the goal's orientation:
    // the tilt cannot fix an orientation, see `graspless_transfer::stage3`).
    let Ok(cand) = planner.candidate(r, 0.3, ReleaseOrientation::Goal)? else {
        report.fail("stage 3: the example task's release at 0.3 m is refused");
        return Ok(());
    };
    let stage = TrackedRelease::new(
        r.controller,
        r.pushers,
        r.support.clone(),
        loaded.settings.tracking,
    )?;
    let Ok(prepared) = stage.prepare_tracking(&r.part, &cand)? else {
        report.fail("stage 3: the tracking refuses the example task's release");
        return Ok(());
    };
    let mode = |feedback: Feedback| RunMode {
        feedback: graspless_transfer::FeedbackRequest {
            mode: feedback,
            ..r.feedback
        },
        planner: loaded.settings.planner,
        correct_at: loaded.settings.correct_at,
        mu_prior: loaded.settings.mu_prior,
        nominal: &r.support,
        correct_before_tilt: false,
    };
    let modes = [
        ("open loop", Feedback::None, BLACK),
        ("identify + correct", Feedback::Identify, RED),
        ("identify + tilt", Feedback::IdentifyTilt, BLUE),
    ];
    let mut sets = Vec::new();
    for (name, feedback, colour) in modes {
        let m = monte_carlo_with(
            &r.part,
            &cand,
            &prepared,
            &mode(feedback),
            0.1,
            runs(),
            FRESH_SEED,
        )?;
        rows(report, name, &m);
        sets.push((name, m, colour));
    }
    let tilt = &sets[2].1;
    let note = format!(
        "issue 17's goal (the thesis builds no stage 3): {} seeded runs on a fresh seed, each platform's μ uniform in ±10 %, sensor noise on; release at 0.3 m at the goal's orientation; stage 3 on the sliding-dynamics plant of the true support, the platform's motion (its rotating-frame terms) included; figures fails below the goal",
        tilt.runs
    );
    report.checks_at_most(
        "issue 17 §4",
        "identify + tilt: share of runs outside 1 mm or 0.01 rad",
        1.0 - GOAL_SHARE,
        1.0 - tilt.share_within,
        "",
        &note,
    );
    // After the stop the platform levels with the part on it: restarts are rare by design
    // (the leveling's acceleration is bounded by the stick condition).
    let restarted = tilt
        .samples
        .iter()
        .filter(|s| s.stage3.as_ref().is_some_and(|r| r.restarts > 0))
        .count();
    report.checks_at_most(
        "issue 17 §3",
        "identify + tilt: share of runs whose part restarted while the platform levelled after the stop",
        0.01,
        restarted as f64 / tilt.runs as f64,
        "",
        &format!(
            "ours only: {} runs as above; the truth (the pushed-body plant's stick test under the platform's pull and motion load) runs on until the platform is level and still; figures fails above 1 %",
            tilt.runs
        ),
    );
    // One run for the figure: both platforms 8 % more slippery than the nominal.
    let truth = r
        .support
        .with_mu(0.92 * r.support.mu())?
        .with_second_mu(0.92 * r.support.second_platform().map_or(0.13, |s| s.mu()))?;
    let one = execute_with(
        &r.part,
        &cand,
        &prepared,
        &mode(Feedback::IdentifyTilt),
        &truth,
        FRESH_SEED,
        true,
    )?;
    figure(out, &loaded, &sets, &one, cand.trajectory.duration)?;
    Ok(())
}

fn rows(report: &mut Report, name: &str, m: &MonteCarlo) {
    let note = format!(
        "ours only (the thesis builds no stage 3): {} runs, seed {:#x}, each platform's μ uniform in ±10 %, sensor noise on",
        m.runs, m.seed
    );
    let item = "issue 17 §4";
    let p = &m.position_error;
    let o = &m.orientation_error;
    for (q, v, unit) in [
        ("position error median", 1e3 * p.median, "mm"),
        ("position error p95", 1e3 * p.p95, "mm"),
        ("position error max", 1e3 * p.max, "mm"),
        ("orientation error median", o.median, "rad"),
        ("orientation error p95", o.p95, "rad"),
        ("orientation error max", o.max, "rad"),
        ("share within 1 mm and 0.01 rad", m.share_within, ""),
    ] {
        report.row(
            Verdict::Beyond,
            item,
            &format!("{name}: {q}"),
            "—",
            super::sig(v, 4),
            unit,
            &note,
        );
    }
}

/// A labelled μ history `(t, μ, σ)`, its colour and the truth.
type Estimates<'a> = (&'a str, Vec<(f64, f64, f64)>, RGBColor, f64);

fn figure(
    out: &Path,
    loaded: &LoadedTask,
    sets: &[(&str, MonteCarlo, RGBColor)],
    one: &TransferRun,
    t_release: f64,
) -> DynResult<()> {
    let goal = loaded.request.goal;
    let path = out.join("transfer_stage3.svg");
    let root = SVGBackend::new(&path, (1100, 900)).into_drawing_area();
    root.fill(&WHITE)?;
    let panels = root.split_evenly((2, 2));
    // (a) The three scatters (mm from the goal), the tolerance circle.
    {
        let pts: Vec<Vec<(f64, f64)>> = sets
            .iter()
            .map(|(_, m, _)| {
                m.samples
                    .iter()
                    .map(|s| {
                        (
                            1e3 * (s.final_pose.x - goal.x),
                            1e3 * (s.final_pose.y - goal.y),
                        )
                    })
                    .collect()
            })
            .collect();
        let r = pts
            .iter()
            .flatten()
            .fold(2.0f64, |a, p| a.max(p.0.abs()).max(p.1.abs()))
            * 1.1;
        let mut chart = ChartBuilder::on(&panels[0])
            .caption(
                format!(
                    "Final positions, {} runs per mode, μ ±10 % on each platform",
                    sets.first().map_or(0, |s| s.1.runs)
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
                        .map(|q| Circle::new(*q, 2, colour.mix(0.5).filled())),
                )?
                .label(format!(
                    "{label}: p95 {:.2} mm, {:.1} % within",
                    1e3 * m.position_error.p95,
                    100.0 * m.share_within
                ))
                .legend(move |(x, y)| Circle::new((x + 8, y), 3, colour.filled()));
        }
        let circle: Vec<(f64, f64)> = (0..=64)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / 64.0;
                (a.cos(), a.sin())
            })
            .collect();
        plot::labelled_line(&mut chart, circle, GREEN.stroke_width(2), "1 mm")?;
        plot::legend_at(&mut chart, SeriesLabelPosition::UpperLeft)?;
    }
    // (b) μ estimates of one run over time: μ₁ while pushing, μ₂ on stage 3 (±3σ).
    let push = one.identification.as_ref();
    let s3 = one.stage3.as_ref();
    {
        let mut series: Vec<Estimates> = Vec::new();
        if let Some(i) = push {
            series.push((
                "μ₁ (push)",
                i.history.iter().map(|e| (e.t, e.mu, e.sigma)).collect(),
                RED,
                one.friction,
            ));
        }
        if let Some(s) = s3 {
            series.push((
                "μ₂ (stage 3)",
                s.identification
                    .history
                    .iter()
                    .map(|e| (t_release + e.t, e.mu, e.sigma))
                    .collect(),
                BLUE,
                one.friction2.unwrap_or(f64::NAN),
            ));
        }
        let (t0, t1) = bounds(series.iter().flat_map(|s| s.1.iter().map(|p| p.0)), 0.05);
        let (m0, m1) = bounds(
            series
                .iter()
                .flat_map(|s| s.1.iter().flat_map(|p| [p.1 - 3.0 * p.2, p.1 + 3.0 * p.2])),
            0.005,
        );
        let mut chart = ChartBuilder::on(&panels[1])
            .caption(
                "One run (μ −8 % on both platforms): μ estimates ±3σ, truths dashed",
                ("sans-serif", 14),
            )
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(55)
            .build_cartesian_2d(t0..t1, m0.max(0.0)..m1)?;
        chart
            .configure_mesh()
            .x_desc("t from the start of the push (s)")
            .y_desc("μ")
            .draw()?;
        for (label, pts, colour, truth) in &series {
            let c = *colour;
            plot::labelled_line(
                &mut chart,
                pts.iter().map(|p| (p.0, p.1)),
                c.stroke_width(2),
                *label,
            )?;
            for k in [-3.0, 3.0] {
                chart.draw_series(LineSeries::new(
                    pts.iter().map(|p| (p.0, p.1 + k * p.2)),
                    c.mix(0.4).stroke_width(1),
                ))?;
            }
            chart.draw_series(DashedLineSeries::new(
                [(t0, *truth), (t1, *truth)],
                6,
                4,
                c.stroke_width(1),
            ))?;
        }
        plot::legend_at(&mut chart, SeriesLabelPosition::UpperRight)?;
    }
    // (c) The tilt commands and the actuators' tilt of that run.
    if let Some(s) = s3 {
        let lim = loaded.request.feedback.tilt.limits.max_tilt;
        let mut chart = ChartBuilder::on(&panels[2])
            .caption(
                format!("Stage 3 of that run: tilt (limits ±{lim} rad, 0.2 rad/s)"),
                ("sans-serif", 14),
            )
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(55)
            .build_cartesian_2d(0.0..s.duration.max(0.1), -1.05 * lim..1.05 * lim)?;
        chart
            .configure_mesh()
            .x_desc("t from release (s)")
            .y_desc("rad")
            .draw()?;
        let get = |f: fn(&graspless_transfer::stage3::TiltSample) -> f64| {
            s.samples
                .iter()
                .map(move |x| (x.t, f(x)))
                .collect::<Vec<_>>()
        };
        plot::labelled_line(&mut chart, get(|x| x.tilt.alpha), RED.stroke_width(2), "α")?;
        plot::labelled_line(&mut chart, get(|x| x.tilt.beta), BLUE.stroke_width(2), "β")?;
        plot::labelled_line(
            &mut chart,
            get(|x| x.command.alpha),
            RED.mix(0.4).stroke_width(1),
            "α commanded",
        )?;
        plot::labelled_line(
            &mut chart,
            get(|x| x.command.beta),
            BLUE.mix(0.4).stroke_width(1),
            "β commanded",
        )?;
        if let Some(e) = s.entry {
            chart.draw_series(DashedLineSeries::new(
                [(e.t, -lim), (e.t, lim)],
                4,
                4,
                BLACK.stroke_width(1),
            ))?;
        }
        plot::legend_at(&mut chart, SeriesLabelPosition::LowerRight)?;
    }
    // (d) Its trajectory from the release, the boundary line, the goal.
    if let Some(s) = s3 {
        let xs: Vec<(f64, f64)> = s.samples.iter().map(|x| (x.pose.x, x.pose.y)).collect();
        let (x0, x1) = bounds(xs.iter().map(|p| p.0).chain([goal.x]), 0.02);
        let (y0, y1) = bounds(xs.iter().map(|p| p.1).chain([goal.y]), 0.02);
        let mut chart = ChartBuilder::on(&panels[3])
            .caption(
                format!(
                    "Its path from release: stopped {:.2} mm, {:.4} rad from the goal",
                    1e3 * s.position_error,
                    s.orientation_error
                ),
                ("sans-serif", 14),
            )
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(55)
            .build_cartesian_2d(x0..x1, y0..y1)?;
        chart
            .configure_mesh()
            .x_desc("X (m)")
            .y_desc("Y (m)")
            .draw()?;
        plot::labelled_line(
            &mut chart,
            xs.clone(),
            BLUE.stroke_width(2),
            "centre of mass",
        )?;
        if let Some(p2) = loaded.request.support.second_platform() {
            // The line between its crossings of the plot's bottom and top edges.
            let [a, b] = p2.boundary();
            if (b[1] - a[1]).abs() > 1e-12 {
                let at = |y: f64| a[0] + (b[0] - a[0]) * (y - a[1]) / (b[1] - a[1]);
                plot::labelled_line(
                    &mut chart,
                    [(at(y0), y0), (at(y1), y1)],
                    BLACK.stroke_width(1),
                    "boundary line",
                )?;
            }
        }
        chart.draw_series(std::iter::once(Cross::new((goal.x, goal.y), 6, RED)))?;
        plot::legend_at(&mut chart, SeriesLabelPosition::UpperLeft)?;
    }
    root.present()?;
    Ok(())
}
