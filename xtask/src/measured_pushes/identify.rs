//! Identification: the support pressure and the pusher friction of each part on each
//! surface, fitted to the measured final poses of the calibration split (every fourth push
//! of each log, clean pushes only) and nothing else.
//!
//! The pressure is a positive mixture of region densities over the part's face plus a
//! gradient,
//!
//! ```text
//! p(r) = w_i 1[r ∈ ½ part] / 0.25 + w_m 1[r ∈ 0.8 part ∖ ½ part] / 0.39
//!      + w_o 1[r ∈ part ∖ 0.8 part] / 0.36 + w_c 1[r ∈ corners] / (n s²)
//!      + g_x x / R + g_y y / R
//! ```
//!
//! (body frame at the centre of mass, `R` the part's radius, `s part` the outline scaled by
//! `s` about the centre of mass, `corners` the `n` copies of the part scaled by `s = 0.15`
//! about its extreme points: a polygon's vertices, an ellipse's axis ends). The load shares
//! `w = softmax(u_i, 0, u_o, u_c)` (weighted by the rings' areas, so that `u = 0` is the
//! uniform pressure with 1 % on the corners) are positive and sum to one, so the mean stays
//! 1 and no bound stops the fit: load on the middle lowers the torsional friction (the part
//! turns more easily), load on the rim and the corners raises it, the gradient tilts it.
//! Its limit surface is the weighted sum of the exact tables of the basis regions (the
//! friction integral is linear in the pressure); the gradient keeps the pressure positive
//! (checked). With the pusher friction μ_f that makes six parameters, fitted by
//! Levenberg–Marquardt (forward differences, nalgebra's Cholesky for the normal equations,
//! a compass step when an iteration finds no descent) on the residuals `sqrt(0.05 + e)` of
//! each push's position error `e` (mm) and orientation error (deg): their sum of squares is
//! the sum of the errors, what the benchmark reports means of. The cost is rough (contact
//! modes switch between neighbouring parameters), so the fit runs from the uniform pressure
//! and from the best of four other starts, and keeps the better end.

use super::data::{start_gap, Push, Shape, GLITCH_GAP, PUSHER_FRICTION};
use super::predict::Predictor;
use super::{settings, TABLE_RESOLUTION};
use crate::DynResult;
use graspless_core_types::angle::wrap_pi;
use graspless_geometry::density::Region;
use graspless_quasistatic_push::pusher::{ExactLimitSurface, TabulatedLimitSurface};
use nalgebra::{DMatrix, DVector, Vector2};
use rayon::prelude::*;
use serde::Serialize;
use std::collections::BTreeMap;

/// Levenberg–Marquardt iterations per part and surface.
const ITERATIONS: usize = 10;

/// Number of fitted parameters.
const N: usize = 6;

/// The corner patches' size: copies of the part scaled by this about each extreme point.
const PATCH: f64 = 0.15;

/// The area shares of the three rings (½ part, 0.8 part minus ½ part, the part minus 0.8
/// part): a uniform pressure puts these shares of the load on them.
const RING_AREA: [f64; 3] = [0.25, 0.39, 0.36];

/// The other starting pressures tried (logits inner, outer, corners): load toward the
/// corners (about 35 % and 85 % on them), the rim, the middle.
const STARTS: [[f64; 3]; 4] = [
    [0.0, 0.0, 4.0],
    [-2.0, 0.0, 6.0],
    [-1.0, 1.0, 0.0],
    [1.5, -1.0, 0.0],
];

/// The corner patches' load share at the start (logit 0): small, nearly uniform.
const CORNER_START: f64 = 0.01;

/// The fitted parameters of one part on one surface.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Params {
    /// Logit of the inner ring's load share (the middle ring's logit is 0).
    pub u_inner: f64,
    /// Logit of the outer ring's load share.
    pub u_outer: f64,
    /// Logit of the corner patches' load share.
    pub u_corner: f64,
    /// Pressure gradient along the body x axis (per part radius, relative to the mean).
    pub gx: f64,
    /// Pressure gradient along the body y axis.
    pub gy: f64,
    /// Pusher–part friction μ_f.
    pub mu_f: f64,
}

