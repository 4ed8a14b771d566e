//! A deliberately simple reference slider for the stage-3 transfer (issue 17): a part sliding
//! on two platforms that meet at a straight line, the second tilted by a time-varying
//! `(α, β)`. It shares no code with `graspless-sliding-dynamics` or
//! `graspless_geometry::support`: its own cell cloud ([`CellCloud`]), its own platform
//! geometry and force sum, its own fixed-step integrator and stick test.
//!
//! - **Platforms.** The second platform lies left of the directed line `boundary[0] →
//!   boundary[1]`. Its plane is the level one turned by `R = R_x(α) R_y(β)` (β about the world
//!   y axis, then α about the world x axis), the convention whose in-plane gravity is
//!   `(g sin β cos α, −g sin α)`. The reference builds the plane's axes `R e_x`, `R e_y` and
//!   normal `R e_z` as 3-vectors and projects `−g e_z` on them: the in-plane pull and the
//!   normal load per unit mass. Poses are coordinates in each platform's own plane (the two
//!   planes are identified along the line).
//! - **Force sum.** Every mass point of the cloud takes the platform under its own world
//!   position: on the first `−μ₁ g m_i v̂_i`, on the second `−μ₂ N_i v̂_i + m_i g_t` with
//!   `N_i = m_i g cos α cos β` (clamped at 0). Force and torque are plain sums.
//! - **The platform's motion, as an option** ([`TiltedReference::with_platform_motion`]): in
//!   the second platform's rotating frame (angular velocity `Ω = (α̇ cos β, β̇, α̇ sin β)` in
//!   its own axes, from `R = R_x(α) R_y(β)`, and its derivative), each point on it at `r`
//!   from the tilt axes' crossing (the pivot) moving at `v` feels
//!   `−2 Ω × v − Ω × (Ω × r) − Ω̇ × r`: its normal part changes `N_i`, its in-plane part
//!   joins the pull.
//! - **Integrator.** Classical RK4 on `(X, Y, θ, Ẋ, Ẏ, θ̇)` of the cloud's centre of mass with
//!   a fixed step `dt` (default 1 ms). The stop, as in [`crate::reference`]: with
//!   `s = √(v² + k²ω²)` and `ṡ = P/(m s)` from the net power `P` of all the forces, a step
//!   in which the part would stop (`ṡ < 0`, `s ≤ |ṡ| dt`) is replaced by a constant
//!   deceleration to rest along the current twist. **At rest** the part stays while the
//!   pull's wrench `W` lies in the friction limit: the reference maximises `W·ξ − P(ξ)` over
//!   unit scaled twists ξ by sampling 402 directions (a Fibonacci sphere) and refining the
//!   best one by shrinking random steps (skipped when the sampled maximum is below zero by
//!   more than its sampling error bound); a positive maximum restarts the part along its
//!   maximiser. The test runs when the part comes to rest and then every `rest_check`
//!   (default 5 ms) once the tilt has moved since the last test by more than that test's
//!   guaranteed margin allows (at least 1e-5 rad), unless the pull is zero.
//!
//! Accuracy (checked in `tests/tests/reference_slider.rs`): translation on one tilted
//! platform (no torque about the cloud's own centre of mass, constant acceleration) to
//! rounding; a stop closes with an error of order `a dt²` (≈ 3 µm at 1 ms); a part crossing
//! the line takes the load of the cells by their centres, an error of order the cell size
//! times the crossing's share of the motion (the default cloud's cells are ≈ R/32).

pub use crate::cell_cloud::CellCloud;
use graspless_core_types::{Pose2, Twist2};
use graspless_geometry::Part;
use nalgebra::{Vector2, Vector3};

/// The second platform's tilt at one time, with its first two derivatives (rad, rad/s,
/// rad/s²).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TiltState {
    /// α (about the world x axis).
    pub alpha: f64,
    /// β (about the world y axis).
    pub beta: f64,
    /// `(α̇, β̇)`.
    pub rate: [f64; 2],
    /// `(α̈, β̈)`.
    pub acceleration: [f64; 2],
}

impl TiltState {
    /// A constant tilt.
    pub fn fixed(alpha: f64, beta: f64) -> Self {
        Self {
            alpha,
            beta,
            ..Self::default()
        }
    }
}

