//! Identifying the support friction while the part moves (issue 17, part 1): a Kalman
//! filter on the camera's poses with the known wrenches as input and μ as a state.
//!
//! # The model
//!
//! The support load is linear in each platform's μ for a known pressure shape:
//! `W_support = μ L(ξ, q) + W_fixed`, with `L` the load per unit μ of the cells on the
//! platform being identified (geometry's `SupportModel::platform_loads`, at the estimated
//! pose q and twist ξ) and `W_fixed` the other platform's (known) load. With the known wrench
//! `W` (the pushers' measured contact forces during the acceleration stage; the pull of gravity
//! along the tilted platform on stage 3), over a control tick of length h the state
//! `z = (X, Y, θ, Ẋ, Ẏ, θ̇, μ, μ_o)` moves by
//!
//! ```text
//! a = M⁻¹ (W + μ_o L_o + μ L),   q⁺ = q + h ξ + ½ h² a,   ξ⁺ = ξ + h a,   μ⁺ = μ,   μ_o⁺ = μ_o,
//! ```
//!
//! (`W_fixed = μ_o L_o`, `L_o` the other platform's load per unit μ)
//!
//! linear in z for `L` frozen at the estimate: a linear Kalman filter with a time-varying
//! transition (the direction of `L` is not differentiated: the camera corrects the velocity
//! far faster than the direction error grows). The process noise is the measured wrench's
//! covariance (the force sensors' noise model propagated through the contacts' wrench
//! matrix) plus a small model noise (0.01 m/s², and its equivalent on the spin). The camera
//! measures (X, Y, θ) with its noise model.
//!
//! **At rest** the friction is static, not `μ L`: while the estimated speed is below
//! 2 mm/s and the known force is inside `μ̂ |L|` (the friction limit of a push along it),
//! the model holds the part (no information on μ); past the limit the motion opens along the
//! push.
//!
//! **The other platform's μ** (μ_o) is known only as well as its identification. While the
//! part straddles the line with a share f of its weight on this platform, an error δ_o of
//! μ_o explains the same friction as an error `δ_o (1 − f)/f` of μ: treated as known, it is
//! read as this platform's, large while f is small (μ₂ overshot by up to 15 % in the stage-3
//! Monte Carlo). So μ_o is an eighth state, constant, with its own prior
//! ([`FrictionEstimator::with_other_mu_sigma`]; default 0: known, the seven-state filter):
//! the filter then splits a friction deficit between the two by their loads and variances,
//! and the frames on the other platform alone identify μ_o.
//!
//! The estimate's standard deviation is the filter's; seeded runs converge to the true μ
//! within three of them (`tests/identify.rs` of this crate checks it).

use crate::sensors::SensorSettings;
use graspless_cooperative_control::{PlantState, PointContact};
use graspless_core_types::noise::{GaussianNoise, PoseNoise};
use graspless_core_types::{angle::wrap_pi, Pose2, Twist2, Wrench2};
use graspless_geometry::support::Tilt;
use graspless_geometry::{Part, SupportModel};
use nalgebra::{Matrix3, SMatrix, SVector, Vector3};
use serde::{Deserialize, Serialize};

/// The state: pose, twist, this platform's μ, the other platform's μ.
type Vector8 = SVector<f64, 8>;
type Matrix8 = SMatrix<f64, 8, 8>;

/// Which platform's μ an estimator identifies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PlatformSide {
    /// The first (level) platform: the pushers' acceleration stage.
    First,
    /// The second platform: the stage-3 slide.
    Second,
}

/// The estimate at one camera frame.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MuEstimate {
    /// Time (s, from the start of the estimator's stage).
    pub t: f64,
    /// Estimated μ.
    pub mu: f64,
    /// Its standard deviation.
    pub sigma: f64,
}

/// An identified friction coefficient.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Identification {
    /// Which platform.
    pub platform: PlatformSide,
    /// The estimate at the end.
    pub mu: f64,
    /// Its standard deviation (the stated bound is three of them).
    pub sigma: f64,
    /// Camera frames used.
    pub frames: usize,
    /// The estimate at every camera frame.
    pub history: Vec<MuEstimate>,
}