impl Params {
    const START: Params = Params {
        u_inner: 0.0,
        u_outer: 0.0,
        u_corner: 0.0,
        gx: 0.0,
        gy: 0.0,
        mu_f: PUSHER_FRICTION,
    };
    fn to_vec(self) -> [f64; N] {
        [
            self.u_inner,
            self.u_outer,
            self.u_corner,
            self.gx,
            self.gy,
            self.mu_f,
        ]
    }
    fn from_vec(v: &[f64]) -> Self {
        Params {
            u_inner: v[0],
            u_outer: v[1],
            u_corner: v[2],
            gx: v[3],
            gy: v[4],
            mu_f: v[5],
        }
    }

    /// The load shares of the inner, middle and outer rings and of the corner patches
    /// (positive, summing to 1; the start is the uniform pressure plus 1 % on the corners).
    pub fn shares(&self) -> [f64; 4] {
        let w = [
            RING_AREA[0] * self.u_inner.exp(),
            RING_AREA[1],
            RING_AREA[2] * self.u_outer.exp(),
            CORNER_START * self.u_corner.exp(),
        ];
        let total: f64 = w.iter().sum();
        w.map(|v| v / total)
    }
}

/// The identified model of one part on one surface.
pub struct Identified {
    /// The fitted parameters.
    pub params: Params,
    /// The limit surface of the fitted pressure.
    pub surface: TabulatedLimitSurface,
    /// Calibration pushes used.
    pub calibration_pushes: usize,
    /// Mean position + orientation error (mm + deg) on the calibration pushes before and
    /// after the fit.
    pub rms: (f64, f64),
}

/// The basis tables of one shape (unit pressure on each region).
struct Basis {
    one: TabulatedLimitSurface,
    inner: TabulatedLimitSurface,
    rim: TabulatedLimitSurface,
    gx: TabulatedLimitSurface,
    gy: TabulatedLimitSurface,
    /// Unit pressure on the corner patches (all of them, one table).
    corners: TabulatedLimitSurface,
    /// Total area of the corner patches over the part's area.
    corner_share: f64,
    /// Outline points of the part (body frame, / R).
    outline: Vec<Vector2<f64>>,
}

impl Basis {
    fn new(shape: &Shape) -> DynResult<Self> {
        let part = &shape.part;
        let r = part.radius();
        let inner_part = shape.scaled(0.5)?;
        let rim_part = shape.scaled(0.8)?;
        let table = |regions: Vec<Region>| -> DynResult<TabulatedLimitSurface> {
            let exact = ExactLimitSurface::from_regions(part, regions, 1.0)?;
            Ok(TabulatedLimitSurface::new(&exact, TABLE_RESOLUTION)?)
        };
        let b = part.boundary().clone();
        let patch = shape.scaled(PATCH)?;
        let anchors = shape.extreme_points();
        // A copy of the part scaled by PATCH about an extreme point a lies inside the
        // (convex) part: a + s (part − a).
        let corner_regions: Vec<Region> = anchors
            .iter()
            .map(|a| {
                Region::new(
                    patch.boundary().translated((1.0 - PATCH) * a),
                    1.0,
                    Vector2::zeros(),
                )
            })
            .collect();
        let corner_share = anchors.len() as f64 * PATCH * PATCH;
        let unit = |g: Vector2<f64>| Region::new(b.clone(), 1.0, g / (2.0 * r));
        Ok(Self {
            one: table(vec![unit(Vector2::zeros())])?,
            inner: table(vec![Region::new(
                inner_part.boundary().clone(),
                1.0,
                Vector2::zeros(),
            )])?,
            rim: table(vec![Region::new(
                rim_part.boundary().clone(),
                1.0,
                Vector2::zeros(),
            )])?,
            gx: table(vec![unit(Vector2::x())])?,
            gy: table(vec![unit(Vector2::y())])?,
            corners: table(corner_regions)?,
            corner_share,
            outline: part.outline(128).iter().map(|p| p / r).collect(),
        })
    }