/// The tilt as a function of time.
pub trait TiltSchedule {
    /// The tilt at time `t` (s).
    fn at(&self, t: f64) -> TiltState;
}

impl<F: Fn(f64) -> TiltState> TiltSchedule for F {
    fn at(&self, t: f64) -> TiltState {
        self(t)
    }
}

/// A tilt sampled at times (e.g. the commands a controller applied, or a tilt platform's
/// ticks): angles linear between samples (held outside), the rate their slope, and the
/// acceleration spread as [`RateChange`] says (a smoothing of the kinks: what the
/// rotating-frame terms see).
#[derive(Debug, Clone, PartialEq)]
pub struct SampledTilt {
    samples: Vec<(f64, f64, f64)>,
    change: RateChange,
}

/// Where a sampled tilt's rate changes (its slopes jump at the samples; the rotating-frame
/// terms see the jump spread over time).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum RateChange {
    /// The rate linear between the intervals' mid-points (centred on each sample).
    #[default]
    AroundTheSample,
    /// Each jump spread over the interval that follows the sample (the rate before the first
    /// sample zero: from rest), as the stage-3 loop holds its actuators' rate change over
    /// the tick.
    OverTheNextInterval,
}

impl SampledTilt {
    /// `(t, α, β)` samples, times strictly increasing (at least one sample).
    pub fn new(samples: Vec<(f64, f64, f64)>) -> Self {
        assert!(!samples.is_empty(), "a sampled tilt needs a sample");
        assert!(
            samples.windows(2).all(|w| w[1].0 > w[0].0),
            "sample times must increase"
        );
        Self {
            samples,
            change: RateChange::default(),
        }
    }

    /// The same samples with the rate changes spread as `change`.
    pub fn with_rate_change(mut self, change: RateChange) -> Self {
        self.change = change;
        self
    }

    fn slope(&self, k: usize) -> [f64; 2] {
        let (a, b) = (self.samples[k], self.samples[k + 1]);
        let h = b.0 - a.0;
        [(b.1 - a.1) / h, (b.2 - a.2) / h]
    }
}

impl TiltSchedule for SampledTilt {
    fn at(&self, t: f64) -> TiltState {
        let s = &self.samples;
        let k = s.partition_point(|x| x.0 <= t);
        if k == 0 || k == s.len() {
            let e = if k == 0 { s[0] } else { s[s.len() - 1] };
            return TiltState::fixed(e.1, e.2);
        }
        let i = k - 1;
        let (a, b) = (s[i], s[k]);
        let w = (t - a.0) / (b.0 - a.0);
        let rate = self.slope(i);
        if self.change == RateChange::OverTheNextInterval {
            let before = if i == 0 {
                [0.0, 0.0]
            } else {
                self.slope(i - 1)
            };
            let h = b.0 - a.0;
            return TiltState {
                alpha: a.1 + w * (b.1 - a.1),
                beta: a.2 + w * (b.2 - a.2),
                rate,
                acceleration: [(rate[0] - before[0]) / h, (rate[1] - before[1]) / h],
            };
        }
        // The rate's change towards the neighbouring interval nearer to t.
        let mid = 0.5 * (a.0 + b.0);
        let (j, other) = if t < mid {
            (i.checked_sub(1), 0.5 * (s[i.saturating_sub(1)].0 + a.0))
        } else {
            (
                (k + 1 < s.len()).then_some(i + 1),
                0.5 * (b.0 + s[(k + 1).min(s.len() - 1)].0),
            )
        };
        let acceleration = match j {
            Some(j) => {
                let r2 = self.slope(j);
                let dt = other - mid;
                [(r2[0] - rate[0]) / dt, (r2[1] - rate[1]) / dt]
            }
            None => [0.0, 0.0],
        };
        TiltState {
            alpha: a.1 + w * (b.1 - a.1),
            beta: a.2 + w * (b.2 - a.2),
            rate,
            acceleration,
        }
    }
}

/// The two platforms.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TwoPlatforms {
    /// The boundary line (world); the second platform lies to its left.
    pub boundary: [[f64; 2]; 2],
    /// Friction coefficient of the first (level) platform.
    pub mu1: f64,
    /// Friction coefficient of the second (tilted) platform.
    pub mu2: f64,
    /// Gravity (m/s²).
    pub g: f64,
}

