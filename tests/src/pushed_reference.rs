//! A reference for pushed motion (chapters 5–6 and the transfer's tracked acceleration
//! stage), sharing no code with `graspless-cooperative-control`'s loop, the pushed plant of
//! `graspless-sliding-dynamics` or `graspless_geometry::support`/`contact`: it replays one
//! control tick of a recorded run — the agents' contact forces held in the part's frame over
//! the tick — and says where the part ends.
//!
//! - **Its own support-friction sum.** A [`CellCloud::clipped`] cloud of the part (area and
//!   centre of mass exact for a uniform density); every mass point `m_i` at `r_i` from the
//!   part's centre of mass moving at `v_i = v + ω × r_i` is braked by `−μ g m_i v_i/|v_i|`,
//!   summed here (not [`CellCloud::friction`]) together with the torques `r_i × f_i`. A
//!   disturbance `ε ξ` of the run scales the world-frame friction componentwise by `1 + ε ξ`
//!   (§6.1.1's uncertain pressure distribution, as the run recorded it).
//! - **Its own contact wrenches.** Contact `i` at `L_i` with inward normal `n_i` and tangent
//!   `t_i = (−n_y, n_x)` takes the force `f_n n_i + f_t t_i` (body frame) and the torque
//!   `L_i × f` about the centre of mass; only the contacts' points and normals are read.
//! - **Its own stick rule.** At rest the part starts to move with the acceleration `a` that
//!   solves `M a = w + F(a)` (w the held body wrench, F the friction of a motion along `a`,
//!   `M = diag(m, m, I)`): the maximiser of the concave `G(a) = w·a − P(a) − ½ aᵀ M a` with
//!   `P(a) = μ g Σ m_i |v_i(a)|` the dissipated power. It sticks when the maximiser is
//!   `a = 0` (w inside the friction limit). Since P is homogeneous of degree one,
//!   `a = h(ξ*) ξ*` with `ξ*` the maximiser of `h(ξ) = w·ξ − P(ξ)` on the sphere `ξᵀMξ = 1`
//!   (projected gradient ascent here; the same mathematics as the plant's break-away test,
//!   written separately, on the referee's own cloud).
//! - **Its own integration.** Classical Runge–Kutta 4 on the world-frame state
//!   `(X, Y, θ, Ẋ, Ẏ, θ̇)`, every tick cut into equal substeps of at most 125 µs. A motion
//!   opening from rest follows `v = a t` in closed form up to a scaled speed of
//!   `10 μ g dt` (below it the direction's own equation, of rate `μ g / speed`, is too stiff
//!   for RK4 at the substep `dt`). A substep in which the part would stop (scaled speed
//!   `s = √(v² + k²ω²)` with `s ≤ −ṡ dt`) is closed by a constant deceleration to rest along
//!   the current twist; the remainder of the tick starts at rest (stick or break away
//!   again). What the closing misses is of order `μ g dt²`.
//!
//! Scope: a level support carrying the part's own weight (pressure ∝ the part's density),
//! μ uniform over the plane; a held wrench fixed in the part's frame.
//!
//! Accuracy: closed forms on a disk (`tests/tests/closed_loop_reference.rs`): a push through
//! the centre of mass sticks below `μ m g` and accelerates at `F/m − μ g` above it (1e-9
//! relative), a couple sticks below `(2/3) μ m g R`, a free translation stops at
//! `v²/(2 μ g)` (1e-9). Against the recorded runs the mismatch per tick is at most 5e-5 of
//! `μ g h` in velocity and 2.5e-4 of `½ μ g h²` in position (ch. 5 at 1 kHz), 5.5e-4 and
//! 8.4e-4 (the disturbed ch. 6 run at 5 kHz), 2.3e-4 and 2.4e-4 (the transfer's tracked
//! stage at 200 Hz): the cloud's quadrature of a spinning part's friction, the RK4 error at the
//! substep and the closing error, far below the friction's own effect on a tick, which is
//! what the tests compare a mismatch with.