    /// A lower bound of the pressure of `p` over the part (relative to the mean of a
    /// uniform one): the least ring pressure (the corner patches only add) plus the least
    /// gradient term (linear: least on the outline).
    fn min_pressure(&self, p: &Params) -> f64 {
        let [a, b, c, _] = p.shares();
        let ring = (a / RING_AREA[0])
            .min(b / RING_AREA[1])
            .min(c / RING_AREA[2]);
        let lin = self
            .outline
            .iter()
            .map(|q| p.gx * q.x + p.gy * q.y)
            .fold(f64::INFINITY, f64::min);
        ring + lin
    }

    /// The limit surface of the pressure `p` (`None` when it is not positive).
    fn surface(&self, p: &Params) -> Option<TabulatedLimitSurface> {
        if !(self.min_pressure(p) > 0.02 && (0.0..=1.5).contains(&p.mu_f)) {
            return None;
        }
        let [a, b, c, d] = p.shares();
        // Ring pressures: a / 0.25 on ½ part, b / 0.39 on 0.8 part minus it, c / 0.36 on
        // the part minus 0.8 part; as unit tables: one, rim (0.8 part), inner (½ part).
        let (pa, pb, pc) = (a / RING_AREA[0], b / RING_AREA[1], c / RING_AREA[2]);
        TabulatedLimitSurface::combine(&[
            (pc - 2.0 * p.gx - 2.0 * p.gy, &self.one),
            (pb - pc, &self.rim),
            (pa - pb, &self.inner),
            (d / self.corner_share, &self.corners),
            (2.0 * p.gx, &self.gx),
            (2.0 * p.gy, &self.gy),
        ])
        .ok()
    }
}

/// Residuals `(Δx, Δy)` mm and `Δθ` deg of `pushes` under `p` (`None` if `p` is infeasible or
/// a simulation fails).
fn residuals(
    basis: &Basis,
    shape: &Shape,
    pushes: &[&Push],
    p: &Params,
    step: f64,
) -> Option<Vec<f64>> {
    let surface = basis.surface(p)?;
    let pred = Predictor::new(shape, &surface, p.mu_f, settings(step)).ok()?;
    let r: Option<Vec<[f64; 2]>> = pushes
        .par_iter()
        .map(|push| {
            let q = pred.predict(shape, push).ok()?;
            let e_pos = (q.position() - push.end.position()).norm() * 1e3;
            let e_rot = wrap_pi(q.theta - push.end.theta).abs().to_degrees();
            Some([(0.05 + e_pos).sqrt(), (0.05 + e_rot).sqrt()])
        })
        .collect();
    Some(r?.into_iter().flatten().collect())
}

/// Mean position + orientation error (mm + deg) from the residuals.
fn rms(r: &[f64]) -> f64 {
    r.iter().map(|v| v * v - 0.05).sum::<f64>() / (r.len() / 2).max(1) as f64
}

/// Fits one part on one surface.
fn identify(shape: &Shape, pushes: &[&Push], step: f64) -> DynResult<Identified> {
    let basis = Basis::new(shape)?;
    let start = Params::START;
    let eval = |x: &[f64; N]| residuals(&basis, shape, pushes, &Params::from_vec(x), step);
    let r0 = eval(&start.to_vec()).ok_or("the uniform model failed")?;
    let rms0 = rms(&r0);
    // The least-squares cost is rough (contact modes switch), so the fit runs from the
    // uniform pressure and from the best of a few others (load toward the corners, the rim
    // or the middle), and keeps the better end.
    let mut other: Option<([f64; N], Vec<f64>)> = None;
    for u in STARTS {
        let xs = [u[0], u[1], u[2], 0.0, 0.0, PUSHER_FRICTION];
        if let Some(rs) = eval(&xs) {
            if other.as_ref().is_none_or(|(_, r)| cost(&rs) < cost(r)) {
                other = Some((xs, rs));
            }
        }
    }
    let mut best = descend(&eval, start.to_vec(), r0);
    if let Some((xs, rs)) = other {
        let end = descend(&eval, xs, rs);
        if cost(&end.1) < cost(&best.1) {
            best = end;
        }
    }
    let (x, r) = best;
    let params = Params::from_vec(&x);
    let surface = basis
        .surface(&params)
        .ok_or("the fitted pressure is not positive")?;
    Ok(Identified {
        params,
        surface,
        calibration_pushes: pushes.len(),
        rms: (rms0, rms(&r)),
    })
}

