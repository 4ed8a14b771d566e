//! Figures and report rows of thesis chapter 3 (the foundation's part: Fig. 3.14, the depth
//! function of the §3.6 triangle and its virtual edge) and the shared-geometry numbers
//! (the chapter 5 triangle's mass properties).

use super::plot;
use super::{Report, Verdict};
use crate::DynResult;
use graspless_geometry::contact::{depth_function, equilibria};
use graspless_geometry::{FingerSpacing, Part};
use plotters::prelude::*;
use std::path::Path;

/// The §3.6 triangle from the shared data folder.
pub fn ch3_triangle() -> DynResult<Part> {
    Ok(Part::from_file(graspless_thesis_data::data_path(
        "parts/ch3_triangle.json",
    ))?)
}

/// Draws Fig. 3.14 and the triangle with its virtual edge; adds the report rows.
pub fn run(out: &Path, report: &mut Report) -> DynResult<()> {
    let part = ch3_triangle()?;
    let spacing = FingerSpacing::new(0.06, 0.0)?;
    let samples = depth_function(part.boundary(), &spacing, 1440);
    let eq = equilibria(&part, &spacing);
    let main = eq
        .iter()
        .filter(|e| e.contact.pose.theta > 0.0)
        .min_by(|a, b| a.contact.depth.total_cmp(&b.contact.depth))
        .ok_or("no equilibrium with the AB-BC virtual edge")?;

    // Fig. 3.14: depth r_d against the orientation θ_o, complete pushes in blue.
    let path = out.join("fig3_14_depth_function.svg");
    {
        let root = SVGBackend::new(&path, (720, 480)).into_drawing_area();
        root.fill(&WHITE)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(
                "Fig. 3.14: depth function of the triangle (x_a2 = 0.06 m)",
                ("sans-serif", 18),
            )
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(-180.0..180.0, -0.02..0.03)?;
        chart
            .configure_mesh()
            .x_desc("θ_o (deg)")
            .y_desc("depth r_d (m)")
            .draw()?;
        let pts = |complete: bool| {
            samples
                .iter()
                .flatten()
                .filter(move |c| c.complete == complete)
                .map(|c| (c.pose.theta.to_degrees(), c.depth))
                .collect::<Vec<_>>()
        };
        chart
            .draw_series(
                pts(false)
                    .into_iter()
                    .map(|p| Circle::new(p, 1, RGBColor(180, 180, 180).filled())),
            )?
            .label("incomplete push")
            .legend(|(x, y)| Circle::new((x, y), 3, RGBColor(180, 180, 180).filled()));
        chart
            .draw_series(
                pts(true)
                    .into_iter()
                    .map(|p| Circle::new(p, 2, BLUE.filled())),
            )?
            .label("complete push (3.11)")
            .legend(|(x, y)| Circle::new((x, y), 3, BLUE.filled()));
        chart
            .draw_series(eq.iter().map(|e| {
                Cross::new(
                    (e.contact.pose.theta.to_degrees(), e.contact.depth),
                    6,
                    RED.stroke_width(2),
                )
            }))?
            .label("equilibrium (local minimum of depth)")
            .legend(|(x, y)| Cross::new((x, y), 4, RED.stroke_width(2)));
        plot::legend_at(&mut chart, SeriesLabelPosition::UpperLeft)?;
        root.present()?;
    }

    // The triangle at the equilibrium, in the agent frame, with fingers and virtual edge.
    let path = out.join("fig3_14_triangle_virtual_edge.svg");
    {
        let root = SVGBackend::new(&path, (520, 520)).into_drawing_area();
        root.fill(&WHITE)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(
                format!(
                    "Triangle at θ_o = {:.1}°, virtual edge PQ",
                    main.contact.pose.theta.to_degrees()
                ),
                ("sans-serif", 18),
            )
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(50)
            .build_cartesian_2d(-0.06..0.1, -0.04..0.12)?;
        chart
            .configure_mesh()
            .x_desc("X (m)")
            .y_desc("Y (m)")
            .draw()?;
        let pose = main.contact.pose;
        let outline = plot::outline_at(&part, &pose, 3);
        chart.draw_series(LineSeries::new(outline, BLACK.stroke_width(2)))?;
        let p = pose.transform_point(main.virtual_edge[0]);
        let q = pose.transform_point(main.virtual_edge[1]);
        plot::labelled_line(
            &mut chart,
            [(p.x, p.y), (q.x, q.y)],
            RED.stroke_width(2),
            "virtual edge",
        )?;
        chart.draw_series([(0.0, 0.0), (0.06, 0.0)].map(|a| Circle::new(a, 5, BLUE.filled())))?;
        chart.draw_series([Cross::new((pose.x, pose.y), 5, BLACK)])?;
        plot::legend(&mut chart)?;
        root.present()?;
    }

    let c = &main.contact;
    let others: Vec<String> = eq
        .iter()
        .filter(|e| !std::ptr::eq(*e, main))
        .map(|e| {
            format!(
                "{:.1}° (depth {:.4} m)",
                e.contact.pose.theta.to_degrees(),
                e.contact.depth
            )
        })
        .collect();
    report.matches(
        "Fig. 3.14",
        "equilibrium orientation θ_o",
        53.0,
        c.pose.theta.to_degrees(),
        0.5,
        "deg",
        &format!(
            "the text's 53° (printed to the degree); the caption's 57° is a misprint (ERRATA 6); part frame at B with x along BC; our depth minimum, golden-section refined. Other equilibria at x_a2 = 0.06 m (not discussed in the thesis): {}",
            if others.is_empty() { "none".to_string() } else { others.join("; ") }
        ),
    );
    report.matches(
        "Fig. 3.14",
        "x_e (width at equilibrium)",
        0.021,
        c.width,
        0.001,
        "m",
        "the thesis's 0.021 is ours (0.0217) truncated, not rounded: 1 mm tolerance",
    );
    report.row(
        Verdict::Differs,
        "Fig. 3.14",
        "y_e (depth at equilibrium)",
        "0.003",
        format!("{:.4}", c.depth),
        "m",
        "ours is the exact COM-to-chord distance, confirmed by a brute-force minimisation independent of the contact code (crates/geometry/tests/contact.rs); the thesis's value is likely read off its plot (docs/errata.md)",
    );

    Ok(())
}
