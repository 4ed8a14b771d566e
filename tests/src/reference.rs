//! A deliberately simple reference slider for chapter 4, sharing no code with
//! `graspless-sliding-dynamics` or `graspless_geometry::support`.
//!
//! - **Its own cell cloud.** The part's own outline ([`Outline`], from the part file's shape:
//!   a polygon's vertices, curves sampled) is covered by square cells scaled to the part —
//!   side `min(√(A/16 000), w/8)` for area `A` and least width `w`, so that a sliver is
//!   resolved across its width as a disk is. A cell inside the part with a linear density
//!   is one mass point at its mass centroid; a cell that the boundary cuts is clipped to the
//!   outline, one point of the clipped area at its mass centroid; a cell that a density
//!   jump crosses is split along it ([`CellCloud::clipped_cells`]). Area, mass and centre of
//!   mass are then exact for uniform, linear and step densities whatever the cell size; the
//!   friction sum is the midpoint rule on each piece, second order in the cell side. (A
//!   part whose outline this crate's convexity test refuses gets [`CellCloud::new`]'s cells
//!   of its radius's square, 400 × 400, refined 5 times; geometry now refuses the one kind
//!   seen, an arc meeting a straight edge at a reflex turn.) The
//!   only questions asked of the part are its shape, [`Part::contains`] and
//!   [`Part::density_at`]. The cloud's own mass, centre of mass and moment of inertia are
//!   used, not geometry's.
//! - **Its own Coulomb force sum.** Every mass point `m_i` at `r_i` (from the cloud's centre
//!   of mass) moving at `v_i = v + ω × r_i` is braked by `−μ g m_i v_i/|v_i|`; the force is
//!   the sum and the torque the sum of `r_i × f_i` (eqs. (4.1)–(4.17) as a plain sum); a
//!   piece that may hold the centre of rotation is summed over 4 × 4 points instead
//!   ([`CellCloud::friction`]).
//! - **Its own fixed-step integrator.** Classical Runge–Kutta 4 on the world-frame state
//!   `(X, Y, θ, Ẋ, Ẏ, θ̇)` with a fixed step `dt`. The stop: with `s = √(v² + k²ω²)` the
//!   scaled speed (k the radius of gyration) and `ṡ = P/(m s) < 0` from the dissipated power
//!   `P = −μ g Σ m_i |v_i|`, a step in which the part would stop (`s ≤ |ṡ| dt`) is replaced by
//!   a constant deceleration to rest along the current twist (time `s/|ṡ|`, displacement
//!   `½ v s/|ṡ|`). What this closing misses is of order `μ g dt²` in length.
//!
//! Accuracy (checked in `tests/tests/reference_slider.rs` against closed forms): pure
//! translation `v²/(2μg)` to rounding (the cloud's torque vanishes about its own centre of
//! mass, and RK4 is exact for constant deceleration); a spinning disk's `3ω²R/(8μg)` to the
//! midpoint rule's `h²/(8R²)` (2.4e-5 relative at the default cells, h = R/71); Farkas et
//! al.'s final `v/(Rω) → 0.653` for a disk to ±0.005. On long spins at low friction the
//! turn's error is the quadrature's, second order in the cell side: on issue 15's hunt
//! (slivers at μ < 0.1 turning 16–55 rad, `tests/tests/sliding_reference_hunt.rs`) it
//! halves fourfold per halving of the cells onto the simulator's answer, and is ≤ 1e-5 of
//! the turn at the default cells; the step `dt` contributes < 1e-6 rad there (2 ms against
//! 0.5 ms).
//!
//! (An earlier cloud, cells of the radius's square `[−R, R]²` kept by their centres, erred
//! by up to 8e-4 of the turn on such slivers and not monotonically in the grid: its
//! boundary and density-jump cells were counted by their centres.)

pub use crate::cell_cloud::CellCloud;
use crate::outline::Outline;
use graspless_core_types::{Pose2, Twist2};
use graspless_geometry::Part;
use nalgebra::Vector2;

/// The reference slider: a [`CellCloud`] integrated with fixed-step RK4.
#[derive(Debug, Clone)]
pub struct ReferenceSlider {
    cloud: CellCloud,
    mu_g: f64,
    dt: f64,
}

/// The result of a reference slide.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReferenceSlide {
    /// The pose at rest of the part's body frame (geometry's centre of mass).
    pub final_pose: Pose2,
    /// Time from release to rest (s).
    pub travel_time: f64,
    /// The cloud's COM velocity and spin when the scaled speed had fallen to `1e-2` of its
    /// start (the final motion's shape: Coulomb friction does not depend on the speed, so
    /// releasing this twist scaled up continues the same path of directions); `None` if the
    /// part stopped first.
    pub late_velocity: Option<Twist2>,
}

type State = [f64; 6];

impl ReferenceSlider {
    /// The default cloud's number of points: cells of side `√(A / POINTS)` for a part of
    /// area `A`.
    pub const POINTS: f64 = 16_000.0;
    /// The default cloud's cells across the part's least width, at least.
    pub const ACROSS: f64 = 8.0;
    /// The most points the default cloud may have: a part that would need more (a sliver
    /// thinner than `ACROSS² · POINTS / MAX_POINTS` = 1/390 of its length) is built at this
    /// count and marked unconverged.
    pub const MAX_POINTS: f64 = 400_000.0;

