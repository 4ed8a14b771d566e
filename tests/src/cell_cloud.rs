//! The cell cloud of the independent references (`reference`, `quasi_static`): mass points
//! over a part built from [`Part::contains`] and [`Part::density_at`] only (and, for
//! [`CellCloud::clipped`], the references' own [`Outline`]).
//!
//! The square `[−R, R]²` around the part's centre of mass (R the part's radius) is cut into
//! `n × n` cells. A cell whose four corners and centre are all inside the part, with a
//! linear density over it, is one mass point at its centre; a cell that the boundary or a
//! density jump cuts is split into four, recursively, `depth` times. The last pieces are
//! kept if their centre is inside ([`CellCloud::new`]). [`CellCloud::clipped`] instead clips
//! a cell that the boundary cuts exactly to the outline polygon, one point of the clipped
//! area at the clipped centroid (split only where a density jump cuts it): area and centre
//! of mass exact for a uniform density, whatever the grid; [`CellCloud::clipped_cells`]
//! does the same on cells of a given side over the outline's bounding box. The cloud's own
//! mass, centre of mass and moment of inertia are used, not geometry's.

use crate::outline::Outline;
use graspless_geometry::Part;
use nalgebra::Vector2;

/// A cloud of mass points over a part, in the part's body frame.
#[derive(Debug, Clone)]
pub struct CellCloud {
    /// Positions relative to the cloud's own centre of mass (body axes, m).
    pub points: Vec<Vector2<f64>>,
    /// Masses (kg).
    pub masses: Vec<f64>,
    /// Areas of the cells the points stand for (m²).
    pub areas: Vec<f64>,
    /// Each cell's second moment of area about its point per unit area and axis (m²;
    /// `h²/12` for a square of side h).
    pub spreads: Vec<f64>,
    /// The cloud's centre of mass in the part's body frame (≈ 0).
    pub com: Vector2<f64>,
    /// Total mass (kg).
    pub mass: f64,
    /// The side of the largest piece's square, `√(max area)` (m).
    pub cell: f64,
    /// Moment of inertia about the cloud's centre of mass (kg·m²).
    pub inertia: f64,
    /// Whether the cloud resolves the part (always `true` from the constructors here, whose
    /// resolution the caller chose; the reference slider's default cloud clears it when the
    /// part would need more points than its cap). A slide on an unresolved cloud is not a
    /// reference.
    pub converged: bool,
}

impl CellCloud {
    /// `n × n` cells over the part's bounding square; a cell that the boundary or a density
    /// jump cuts is split in four, recursively, `depth` times (its smallest pieces are
    /// `2^depth` times finer), the last pieces kept if their centre is inside.
    pub fn new(part: &Part, n: usize, depth: u32) -> Self {
        let r = part.radius() * (1.0 + 1e-9);
        let h = 2.0 * r / n as f64;
        let lo = Vector2::new(-r, -r);
        let mut cells = Cells::default();
        for i in 0..n {
            for j in 0..n {
                let c0 = lo + Vector2::new(i as f64 * h, j as f64 * h);
                refine(part, None, c0, h, depth, &mut cells);
            }
        }
        Self::from_cells(cells)
    }

    /// Like [`CellCloud::new`], but a cell that the boundary cuts is clipped to `outline`
    /// (the part's own, not grown): one point of the clipped area (times the density there)
    /// at the clipped piece's centroid; only cells that a density jump cuts are split.
    pub fn clipped(part: &Part, outline: &Outline, n: usize, depth: u32) -> Self {
        let r = part.radius() * (1.0 + 1e-9);
        let h = 2.0 * r / n as f64;
        let lo = Vector2::new(-r, -r);
        let mut cells = Cells::default();
        let poly: Vec<Vector2<f64>> = (0..outline.len()).map(|k| outline.vertex(k)).collect();
        for i in 0..n {
            for j in 0..n {
                let c0 = lo + Vector2::new(i as f64 * h, j as f64 * h);
                refine(part, Some(&poly), c0, h, depth, &mut cells);
            }
        }
        Self::from_cells(cells)
    }

    /// Like [`CellCloud::clipped`], but on square cells of side `h` over the outline's
    /// bounding box (cells scaled to the part, not to its radius: a sliver gets as many
    /// points as a disk of its area). A cell wholly outside the outline (its centre farther
    /// than half its diagonal) is skipped without clipping.
    pub fn clipped_cells(part: &Part, outline: &Outline, h: f64, depth: u32) -> Self {
        let poly: Vec<Vector2<f64>> = (0..outline.len()).map(|k| outline.vertex(k)).collect();
        let half_diagonal = h * std::f64::consts::FRAC_1_SQRT_2;
        Self::clipped_grid(part, &poly, h, depth, |c| {
            outline.nearest(c).distance > half_diagonal
        })
    }