/// The sum of squared residuals.
fn cost(r: &[f64]) -> f64 {
    r.iter().map(|v| v * v).sum()
}

/// Levenberg–Marquardt from `x` (residuals `r`), with a compass step when an iteration
/// finds no descent (the forward-difference Jacobian of a rough cost can mislead).
fn descend(
    eval: &impl Fn(&[f64; N]) -> Option<Vec<f64>>,
    mut x: [f64; N],
    mut r: Vec<f64>,
) -> ([f64; N], Vec<f64>) {
    let mut lambda = 1e-2;
    let steps = [0.05, 0.05, 0.05, 0.02, 0.02, 0.02];
    for _ in 0..ITERATIONS {
        // Forward-difference Jacobian.
        let mut jac = DMatrix::zeros(r.len(), N);
        for c in 0..N {
            let mut xp = x;
            xp[c] += steps[c];
            let rp = eval(&xp).or_else(|| {
                xp[c] = x[c] - steps[c];
                eval(&xp).map(|rm| {
                    // Backward difference: flip the sign through the difference below.
                    rm.iter().zip(&r).map(|(a, b)| 2.0 * b - a).collect()
                })
            });
            let Some(rp) = rp else { continue };
            for (i, (a, b)) in rp.iter().zip(&r).enumerate() {
                jac[(i, c)] = (a - b) / steps[c];
            }
        }
        let rv = DVector::from_column_slice(&r);
        let jtj = jac.transpose() * &jac;
        let jtr = jac.transpose() * &rv;
        let now = cost(&r);
        let mut improved = false;
        for _ in 0..8 {
            let mut a = jtj.clone();
            for d in 0..N {
                a[(d, d)] += lambda * jtj[(d, d)].max(1e-9);
            }
            let Some(ch) = a.cholesky() else {
                lambda *= 4.0;
                continue;
            };
            let dx = ch.solve(&(-&jtr));
            let mut xn = x;
            for d in 0..N {
                xn[d] += dx[d];
            }
            if let Some(rn) = eval(&xn) {
                if cost(&rn) < now {
                    (x, r) = (xn, rn);
                    lambda = (lambda / 3.0).max(1e-6);
                    improved = true;
                    break;
                }
            }
            lambda *= 4.0;
        }
        if !improved {
            // Compass: the best of ±5 difference steps along each parameter.
            let mut found: Option<([f64; N], Vec<f64>)> = None;
            for c in 0..N {
                for sign in [1.0, -1.0] {
                    let mut xn = x;
                    xn[c] += sign * 5.0 * steps[c];
                    if let Some(rn) = eval(&xn) {
                        let bar = found.as_ref().map_or(now, |(_, f)| cost(f));
                        if cost(&rn) < bar {
                            found = Some((xn, rn));
                        }
                    }
                }
            }
            match found {
                Some(f) => (x, r) = f,
                None => break,
            }
        }
    }
    (x, r)
}

