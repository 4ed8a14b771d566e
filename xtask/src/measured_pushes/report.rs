//! The benchmark's output: the printed table, report rows with verdicts, `summary.json`,
//! the figure and the CI check.

use super::data::{Shape, GLITCH_GAP, PUSHER_FRICTION, PUSHER_RADIUS};
use super::identify::Identified;
use super::stats::{error, Summary};
use super::{Options, Predicted, ShapeModels, COLUMNS, TABLE_RESOLUTION};
use crate::figures::{plot, verdict_word, Report, Verdict};
use crate::DynResult;
use plotters::prelude::*;
use serde::Serialize;
use std::collections::BTreeMap;
use std::fmt::Write as _;

/// Wall-clock times of a run.
#[derive(Debug, Serialize)]
pub struct Timing {
    /// Building every uniform table and ellipsoid (s).
    pub tables_s: f64,
    /// Identification (s).
    pub identify_s: f64,
    /// Predicting every push with `ours` (the tabulated exact limit surface) (s).
    pub predict_ours_s: f64,
    /// Predicting every push with the two other simulated models (s).
    pub predict_other_models_s: f64,
    /// Pushes predicted.
    pub pushes: usize,
    /// Threads.
    pub threads: usize,
}

/// The issue's anchor: an independent computation of the uniform exact model on the clean
/// pushes, and the CSV columns' and the static baseline's errors on them (mm, deg).
const ANCHOR_UNIFORM: [f64; 4] = [3.80, 2.64, 5.06, 3.36];
const ANCHOR_ELLIPSOID: [f64; 2] = [3.66, 4.43];
const ANCHOR_POLY4: [f64; 2] = [3.40, 4.06];
const ANCHOR_STATIC: [f64; 2] = [21.9, 12.9];
/// Clean pushes in the anchor's count.
const ANCHOR_CLEAN: usize = 10_215;

fn summaries<'a>(
    rows: impl Iterator<Item = &'a Predicted> + Clone,
) -> BTreeMap<&'static str, Summary> {
    COLUMNS
        .iter()
        .enumerate()
        .map(|(c, name)| {
            let e: Vec<(f64, f64)> = rows
                .clone()
                .map(|p| error(&p.poses[c], &p.push.end))
                .collect();
            (*name, Summary::of(&e))
        })
        .collect()
}