/// The default relative standard deviation of the prior on μ: 0.1/√3 ≈ 0.058, that of a
/// uniform ±10 % (the support's μ known to ±10 %).
pub const MU_PRIOR: f64 = 0.057_735_026_918_962_58;

/// Speed (m/s, with the spin scaled by the radius of gyration) under which the estimator
/// treats the part as possibly at rest.
const REST_SPEED: f64 = 2e-3;
/// Model noise on the acceleration (m/s²), unless set ([`FrictionEstimator::with_model_noise`]).
pub const MODEL_ACCELERATION: f64 = 0.01;

/// The Kalman filter of the module docs.
#[derive(Debug, Clone)]
pub struct FrictionEstimator<'a> {
    part: &'a Part,
    /// The support with the known μ of the other platform and a reference μ on this one.
    support: SupportModel,
    side: PlatformSide,
    reference_mu: f64,
    /// The other platform's μ in `support` (its loads are per unit of it).
    other_reference_mu: f64,
    mass: f64,
    inertia: f64,
    k: f64,
    z: Vector8,
    p: Matrix8,
    frames: usize,
    history: Vec<MuEstimate>,
    model_acceleration: f64,
}

impl<'a> FrictionEstimator<'a> {
    /// The same estimator with the model noise `acceleration` (m/s², its equivalent on the
    /// spin) instead of [`MODEL_ACCELERATION`]: what the model does not describe, e.g. the
    /// other platform's μ known only to a few per cent.
    pub fn with_model_noise(mut self, acceleration: f64) -> Self {
        self.model_acceleration = acceleration;
        self
    }

    /// The same estimator with the other platform's μ estimated too, its prior
    /// N(`support`'s μ of the other side, `sigma`²) (see the module docs; 0, the default:
    /// known).
    pub fn with_other_mu_sigma(mut self, sigma: f64) -> Self {
        for i in 0..8 {
            self.p[(i, 7)] = 0.0;
            self.p[(7, i)] = 0.0;
        }
        self.p[(7, 7)] = sigma * sigma;
        self
    }

    /// An estimator of `side`'s μ for `part` on `support` (whose other platform's μ is taken
    /// as known), starting at `start` with standard deviations `pose_sigma` (m and rad) and
    /// `speed_sigma` (m/s and rad/s), and the prior μ ~ N(`support`'s μ of `side`,
    /// `mu_sigma`²).
    pub fn new(
        part: &'a Part,
        support: SupportModel,
        side: PlatformSide,
        start: &PlantState,
        pose_sigma: (f64, f64),
        speed_sigma: (f64, f64),
        mu_sigma: f64,
    ) -> Self {
        let second = support.second_platform().map(|s| s.mu());
        let (reference_mu, other_reference_mu) = match side {
            // No second platform: its load is zero whatever its μ.
            PlatformSide::First => (support.mu(), second.unwrap_or(1.0)),
            PlatformSide::Second => (second.unwrap_or(support.mu()), support.mu()),
        };
        let (q, v) = (start.pose, start.twist);
        let z = Vector8::from_column_slice(&[
            q.x,
            q.y,
            q.theta,
            v.vx,
            v.vy,
            v.omega,
            reference_mu,
            other_reference_mu,
        ]);
        let (ps, pa) = pose_sigma;
        let (vs, va) = speed_sigma;
        let p = Matrix8::from_diagonal(&Vector8::from_column_slice(&[
            ps * ps,
            ps * ps,
            pa * pa,
            vs * vs,
            vs * vs,
            va * va,
            mu_sigma * mu_sigma,
            0.0,
        ]));
        Self {
            part,
            support,
            side,
            reference_mu,
            other_reference_mu,
            mass: part.mass(),
            inertia: part.inertia(),
            k: (part.inertia() / part.mass()).sqrt(),
            z,
            p,
            frames: 0,
            history: Vec::new(),
            model_acceleration: MODEL_ACCELERATION,
        }
    }