    /// The default accuracy: the part's cells clipped to its own outline
    /// ([`CellCloud::clipped_cells`]), of side `min(√(A / POINTS), w / ACROSS)` for area `A`
    /// and least width `w`; `dt = 2 ms`.
    pub fn new(part: &Part, mu: f64, g: f64) -> Self {
        Self::with_cloud(Self::default_cloud(part), mu, g, 2e-3)
    }

    /// The cloud [`ReferenceSlider::new`] slides (see there).
    pub fn default_cloud(part: &Part) -> CellCloud {
        let Ok(outline) = Outline::new(part, 0.0) else {
            // An outline this file's own convexity test refuses (geometry refuses the one
            // kind seen, an arc meeting a straight edge at a reflex turn, since its collinear
            // vertex check): cells of the radius's square kept by their centres
            // (`Part::contains`), 400 × 400 refined 5 times.
            return CellCloud::new(part, 400, 5);
        };
        let n = outline.len();
        let area = (0..n)
            .map(|k| {
                let (p, q) = (outline.vertex(k), outline.vertex(k + 1));
                p.x * q.y - q.x * p.y
            })
            .sum::<f64>()
            / 2.0;
        let h = (area / Self::POINTS)
            .sqrt()
            .min(outline.min_width() / Self::ACROSS);
        let floor = (area / Self::MAX_POINTS).sqrt();
        let mut cloud = CellCloud::clipped_cells(part, &outline, h.max(floor), 5);
        cloud.converged = h >= floor;
        cloud
    }

    /// A chosen resolution: `n × n` cells refined `depth` times, time step `dt` (s).
    pub fn with_resolution(part: &Part, mu: f64, g: f64, n: usize, depth: u32, dt: f64) -> Self {
        Self {
            cloud: CellCloud::new(part, n, depth),
            mu_g: mu * g,
            dt,
        }
    }

    /// A given cloud (its own resolution), time step `dt` (s).
    pub fn with_cloud(cloud: CellCloud, mu: f64, g: f64, dt: f64) -> Self {
        Self {
            cloud,
            mu_g: mu * g,
            dt,
        }
    }

    /// The cloud.
    pub fn cloud(&self) -> &CellCloud {
        &self.cloud
    }

    fn rate(&self, s: &State) -> (State, f64) {
        let (c, sn) = (s[2].cos(), s[2].sin());
        // World velocity into the cloud's axes, friction back to the world.
        let vb = Vector2::new(c * s[3] + sn * s[4], -sn * s[3] + c * s[4]);
        let (fb, t, p) = self.cloud.friction(vb, s[5]);
        let fw = Vector2::new(c * fb.x - sn * fb.y, sn * fb.x + c * fb.y);
        let k = self.mu_g;
        (
            [
                s[3],
                s[4],
                s[5],
                k * fw.x / self.cloud.mass,
                k * fw.y / self.cloud.mass,
                k * t / self.cloud.inertia,
            ],
            -k * p,
        )
    }

    fn speed(&self, s: &State) -> f64 {
        let k2 = self.cloud.inertia / self.cloud.mass;
        (s[3] * s[3] + s[4] * s[4] + k2 * s[5] * s[5]).sqrt()
    }

    /// Slides the part from `start` (pose of its centre of mass) with `velocity` (world COM
    /// velocity and spin) until it rests.
    pub fn simulate(&self, start: &Pose2, velocity: &Twist2) -> ReferenceSlide {
        let dt = self.dt;
        // The cloud's centre of mass in the world, and its velocity.
        let c0 = start.transform_point(self.cloud.com);
        let rc = c0 - Vector2::new(start.x, start.y);
        let mut s: State = [
            c0.x,
            c0.y,
            start.theta,
            velocity.vx - velocity.omega * rc.y,
            velocity.vy + velocity.omega * rc.x,
            velocity.omega,
        ];
        let s_start = self.speed(&s);
        let mut time = 0.0;
        let mut late = None;
        let max_steps = 10_000_000usize;
        for _ in 0..max_steps {
            let sp = self.speed(&s);
            if sp == 0.0 {
                break;
            }
            if late.is_none() && sp <= 1e-2 * s_start {
                late = Some(Twist2::new(s[3], s[4], s[5]));
            }
            let (k1, power) = self.rate(&s);
            let sdot = power / (self.cloud.mass * sp);
            if sp <= -sdot * dt {
                // Stops within this step: constant deceleration to rest.
                let tau = sp / -sdot;
                for i in 0..3 {
                    s[i] += 0.5 * s[i + 3] * tau;
                }
                time += tau;
                s[3] = 0.0;
                s[4] = 0.0;
                s[5] = 0.0;
                break;
            }
            let add = |a: &State, b: &State, h: f64| {
                let mut o = *a;
                for i in 0..6 {
                    o[i] += h * b[i];
                }
                o
            };
            let (k2, _) = self.rate(&add(&s, &k1, dt / 2.0));
            let (k3, _) = self.rate(&add(&s, &k2, dt / 2.0));
            let (k4, _) = self.rate(&add(&s, &k3, dt));
            for i in 0..6 {
                s[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
            time += dt;
        }
        // Back from the cloud's centre of mass to the part's body-frame origin.
        let (c, sn) = (s[2].cos(), s[2].sin());
        let off = Vector2::new(
            c * self.cloud.com.x - sn * self.cloud.com.y,
            sn * self.cloud.com.x + c * self.cloud.com.y,
        );
        ReferenceSlide {
            final_pose: Pose2::new(s[0] - off.x, s[1] - off.y, s[2]),
            travel_time: time,
            late_velocity: late,
        }
    }
}