    fn clipped_grid(
        part: &Part,
        poly: &[Vector2<f64>],
        h: f64,
        depth: u32,
        outside: impl Fn(Vector2<f64>) -> bool,
    ) -> Self {
        let (lo, hi) = poly.iter().fold(
            (
                Vector2::repeat(f64::INFINITY),
                Vector2::repeat(f64::NEG_INFINITY),
            ),
            |(lo, hi), p| (lo.inf(p), hi.sup(p)),
        );
        let count = |a: f64, b: f64| ((b - a) / h).ceil().max(1.0) as usize;
        let (nx, ny) = (count(lo.x, hi.x), count(lo.y, hi.y));
        // The grid centred on the box.
        let lo = (lo + hi) / 2.0 - Vector2::new(nx as f64, ny as f64) * (h / 2.0);
        let mut cells = Cells::default();
        for i in 0..nx {
            for j in 0..ny {
                let c0 = lo + Vector2::new(i as f64 * h, j as f64 * h);
                if outside(c0 + Vector2::new(h / 2.0, h / 2.0)) {
                    continue;
                }
                refine(part, Some(poly), c0, h, depth, &mut cells);
            }
        }
        Self::from_cells(cells)
    }

    fn from_cells(cells: Cells) -> Self {
        let Cells {
            pts,
            ms,
            areas,
            spreads,
        } = cells;
        let mass: f64 = ms.iter().sum();
        let com = pts
            .iter()
            .zip(&ms)
            .fold(Vector2::zeros(), |a, (p, m)| a + p * *m)
            / mass;
        let points: Vec<Vector2<f64>> = pts.iter().map(|p| p - com).collect();
        let inertia = points
            .iter()
            .zip(&ms)
            .zip(&spreads)
            .map(|((p, m), sp)| m * (p.norm_squared() + 2.0 * sp))
            .sum();
        let cell = areas.iter().fold(0.0f64, |a, b| a.max(*b)).sqrt();
        Self {
            points,
            masses: ms,
            cell,
            areas,
            spreads,
            com,
            mass,
            inertia,
            converged: true,
        }
    }

    /// Support friction per unit μg on the cloud moving with `v` (COM velocity) and spin `w`,
    /// all in the cloud's axes: `(F, T, Σ m_i |v_i|)`.
    ///
    /// A piece whose point moves slower than `1.5 |w|` times the largest cell's side may
    /// hold the centre of rotation, about which the sliding direction turns through every
    /// angle: one point would give it the full force of its mass in an arbitrary direction
    /// (a point at the centre of a spinning disk pushes it by 6e-5 of μmg). Its friction is
    /// the mean over 4 × 4 points on a square of its own spread instead.
    pub fn friction(&self, v: Vector2<f64>, w: f64) -> (Vector2<f64>, f64, f64) {
        let mut f = Vector2::zeros();
        let mut t = 0.0;
        let mut p = 0.0;
        let mut add = |r: Vector2<f64>, m: f64| {
            let vi = Vector2::new(v.x - w * r.y, v.y + w * r.x);
            let n = vi.norm();
            if n > 0.0 {
                let fi = vi * (-m / n);
                f += fi;
                t += r.x * fi.y - r.y * fi.x;
                p += m * n;
            }
        };
        // (1.5: beyond the diagonal √2, off the lattice's distances.)
        let near = 1.5 * w.abs() * self.cell;
        for ((r, m), spread) in self.points.iter().zip(&self.masses).zip(&self.spreads) {
            let vi = Vector2::new(v.x - w * r.y, v.y + w * r.x);
            if vi.norm() >= near {
                add(*r, *m);
                continue;
            }
            let side = (12.0 * spread).sqrt();
            for a in 0..4 {
                for b in 0..4 {
                    let d =
                        Vector2::new(a as f64 + 0.5, b as f64 + 0.5) / 4.0 - Vector2::new(0.5, 0.5);
                    add(r + d * side, m / 16.0);
                }
            }
        }
        (f, t, p)
    }
}

#[derive(Default)]
struct Cells {
    pts: Vec<Vector2<f64>>,
    ms: Vec<f64>,
    areas: Vec<f64>,
    spreads: Vec<f64>,
}