    /// The estimated state.
    pub fn state(&self) -> PlantState {
        PlantState {
            pose: Pose2::new(self.z[0], self.z[1], self.z[2]),
            twist: Twist2::new(self.z[3], self.z[4], self.z[5]),
        }
    }

    /// The estimated μ.
    pub fn mu(&self) -> f64 {
        self.z[6]
    }

    /// Its standard deviation.
    pub fn sigma(&self) -> f64 {
        self.p[(6, 6)].max(0.0).sqrt()
    }

    /// The other platform's estimated μ (its prior's mean while it is taken as known).
    pub fn other_mu(&self) -> f64 {
        self.z[7]
    }

    /// Its standard deviation.
    pub fn other_sigma(&self) -> f64 {
        self.p[(7, 7)].max(0.0).sqrt()
    }

    /// The state's covariance (x, y, θ, ẋ, ẏ, θ̇, μ, μ_o).
    pub fn covariance(&self) -> &SMatrix<f64, 8, 8> {
        &self.p
    }

    /// The identification so far.
    pub fn identification(&self) -> Identification {
        Identification {
            platform: self.side,
            mu: self.mu(),
            sigma: self.sigma(),
            frames: self.frames,
            history: self.history.clone(),
        }
    }

    /// The loads per unit μ of this platform and of the other, world frame, for the part
    /// moving with the world twist `twist` at `pose` (tilt of the second platform `tilt`).
    fn loads(&self, pose: &Pose2, twist: &Twist2, tilt: &Tilt) -> (Wrench2, Wrench2) {
        let body = twist.world_to_body(pose);
        let [first, second] = self.support.platform_loads(self.part, pose, &body, tilt);
        let (this, other) = match self.side {
            PlatformSide::First => (first, second),
            PlatformSide::Second => (second, first),
        };
        (
            (this * (1.0 / self.reference_mu)).body_to_world(pose),
            (other * (1.0 / self.other_reference_mu)).body_to_world(pose),
        )
    }

    /// Advances the estimate over `h` seconds under the known world wrench `known` (force and
    /// torque about the centre of mass) of covariance `known_cov`, with the second platform
    /// tilted by `tilt`.
    pub fn predict(&mut self, h: f64, known: &Wrench2, known_cov: &Matrix3<f64>, tilt: &Tilt) {
        let st = self.state();
        let speed = st.twist.linear().norm() + self.k * st.twist.omega.abs();
        let (mu, mu_o) = (self.mu(), self.other_mu());
        let (unit, other, stuck) = if speed > REST_SPEED {
            let (u, f) = self.loads(&st.pose, &st.twist, tilt);
            (u, f, false)
        } else {
            // Possibly at rest: the push breaks away along itself past the friction limit.
            let net = *known;
            let dir = net.force();
            let n = dir.norm();
            if n == 0.0 {
                (Wrench2::ZERO, Wrench2::ZERO, true)
            } else {
                let probe = Twist2::new(dir.x / n, dir.y / n, 0.0);
                let (u, f) = self.loads(&st.pose, &probe, tilt);
                let limit = (u * mu + f * mu_o).force().norm();
                (u, f, n <= limit)
            }
        };
        let minv = Vector3::new(1.0 / self.mass, 1.0 / self.mass, 1.0 / self.inertia);
        let w = Vector3::new(known.fx, known.fy, known.torque);
        let (l, lo) = (
            Vector3::new(unit.fx, unit.fy, unit.torque),
            Vector3::new(other.fx, other.fy, other.torque),
        );
        let mut tr = Matrix8::identity();
        let mut next = self.z;
        if stuck {
            // Held by static friction: no acceleration, no information on μ.
            for i in 0..3 {
                next[i] += h * self.z[3 + i];
                tr[(i, 3 + i)] = h;
            }
        } else {
            let a = (w + lo * mu_o + l * mu).component_mul(&minv);
            let (dl, dlo) = (l.component_mul(&minv), lo.component_mul(&minv));
            for i in 0..3 {
                next[i] += h * self.z[3 + i] + 0.5 * h * h * a[i];
                next[3 + i] += h * a[i];
                tr[(i, 3 + i)] = h;
                tr[(i, 6)] = 0.5 * h * h * dl[i];
                tr[(3 + i, 6)] = h * dl[i];
                tr[(i, 7)] = 0.5 * h * h * dlo[i];
                tr[(3 + i, 7)] = h * dlo[i];
            }
        }
        // Input noise through B = [½h² M⁻¹; h M⁻¹; 0], plus the model noise.
        let mut b = SMatrix::<f64, 8, 3>::zeros();
        for i in 0..3 {
            b[(i, i)] = 0.5 * h * h * minv[i];
            b[(3 + i, i)] = h * minv[i];
        }
        let model = Matrix3::from_diagonal(&Vector3::new(
            (self.model_acceleration * self.mass).powi(2),
            (self.model_acceleration * self.mass).powi(2),
            (self.model_acceleration * self.inertia / self.k).powi(2),
        ));
        let q = b * (known_cov + model) * b.transpose();
        self.z = next;
        self.p = tr * self.p * tr.transpose() + q;
    }