use crate::cell_cloud::CellCloud;
use crate::outline::Outline;
use graspless_cooperative_control::ClosedLoopRun;
use graspless_core_types::{Pose2, Twist2};
use graspless_geometry::{contact::PointContact, Part};
use nalgebra::{Vector2, Vector3};

/// The opening of a motion from rest is followed in closed form up to a scaled speed of
/// this many `μ g dt` (dt the substep), where the direction's equation has a rate of at most
/// `1/(OPENING dt)`.
const OPENING: f64 = 10.0;

/// World-frame state `(X, Y, θ, Ẋ, Ẏ, θ̇)` of the part's centre of mass.
type State = [f64; 6];

/// The reference for pushed motion (see the module docs).
#[derive(Debug, Clone)]
pub struct PushedReferee {
    /// Mass points relative to the part's centre of mass (body frame).
    points: Vec<Vector2<f64>>,
    masses: Vec<f64>,
    mass: f64,
    inertia: f64,
    mu_g: f64,
    /// Contact points and inward normals (body frame).
    contacts: Vec<(Vector2<f64>, Vector2<f64>)>,
    /// The longest RK4 substep (s).
    max_substep: f64,
    stick: bool,
}

/// One tick replayed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TickReplay {
    /// Pose at the end of the tick.
    pub pose: Pose2,
    /// Velocity at the end of the tick (world frame, of the centre of mass).
    pub velocity: Twist2,
    /// Substeps begun at rest in which the held wrench stayed within the friction limit.
    pub stuck_substeps: usize,
    /// Substeps of the tick.
    pub substeps: usize,
    /// Substeps begun at rest from which the part broke away.
    pub breakaways: usize,
}

impl PushedReferee {
    /// The reference for `part` on a support of friction `mu` under gravity `g`, pushed at
    /// `contacts`: a 60 × 60 clipped cloud, RK4 substeps of at most 125 µs (8 per tick at
    /// 1 kHz).
    pub fn new(part: &Part, mu: f64, g: f64, contacts: &[PointContact]) -> Self {
        let outline = Outline::new(part, 0.0).expect("a convex part");
        let cloud = CellCloud::clipped(part, &outline, 60, 2);
        // Positions from the part's centre of mass (the body-frame origin), not the cloud's.
        let points: Vec<Vector2<f64>> = cloud.points.iter().map(|p| p + cloud.com).collect();
        let inertia = cloud.inertia + cloud.mass * cloud.com.norm_squared();
        Self {
            points,
            masses: cloud.masses,
            mass: cloud.mass,
            inertia,
            mu_g: mu * g,
            contacts: contacts.iter().map(|c| (c.point, c.normal)).collect(),
            max_substep: 1.25e-4,
            stick: true,
        }
    }

    /// The same referee with the support's friction scaled by `factor` (a mutated model:
    /// the tests show that the check fails with it).
    pub fn with_friction_scaled(mut self, factor: f64) -> Self {
        self.mu_g *= factor;
        self
    }

    /// The same referee without the stick rule (a mutated model: at rest the friction is
    /// zero and any wrench accelerates the part).
    pub fn without_stick(mut self) -> Self {
        self.stick = false;
        self
    }

    /// RK4 substeps of at most `max_substep` seconds.
    pub fn with_max_substep(mut self, max_substep: f64) -> Self {
        self.max_substep = max_substep;
        self
    }

    /// The mass and moment of inertia about the centre of mass of the referee's own cloud.
    pub fn mass_properties(&self) -> (f64, f64) {
        (self.mass, self.inertia)
    }

    /// The held body wrench `(F_x, F_y, T)` of the contact forces `u = (f_n1, f_t1, …)`.
    pub fn body_wrench(&self, u: &[f64]) -> Vector3<f64> {
        let mut w = Vector3::zeros();
        for (i, (p, n)) in self.contacts.iter().enumerate() {
            let t = Vector2::new(-n.y, n.x);
            let f = n * u[2 * i] + t * u[2 * i + 1];
            w += Vector3::new(f.x, f.y, p.x * f.y - p.y * f.x);
        }
        w
    }