impl Cells {
    /// A piece of area `area`, centroid `c` and area covariance `cov` as one mass point:
    /// mass `ρ(c) A`, at the mass centroid `c + cov ∇ρ / ρ(c)` — both exact for a density
    /// linear over the piece (the gradient by central differences of `density_at`, a
    /// hundredth of the piece's size apart).
    fn push_piece(&mut self, part: &Part, (area, c, cov): Piece) {
        let rho = part.density_at(c);
        let e = 1e-2 * (cov[0] + cov[1]).sqrt().max(1e-300);
        let grad = Vector2::new(
            part.density_at(c + Vector2::new(e, 0.0)) - part.density_at(c - Vector2::new(e, 0.0)),
            part.density_at(c + Vector2::new(0.0, e)) - part.density_at(c - Vector2::new(0.0, e)),
        ) / (2.0 * e);
        let shift = Vector2::new(
            cov[0] * grad.x + cov[2] * grad.y,
            cov[2] * grad.x + cov[1] * grad.y,
        ) / rho;
        self.pts.push(c + shift);
        self.ms.push(rho * area);
        self.areas.push(area);
        self.spreads.push((cov[0] + cov[1]) / 2.0);
    }
}

/// Adds the cell with lower-left corner `c0` and side `h` to the cloud: one point if it is
/// inside with a linear density (centre value = mean of the corners), else four sub-cells;
/// at the last level, the cell's centre if inside (no `outline`) or the cell clipped to
/// `outline`.
fn refine(
    part: &Part,
    outline: Option<&[Vector2<f64>]>,
    c0: Vector2<f64>,
    h: f64,
    depth: u32,
    cells: &mut Cells,
) {
    let centre = c0 + Vector2::new(h / 2.0, h / 2.0);
    let corners = [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0)]
        .map(|(a, b)| c0 + Vector2::new(a * h, b * h));
    let inside = corners.map(|c| part.contains(c));
    let all = inside.iter().all(|c| *c);
    let rho_c = part.density_at(centre);
    let mean = corners.iter().map(|c| part.density_at(*c)).sum::<f64>() / 4.0;
    let linear = (mean - rho_c).abs() <= 1e-12 * rho_c.abs();
    let any = inside.iter().any(|c| *c) || part.contains(centre);
    if outline.is_none() && !any {
        // (A vertex poking into a cell past none of its corners nor its centre is missed:
        // a sliver of area below the cell's.)
        return;
    }
    if all && linear {
        let s2 = h * h / 12.0;
        match outline {
            None => {
                cells.pts.push(centre);
                cells.ms.push(rho_c * h * h);
                cells.areas.push(h * h);
                cells.spreads.push(s2);
            }
            Some(_) => cells.push_piece(part, (h * h, centre, [s2, s2, 0.0])),
        }
        return;
    }
    if depth == 0 {
        match outline {
            None => {
                if part.contains(centre) {
                    cells.pts.push(centre);
                    cells.ms.push(rho_c * h * h);
                    cells.areas.push(h * h);
                    cells.spreads.push(h * h / 12.0);
                }
            }
            Some(poly) => {
                if let Some(piece) = clip_square(poly, c0, h) {
                    cells.push_piece(part, piece);
                }
            }
        }
        return;
    }
    if let (Some(poly), false) = (outline, linear) {
        // A straight density jump across the cell: split it there (exact for a step).
        if let Some(pieces) = split_at_jump(part, poly, c0, h) {
            for piece in pieces {
                cells.push_piece(part, piece);
            }
            return;
        }
    }
    if let (Some(poly), true) = (outline, linear) {
        // Clipping is exact: only a density jump needs a finer cell.
        if let Some(piece) = clip_square(poly, c0, h) {
            cells.push_piece(part, piece);
        }
        return;
    }
    let hh = h / 2.0;
    for (a, b) in [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0)] {
        refine(
            part,
            outline,
            c0 + Vector2::new(a * hh, b * hh),
            hh,
            depth - 1,
            cells,
        );
    }
}

/// A piece of a cell: area, centroid, covariance of its area about it (xx, yy, xy; m²).
type Piece = (f64, Vector2<f64>, [f64; 3]);

/// The convex polygon `poly` (counter-clockwise) clipped to the square `[c0, c0 + h]²`
/// (Sutherland–Hodgman): its area, centroid and spread, if it is not empty.
fn clip_square(poly: &[Vector2<f64>], c0: Vector2<f64>, h: f64) -> Option<Piece> {
    moments(&clip_to_square(poly, c0, h), c0, h)
}