    /// Corrects the estimate with a camera frame `measured` at time `t` with noise `noise`.
    pub fn update(&mut self, t: f64, measured: &Pose2, noise: &PoseNoise) {
        let r = Matrix3::from_diagonal(&Vector3::new(
            noise.position.powi(2).max(1e-18),
            noise.position.powi(2).max(1e-18),
            noise.orientation.powi(2).max(1e-18),
        ));
        let innov = Vector3::new(
            measured.x - self.z[0],
            measured.y - self.z[1],
            wrap_pi(measured.theta - self.z[2]),
        );
        let ph = self.p.fixed_view::<8, 3>(0, 0).into_owned();
        let s = self.p.fixed_view::<3, 3>(0, 0).into_owned() + r;
        let Some(s_inv) = s.try_inverse() else {
            return;
        };
        let gain = ph * s_inv;
        self.z += gain * innov;
        // Joseph form: (I − KH) P (I − KH)ᵀ + K R Kᵀ.
        let mut ikh = Matrix8::identity();
        let block = ikh.fixed_view::<8, 3>(0, 0) - gain;
        ikh.fixed_view_mut::<8, 3>(0, 0).copy_from(&block);
        self.p = ikh * self.p * ikh.transpose() + gain * r * gain.transpose();
        self.frames += 1;
        self.history.push(MuEstimate {
            t,
            mu: self.mu(),
            sigma: self.sigma(),
        });
    }
}

/// The camera displacement (in standard deviations of its position noise, at least 0.5 mm)
/// from which the part counts as moving: the estimator starts there.
const START_DISPLACEMENT: f64 = 5.0;

/// The pushers' force sensors and the camera during the acceleration stage, feeding a
/// [`FrictionEstimator`] of the first platform's μ.
///
/// The part sticks at its start until the push beats static friction, which the estimator's
/// kinetic model does not describe and noisy force readings cannot time (a reading pushed
/// over the friction limit by noise, read as a slide the camera does not see, biases μ up).
/// So the estimator starts at the first camera frame that sees the part more than
/// 5 standard deviations of its position noise (at least 0.5 mm) from its start — moving, and
/// from then on sliding, as the trajectory only speeds up — with that frame's pose, an
/// unknown velocity (0.05 m/s, 0.5 rad/s) and the prior μ.
///
/// The prior is the nominal μ with a standard deviation of `mu_prior` times it (the
/// transfer's default [`MU_PRIOR`]: how well the support is known before the push). With the
/// stated force noise the push alone identifies μ to about 5 % (see the crate's tests), no
/// better than a ±10 % prior: the prior keeps the correction from acting on a coarser
/// estimate than what was known before.
#[derive(Debug)]
pub struct PushSensing<'a> {
    part: &'a Part,
    nominal: SupportModel,
    start: Pose2,
    estimator: Option<FrictionEstimator<'a>>,
    sensors: SensorSettings,
    /// The prior's standard deviation relative to the nominal μ.
    mu_prior: f64,
    noise: GaussianNoise,
    next_frame: f64,
    /// When the estimator started (s).
    started: Option<f64>,
}