/// The end of a reference run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TiltedRun {
    /// The pose of the part's body frame at the end.
    pub final_pose: Pose2,
    /// The cloud's COM velocity (world) and spin at the end.
    pub final_twist: Twist2,
    /// Whether the part was at rest at the end.
    pub at_rest: bool,
    /// The smallest normal load per unit mass on any cell of the second platform, over the
    /// run, as a share of g (1 on a level platform; below 0 would be lift-off).
    pub min_normal_share: f64,
    /// How many times the part came to rest and broke away again.
    pub restarts: usize,
}

type State = [f64; 6];

/// The reference: a cell cloud, the platforms, a time step.
#[derive(Debug, Clone)]
pub struct TiltedReference {
    cloud: CellCloud,
    platforms: TwoPlatforms,
    normal: Vector2<f64>,
    offset: f64,
    dt: f64,
    rest_check: f64,
    pivot: Option<Vector2<f64>>,
}

/// What the forces give at one state: rates, net power, smallest normal share.
struct Eval {
    rate: State,
    power: f64,
    min_normal: f64,
}

impl TiltedReference {
    /// A 64 × 64 cloud refined 3 times, `dt = 1 ms`, the stick test every 5 ms.
    pub fn new(part: &Part, platforms: TwoPlatforms) -> Self {
        Self::with_cloud(CellCloud::new(part, 64, 3), platforms, 1e-3)
    }

    /// A chosen cloud and time step.
    pub fn with_cloud(cloud: CellCloud, platforms: TwoPlatforms, dt: f64) -> Self {
        let [a, b] = platforms.boundary.map(Vector2::from);
        let d = (b - a).normalize();
        let normal = Vector2::new(-d.y, d.x);
        Self {
            cloud,
            platforms,
            normal,
            offset: normal.dot(&a),
            dt,
            rest_check: 5e-3,
            pivot: None,
        }
    }

    /// The same reference with the second platform's motion (Coriolis, centrifugal and Euler
    /// terms) about the tilt axes crossing at `pivot` (world, in the plane).
    pub fn with_platform_motion(mut self, pivot: [f64; 2]) -> Self {
        self.pivot = Some(Vector2::from(pivot));
        self
    }

    /// The cloud.
    pub fn cloud(&self) -> &CellCloud {
        &self.cloud
    }

    /// The second platform's in-plane pull per unit mass (its own axes) and normal share,
    /// from its axes and normal built as 3-vectors.
    pub fn pull_and_normal(alpha: f64, beta: f64, g: f64) -> (Vector2<f64>, f64) {
        let rx = |v: Vector3<f64>| {
            let (s, c) = alpha.sin_cos();
            Vector3::new(v.x, c * v.y - s * v.z, s * v.y + c * v.z)
        };
        let ry = |v: Vector3<f64>| {
            let (s, c) = beta.sin_cos();
            Vector3::new(c * v.x + s * v.z, v.y, -s * v.x + c * v.z)
        };
        let r = |v: Vector3<f64>| rx(ry(v));
        let down = Vector3::new(0.0, 0.0, -g);
        let (ex, ey, n) = (r(Vector3::x()), r(Vector3::y()), r(Vector3::z()));
        (
            Vector2::new(down.dot(&ex), down.dot(&ey)),
            -down.dot(&n) / g,
        )
    }

    /// The platform's angular velocity and acceleration in its own axes.
    fn omega(t: &TiltState) -> (Vector3<f64>, Vector3<f64>) {
        let (sb, cb) = t.beta.sin_cos();
        let [da, db] = t.rate;
        let [dda, ddb] = t.acceleration;
        (
            Vector3::new(da * cb, db, da * sb),
            Vector3::new(dda * cb - da * db * sb, ddb, dda * sb + da * db * cb),
        )
    }

