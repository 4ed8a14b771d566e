//! The figures' plotting helpers, used by every chapter: a labelled line with its legend
//! entry, the legend box, axis bounds with a margin, a part's outline at a pose, and a time
//! series figure.

use crate::DynResult;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use std::path::Path;

/// A chart on an SVG with f64 axes, as every figure draws.
pub type Chart<'a, 'b> =
    ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// Draws `points` as a line in `style` with a legend entry `label` (a short stroke in the
/// same colour).
pub fn labelled_line<'b: 'a, 'a>(
    chart: &mut Chart<'a, 'b>,
    points: impl IntoIterator<Item = (f64, f64)>,
    style: ShapeStyle,
    label: impl Into<String>,
) -> DynResult<()> {
    let legend_style = ShapeStyle {
        stroke_width: style.stroke_width.max(1),
        ..style
    };
    chart
        .draw_series(LineSeries::new(points, style))?
        .label(label)
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], legend_style));
    Ok(())
}

/// Draws the legend of the labelled series: translucent white, black border.
pub fn legend<'b: 'a, 'a>(chart: &mut Chart<'a, 'b>) -> DynResult<()> {
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()?;
    Ok(())
}

/// The range of `values` widened by `pad` on each side (`(-1, 1)` for no finite value).
pub fn bounds(values: impl Iterator<Item = f64>, pad: f64) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(x), b.max(x))
        });
    if lo.is_finite() && hi.is_finite() {
        (lo - pad, hi + pad)
    } else {
        (-1.0, 1.0)
    }
}

/// The part's outline placed at `pose`, as a closed polyline (`n` samples plus the corners,
/// first point repeated at the end).
pub fn outline_at(
    part: &graspless_geometry::Part,
    pose: &graspless_core_types::Pose2,
    n: usize,
) -> Vec<(f64, f64)> {
    let mut pts: Vec<(f64, f64)> = part
        .outline(n)
        .iter()
        .map(|p| {
            let q = pose.transform_point(*p);
            (q.x, q.y)
        })
        .collect();
    if let Some(first) = pts.first().copied() {
        pts.push(first);
    }
    pts
}

/// Draws time series `(label, values)` against `t` into an SVG (series whose label says
/// "desired" thinner).
pub fn plot_series(
    path: &Path,
    title: &str,
    y_desc: &str,
    t: &[f64],
    series: &[(String, Vec<f64>)],
) -> DynResult<()> {
    let root = SVGBackend::new(path, (900, 420)).into_drawing_area();
    root.fill(&WHITE)?;
    let (lo, hi) = bounds(series.iter().flat_map(|(_, v)| v.iter().copied()), 0.0);
    let hi = if hi > lo { hi } else { lo + 1.0 };
    let pad = 0.05 * (hi - lo);
    let t_end = t.last().copied().unwrap_or(1.0);
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..t_end, (lo - pad)..(hi + pad))?;
    chart
        .configure_mesh()
        .x_desc("t (s)")
        .y_desc(y_desc)
        .draw()?;
    for (k, (label, v)) in series.iter().enumerate() {
        let colour = Palette99::pick(k).to_rgba();
        let width = if label.contains("desired") { 1 } else { 2 };
        labelled_line(
            &mut chart,
            t.iter().copied().zip(v.iter().copied()),
            colour.stroke_width(width),
            label.clone(),
        )?;
    }
    legend(&mut chart)?;
    root.present()?;
    Ok(())
}
