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

/// Draws the legend of the labelled series: translucent white, black border, at the middle
/// of the right edge.
pub fn legend<'b: 'a, 'a>(chart: &mut Chart<'a, 'b>) -> DynResult<()> {
    legend_at(chart, SeriesLabelPosition::MiddleRight)
}

/// [`legend`] at `position` (where it hides nothing the figure is about).
pub fn legend_at<'b: 'a, 'a>(
    chart: &mut Chart<'a, 'b>,
    position: SeriesLabelPosition,
) -> DynResult<()> {
    chart
        .configure_series_labels()
        .position(position)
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
    plot_series_clipped(path, title, y_desc, t, series, None)
}

/// [`plot_series`] with the value axis scaled to the samples from `t ≥ from` on (`Some`):
/// an initial transient beyond that range is drawn clipped at the axis's edge and its peak
/// named on the figure, so that it does not flatten the rest.
pub fn plot_series_clipped(
    path: &Path,
    title: &str,
    y_desc: &str,
    t: &[f64],
    series: &[(String, Vec<f64>)],
    from: Option<f64>,
) -> DynResult<()> {
    let root = SVGBackend::new(path, (900, 420)).into_drawing_area();
    root.fill(&WHITE)?;
    let t0 = from.unwrap_or(f64::NEG_INFINITY);
    let scaled = series.iter().flat_map(|(_, v)| {
        t.iter()
            .zip(v)
            .filter(move |(ti, _)| **ti >= t0)
            .map(|(_, x)| *x)
    });
    let (lo, hi) = bounds(scaled, 0.0);
    let hi = if hi > lo { hi } else { lo + 1.0 };
    let pad = 0.05 * (hi - lo);
    // The largest |value| outside the axis, with its series and time.
    let off_scale = series
        .iter()
        .flat_map(|(label, v)| t.iter().zip(v).map(move |(ti, x)| (label, *ti, *x)))
        .filter(|(_, _, x)| *x > hi + pad || *x < lo - pad)
        .max_by(|a, b| a.2.abs().total_cmp(&b.2.abs()));
    // Head room for the note on the clipped peak, above the data.
    let room = if off_scale.is_some() { 3.0 * pad } else { 0.0 };
    let (y0, y1) = (lo - pad, hi + pad + room);
    let t_end = t.last().copied().unwrap_or(1.0);
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..t_end, y0..y1)?;
    chart
        .configure_mesh()
        .x_desc("t (s)")
        .y_desc(y_desc)
        .draw()?;
    // A "… desired" series takes the colour of the series it is the reference of, dashed
    // and thin, so that each pair reads as one colour.
    let mut colours: Vec<(&str, RGBAColor)> = Vec::new();
    for (label, v) in series {
        let points = t.iter().copied().zip(v.iter().map(|x| x.clamp(y0, y1)));
        let base = label.strip_suffix(" desired");
        match base.and_then(|b| colours.iter().find(|(l, _)| *l == b).map(|c| c.1)) {
            Some(colour) => {
                let style = colour.stroke_width(1);
                chart
                    .draw_series(DashedLineSeries::new(points, 5, 3, style))?
                    .label(label.clone())
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 6, y)], style));
            }
            None => {
                let colour = Palette99::pick(colours.len()).to_rgba();
                colours.push((label, colour));
                labelled_line(&mut chart, points, colour.stroke_width(2), label.clone())?;
            }
        }
    }
    if let Some((label, ti, x)) = off_scale {
        // The unit from the axis's description, "F_n (N)" -> "N", unless the series's label
        // names its own ("ū₁ (N)").
        let unit = y_desc
            .rsplit_once('(')
            .and_then(|(_, u)| u.strip_suffix(')'))
            .filter(|_| !label.contains('('))
            .unwrap_or("");
        let note = format!(
            "axis clipped to the values from t = {t0} s on: {label} peaks at {x:.0} {unit} at t = {ti:.3} s (drawn at the top edge)"
        );
        let at = (0.02 * t_end, y1 - 0.25 * room);
        chart.draw_series(std::iter::once(Text::new(
            note,
            at,
            ("sans-serif", 14).into_font().color(&BLACK),
        )))?;
    }
    legend(&mut chart)?;
    root.present()?;
    Ok(())
}