    fn eval(&self, s: &State, tilt: &TiltState) -> Eval {
        let p = &self.platforms;
        let (c, sn) = (s[2].cos(), s[2].sin());
        let (gt, share) = Self::pull_and_normal(tilt.alpha, tilt.beta, p.g);
        let (om, dom) = Self::omega(tilt);
        let moving = self.pivot.is_some() && (om.norm() > 0.0 || dom.norm() > 0.0);
        let (mut f, mut torque, mut power) = (Vector2::zeros(), 0.0, 0.0);
        let mut min_normal = f64::INFINITY;
        for (r, m) in self.cloud.points.iter().zip(&self.cloud.masses) {
            let rw = Vector2::new(c * r.x - sn * r.y, sn * r.x + c * r.y);
            let pos = Vector2::new(s[0], s[1]) + rw;
            let v = Vector2::new(s[3] - s[5] * rw.y, s[4] + s[5] * rw.x);
            let speed = v.norm();
            let fi = if self.normal.dot(&pos) - self.offset >= 0.0 {
                let (mut pull, mut normal) = (gt, p.g * share);
                if moving {
                    let rp = pos - self.pivot.expect("moving");
                    let r3 = Vector3::new(rp.x, rp.y, 0.0);
                    let v3 = Vector3::new(v.x, v.y, 0.0);
                    let a = -2.0 * om.cross(&v3) - om.cross(&om.cross(&r3)) - dom.cross(&r3);
                    pull += Vector2::new(a.x, a.y);
                    normal -= a.z;
                }
                min_normal = min_normal.min(normal / p.g);
                let friction = if speed > 0.0 {
                    v * (-p.mu2 * normal.max(0.0) / speed)
                } else {
                    Vector2::zeros()
                };
                (friction + pull) * *m
            } else if speed > 0.0 {
                v * (-p.mu1 * p.g * m / speed)
            } else {
                Vector2::zeros()
            };
            f += fi;
            torque += rw.x * fi.y - rw.y * fi.x;
            power += fi.dot(&v);
        }
        let (mass, inertia) = (self.cloud.mass, self.cloud.inertia);
        Eval {
            rate: [s[3], s[4], s[5], f.x / mass, f.y / mass, torque / inertia],
            power,
            min_normal,
        }
    }

    fn speed(&self, s: &State) -> f64 {
        let k2 = self.cloud.inertia / self.cloud.mass;
        (s[3] * s[3] + s[4] * s[4] + k2 * s[5] * s[5]).sqrt()
    }

