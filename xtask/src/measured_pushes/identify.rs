//! Identification: the support pressure and the pusher friction of each part on each
//! surface, fitted to the measured final poses of the calibration split (every fourth push
//! of each log, clean pushes only) and nothing else.
//!
//! The pressure is a low-order field over the part's face,
//!
//! ```text
//! p(r) = 1 − k_c − k_r + 4 k_c · 1[r ∈ ½ part] + (k_r / 0.64) · 1[r ∈ 0.8 part]
//!        + g_x x / R + g_y y / R
//! ```
//!
//! (body frame at the centre of mass, `R` the part's radius, `s part` the outline scaled by
//! `s` about the centre of mass; the mean stays 1): `k_c > 0` concentrates the load on the
//! middle of the face (less torsional friction: the part turns more easily), `k_r < 0`
//! moves it to the rim (more torsional friction), and the gradient tilts it. Its limit
//! surface is the weighted sum of the exact tables of the five basis fields (the friction
//! integral is linear in the pressure). With the pusher friction μ_f that makes five
//! parameters, fitted by Levenberg–Marquardt (forward differences, nalgebra's Cholesky for
//! the normal equations) on the residuals `sqrt(0.05 + e)` of each push's position error
//! `e` (mm) and orientation error (deg): their sum of squares is the sum of the errors,
//! what the benchmark reports means of.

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
const ITERATIONS: usize = 8;

/// Number of fitted parameters.
const N: usize = 5;

/// The fitted parameters of one part on one surface.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Params {
    /// Centre concentration k_c (0: uniform).
    pub k: f64,
    /// Rim concentration k_r (negative: toward the rim).
    pub kr: f64,
    /// Pressure gradient along the body x axis (per part radius, relative to the mean).
    pub gx: f64,
    /// Pressure gradient along the body y axis.
    pub gy: f64,
    /// Pusher–part friction μ_f.
    pub mu_f: f64,
}

impl Params {
    const START: Params = Params {
        k: 0.0,
        kr: 0.0,
        gx: 0.0,
        gy: 0.0,
        mu_f: PUSHER_FRICTION,
    };
    fn to_vec(self) -> [f64; N] {
        [self.k, self.kr, self.gx, self.gy, self.mu_f]
    }
    fn from_vec(v: &[f64]) -> Self {
        Params {
            k: v[0],
            kr: v[1],
            gx: v[2],
            gy: v[3],
            mu_f: v[4],
        }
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

/// The basis tables of one shape.
struct Basis {
    one: TabulatedLimitSurface,
    inner: TabulatedLimitSurface,
    rim: TabulatedLimitSurface,
    gx: TabulatedLimitSurface,
    gy: TabulatedLimitSurface,
    /// Outline points of the part and of its inner half (body frame, / R).
    outline: Vec<Vector2<f64>>,
    inner_outline: Vec<Vector2<f64>>,
    rim_outline: Vec<Vector2<f64>>,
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
            outline: part.outline(128).iter().map(|p| p / r).collect(),
            inner_outline: inner_part.outline(128).iter().map(|p| p / r).collect(),
            rim_outline: rim_part.outline(128).iter().map(|p| p / r).collect(),
        })
    }

    /// The smallest pressure of `p` over the part (relative to the mean of a uniform one).
    fn min_pressure(&self, p: &Params) -> f64 {
        let lin = |q: &Vector2<f64>| p.gx * q.x + p.gy * q.y;
        let base = 1.0 - p.k - p.kr;
        let min_over = |pts: &[Vector2<f64>], v: f64| {
            pts.iter().map(|q| v + lin(q)).fold(f64::INFINITY, f64::min)
        };
        // The field is linear on each ring: its minimum is on a ring's outline.
        let rim = p.kr / 0.64;
        min_over(&self.outline, base)
            .min(min_over(&self.rim_outline, base + rim))
            .min(min_over(&self.inner_outline, base + rim))
            .min(min_over(&self.inner_outline, base + rim + 4.0 * p.k))
    }

    /// The limit surface of the pressure `p` (`None` when it is not positive).
    fn surface(&self, p: &Params) -> Option<TabulatedLimitSurface> {
        if !(self.min_pressure(p) > 0.05 && (0.0..=1.5).contains(&p.mu_f)) {
            return None;
        }
        TabulatedLimitSurface::combine(&[
            (1.0 - p.k - p.kr - 2.0 * p.gx - 2.0 * p.gy, &self.one),
            (4.0 * p.k, &self.inner),
            (p.kr / 0.64, &self.rim),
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
    let mut x = start.to_vec();
    let mut r = residuals(&basis, shape, pushes, &start, step).ok_or("the uniform model failed")?;
    let rms0 = rms(&r);
    let mut lambda = 1e-2;
    let steps = [0.02; N];
    for _ in 0..ITERATIONS {
        // Forward-difference Jacobian.
        let mut jac = DMatrix::zeros(r.len(), N);
        for c in 0..N {
            let mut xp = x;
            xp[c] += steps[c];
            let rp = residuals(&basis, shape, pushes, &Params::from_vec(&xp), step).or_else(|| {
                xp[c] = x[c] - steps[c];
                residuals(&basis, shape, pushes, &Params::from_vec(&xp), step).map(|rm| {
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
        let cost = rv.norm_squared();
        let mut improved = false;
        for _ in 0..6 {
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
            if let Some(rn) = residuals(&basis, shape, pushes, &Params::from_vec(&xn), step) {
                if DVector::from_column_slice(&rn).norm_squared() < cost {
                    x = xn;
                    r = rn;
                    lambda = (lambda / 3.0).max(1e-6);
                    improved = true;
                    break;
                }
            }
            lambda *= 4.0;
        }
        if !improved {
            break;
        }
    }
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