/// Writes everything and prints the table.
pub fn write(
    opts: &Options,
    shapes: &BTreeMap<String, Shape>,
    models: &BTreeMap<String, ShapeModels>,
    identified: &BTreeMap<(String, String), Identified>,
    predicted: &[Predicted],
    timing: &Timing,
) -> DynResult<()> {
    let clean = || predicted.iter().filter(|p| p.clean);
    let eval = || {
        predicted
            .iter()
            .filter(|p| p.clean && !p.push.calibration())
    };
    let all_clean = summaries(clean());
    let held_out = summaries(eval());
    let mut text = String::new();
    let _ = writeln!(
        text,
        "measured pushes: {} predicted, {} clean (start gap within {} mm), {} held out",
        predicted.len(),
        clean().count(),
        GLITCH_GAP * 1e3,
        eval().count()
    );
    let _ = writeln!(
        text,
        "timing ({} threads): tables {:.2} s, identification {:.2} s, every push predicted by ours {:.2} s, by ours_ellipsoid and ours_identified {:.2} s",
        timing.threads, timing.tables_s, timing.identify_s, timing.predict_ours_s, timing.predict_other_models_s
    );
    let header = |t: &mut String, title: &str| {
        let _ = writeln!(t, "\n{title}\n| group | pushes | {} |", COLUMNS.join(" | "));
        let _ = writeln!(t, "|---|---|{}", "---|".repeat(COLUMNS.len()));
    };
    let line = |t: &mut String, name: &str, s: &BTreeMap<&str, Summary>| {
        let cells: Vec<String> = COLUMNS
            .iter()
            .map(|c| {
                let v = s[c];
                format!(
                    "{:.2} / {:.2} mm, {:.2} / {:.2}°",
                    v.position_mean_mm,
                    v.position_median_mm,
                    v.orientation_mean_deg,
                    v.orientation_median_deg
                )
            })
            .collect();
        let _ = writeln!(
            t,
            "| {name} | {} | {} |",
            s["ours"].pushes,
            cells.join(" | ")
        );
    };
    header(
        &mut text,
        "Held-out clean pushes (mean / median position error, mean / median orientation error):",
    );
    let mut groups: Vec<(String, String)> = identified.keys().cloned().collect();
    groups.sort_by(|a, b| (&a.1, &a.0).cmp(&(&b.1, &b.0)));
    for surface in ["abs", "plywood"] {
        for (shape, s) in groups.iter().filter(|g| g.1 == surface) {
            let rows = eval().filter(|p| &p.push.shape == shape && &p.push.surface == s);
            if rows.clone().count() > 0 {
                line(&mut text, &format!("{surface} {shape}"), &summaries(rows));
            }
        }
        let rows = eval().filter(|p| p.push.surface == surface);
        if rows.clone().count() > 0 {
            line(&mut text, &format!("{surface} (all)"), &summaries(rows));
        }
    }
    line(&mut text, "overall", &held_out);
    header(&mut text, "All clean pushes (the anchor's set):");
    line(&mut text, "overall", &all_clean);
    let _ = writeln!(
        text,
        "\nidentified (calibration: every fourth push of each log, clean only):\n| group | pushes | load share inner / middle / outer / corners | g_x | g_y | μ_f | mean error mm + deg, before → after |\n|---|---|---|---|---|---|---|"
    );
    for g in &groups {
        let id = &identified[g];
        let p = id.params;
        let sh = p.shares();
        let _ = writeln!(
            text,
            "| {} {} | {} | {:.3} / {:.3} / {:.3} / {:.3} | {:.3} | {:.3} | {:.3} | {:.2} → {:.2} |",
            g.1,
            g.0,
            id.calibration_pushes,
            sh[0],
            sh[1],
            sh[2],
            sh[3],
            p.gx,
            p.gy,
            p.mu_f,
            id.rms.0,
            id.rms.1
        );
    }
    let table_err = models
        .values()
        .map(|m| m.uniform.max_error())
        .fold(0.0, f64::max);
    let _ = writeln!(
        text,
        "\nlimit-surface tables: {TABLE_RESOLUTION} cells per cube face, largest interpolation error {table_err:.1e} μN; ours {}; step {} mm",
        if opts.exact { "exact (not tabulated)" } else { "tabulated" },
        opts.step * 1e3
    );
    print!("{text}");

    // summary.json: the evaluation pushes, every column on the same pushes.
    let keys = ["ours", "ours_identified", "ellipsoid", "poly4", "static"];
    let summary: BTreeMap<&str, Summary> = keys.iter().map(|k| (*k, held_out[k])).collect();
    std::fs::write(
        opts.out.join("summary.json"),
        serde_json::to_string_pretty(&summary)?,
    )?;

    // Report rows.
    let mut report = Report::default();
    let item = "Measured pushes";
    let full = opts.subset.is_none();
    let u = &all_clean["ours"];
    let ours_rows = [
        (
            "ours (uniform, exact): mean position error",
            ANCHOR_UNIFORM[0],
            u.position_mean_mm,
            "mm",
        ),
        (
            "ours (uniform, exact): median position error",
            ANCHOR_UNIFORM[1],
            u.position_median_mm,
            "mm",
        ),
        (
            "ours (uniform, exact): mean orientation error",
            ANCHOR_UNIFORM[2],
            u.orientation_mean_deg,
            "deg",
        ),
        (
            "ours (uniform, exact): median orientation error",
            ANCHOR_UNIFORM[3],
            u.orientation_median_deg,
            "deg",
        ),
    ];
    let anchor_note = "anchor: an independent computation of the same model (0.25 mm steps, exact support load) on the 10 215 clean pushes";
    for (q, a, o, unit) in ours_rows {
        if full {
            let tol = if unit == "mm" { 0.1 } else { 0.15 };
            report.matches(item, q, a, o, tol, unit, anchor_note);
        } else {
            report.row(
                Verdict::Differs,
                item,
                q,
                a,
                format!("{o:.3}"),
                unit,
                "subset run: the anchor is over all clean pushes",
            );
        }
    }
    let csv_rows: [(&str, [f64; 2], usize); 3] = [
        ("Zhou's ellipsoid (CSV)", ANCHOR_ELLIPSOID, 3),
        ("Zhou's poly4 (CSV)", ANCHOR_POLY4, 4),
        ("part does not move", ANCHOR_STATIC, 5),
    ];
    for (name, a, c) in csv_rows {
        let s = &all_clean[COLUMNS[c]];
        if full {
            report.matches(
                item,
                &format!("{name}: mean position error"),
                a[0],
                s.position_mean_mm,
                0.05 + 0.005 * a[0],
                "mm",
                "the same column and glitch rule as the anchor: checks our reading of the data",
            );
            report.matches(
                item,
                &format!("{name}: mean orientation error"),
                a[1],
                s.orientation_mean_deg,
                0.05 + 0.005 * a[1],
                "deg",
                "the same column and glitch rule as the anchor",
            );
        }
    }
    if full {
        report.matches_text(
            item,
            "clean pushes",
            &ANCHOR_CLEAN.to_string(),
            &clean().count().to_string(),
            &format!("glitch rule: start gap within ±{} mm", GLITCH_GAP * 1e3),
        );
    }
    for (key, id) in identified {
        let p = id.params;
        let sh = p.shares();
        report.row(
            Verdict::Fitted,
            item,
            &format!(
                "identified {} {}: load shares inner, middle, outer, corners; g_x, g_y, μ_f",
                key.1, key.0
            ),
            "",
            format!(
                "{:.3}, {:.3}, {:.3}, {:.3}; {:.3}, {:.3}, {:.3}",
                sh[0], sh[1], sh[2], sh[3], p.gx, p.gy, p.mu_f
            ),
            "",
            &format!(
                "Levenberg–Marquardt on {} clean calibration pushes",
                id.calibration_pushes
            ),
        );
    }
    for surface in ["abs", "plywood"] {
        let s = summaries(eval().filter(|p| p.push.surface == surface));
        let (i, z) = (&s["ours_identified"], &s["poly4"]);
        let better = i.position_mean_mm < z.position_mean_mm
            && i.orientation_mean_deg < z.orientation_mean_deg;
        report.row(
            if better {
                Verdict::Fitted
            } else {
                Verdict::Differs
            },
            item,
            &format!("{surface}: held-out mean error, identified vs poly4"),
            format!(
                "{:.3} mm / {:.3}°",
                z.position_mean_mm, z.orientation_mean_deg
            ),
            format!(
                "{:.3} mm / {:.3}°",
                i.position_mean_mm, i.orientation_mean_deg
            ),
            "mm / deg",
            if better {
                "ours identified is closer than poly4 in position and orientation"
            } else {
                "ours identified is not closer than poly4 in both position and orientation"
            },
        );
    }
    report.row(
        Verdict::Input,
        item,
        "pusher radius, friction",
        "",
        format!("{} m, {}", PUSHER_RADIUS, PUSHER_FRICTION),
        "",
        "the data's README (Zhou's evaluation)",
    );
    let mut md = String::from("# Measured pushes: report\n\nRegenerated by `cargo xtask measured-pushes`.\n\n| item | quantity | anchor | ours | unit | verdict | note |\n|---|---|---|---|---|---|---|\n");
    for r in &report.rows {
        let v = verdict_word(r.verdict, r.tolerance);
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {} | {} |",
            r.item, r.quantity, r.thesis, r.ours, r.unit, v, r.note
        );
    }
    md.push_str("\n```text\n");
    md.push_str(&text);
    md.push_str("```\n");
    std::fs::write(opts.out.join("report.md"), md)?;
    std::fs::write(
        opts.out.join("report.json"),
        serde_json::to_string_pretty(&report.rows)?,
    )?;
    std::fs::write(
        opts.out.join("timing.json"),
        serde_json::to_string_pretty(timing)?,
    )?;
    figure(opts, shapes, predicted)?;
    println!("wrote {}", opts.out.display());
    let mut failures = report.failures.clone();
    if let Some(path) = &opts.check {
        failures.extend(check(path, &summary)?);
    }
    if failures.is_empty() {
        Ok(())
    } else {
        Err(failures.join("; ").into())
    }
}