    /// Support friction (body frame: force and torque) of the body-frame twist `(v, ω)`,
    /// with the dissipated power.
    fn friction(&self, v: Vector2<f64>, w: f64) -> (Vector3<f64>, f64) {
        let mut out = Vector3::zeros();
        let mut power = 0.0;
        for (r, m) in self.points.iter().zip(&self.masses) {
            let vi = Vector2::new(v.x - w * r.y, v.y + w * r.x);
            let s = vi.norm();
            if s > 0.0 {
                let f = vi * (-self.mu_g * m / s);
                out += Vector3::new(f.x, f.y, r.x * f.y - r.y * f.x);
                power += self.mu_g * m * s;
            }
        }
        (out, power)
    }

    /// `ds/dt` of the state under the held body wrench `w` and disturbance factors `xi`.
    fn rate(&self, s: &State, w: &Vector3<f64>, xi: &Vector3<f64>) -> State {
        let (sn, c) = s[2].sin_cos();
        let vb = Vector2::new(c * s[3] + sn * s[4], -sn * s[3] + c * s[4]);
        let (fb, _) = self.friction(vb, s[5]);
        // Friction and agents to the world frame; the disturbance scales the world friction.
        let fr = Vector3::new(c * fb.x - sn * fb.y, sn * fb.x + c * fb.y, fb.z);
        let ag = Vector3::new(c * w.x - sn * w.y, sn * w.x + c * w.y, w.z);
        let tot = ag + fr + fr.component_mul(xi);
        [
            s[3],
            s[4],
            s[5],
            tot.x / self.mass,
            tot.y / self.mass,
            tot.z / self.inertia,
        ]
    }

    /// The scaled speed `√(v² + k² ω²)`.
    fn speed(&self, s: &State) -> f64 {
        let k2 = self.inertia / self.mass;
        (s[3] * s[3] + s[4] * s[4] + k2 * s[5] * s[5]).sqrt()
    }

    /// At rest under the held body wrench `w`: the break-away acceleration (body frame), or
    /// `None` if the part sticks (see the module docs).
    ///
    /// `G(s ξ) = s h(ξ) − ½ s² ξᵀMξ` with `h(ξ) = w·ξ − P(ξ)` (P is homogeneous of degree
    /// one), so the maximiser is `a = h(ξ*) ξ*` with `ξ*` the maximiser of h on the sphere
    /// `ξᵀMξ = 1`, and the part sticks when `h ≤ 0` there. (Ascending G itself is
    /// ill-conditioned near the friction limit, where `a` is small and P's curvature `∝ 1/|a|`.)
    /// h is concave: projected gradient ascent in the metric M, the step halved until h
    /// grows and grown after each success.
    pub fn breakaway(&self, w: &Vector3<f64>) -> Option<Vector3<f64>> {
        let m = Vector3::new(self.mass, self.mass, self.inertia);
        let norm_m = |a: &Vector3<f64>| a.dot(&a.component_mul(&m)).sqrt();
        let h = |xi: &Vector3<f64>| {
            let (f, p) = self.friction(Vector2::new(xi.x, xi.y), xi.z);
            (w.dot(xi) - p, w + f)
        };
        let free = w.component_div(&m);
        let scale = norm_m(&free);
        if scale == 0.0 {
            return None;
        }
        let mut xi = free / scale;
        let (mut hv, mut grad) = h(&xi);
        let mut t = 0.1 / scale;
        for _ in 0..5000 {
            let cand = xi + grad.component_div(&m) * t;
            let cand = cand / norm_m(&cand);
            let (hc, gc) = h(&cand);
            if hc > hv {
                let moved = norm_m(&(cand - xi));
                (xi, hv, grad) = (cand, hc, gc);
                t *= 2.0;
                if moved < 1e-13 {
                    break;
                }
            } else {
                t *= 0.25;
                if t * scale < 1e-16 {
                    break;
                }
            }
        }
        // `h` is a power per unit scaled speed, of the order of `scale` (√(wᵀM⁻¹w)).
        (hv > 1e-10 * scale).then_some(xi * hv)
    }

