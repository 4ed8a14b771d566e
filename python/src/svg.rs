//! Notebook pictures (`_repr_svg_`): part outlines at poses and paths, in world
//! coordinates (y up), scaled to fit a fixed-width SVG.

use graspless_core_types::Pose2;
use graspless_geometry::Part;
use nalgebra::Vector2;
use std::fmt::Write;

/// Points per part outline in a picture.
const OUTLINE_POINTS: usize = 96;
/// Width of every picture (px).
const WIDTH_PX: f64 = 420.0;

/// A picture being drawn.
#[derive(Debug, Default)]
pub struct Picture {
    shapes: Vec<String>,
    markers: Vec<([f64; 2], &'static str)>,
    min: [f64; 2],
    max: [f64; 2],
    empty: bool,
}

fn fmt_points(points: &[[f64; 2]]) -> String {
    let mut s = String::with_capacity(points.len() * 24);
    for p in points {
        let _ = write!(s, "{:.6},{:.6} ", p[0], p[1]);
    }
    s
}

impl Picture {
    /// An empty picture.
    pub fn new() -> Self {
        Self {
            shapes: Vec::new(),
            markers: Vec::new(),
            min: [f64::INFINITY; 2],
            max: [f64::NEG_INFINITY; 2],
            empty: true,
        }
    }

    fn extend(&mut self, points: &[[f64; 2]]) {
        for p in points
            .iter()
            .filter(|p| p[0].is_finite() && p[1].is_finite())
        {
            self.empty = false;
            for ((lo, hi), v) in self.min.iter_mut().zip(self.max.iter_mut()).zip(p) {
                *lo = lo.min(*v);
                *hi = hi.max(*v);
            }
        }
    }

    /// `part`'s outline at `pose` (world frame).
    pub fn part(&mut self, part: &Part, pose: &Pose2, stroke: &str, fill: &str, opacity: f64) {
        let points: Vec<[f64; 2]> = part
            .outline(OUTLINE_POINTS)
            .into_iter()
            .map(|p| {
                let w = pose.transform_point(p);
                [w.x, w.y]
            })
            .collect();
        self.extend(&points);
        self.shapes.push(format!(
            r#"<polygon points="{}" stroke="{stroke}" fill="{fill}" fill-opacity="{opacity}" stroke-width="{{SW12}}"/>"#,
            fmt_points(&points)
        ));
        // The centre of mass and the part's own x axis.
        let axis = pose.transform_point(Vector2::new(0.3 * part.radius(), 0.0));
        let line = [[pose.x, pose.y], [axis.x, axis.y]];
        self.shapes.push(format!(
            r#"<polyline points="{}" stroke="{stroke}" fill="none" stroke-width="{{SW10}}"/>"#,
            fmt_points(&line)
        ));
    }

    /// A path (world frame).
    pub fn path(&mut self, points: &[[f64; 2]], stroke: &str, dashed: bool) {
        if points.is_empty() {
            return;
        }
        self.extend(points);
        let dash = if dashed {
            r#" stroke-dasharray="{DASH}""#
        } else {
            ""
        };
        self.shapes.push(format!(
            r#"<polyline points="{}" stroke="{stroke}" fill="none" stroke-width="{{SW15}}"{dash}/>"#,
            fmt_points(points)
        ));
    }

    /// A marker at `p` (world frame).
    pub fn marker(&mut self, p: [f64; 2], colour: &'static str) {
        self.extend(&[p]);
        self.markers.push((p, colour));
    }

    /// The SVG document, with `title` in its top-left corner.
    pub fn finish(&self, title: &str) -> String {
        let (min, max) = if self.empty {
            ([-1.0, -1.0], [1.0, 1.0])
        } else {
            (self.min, self.max)
        };
        let span = (max[0] - min[0]).max(max[1] - min[1]).max(1e-9);
        let pad = 0.08 * span;
        let (x0, y0) = (min[0] - pad, min[1] - pad);
        let (w, h) = (max[0] - min[0] + 2.0 * pad, max[1] - min[1] + 2.0 * pad);
        let height_px = (WIDTH_PX * h / w).clamp(80.0, 2.0 * WIDTH_PX);
        let mut out = String::new();
        let _ = write!(
            out,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{WIDTH_PX}" height="{height_px:.0}" viewBox="{:.6} {:.6} {:.6} {:.6}" preserveAspectRatio="xMidYMid meet">"#,
            x0,
            -(y0 + h),
            w,
            h
        );
        // World y up: flip about y = 0.
        out.push_str(r#"<g transform="scale(1,-1)">"#);
        // Stroke widths in world units (not `vector-effect`, which some renderers ignore):
        // one pixel is the larger of the two axes' world-per-pixel scales ("meet").
        let px = (w / WIDTH_PX).max(h / height_px);
        let (sw10, sw12, sw15) = (
            format!("{:.6}", px),
            format!("{:.6}", 1.2 * px),
            format!("{:.6}", 1.5 * px),
        );
        let dash = format!("{:.6} {:.6}", 4.0 * px, 3.0 * px);
        for s in &self.shapes {
            out.push_str(
                &s.replace("{SW10}", &sw10)
                    .replace("{SW12}", &sw12)
                    .replace("{SW15}", &sw15)
                    .replace("{DASH}", &dash),
            );
        }
        for (p, colour) in &self.markers {
            let _ = write!(
                out,
                r#"<circle cx="{:.6}" cy="{:.6}" r="{:.6}" fill="{colour}"/>"#,
                p[0],
                p[1],
                5.0 * px
            );
        }
        out.push_str("</g>");
        let _ = write!(
            out,
            r##"<text x="{:.6}" y="{:.6}" font-size="{:.6}" font-family="sans-serif" fill="#333">{}</text>"##,
            x0 + 4.0 * px,
            -(y0 + h) + 16.0 * px,
            13.0 * px,
            escape(title)
        );
        out.push_str("</svg>");
        out
    }
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}