/// Compares a summary with the recorded one: an error that grows by more than 10 % fails.
fn check(path: &std::path::Path, now: &BTreeMap<&str, Summary>) -> DynResult<Vec<String>> {
    let text = std::fs::read_to_string(path)?;
    let recorded: serde_json::Value = serde_json::from_str(&text)?;
    let mut out = Vec::new();
    for (col, s) in now {
        let Some(r) = recorded.get(*col) else {
            continue;
        };
        for (k, v) in [
            ("position_mean_mm", s.position_mean_mm),
            ("position_median_mm", s.position_median_mm),
            ("orientation_mean_deg", s.orientation_mean_deg),
            ("orientation_median_deg", s.orientation_median_deg),
        ] {
            let Some(base) = r.get(k).and_then(|x| x.as_f64()) else {
                continue;
            };
            if !(v <= 1.1 * base) {
                out.push(format!(
                    "{col} {k}: {v:.4} exceeds the recorded {base:.4} by more than 10 %"
                ));
            }
        }
    }
    println!(
        "check against {}: {}",
        path.display(),
        if out.is_empty() { "ok" } else { "FAILED" }
    );
    Ok(out)
}

/// Error distributions side by side, and a few pushes drawn.
fn figure(
    opts: &Options,
    shapes: &BTreeMap<String, Shape>,
    predicted: &[Predicted],
) -> DynResult<()> {
    let path = opts.out.join("measured_pushes.svg");
    let root = SVGBackend::new(&path, (1200, 900)).into_drawing_area();
    root.fill(&WHITE)?;
    let (top, bottom) = root.split_vertically(450);
    let panels = top.split_evenly((1, 2));
    let eval: Vec<&Predicted> = predicted
        .iter()
        .filter(|p| p.clean && !p.push.calibration())
        .collect();
    let colours = [RED, MAGENTA, BLUE, GREEN, CYAN, BLACK];
    for (k, panel) in panels.iter().enumerate() {
        let (title, xmax) = if k == 0 {
            ("position error (mm), held-out clean pushes", 15.0)
        } else {
            ("orientation error (deg)", 20.0)
        };
        let mut chart = ChartBuilder::on(panel)
            .caption(title, ("sans-serif", 16))
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(45)
            .build_cartesian_2d(0.0..xmax, 0.0..1.0)?;
        chart
            .configure_mesh()
            .y_desc("fraction of pushes with a smaller error")
            .draw()?;
        for (c, name) in COLUMNS.iter().enumerate() {
            let mut e: Vec<f64> = eval
                .iter()
                .map(|p| {
                    let (a, b) = error(&p.poses[c], &p.push.end);
                    if k == 0 {
                        a
                    } else {
                        b
                    }
                })
                .collect();
            e.sort_by(f64::total_cmp);
            let n = e.len().max(1) as f64;
            // The empirical distribution, at most ~400 points drawn.
            let stride = (e.len() / 400).max(1);
            let pts: Vec<(f64, f64)> = e
                .iter()
                .enumerate()
                .filter(|(i, _)| i % stride == 0 || i + 1 == e.len())
                .map(|(i, v)| (v.min(xmax), (i + 1) as f64 / n))
                .collect();
            plot::labelled_line(&mut chart, pts, colours[c].stroke_width(2), *name)?;
        }
        plot::legend(&mut chart)?;
    }
    // A few pushes: start (grey), measured end (black), ours (red), identified (blue), poly4
    // (cyan, as above).
    let picks: Vec<&&Predicted> = ["rect1", "tri3", "ellip2", "hex"]
        .iter()
        .filter_map(|s| {
            eval.iter()
                .find(|p| p.push.shape == *s && p.push.surface == "abs")
        })
        .collect();
    let cells = bottom.split_evenly((1, picks.len().max(1)));
    for (cell, p) in cells.iter().zip(picks) {
        let shape = &shapes[&p.push.shape];
        let poses = [
            (p.push.start, RGBColor(160, 160, 160)),
            (p.push.end, BLACK),
            (p.poses[0], RED),
            (p.poses[2], BLUE),
            (p.poses[4], CYAN),
        ];
        let outlines: Vec<Vec<(f64, f64)>> = poses
            .iter()
            .map(|(q, _)| crate::figures::plot::outline_at(&shape.part, &shape.to_com(q), 64))
            .collect();
        let (mut x0, mut x1, mut y0, mut y1) = (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        );
        for o in &outlines {
            for &(x, y) in o {
                x0 = x0.min(x);
                x1 = x1.max(x);
                y0 = y0.min(y);
                y1 = y1.max(y);
            }
        }
        for q in &p.push.pusher {
            x0 = x0.min(q.x);
            x1 = x1.max(q.x);
            y0 = y0.min(q.y);
            y1 = y1.max(q.y);
        }
        let half = 0.5 * (x1 - x0).max(y1 - y0) + 0.01;
        let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
        let mut chart = ChartBuilder::on(cell)
            .caption(
                format!(
                    "{} {} #{}: grey start, black measured",
                    p.push.surface, p.push.shape, p.push.index
                ),
                ("sans-serif", 14),
            )
            .margin(8)
            .build_cartesian_2d(cx - half..cx + half, cy - half..cy + half)?;
        for (o, (_, colour)) in outlines.into_iter().zip(poses) {
            chart.draw_series(LineSeries::new(o, colour.stroke_width(2)))?;
        }
        let [a, b] = p.push.pusher;
        chart.draw_series(LineSeries::new(
            vec![(a.x, a.y), (b.x, b.y)],
            BLACK.stroke_width(1),
        ))?;
        chart.draw_series(std::iter::once(Circle::new((b.x, b.y), 4, BLACK.filled())))?;
    }
    root.present()?;
    Ok(())
}