    /// Replays one tick of length `h` from `pose`, `velocity` (world frame, of the centre of
    /// mass) under the contact forces `u` held in the part's frame and the disturbance
    /// factors `xi` of the true friction.
    pub fn tick(
        &self,
        pose: &Pose2,
        velocity: &Twist2,
        u: &[f64],
        xi: &Vector3<f64>,
        h: f64,
    ) -> TickReplay {
        let w = self.body_wrench(u);
        let mut s: State = [
            pose.x,
            pose.y,
            pose.theta,
            velocity.vx,
            velocity.vy,
            velocity.omega,
        ];
        let (mut stuck, mut breakaways) = (0, 0);
        // The wrench is held in the part's frame and the support is level and uniform: the
        // stick test at rest is the same all tick.
        let mut at_rest: Option<Option<Vector3<f64>>> = None;
        // The break-away acceleration while a motion opens from rest.
        let mut opening: Option<Vector3<f64>> = None;
        let substeps = ((h / self.max_substep).ceil() as usize).max(1);
        let dt = h / substeps as f64;
        for _ in 0..substeps {
            let mut left = dt;
            // A stop closed inside the substep leaves its remainder at rest (at most twice).
            for _ in 0..3 {
                if left <= 0.0 {
                    break;
                }
                if self.stick && self.speed(&s) == 0.0 && opening.is_none() {
                    match *at_rest.get_or_insert_with(|| self.breakaway(&w)) {
                        None => {
                            stuck += 1;
                            break;
                        }
                        Some(a) => {
                            breakaways += 1;
                            opening = Some(a);
                        }
                    }
                }
                if let Some(a) = opening {
                    // The motion opens along `a` exactly (v = a t keeps the friction's
                    // directions). Below the opening speed the direction's own equation
                    // (rate μg/speed) is too stiff for RK4 at this substep: the opening is
                    // followed in closed form until then.
                    let k2m = self.inertia / self.mass;
                    let a_scaled = (a.x * a.x + a.y * a.y + k2m * a.z * a.z).sqrt();
                    let open = OPENING * self.mu_g * dt;
                    let d = ((open - self.speed(&s)) / a_scaled).clamp(0.0, left);
                    let (sn, c) = s[2].sin_cos();
                    let aw = [c * a.x - sn * a.y, sn * a.x + c * a.y, a.z];
                    for i in 0..3 {
                        s[i] += s[3 + i] * d + 0.5 * aw[i] * d * d;
                        s[3 + i] += aw[i] * d;
                    }
                    left -= d;
                    if left <= 0.0 {
                        break;
                    }
                    opening = None;
                }
                let sp = self.speed(&s);
                let k1 = self.rate(&s, &w, xi);
                if self.stick && sp > 0.0 {
                    let k2m = self.inertia / self.mass;
                    let sdot = (s[3] * k1[3] + s[4] * k1[4] + k2m * s[5] * k1[5]) / sp;
                    if sdot < 0.0 && sp <= -sdot * left {
                        let tau = sp / -sdot;
                        for i in 0..3 {
                            s[i] += 0.5 * s[i + 3] * tau;
                            s[i + 3] = 0.0;
                        }
                        left -= tau;
                        continue;
                    }
                }
                let add = |a: &State, b: &State, c: f64| -> State {
                    std::array::from_fn(|j| a[j] + c * b[j])
                };
                let k2 = self.rate(&add(&s, &k1, left / 2.0), &w, xi);
                let k3 = self.rate(&add(&s, &k2, left / 2.0), &w, xi);
                let k4 = self.rate(&add(&s, &k3, left), &w, xi);
                s = std::array::from_fn(|j| {
                    s[j] + left / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j])
                });
                break;
            }
        }
        TickReplay {
            pose: Pose2::new(s[0], s[1], s[2]),
            velocity: Twist2::new(s[3], s[4], s[5]),
            stuck_substeps: stuck,
            substeps,
            breakaways,
        }
    }
}