/// Fits every (shape, surface) on its clean calibration pushes (the first `cap` of them,
/// if given).
pub fn identify_all(
    shapes: &BTreeMap<String, Shape>,
    pushes: &[Push],
    cap: Option<usize>,
    step: f64,
) -> DynResult<BTreeMap<(String, String), Identified>> {
    let mut groups: BTreeMap<(String, String), Vec<&Push>> = BTreeMap::new();
    for p in pushes {
        let shape = &shapes[&p.shape];
        let group = groups
            .entry((p.shape.clone(), p.surface.clone()))
            .or_default();
        if p.calibration()
            && start_gap(shape, p).abs() <= GLITCH_GAP
            && cap.is_none_or(|c| group.len() < c)
        {
            group.push(p);
        }
    }
    let fitted: Vec<_> = groups
        .into_par_iter()
        .map(|(key, group)| {
            let shape = &shapes[&key.0];
            let id = if group.len() >= 8 {
                identify(shape, &group, step)
            } else {
                // Too few calibration pushes (a small subset): the uniform model.
                identify_none(shape)
            };
            (key, id.map_err(|e| e.to_string()))
        })
        .collect();
    let mut out = BTreeMap::new();
    for (key, id) in fitted {
        out.insert(key, id?);
    }
    Ok(out)
}

fn identify_none(shape: &Shape) -> DynResult<Identified> {
    let basis = Basis::new(shape)?;
    Ok(Identified {
        params: Params::START,
        surface: basis.surface(&Params::START).ok_or("uniform")?,
        calibration_pushes: 0,
        rms: (f64::NAN, f64::NAN),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use graspless_core_types::Twist2;
    use graspless_quasistatic_push::pusher::LimitSurface;

    fn rectangle() -> Shape {
        let v = vec![
            [-0.045, -0.056],
            [0.045, -0.056],
            [0.045, 0.056],
            [-0.045, 0.056],
        ];
        let part = graspless_geometry::Part::polygon(&v, 1.0).unwrap();
        Shape {
            com: part.com(),
            part,
            ellipse: None,
            polygon: Some(v),
        }
    }

    /// The shares are positive and sum to one for any logits; zero logits are the uniform
    /// pressure with 1 % on the corners.
    #[test]
    fn shares_are_a_partition() {
        let s = Params::START.shares();
        assert!((s[0] - 0.25 / 1.01).abs() < 1e-12 && (s[3] - 0.01 / 1.01).abs() < 1e-12);
        for u in [[-40.0, 3.0, 9.0], [30.0, -30.0, 0.0], [0.0, 0.0, -700.0]] {
            let p = Params::from_vec(&[u[0], u[1], u[2], 0.0, 0.0, 0.2]);
            let s = p.shares();
            assert!(s.iter().all(|v| *v >= 0.0), "{s:?}");
            assert!((s.iter().sum::<f64>() - 1.0).abs() < 1e-12, "{s:?}");
        }
    }

    /// The ring algebra: shares equal to the rings' areas and none on the corners give
    /// the uniform pressure's limit surface; load on the corners raises the torsional
    /// friction of a pure spin, load on the middle lowers it.
    #[test]
    fn ring_and_corner_pressures() {
        let shape = rectangle();
        let basis = Basis::new(&shape).unwrap();
        let uniform = Params::from_vec(&[0.0, 0.0, -700.0, 0.0, 0.0, 0.2]);
        let u = basis.surface(&uniform).unwrap();
        for xi in [
            Twist2::new(0.1, 0.0, 0.0),
            Twist2::new(0.01, -0.02, 0.7),
            Twist2::new(0.0, 0.0, 1.0),
        ] {
            let (a, b) = (u.load(&xi), basis.one.load(&xi));
            assert!((a - b).force().norm() < 1e-9 && (a.torque - b.torque).abs() < 1e-9);
        }
        let spin = Twist2::new(0.0, 0.0, 1.0);
        let torque = |p: &Params| basis.surface(p).unwrap().load(&spin).torque.abs();
        let corners = Params::from_vec(&[0.0, 0.0, 6.0, 0.0, 0.0, 0.2]);
        let middle = Params::from_vec(&[3.0, 0.0, -700.0, 0.0, 0.0, 0.2]);
        assert!(torque(&corners) > 1.2 * torque(&uniform));
        assert!(torque(&middle) < 0.8 * torque(&uniform));
        // A gradient that makes the pressure negative somewhere is refused.
        let steep = Params::from_vec(&[0.0, 0.0, 0.0, 3.0, 0.0, 0.2]);
        assert!(basis.surface(&steep).is_none());
    }
}