    /// The stick test at rest: the maximiser of `W·ξ − P(ξ)` over unit scaled twists (COM
    /// velocity and `k ω`) if its maximum is positive. `W·ξ − P(ξ)` is the net power of all
    /// the forces at the twist ξ, so it is [`Self::eval`]'s power.
    ///
    /// Also returns how far (|Δα| + |Δβ|, rad) the tilt may move before the answer can
    /// change: the guaranteed margin over the value's sensitivity to the tilt (≤ m g (1 + μ)
    /// per radian).
    fn break_away(&self, s: &State, tilt: &TiltState) -> (Option<[f64; 3]>, f64) {
        let pulled = self.eval(s, tilt).rate;
        if pulled[3..].iter().all(|x| *x == 0.0) {
            return (None, 1e-5); // no pull: nothing to break away with
        }
        let k = (self.cloud.inertia / self.cloud.mass).sqrt();
        let value = |xi: [f64; 3]| {
            let mut at = *s;
            at[3] = xi[0];
            at[4] = xi[1];
            at[5] = xi[2] / k;
            self.eval(&at, tilt).power
        };
        let unit = |x: [f64; 3]| {
            let n = (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]).sqrt();
            [x[0] / n, x[1] / n, x[2] / n]
        };
        let count = 402;
        let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
        let (mut best, mut best_value) = ([1.0, 0.0, 0.0], f64::NEG_INFINITY);
        for i in 0..count {
            let z = 1.0 - 2.0 * (i as f64 + 0.5) / count as f64;
            let r = (1.0 - z * z).sqrt();
            let phi = golden * i as f64;
            let xi = [r * phi.cos(), r * phi.sin(), z];
            let v = value(xi);
            if v > best_value {
                (best, best_value) = (xi, v);
            }
        }
        // The sampled maximum is within `L × 0.18` of the true one (`L ≤ |W| + μ g m` the
        // value's Lipschitz constant on the sphere, 0.18 rad the samples' spacing): far
        // below zero, the part stays without refining.
        let w = self.eval(s, tilt).rate;
        let mu = self.platforms.mu1.max(self.platforms.mu2);
        let lip = self.cloud.mass * (w[3].hypot(w[4]) + mu * self.platforms.g)
            + (w[5] * self.cloud.inertia / k).abs();
        let margin = -best_value - 0.18 * lip;
        if margin > 0.0 {
            let per_radian = self.cloud.mass * self.platforms.g * (1.0 + mu);
            return (None, (margin / per_radian).max(1e-5));
        }
        // Refinement: steps along fixed pseudo-random directions, shrinking.
        let mut step = 0.2;
        let mut seed = 0x9e37_79b9_7f4a_7c15u64;
        let mut rnd = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        while step > 1e-5 {
            let mut improved = false;
            for _ in 0..12 {
                let d = [rnd(), rnd(), rnd()];
                let xi = unit([
                    best[0] + step * d[0],
                    best[1] + step * d[1],
                    best[2] + step * d[2],
                ]);
                let v = value(xi);
                if v > best_value {
                    (best, best_value, improved) = (xi, v, true);
                }
            }
            if !improved {
                step *= 0.5;
            }
        }
        (
            (best_value > 0.0).then(|| [best[0], best[1], best[2] / k]),
            1e-5,
        )
    }

    /// Runs the part from `start` (pose of its body frame) with `velocity` (world COM
    /// velocity and spin) for `duration` s under the tilt `tilt(t)`.
    pub fn simulate(
        &self,
        start: &Pose2,
        velocity: &Twist2,
        duration: f64,
        tilt: &impl TiltSchedule,
    ) -> TiltedRun {
        let dt = self.dt;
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
        let scale = self.platforms.mu1.min(self.platforms.mu2) * self.platforms.g;
        let mut t = 0.0;
        let mut min_normal = f64::INFINITY;
        let mut restarts = 0;
        let mut next_check = 0.0;
        let mut checked: Option<(f64, f64, f64)> = None;
        let steps = (duration / dt).ceil() as usize;
        for _ in 0..steps {
            let h = dt.min(duration - t);
            if h <= 0.0 {
                break;
            }
            let tilt0 = tilt.at(t);
            let sp = self.speed(&s);
            if sp == 0.0 {
                let changed = checked.is_none_or(|(a, b, allowed)| {
                    (a - tilt0.alpha).abs() + (b - tilt0.beta).abs() > allowed
                });
                if t >= next_check && changed {
                    next_check = t + self.rest_check;
                    let (restart, allowed) = self.break_away(&s, &tilt0);
                    checked = Some((tilt0.alpha, tilt0.beta, allowed));
                    if let Some(xi) = restart {
                        // Restart along the maximiser at a speed far below any motion's.
                        let eps = 1e-9 * scale.max(1e-12) * dt;
                        s[3] = xi[0] * eps;
                        s[4] = xi[1] * eps;
                        s[5] = xi[2] * eps;
                        restarts += 1;
                    }
                }
                if self.speed(&s) == 0.0 {
                    t += h;
                    continue;
                }
            }
            let e1 = self.eval(&s, &tilt0);
            min_normal = min_normal.min(e1.min_normal);
            let sp = self.speed(&s);
            let sdot = e1.power / (self.cloud.mass * sp);
            if sdot < 0.0 && sp <= -sdot * h {
                let tau = sp / -sdot;
                for i in 0..3 {
                    s[i] += 0.5 * s[i + 3] * tau;
                }
                s[3] = 0.0;
                s[4] = 0.0;
                s[5] = 0.0;
                next_check = t + tau;
                checked = None;
                t += h;
                continue;
            }
            let add = |a: &State, b: &State, w: f64| {
                let mut o = *a;
                for i in 0..6 {
                    o[i] += w * b[i];
                }
                o
            };
            let tm = tilt.at(t + h / 2.0);
            let k1 = e1.rate;
            let k2 = self.eval(&add(&s, &k1, h / 2.0), &tm).rate;
            let k3 = self.eval(&add(&s, &k2, h / 2.0), &tm).rate;
            let k4 = self.eval(&add(&s, &k3, h), &tilt.at(t + h)).rate;
            for i in 0..6 {
                s[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
            t += h;
        }
        let (c, sn) = (s[2].cos(), s[2].sin());
        let com = self.cloud.com;
        let off = Vector2::new(c * com.x - sn * com.y, sn * com.x + c * com.y);
        TiltedRun {
            final_pose: Pose2::new(s[0] - off.x, s[1] - off.y, s[2]),
            final_twist: Twist2::new(s[3], s[4], s[5]),
            at_rest: self.speed(&s) == 0.0,
            min_normal_share: min_normal.min(1.0),
            restarts,
        }
    }
}
