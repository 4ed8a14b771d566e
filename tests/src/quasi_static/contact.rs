//! Contacts of point fingers with the (grown) outline, their modes, and each mode's
//! equations and sign conditions.
//!
//! A finger touching a run of facets is a *face* contact: inward normal `n`, tangent
//! `t = J n`, contact point `p` on the part. Its modes: `Normal` (frictionless: normal force
//! λ ≥ 0), `Stick` (no slip; `|λ_t| ≤ μ λ_n`), `Slide(s)` (force `λ (n + s μ t)`, the part
//! slipping along `−s t` relative to the finger), `Separate` (no force, the gap opening).
//! A point finger at a corner `V` (inward normals `n₋`, `n₊` of the facets before and after
//! it) is `Pinned` (no relative motion; the force anywhere in the cone from `n₋` to `n₊`
//! widened by the friction angle on each side), `Edge(side)` (sliding onto that facet,
//! the friction dragging the part the way the finger moves), or `Separate` (the finger
//! leaving to either facet's outer side). Velocity rows carry a Baumgarte term `−gap/τ` that
//! holds a touching finger on the outline against integration drift.

use super::power::System;
use crate::outline::{Outline, Run};
use nalgebra::{Vector2, Vector3};
use std::f64::consts::PI;

type V2 = Vector2<f64>;
type V3 = Vector3<f64>;

/// Relaxation length of the Baumgarte term (m of finger travel): twice the largest step,
/// so that RK4 damps it (`h/τ ≤ ½`).
pub(crate) const TAU: f64 = 1e-2;

/// Where a touching finger meets the part.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Feature {
    /// Along a run of facets.
    Run(Run),
    /// At a corner vertex (point fingers only).
    Corner(usize),
}

/// A contact mode (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Mode {
    Separate,
    Normal,
    Stick,
    Slide(f64),
    Pinned,
    /// Sliding from the corner onto the facet after it (`true`) or before it (`false`).
    Edge(bool),
}

impl Mode {
    /// The modes a finger at `feature` may be in, active ones first.
    pub fn options(feature: &Feature, mu: f64) -> Vec<Mode> {
        match (feature, mu > 0.0) {
            (Feature::Run(_), false) => vec![Mode::Normal, Mode::Separate],
            (Feature::Run(_), true) => vec![
                Mode::Stick,
                Mode::Slide(1.0),
                Mode::Slide(-1.0),
                Mode::Separate,
            ],
            (Feature::Corner(_), _) => vec![
                Mode::Pinned,
                Mode::Edge(true),
                Mode::Edge(false),
                Mode::Separate,
            ],
        }
    }
}

/// One touching finger at one instant (body frame).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Contact {
    /// Finger centre.
    pub c: V2,
    /// Finger velocity.
    pub u: V2,
    pub feature: Feature,
    pub mode: Mode,
}

/// Geometry of a contact: point on the part, inward normal, gap (Baumgarte), and for a
/// corner the two facets.
struct Geo {
    p: V2,
    n: V2,
    gap: f64,
    /// Corner: inward normals and unit directions into the facets, (before, after).
    corner: Option<([V2; 2], [V2; 2], V2)>,
}

fn geo(outline: &Outline, c: &Contact) -> Geo {
    match c.feature {
        Feature::Run(run) => {
            let near = outline.nearest_on_run(c.c, run);
            let nu = outline.normal(near.facet);
            Geo {
                p: near.point - nu * outline.grow(),
                n: -nu,
                gap: near.distance,
                corner: None,
            }
        }
        Feature::Corner(k) => {
            let v = outline.vertex(k);
            let m = outline.len();
            let (nb, na) = (-outline.normal(k + m - 1), -outline.normal(k));
            let tb = (outline.vertex(k + m - 1) - v).normalize();
            let ta = (outline.vertex(k + 1) - v).normalize();
            Geo {
                p: v,
                n: (nb + na).normalize(),
                gap: 0.0,
                corner: Some(([nb, na], [tb, ta], c.c - v)),
            }
        }
    }
}

fn perp(n: V2) -> V2 {
    Vector2::new(-n.y, n.x)
}

fn cross(a: V2, b: V2) -> f64 {
    a.x * b.y - a.y * b.x
}

/// The scaled wrench of a unit force `f` at `p` (and the velocity row along `f` at `p`).
fn row(p: V2, f: V2, l: f64) -> V3 {
    V3::new(f.x, f.y, cross(p, f) / l)
}

/// A mode's assembled equations, with what the sign checks need.
pub(crate) struct Assembled {
    pub system: System,
    geos: Vec<Geo>,
    /// First multiplier of each contact.
    offsets: Vec<usize>,
}

/// Builds the equations of `contacts` in their modes (`l` the scale, `mu` finger friction).
pub(crate) fn assemble(outline: &Outline, contacts: &[Contact], l: f64, mu: f64) -> Assembled {
    let mut sys = System::default();
    let mut geos = Vec::new();
    let mut offsets = Vec::new();
    for c in contacts {
        let g = geo(outline, c);
        offsets.push(sys.rows.len());
        let (p, n) = (g.p, g.n);
        match c.mode {
            Mode::Separate => {}
            Mode::Normal | Mode::Slide(_) => {
                let r = row(p, n, l);
                sys.rows.push(r);
                sys.rhs.push(n.dot(&c.u) - g.gap / TAU);
                sys.gens.push(match c.mode {
                    Mode::Slide(s) => row(p, n + perp(n) * (s * mu), l),
                    _ => r,
                });
            }
            Mode::Stick => {
                let t = perp(n);
                for (e, b) in [(n, n.dot(&c.u) - g.gap / TAU), (t, t.dot(&c.u))] {
                    sys.rows.push(row(p, e, l));
                    sys.rhs.push(b);
                    sys.gens.push(row(p, e, l));
                }
            }
            Mode::Pinned => {
                let (_, _, delta) = g.corner.expect("a corner");
                for (e, b) in [
                    (Vector2::x(), c.u.x + delta.x / TAU),
                    (Vector2::y(), c.u.y + delta.y / TAU),
                ] {
                    sys.rows.push(row(p, e, l));
                    sys.rhs.push(b);
                    sys.gens.push(row(p, e, l));
                }
            }
            Mode::Edge(after) => {
                let (ns, ts, delta) = g.corner.expect("a corner");
                let i = usize::from(after);
                let (n, t) = (ns[i], ts[i]);
                sys.rows.push(row(p, n, l));
                // The gap to the facet's line is −n·(c − V).
                sys.rhs.push(n.dot(&c.u) + n.dot(&delta) / TAU);
                sys.gens.push(row(p, n + t * mu, l));
            }
        }
        geos.push(g);
    }
    Assembled {
        system: sys,
        geos,
        offsets,
    }
}

