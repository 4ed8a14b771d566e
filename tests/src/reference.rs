//! A deliberately simple reference slider for chapter 4, sharing no code with
//! `graspless-sliding-dynamics` or `graspless_geometry::support`.
//!
//! - **Its own cell cloud.** The square `[−R, R]²` around the part's centre of mass (R the
//!   part's radius) is cut into `n × n` cells. A cell whose four corners and centre are all
//!   inside the part is one mass point at its centre; a cell that the boundary cuts is split
//!   into `k × k` sub-cells, each kept if its centre is inside. The only questions asked of
//!   the part are [`Part::contains`] and [`Part::density_at`]. The cloud's own mass, centre
//!   of mass and moment of inertia are used, not geometry's.
//! - **Its own Coulomb force sum.** Every mass point `m_i` at `r_i` (from the cloud's centre
//!   of mass) moving at `v_i = v + ω × r_i` is braked by `−μ g m_i v_i/|v_i|`; the force is
//!   the sum and the torque the sum of `r_i × f_i` (eqs. (4.1)–(4.17) as a plain sum).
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
//! cloud's quadrature error (≈ 1e-4 relative at the default resolution); Farkas et al.'s
//! final `v/(Rω) → 0.653` for a disk to ±0.005.

pub use crate::cell_cloud::CellCloud;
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
    /// The default accuracy: a [`CellCloud::resolved`] cloud, `dt = 2 ms`.
    pub fn new(part: &Part, mu: f64, g: f64) -> Self {
        Self {
            cloud: CellCloud::resolved(part),
            mu_g: mu * g,
            dt: 2e-3,
        }
    }

    /// A chosen resolution: `n × n` cells refined `depth` times, time step `dt` (s).
    pub fn with_resolution(part: &Part, mu: f64, g: f64, n: usize, depth: u32, dt: f64) -> Self {
        Self {
            cloud: CellCloud::new(part, n, depth),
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