impl<'a> PushSensing<'a> {
    /// Sensing for `part` at rest at `start` on the `nominal` support (prior μ: its value, with
    /// a standard deviation of `mu_prior` times it), seeded by `seed`.
    pub fn new(
        part: &'a Part,
        nominal: &SupportModel,
        start: &Pose2,
        sensors: SensorSettings,
        mu_prior: f64,
        seed: u64,
    ) -> Self {
        Self {
            mu_prior,
            part,
            nominal: nominal.clone(),
            start: *start,
            estimator: None,
            sensors,
            noise: GaussianNoise::new(seed),
            next_frame: 0.0,
            started: None,
        }
    }

    /// One control tick starting at `t` (length `h`) in the true `state`, with the contact
    /// forces `forces(i)` (normal, tangential) held on `contacts`: a camera frame if one is
    /// due, then the prediction under the measured forces.
    pub fn on_tick(
        &mut self,
        t: f64,
        h: f64,
        state: &PlantState,
        contacts: &[PointContact],
        forces: impl Fn(usize) -> (f64, f64),
    ) {
        let camera = self.sensors.pose_noise;
        if t + 1e-9 >= self.next_frame {
            self.next_frame += 1.0 / self.sensors.camera_rate;
            let seen = camera.measure(&state.pose, &mut self.noise);
            match &mut self.estimator {
                Some(e) => e.update(t, &seen, &camera),
                None => {
                    let moved = (seen.position() - self.start.position()).norm();
                    if moved > (START_DISPLACEMENT * camera.position).max(5e-4) {
                        let mut e = FrictionEstimator::new(
                            self.part,
                            self.nominal.clone(),
                            PlatformSide::First,
                            &PlantState::at_rest(seen),
                            (camera.position.max(1e-6), camera.orientation.max(1e-5)),
                            (0.05, 0.5),
                            self.mu_prior * self.nominal.mu(),
                        );
                        e.history.push(MuEstimate {
                            t,
                            mu: e.mu(),
                            sigma: e.sigma(),
                        });
                        self.estimator = Some(e);
                        self.started = Some(t);
                    }
                }
            }
        }
        let Some(estimator) = &mut self.estimator else {
            return;
        };
        let fnoise = self.sensors.force_noise;
        let mut body = Wrench2::ZERO;
        let mut cov = Matrix3::zeros();
        for (i, c) in contacts.iter().enumerate() {
            let (f_n, f_t) = forces(i);
            let (m_n, m_t) = (
                fnoise.measure(f_n, &mut self.noise),
                fnoise.measure(f_t, &mut self.noise),
            );
            body += c.wrench(m_n, m_t);
            let g = c.wrench_matrix();
            let (sn, st) = (fnoise.sigma(m_n), fnoise.sigma(m_t));
            cov += g.column(0) * g.column(0).transpose() * (sn * sn)
                + g.column(1) * g.column(1).transpose() * (st * st);
        }
        let theta = estimator.state().pose.theta;
        let world = body.body_to_world(&Pose2::new(0.0, 0.0, theta));
        let (s, c) = theta.sin_cos();
        let r = Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0);
        let cov = r * cov * r.transpose();
        estimator.predict(h, &world, &cov, &Tilt::LEVEL);
    }

    /// The estimator, once the part moves.
    pub fn estimator(&self) -> Option<&FrictionEstimator<'a>> {
        self.estimator.as_ref()
    }

    /// The identification so far: the prior (the nominal μ, no frames) until the part moves.
    pub fn identification(&self) -> Identification {
        match &self.estimator {
            Some(e) => e.identification(),
            None => Identification {
                platform: PlatformSide::First,
                mu: self.nominal.mu(),
                sigma: self.mu_prior * self.nominal.mu(),
                frames: 0,
                history: Vec::new(),
            },
        }
    }
}
