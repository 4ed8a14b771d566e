//! The chapter's plan drawings: a part's outlines, fingers, push arrows, reachable cone and
//! goals on one square panel with its legend, and for plans a second panel at the part's
//! scale.

use super::plot;
use crate::DynResult;
use graspless_geometry::Part;
use graspless_quasistatic_push::virtual_fence::FencePlan;
use nalgebra::Vector2;
use plotters::prelude::*;
use std::path::Path;

pub type Pt = (f64, f64);

/// One drawing: outlines (grey: start of each push, black: final), fingers at each push start,
/// push arrows, cone directions from an origin, goals; with `zoom` a second panel at the
/// scale of the part around the start and the goals (plans whose pushes run metres out).
#[derive(Default)]
pub struct Drawing {
    pub outlines: Vec<(Vec<Pt>, bool)>,
    pub fingers: Vec<Pt>,
    pub arrows: Vec<(Pt, Pt)>,
    pub cone: Option<(Pt, Vec<Pt>)>,
    pub goals: Vec<(Pt, String)>,
    pub path: Vec<Pt>,
    pub zoom: bool,
}

/// The centre and half-span of a square window around `points`, with a margin.
fn window(points: impl Iterator<Item = Pt>) -> Option<(Pt, f64)> {
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    let mut any = false;
    for p in points.filter(|p| p.0.is_finite() && p.1.is_finite()) {
        any = true;
        x0 = x0.min(p.0);
        x1 = x1.max(p.0);
        y0 = y0.min(p.1);
        y1 = y1.max(p.1);
    }
    any.then(|| {
        (
            (0.5 * (x0 + x1), 0.5 * (y0 + y1)),
            (x1 - x0).max(y1 - y0) * 0.55 + 0.02,
        )
    })
}

pub fn draw(file: &Path, title: &str, d: &Drawing) -> DynResult<()> {
    let whole = window(
        d.outlines
            .iter()
            .flat_map(|o| o.0.iter().copied())
            .chain(d.fingers.iter().copied())
            .chain(d.goals.iter().map(|g| g.0)),
    )
    .ok_or_else(|| format!("{title}: nothing to draw"))?;
    if d.zoom {
        // The part's scale: the first and last outlines and the goals.
        let near = window(
            d.outlines
                .first()
                .into_iter()
                .chain(d.outlines.last())
                .flat_map(|o| o.0.iter().copied())
                .chain(d.goals.iter().map(|g| g.0)),
        )
        .unwrap_or(whole);
        let root = SVGBackend::new(file, (1240, 640)).into_drawing_area();
        root.fill(&WHITE)?;
        let panels = root.split_evenly((1, 2));
        panel(&panels[0], title, d, whole)?;
        panel(&panels[1], "the same plan near its start and goal", d, near)?;
        root.present()?;
    } else {
        let root = SVGBackend::new(file, (640, 640)).into_drawing_area();
        root.fill(&WHITE)?;
        panel(&root, title, d, whole)?;
        root.present()?;
    }
    Ok(())
}

/// One panel of [`draw`] showing the square window `((cx, cy), span)`, with a legend of what
/// it shows.
fn panel(
    area: &DrawingArea<SVGBackend, plotters::coord::Shift>,
    title: &str,
    d: &Drawing,
    ((cx, cy), span): (Pt, f64),
) -> DynResult<()> {
    let mut chart = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 16))
        .margin(10)
        .x_label_area_size(35)
        .y_label_area_size(45)
        .build_cartesian_2d(cx - span..cx + span, cy - span..cy + span)?;
    chart
        .configure_mesh()
        .x_desc("X_w (m)")
        .y_desc("Y_w (m)")
        .draw()?;
    let grey = RGBColor(160, 160, 160);
    if let Some((o, dirs)) = &d.cone {
        for (k, v) in dirs.iter().enumerate() {
            let series = chart.draw_series(LineSeries::new(
                [*o, (o.0 + v.0 * 4.0 * span, o.1 + v.1 * 4.0 * span)],
                GREEN.stroke_width(1),
            ))?;
            if k == 0 {
                series.label("reachable cone (edges)").legend(|(x, y)| {
                    PathElement::new(vec![(x, y), (x + 16, y)], GREEN.stroke_width(1))
                });
            }
        }
    }
    let mut first_grey = true;
    for (o, last) in &d.outlines {
        let style = if *last {
            BLACK.stroke_width(2)
        } else {
            grey.stroke_width(1)
        };
        let series = chart.draw_series(LineSeries::new(o.clone(), style))?;
        if *last {
            series.label("part at the end").legend(|(x, y)| {
                PathElement::new(vec![(x, y), (x + 16, y)], BLACK.stroke_width(2))
            });
        } else if first_grey {
            first_grey = false;
            series
                .label("part before each push")
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], grey));
        }
    }
    if !d.path.is_empty() {
        chart
            .draw_series(LineSeries::new(d.path.clone(), RED.stroke_width(1)))?
            .label("centre of mass (referee)")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], RED));
    }
    for (k, (a, b)) in d.arrows.iter().enumerate() {
        let series = chart.draw_series(LineSeries::new([*a, *b], BLUE.stroke_width(1)))?;
        if k == 0 {
            series
                .label("finger travel")
                .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], BLUE));
        }
    }
    if !d.fingers.is_empty() {
        chart
            .draw_series(d.fingers.iter().map(|p| Circle::new(*p, 3, BLUE.filled())))?
            .label("fingers at each push start")
            .legend(|(x, y)| Circle::new((x + 8, y), 3, BLUE.filled()));
    }
    if !d.goals.is_empty() {
        chart
            .draw_series(
                d.goals
                    .iter()
                    .map(|g| Cross::new(g.0, 7, RED.stroke_width(2))),
            )?
            .label("goal of the centre of mass")
            .legend(|(x, y)| Cross::new((x + 8, y), 5, RED.stroke_width(2)));
        chart.draw_series(d.goals.iter().map(|(p, name)| {
            Text::new(
                name.clone(),
                (p.0 + 0.03 * span, p.1 + 0.03 * span),
                ("sans-serif", 13).into_font().color(&RED),
            )
        }))?;
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()?;
    Ok(())
}

pub fn pt(v: Vector2<f64>) -> Pt {
    (v.x, v.y)
}

/// The drawing of a plan: part before each push and at the end, fingers, push arrows.
pub fn plan_drawing(part: &Part, plan: &FencePlan) -> Drawing {
    let mut d = Drawing::default();
    let mut pose = plan.start;
    let sp = plan.spacing;
    for p in &plan.pushes {
        d.outlines.push((plot::outline_at(part, &pose, 3), false));
        let a1 = p.agent_pose.position();
        let a2 = p.agent_pose.transform_point(Vector2::new(sp.x_a2, sp.y_a2));
        let dir = p.agent_pose.rotate(Vector2::new(0.0, 1.0)) * p.distance;
        d.fingers.extend([pt(a1), pt(a2)]);
        d.arrows.push((pt(a1), pt(a1 + dir)));
        d.arrows.push((pt(a2), pt(a2 + dir)));
        pose = p.part_pose_after;
    }
    d.outlines.push((plot::outline_at(part, &pose, 3), true));
    d.goals.push(((plan.goal.x, plan.goal.y), String::new()));
    d.zoom = true;
    d
}