/// `poly` clipped to the half-plane `n · (p − a) ≥ 0`.
fn clip_half(pts: &[Vector2<f64>], a: Vector2<f64>, n: Vector2<f64>) -> Vec<Vector2<f64>> {
    let mut out = Vec::with_capacity(pts.len() + 2);
    for k in 0..pts.len() {
        let (p, q) = (pts[k], pts[(k + 1) % pts.len()]);
        let (fp, fq) = (n.dot(&(p - a)), n.dot(&(q - a)));
        if fp >= 0.0 {
            out.push(p);
        }
        if (fp >= 0.0) != (fq >= 0.0) {
            out.push(p + (q - p) * (fp / (fp - fq)));
        }
    }
    out
}

fn clip_to_square(poly: &[Vector2<f64>], c0: Vector2<f64>, h: f64) -> Vec<Vector2<f64>> {
    let mut pts: Vec<Vector2<f64>> = poly.to_vec();
    let far = c0 + Vector2::new(h, h);
    for (a, n) in [
        (c0, Vector2::x()),
        (far, -Vector2::x()),
        (c0, Vector2::y()),
        (far, -Vector2::y()),
    ] {
        if pts.is_empty() {
            break;
        }
        pts = clip_half(&pts, a, n);
    }
    pts
}

/// Area, centroid and spread of a polygon (shoelace, about `c0` for accuracy).
fn moments(pts: &[Vector2<f64>], c0: Vector2<f64>, h: f64) -> Option<Piece> {
    if pts.len() < 3 {
        return None;
    }
    let (mut a2, mut cx, mut cy, mut iyy, mut ixx, mut ixy) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    for k in 0..pts.len() {
        let (p, q) = (pts[k] - c0, pts[(k + 1) % pts.len()] - c0);
        let w = p.x * q.y - q.x * p.y;
        a2 += w;
        cx += (p.x + q.x) * w;
        cy += (p.y + q.y) * w;
        iyy += (p.y * p.y + p.y * q.y + q.y * q.y) * w;
        ixx += (p.x * p.x + p.x * q.x + q.x * q.x) * w;
        ixy += (p.x * q.y + 2.0 * p.x * p.y + 2.0 * q.x * q.y + q.x * p.y) * w;
    }
    let area = a2 / 2.0;
    if area <= 1e-18 * h * h {
        return None;
    }
    let (mx, my) = (cx / (3.0 * a2), cy / (3.0 * a2));
    // ∫x² = Σ(…)w/12, ∫y² likewise, ∫xy = Σ(…)w/24; about the centroid, per unit area.
    let cov = [
        (ixx / 12.0 / area - mx * mx).max(0.0),
        (iyy / 12.0 / area - my * my).max(0.0),
        ixy / 24.0 / area - mx * my,
    ];
    Some((area, c0 + Vector2::new(mx, my), cov))
}

/// The cell `[c0, c0 + h]²` clipped to `poly` and split along a straight density jump that
/// crosses it: the jump is located on the two cell edges whose ends differ in density by
/// bisection of [`Part::density_at`]. `None` unless exactly two edges hold a jump.
fn split_at_jump(
    part: &Part,
    poly: &[Vector2<f64>],
    c0: Vector2<f64>,
    h: f64,
) -> Option<Vec<Piece>> {
    let corners = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]
        .map(|(a, b)| c0 + Vector2::new(a * h, b * h));
    let mut jumps = Vec::new();
    for k in 0..4 {
        let (a, b) = (corners[k], corners[(k + 1) % 4]);
        let (ra, rb) = (part.density_at(a), part.density_at(b));
        let mid = part.density_at((a + b) / 2.0);
        let scale = ra.abs().max(rb.abs());
        if (mid - (ra + rb) / 2.0).abs() <= 1e-9 * scale {
            continue; // linear along this edge: no jump on it
        }
        // Bisection on which end's value the density is nearer to.
        let (mut lo, mut hi) = (0.0, 1.0);
        for _ in 0..60 {
            let t = 0.5 * (lo + hi);
            let r = part.density_at(a + (b - a) * t);
            if (r - ra).abs() <= (r - rb).abs() {
                lo = t;
            } else {
                hi = t;
            }
        }
        jumps.push(a + (b - a) * (0.5 * (lo + hi)));
    }
    if jumps.len() != 2 || (jumps[1] - jumps[0]).norm() < 1e-9 * h {
        return None;
    }
    let cell = clip_to_square(poly, c0, h);
    let d = jumps[1] - jumps[0];
    let n = Vector2::new(-d.y, d.x);
    let pieces: Vec<Piece> = [n, -n]
        .iter()
        .filter_map(|m| moments(&clip_half(&cell, jumps[0], *m), c0, h))
        .collect();
    Some(pieces)
}
