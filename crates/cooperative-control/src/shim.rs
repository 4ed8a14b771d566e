//! TEMPORARY — TO BE REPLACED by issue-7's `graspless_geometry::contact::PointContact`,
//! `graspless_geometry::support::SupportModel` and `graspless_sliding_dynamics::plant`
//! (same names and signatures as the shared contract). Private; not part of the API.
#![allow(missing_docs)]

use graspless_core_types::{Pose2, Twist2, Wrench2};
use graspless_geometry::{GeometryError, Part};
use graspless_sliding_dynamics::{SimulationSettings, SlidingError};
use nalgebra::{DMatrix, Vector2};

/// Contract: `contact::PointContact`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointContact {
    pub point: Vector2<f64>,
    pub normal: Vector2<f64>,
    pub mu: f64,
}

impl PointContact {
    pub fn new(point: Vector2<f64>, normal: Vector2<f64>, mu: f64) -> Result<Self, GeometryError> {
        let n = normal.norm();
        if !(point.iter().all(|v| v.is_finite())
            && n.is_finite()
            && n > 0.0
            && mu.is_finite()
            && mu >= 0.0)
        {
            return Err(GeometryError::Format("bad contact".into()));
        }
        Ok(Self {
            point,
            normal: normal / n,
            mu,
        })
    }
    pub fn tangent(&self) -> Vector2<f64> {
        Vector2::new(-self.normal.y, self.normal.x)
    }
    pub fn wrench(&self, f_n: f64, f_t: f64) -> Wrench2 {
        Wrench2::from_force_at(self.normal * f_n + self.tangent() * f_t, self.point)
    }
}

/// Contract: `contact::wrench_matrix`.
pub fn wrench_matrix(contacts: &[PointContact]) -> DMatrix<f64> {
    let mut w = DMatrix::zeros(3, 2 * contacts.len());
    for (i, c) in contacts.iter().enumerate() {
        for (k, wr) in [c.wrench(1.0, 0.0), c.wrench(0.0, 1.0)].iter().enumerate() {
            w[(0, 2 * i + k)] = wr.fx;
            w[(1, 2 * i + k)] = wr.fy;
            w[(2, 2 * i + k)] = wr.torque;
        }
    }
    w
}

/// Contract: `support::SupportModel`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SupportModel {
    mu: f64,
    gravity: f64,
}

impl SupportModel {
    pub fn new(mu: f64, gravity: f64) -> Result<Self, GeometryError> {
        Ok(Self { mu, gravity })
    }
    pub fn load(&self, part: &Part, body_twist: &Twist2) -> Wrench2 {
        part.support_load(body_twist, self.mu, self.gravity)
    }
}

/// Contract: `plant::PlantState`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlantState {
    pub pose: Pose2,
    pub twist: Twist2,
}

/// Contract: `plant::PushedPlant` (fixed-step RK4, no stick handling).
#[derive(Debug, Clone)]
pub struct PushedPlant {
    part: Part,
    support: SupportModel,
}

impl PushedPlant {
    pub fn new(
        part: Part,
        support: SupportModel,
        _settings: SimulationSettings,
    ) -> Result<Self, SlidingError> {
        Ok(Self { part, support })
    }
    pub fn part(&self) -> &Part {
        &self.part
    }
    pub fn support(&self) -> &SupportModel {
        &self.support
    }
    pub fn advance(
        &self,
        state: &PlantState,
        t0: f64,
        dt: f64,
        mut wrench: impl FnMut(f64, &PlantState) -> Wrench2,
    ) -> Result<PlantState, SlidingError> {
        let (m, i0) = (self.part.mass(), self.part.inertia());
        let mut f = |t: f64, s: &[f64; 6]| -> [f64; 6] {
            let st = PlantState {
                pose: Pose2::new(s[0], s[1], s[2]),
                twist: Twist2::new(s[3], s[4], s[5]),
            };
            let bt = st.twist.world_to_body(&st.pose);
            let load = self.support.load(&self.part, &bt);
            let lf = st.pose.rotate(load.force());
            let ext = wrench(t, &st);
            [
                s[3],
                s[4],
                s[5],
                (lf.x + ext.fx) / m,
                (lf.y + ext.fy) / m,
                (load.torque + ext.torque) / i0,
            ]
        };
        let n = (dt / 2e-4).ceil().max(1.0) as usize;
        let h = dt / n as f64;
        let mut s = [
            state.pose.x,
            state.pose.y,
            state.pose.theta,
            state.twist.vx,
            state.twist.vy,
            state.twist.omega,
        ];
        for k in 0..n {
            let t = t0 + k as f64 * h;
            let add = |a: &[f64; 6], b: &[f64; 6], c: f64| {
                std::array::from_fn::<f64, 6, _>(|j| a[j] + c * b[j])
            };
            let k1 = f(t, &s);
            let k2 = f(t + h / 2.0, &add(&s, &k1, h / 2.0));
            let k3 = f(t + h / 2.0, &add(&s, &k2, h / 2.0));
            let k4 = f(t + h, &add(&s, &k3, h));
            s = std::array::from_fn(|j| {
                s[j] + h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j])
            });
        }
        Ok(PlantState {
            pose: Pose2::new(s[0], s[1], s[2]),
            twist: Twist2::new(s[3], s[4], s[5]),
        })
    }
}

/// Contract: `PointContact::at_point` (polygon parts only in this shim).
pub fn at_point(part: &Part, p: Vector2<f64>, mu: f64) -> Result<PointContact, GeometryError> {
    let verts: Vec<Vector2<f64>> = part
        .spec()
        .polygon
        .clone()
        .ok_or_else(|| GeometryError::Format("shim: polygon parts only".into()))?
        .iter()
        .map(|v| Vector2::new(v[0], v[1]) - part.com())
        .collect();
    let n = verts.len();
    let mut best = (f64::INFINITY, Vector2::zeros());
    for i in 0..n {
        let (a, b) = (verts[i], verts[(i + 1) % n]);
        let d = b - a;
        let s = ((p - a).dot(&d) / d.norm_squared()).clamp(0.0, 1.0);
        let dist = (a + d * s - p).norm();
        if dist < best.0 {
            let mut nrm = Vector2::new(-d.y, d.x).normalize();
            if nrm.dot(&(-a)) < 0.0 {
                nrm = -nrm;
            }
            best = (dist, nrm);
        }
    }
    if best.0 > 1e-9 {
        return Err(GeometryError::NotOnBoundary {
            x: p.x,
            y: p.y,
            distance: best.0,
        });
    }
    PointContact::new(p, best.1, mu)
}