/// How a recorded run compares with the referee, tick by tick (each tick replayed from the
/// recorded state at its start).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Agreement {
    /// Largest position mismatch at a tick's end (m; the angle counted as `R Δθ`).
    pub position: f64,
    /// Largest velocity mismatch (m/s; the spin counted as `R Δω`).
    pub velocity: f64,
    /// The largest mismatches over the ticks that began or ended at rest.
    pub rest_position: f64,
    /// See [`Agreement::rest_position`].
    pub rest_velocity: f64,
    /// Ticks replayed.
    pub ticks: usize,
    /// Ticks that began at rest in the recording.
    pub began_at_rest: usize,
    /// Ticks the referee held at rest throughout (every substep stuck).
    pub stuck: usize,
    /// Ticks in which the referee broke the part away from rest.
    pub broke_away: usize,
}

/// One recorded tick: the state at its start, the contact forces and disturbance factors
/// held over it, its length, and the recorded state at its end.
#[derive(Debug, Clone, Copy)]
pub struct RecordedTick<'a> {
    /// Pose at the start.
    pub pose: Pose2,
    /// Velocity at the start.
    pub velocity: Twist2,
    /// Contact forces `(f_n1, f_t1, …)`.
    pub forces: &'a [f64],
    /// Disturbance factors of the true friction.
    pub disturbance: Vector3<f64>,
    /// Tick length (s).
    pub h: f64,
    /// Pose at the end.
    pub end_pose: Pose2,
    /// Velocity at the end.
    pub end_velocity: Twist2,
}

impl PushedReferee {
    /// Replays every tick and measures the mismatches; `radius` weighs angles.
    pub fn agreement<'a>(
        &self,
        ticks: impl IntoIterator<Item = RecordedTick<'a>>,
        radius: f64,
    ) -> Agreement {
        let mut out = Agreement::default();
        let rest = |v: &Twist2| v.vx == 0.0 && v.vy == 0.0 && v.omega == 0.0;
        for t in ticks {
            let r = self.tick(&t.pose, &t.velocity, t.forces, &t.disturbance, t.h);
            let dp = (r.pose.x - t.end_pose.x)
                .hypot(r.pose.y - t.end_pose.y)
                .max(radius * (r.pose.theta - t.end_pose.theta).abs());
            let dv = (r.velocity.vx - t.end_velocity.vx)
                .hypot(r.velocity.vy - t.end_velocity.vy)
                .max(radius * (r.velocity.omega - t.end_velocity.omega).abs());
            out.ticks += 1;
            out.position = out.position.max(dp);
            out.velocity = out.velocity.max(dv);
            if rest(&t.velocity) || rest(&t.end_velocity) {
                out.rest_position = out.rest_position.max(dp);
                out.rest_velocity = out.rest_velocity.max(dv);
            }
            if rest(&t.velocity) {
                out.began_at_rest += 1;
                out.stuck += usize::from(r.stuck_substeps == r.substeps);
                out.broke_away += usize::from(r.breakaways > 0);
            }
        }
        out
    }
}

/// The ticks of a closed-loop run recorded at every tick (`record_every = 1`): each sample
/// to the next, the last to the run's final state.
pub fn recorded_ticks(run: &ClosedLoopRun) -> Vec<RecordedTick<'_>> {
    let s = &run.samples;
    assert_eq!(s.len(), run.ticks, "the run must record every tick");
    (0..s.len())
        .map(|k| {
            let a = &s[k];
            let (end_pose, end_velocity, t_end) = match s.get(k + 1) {
                Some(b) => (b.pose, b.velocity, b.t),
                None => (run.final_pose, run.final_velocity, run.duration),
            };
            RecordedTick {
                pose: a.pose,
                velocity: a.velocity,
                forces: &a.forces.forces,
                disturbance: a.disturbance,
                h: t_end - a.t,
                end_pose,
                end_velocity,
            }
        })
        .collect()
}