impl Assembled {
    /// The smallest sign margin of the modes at twist `xi` (scaled, body) and multipliers
    /// `lambda` (per unit μg): ≥ 0 when every condition holds. Forces are relative to the
    /// total weight `w`, speeds to the finger speed.
    pub fn margin(
        &self,
        contacts: &[Contact],
        xi: &V3,
        lambda: &[f64],
        l: f64,
        mu: f64,
        w: f64,
    ) -> f64 {
        let mut worst = f64::INFINITY;
        for (j, c) in contacts.iter().enumerate() {
            let g = &self.geos[j];
            let lam = &lambda[self.offsets[j]..];
            // The part's velocity at the contact, and the finger's relative to it.
            let vp = Vector2::new(xi.x - xi.z * g.p.y / l, xi.y + xi.z * g.p.x / l);
            let d = c.u - vp;
            let m = match c.mode {
                Mode::Separate => match g.corner {
                    None => (-g.n).dot(&d),
                    Some((ns, _, _)) => (-ns[0]).dot(&d).max((-ns[1]).dot(&d)),
                },
                Mode::Normal => lam[0] / w,
                Mode::Stick => (lam[0] / w).min((mu * lam[0] - lam[1].abs()) / w),
                Mode::Slide(s) => (lam[0] / w).min(s * perp(g.n).dot(&d)),
                Mode::Pinned => {
                    let (ns, _, _) = g.corner.expect("a corner");
                    cone_margin(ns, V2::new(lam[0], lam[1]), mu) / w
                }
                Mode::Edge(after) => {
                    let (_, ts, _) = g.corner.expect("a corner");
                    (lam[0] / w).min(ts[usize::from(after)].dot(&d))
                }
            };
            worst = worst.min(m);
        }
        worst
    }

    /// The largest speed of a finger relative to the part at its contact (for step control).
    pub fn slip(&self, contacts: &[Contact], xi: &V3, l: f64) -> f64 {
        contacts
            .iter()
            .zip(&self.geos)
            .filter(|(c, _)| c.mode != Mode::Separate)
            .map(|(c, g)| {
                let vp = Vector2::new(xi.x - xi.z * g.p.y / l, xi.y + xi.z * g.p.x / l);
                (c.u - vp).norm()
            })
            .fold(0.0, f64::max)
    }

    /// Normal force of each contact per unit μg (0 when separating).
    pub fn normal_forces(&self, contacts: &[Contact], lambda: &[f64]) -> Vec<f64> {
        contacts
            .iter()
            .enumerate()
            .map(|(j, c)| {
                let g = &self.geos[j];
                let lam = &lambda[self.offsets[j]..];
                match c.mode {
                    Mode::Separate => 0.0,
                    Mode::Normal | Mode::Slide(_) | Mode::Stick | Mode::Edge(_) => lam[0],
                    Mode::Pinned => V2::new(lam[0], lam[1]).dot(&g.n),
                }
            })
            .collect()
    }

    /// The contact force on the part of each contact per unit μg (body frame).
    pub fn forces(&self, contacts: &[Contact], lambda: &[f64], mu: f64) -> Vec<V2> {
        contacts
            .iter()
            .enumerate()
            .map(|(j, c)| {
                let g = &self.geos[j];
                let lam = &lambda[self.offsets[j]..];
                match c.mode {
                    Mode::Separate => V2::zeros(),
                    Mode::Normal => g.n * lam[0],
                    Mode::Slide(s) => (g.n + perp(g.n) * (s * mu)) * lam[0],
                    Mode::Stick => g.n * lam[0] + perp(g.n) * lam[1],
                    Mode::Pinned => V2::new(lam[0], lam[1]),
                    Mode::Edge(after) => {
                        let (ns, ts, _) = g.corner.expect("a corner");
                        let i = usize::from(after);
                        (ns[i] + ts[i] * mu) * lam[0]
                    }
                }
            })
            .collect()
    }
}

/// How far inside the corner's force cone `f` lies (its magnitude times the angle to the
/// nearer edge; negative outside). The cone runs counter-clockwise from `n₋` to `n₊`,
/// widened by `atan μ` on each side.
fn cone_margin(ns: [V2; 2], f: V2, mu: f64) -> f64 {
    let a0 = ns[0].y.atan2(ns[0].x);
    let turn = cross(ns[0], ns[1]).atan2(ns[0].dot(&ns[1]));
    let half = turn / 2.0 + mu.atan();
    if half >= PI {
        return f.norm();
    }
    let mid = a0 + turn / 2.0;
    let psi = (f.y.atan2(f.x) - mid + PI).rem_euclid(2.0 * PI) - PI;
    f.norm() * (half - psi.abs()).min(PI / 2.0)
}
