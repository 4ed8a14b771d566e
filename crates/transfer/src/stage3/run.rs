//! The stage-3 loop: the estimator, the guidance law and the actuators as a controller of
//! the workspace's one tick loop, on the true plant.

use super::guidance::{Hedge, SlideModel};
use super::{
    StageMark, TiltActuators, TiltLimits, TiltRequest, TiltRun, TiltSample, TiltSettings,
    TiltStatus, MAX_TICKS,
};
use crate::error::TransferError;
use crate::identify::{FrictionEstimator, PlatformSide};
use crate::planner::{ORIENTATION_TOLERANCE, POSITION_TOLERANCE};
use crate::sensors::SensorSettings;
use graspless_cooperative_control::{
    run_sampled, ControlError, HeldInput, PlantState, PushedPlant, SampledController, TickRule,
};
use graspless_core_types::noise::GaussianNoise;
use graspless_core_types::{angle::wrap_pi, Twist2, Wrench2};
use graspless_geometry::support::{Footprint, PlatformMotion, Tilt};
use graspless_geometry::{Part, SupportModel};
use graspless_sliding_dynamics::SimulationSettings;
use nalgebra::{Matrix3, Vector2};

/// Speed (m/s) under which the law holds its last choice (the part is stopping: nothing
/// left to steer, and the direction of motion is noise).
const HOLD_SPEED: f64 = 1e-4;

/// The footprint's extent along the world direction `n` from the centre of mass at the
/// orientation `theta`: (behind, ahead).
fn extent(part: &Part, theta: f64, n: Vector2<f64>) -> (f64, f64) {
    let nb = graspless_core_types::Pose2::new(0.0, 0.0, theta).inverse_rotate(n);
    part.outline(64)
        .iter()
        .map(|q| q.dot(&nb))
        .fold((0.0f64, 0.0f64), |(lo, hi), d| (lo.min(d), hi.max(d)))
}

/// A probe tilt (rad) whose pull measures the share of the weight beyond the line.
const PROBE: f64 = 0.01;

/// The slowest leveling acceleration (rad/s²): 1.3 s to level from 5° (its Euler load at
/// 0.3 m from the pivot, 0.15 m/s², is 1.5 % of the weight).
const LEVEL_ACCEL_MIN: f64 = 0.5;

/// What the loop does.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Phase {
    /// Steering the sliding part.
    Steer,
    /// The part stopped: the platform back to level, at the leveling limits.
    Level,
}

/// The leveling acceleration (rad/s²) of [`TiltFeedback::leveling_limits`] for a part at
/// rest at `rho` from the pivot under the pull `pull` (m/s², per unit mass) of `tilt`, with
/// the friction coefficient `mu`: `share` of the stick margin, within
/// [[`LEVEL_ACCEL_MIN`], the actuators' limit].
pub(crate) fn leveling_accel(
    limits: &TiltLimits,
    share: f64,
    g: f64,
    tilt: &Tilt,
    pull: f64,
    rho: Vector2<f64>,
    mu: f64,
) -> f64 {
    let lever = rho.x.abs() + rho.y.abs();
    let r = limits.max_tilt_rate;
    let spare = g * tilt.normal_factor() - (pull + 2.0 * r * r * rho.norm()) / mu;
    let accel = if lever > 0.0 {
        share * spare / lever
    } else {
        f64::INFINITY
    };
    accel.clamp(
        LEVEL_ACCEL_MIN.min(limits.max_tilt_accel),
        limits.max_tilt_accel,
    )
}

struct TiltFeedback<'a> {
    /// The hedge's scenarios μ̂₂ ± `hedge_sigmas` σ̂ (0: the certainty-equivalent choice).
    hedge_sigmas: f64,
    /// The recourse time in model steps.
    recourse_steps: usize,
    /// The last tick's hedged choice (its warm start).
    hedge: Hedge,
    part: &'a Part,
    model: &'a SupportModel,
    goal: graspless_core_types::Pose2,
    limits: TiltLimits,
    slide: SlideModel,
    g: f64,
    /// The boundary line's normal, towards the second platform.
    normal: Vector2<f64>,
    sensors: SensorSettings,
    noise: GaussianNoise,
    estimator: FrictionEstimator<'a>,
    tilt: Tilt,
    /// The actuators' angles and rates (their angles are `tilt`).
    actuators: TiltActuators,
    target: Tilt,
    detail: bool,
    samples: Vec<TiltSample>,
    peak_tilt: f64,
    peak_rate: f64,
    peak_accel: f64,
    entry: Option<StageMark>,
    stopped: bool,
    phase: Phase,
    /// The leveling limits (chosen when the actuators have come to rest after the stop).
    level: TiltLimits,
    /// The share of the stick margin the leveling may use.
    level_share: f64,
    /// The first stop.
    stop: Option<StageMark>,
    /// How often the part started moving again after a stop.
    restarts: usize,
    /// Whether the truth was at rest after the last tick.
    resting: bool,
}

impl TiltFeedback<'_> {
    /// One tick of the actuators towards `applied` within `limits`, the peaks and the
    /// sample (`command` the law's target): the tick's held input.
    #[allow(clippy::too_many_arguments)]
    fn actuate(
        &mut self,
        t: f64,
        h: f64,
        state: &PlantState,
        estimate: graspless_core_types::Pose2,
        command: Tilt,
        applied: Tilt,
        limits: TiltLimits,
        predicted_stop: Option<[f64; 2]>,
    ) -> (Tilt, [f64; 2]) {
        let before = self.actuators.rates();
        let next = self.actuators.step(&applied, &limits, h);
        let after = self.actuators.rates();
        // The platform's angular acceleration over the tick: the actuators' rate change at
        // its start spread over it (the truth's; the controller's models neglect it).
        let accel = if h > 0.0 {
            [(after[0] - before[0]) / h, (after[1] - before[1]) / h]
        } else {
            [0.0, 0.0]
        };
        if self.detail {
            self.samples.push(TiltSample {
                t,
                pose: state.pose,
                estimate,
                tilt: self.tilt,
                command,
                mu: self.estimator.mu(),
                sigma: self.estimator.sigma(),
                predicted_stop,
            });
        }
        self.peak_tilt = self.peak_tilt.max(next.magnitude());
        if h > 0.0 {
            let rate = (next.alpha - self.tilt.alpha)
                .abs()
                .max((next.beta - self.tilt.beta).abs())
                / h;
            self.peak_rate = self.peak_rate.max(rate);
            self.peak_accel = self.peak_accel.max(accel[0].abs().max(accel[1].abs()));
        }
        (next, accel)
    }

    /// The limits to level the platform with from the actuators' state now, the part at rest
    /// at the estimated pose: the acceleration [`leveling_accel`] allows at the largest tilt
    /// of the move (the tilt now, or where an axis moving away from level stops braking at
    /// that acceleration: a few fixed-point passes), μ₂⁻ the estimate less two standard
    /// deviations.
    fn leveling_limits(&self) -> TiltLimits {
        let Some(second) = self.model.second_platform() else {
            return self.limits;
        };
        let pose = self.estimator.state().pose;
        let mu = self.estimator.mu();
        let mu_lo = (mu - 2.0 * self.estimator.sigma()).max(0.5 * mu).max(1e-6);
        let rho = pose.position() - second.pivot();
        let worst = |a: f64| {
            let far = |x: &super::actuators::Actuator| {
                if x.angle * x.rate > 0.0 {
                    x.angle + x.rate * x.rate.abs() / (2.0 * a)
                } else {
                    x.angle
                }
            };
            Tilt {
                alpha: far(&self.actuators.alpha),
                beta: far(&self.actuators.beta),
            }
        };
        let mut accel = self.limits.max_tilt_accel;
        for _ in 0..4 {
            let tilt = worst(accel);
            let pull = self.model.gravity_at(self.part, &pose, &tilt);
            let pull = Vector2::new(pull.fx, pull.fy).norm() / self.part.mass();
            accel = accel.min(leveling_accel(
                &self.limits,
                self.level_share,
                self.g,
                &tilt,
                pull,
                rho,
                mu_lo,
            ));
        }
        TiltLimits {
            max_tilt_accel: accel,
            ..self.limits
        }
    }

    /// The share of the part's weight on the second platform at the estimated pose, and the
    /// direction of a pull without torque (towards the centroid of the cells beyond the line
    /// while straddling; the line's normal before it; none wholly beyond).
    ///
    /// Two probe pulls, along x and along −y: the force is the mass beyond the line times the
    /// pull, the torque its centroid's lever r: τx = −r_y F, τy = −r_x F. Wholly on one side
    /// the first tells (no pull: before the line; the whole weight's without torque: beyond),
    /// so a straddling tick cuts the footprint twice (it was three times, with a footprint
    /// query first).
    fn share(&self, pose: &graspless_core_types::Pose2) -> (f64, Option<Vector2<f64>>) {
        let along_x = Tilt {
            alpha: 0.0,
            beta: PROBE,
        };
        let wx = self.model.gravity_at(self.part, pose, &along_x);
        if !(wx.fx > 0.0) {
            return (0.0, Some(self.normal));
        }
        let full = self.part.mass() * along_x.in_plane_gravity(self.g).x;
        if wx.fx == full && wx.torque == 0.0 {
            return (1.0, None);
        }
        let along_y = Tilt {
            alpha: PROBE,
            beta: 0.0,
        };
        let wy = self.model.gravity_at(self.part, pose, &along_y);
        let share = (wx.fx / full).clamp(0.0, 1.0);
        let lever = Vector2::new(wy.torque / wy.fy, -wx.torque / wx.fx);
        let lever = lever.try_normalize(1e-12).unwrap_or(self.normal);
        (share, Some(lever))
    }
}

impl SampledController for TiltFeedback<'_> {
    fn command(
        &mut self,
        _k: usize,
        t: f64,
        h: f64,
        state: &PlantState,
    ) -> Result<HeldInput, ControlError> {
        if self.phase != Phase::Steer {
            // The part is at rest: the platform back to level (the law and the estimator
            // rest; the truth checks the stick).
            let estimate = self.estimator.state().pose;
            let level = Tilt::LEVEL;
            let (next, accel) = self.actuate(t, h, state, estimate, level, level, self.level, None);
            let held = HeldInput::tilt_moving(self.tilt, next, accel);
            self.tilt = next;
            return Ok(held);
        }
        let camera = self.sensors.pose_noise;
        let seen = camera.measure(&state.pose, &mut self.noise);
        self.estimator.update(t, &seen, &camera);
        let est = self.estimator.state();
        if self.entry.is_none() && self.model.footprint(self.part, &state.pose) != Footprint::First
        {
            self.entry = Some(StageMark {
                t,
                pose: state.pose,
            });
        }
        let (_, lever) = self.share(&est.pose);
        // The model at the estimates of both μ's (μ₁'s moves only with its prior on,
        // `TiltSettings::first_mu_sigma`).
        let model = SlideModel {
            mu1: self.estimator.other_mu().max(1e-3),
            mu2: self.estimator.mu().max(1e-3),
            ..self.slide
        };
        let v = est.twist.linear();
        let mut predicted = None;
        if v.norm() > HOLD_SPEED {
            if self.hedge_sigmas > 0.0 {
                self.hedge = model.choose_hedged(
                    est.pose.position(),
                    v,
                    self.actuators,
                    self.hedge,
                    self.goal.position(),
                    self.estimator.sigma() * self.hedge_sigmas,
                    self.recourse_steps,
                );
                self.target = self.hedge.first;
            } else {
                self.target = model.choose(
                    est.pose.position(),
                    v,
                    self.actuators,
                    self.target,
                    self.goal.position(),
                );
            }
            if self.detail {
                predicted = model
                    .stop(est.pose.position(), v, self.actuators, self.target)
                    .map(|s| [s.x, s.y]);
            }
        }
        let applied = model.applied(&self.target, lever);
        let (next, accel) = self.actuate(
            t,
            h,
            state,
            est.pose,
            self.target,
            applied,
            self.limits,
            predicted,
        );
        // The estimator's prediction under the pull it knows (the tilt at mid-tick) and, with
        // the platform moving, what its motion changes: the in-plane rotating-frame terms and
        // the change of the second platform's friction with the normal load (at the
        // estimated μ₂; the estimator's own load is the still platform's).
        let mid = Tilt {
            alpha: 0.5 * (self.tilt.alpha + next.alpha),
            beta: 0.5 * (self.tilt.beta + next.beta),
        };
        let motion = PlatformMotion {
            tilt: mid,
            rate: if h > 0.0 {
                [
                    (next.alpha - self.tilt.alpha) / h,
                    (next.beta - self.tilt.beta) / h,
                ]
            } else {
                [0.0, 0.0]
            },
            acceleration: accel,
        };
        let known = if motion.is_still() {
            self.model.gravity_at(self.part, &est.pose, &mid)
        } else {
            let body = est.twist.world_to_body(&est.pose);
            let pull = self.model.pull_moving(self.part, &est.pose, &motion, &body);
            let change = if body == Twist2::ZERO {
                Wrench2::ZERO
            } else {
                let [_, still] = self.model.platform_loads(self.part, &est.pose, &body, &mid);
                let [_, moving] = self
                    .model
                    .platform_loads_moving(self.part, &est.pose, &body, &motion, &body);
                (moving - still).body_to_world(&est.pose) * (self.estimator.mu() / self.slide.mu2)
            };
            pull + change
        };
        self.estimator.predict(h, &known, &Matrix3::zeros(), &mid);
        let held = HeldInput::tilt_moving(self.tilt, next, accel);
        self.tilt = next;
        Ok(held)
    }

    fn after(&mut self, _k: usize, t: f64, h: f64, state: &PlantState) -> bool {
        let rest = state.twist == Twist2::ZERO;
        if self.phase == Phase::Steer {
            if rest {
                self.stop = Some(StageMark {
                    t: t + h,
                    pose: state.pose,
                });
                self.level = self.leveling_limits();
                self.phase = Phase::Level;
            }
        } else if self.resting && !rest {
            self.restarts += 1;
        }
        self.resting = rest;
        let still = self.actuators.rates() == [0.0, 0.0];
        if self.phase == Phase::Level && rest && still && self.tilt.is_level() {
            self.stopped = true;
            return false;
        }
        true
    }
}

/// [`super::TiltController::run`].
pub(super) fn run(
    settings: &TiltSettings,
    request: &TiltRequest<'_>,
    detail: bool,
) -> Result<TiltRun, TransferError> {
    let sensors = request.sensors.validate()?;
    request.goal.validate()?;
    let (Some(second), Some(_)) = (
        request.model.second_platform(),
        request.truth.second_platform(),
    ) else {
        return Err(TransferError::setting(
            "platform2",
            "stage 3 needs a second platform in the model and the truth",
        ));
    };
    if !second.contains(request.goal.position()) {
        return Err(TransferError::setting(
            "platform2",
            "the goal must lie beyond the boundary line, on platform 2",
        ));
    }
    let ticks = settings.duration * sensors.camera_rate;
    if !(ticks <= MAX_TICKS as f64) {
        return Err(TransferError::setting(
            "stage3.duration",
            format!(
                "{ticks} control ticks (duration × camera_rate) exceed the ceiling {MAX_TICKS}"
            ),
        ));
    }
    let first_mu_sigma = match request.first_mu_sigma {
        Some(s) if s.is_finite() && s >= 0.0 => s,
        Some(s) => {
            return Err(TransferError::setting(
                "first_mu_sigma",
                format!("must be finite and non-negative, got {s}"),
            ))
        }
        None => settings.first_mu_sigma * request.model.mu(),
    };
    let camera = sensors.pose_noise;
    let mut noise = GaussianNoise::new(request.seed);
    let first = camera.measure(&request.release.pose, &mut noise);
    let believed = PlantState {
        pose: first,
        twist: request.believed_velocity,
    };
    let estimator = FrictionEstimator::new(
        request.part,
        request.model.clone(),
        PlatformSide::Second,
        &believed,
        (camera.position.max(1e-6), camera.orientation.max(1e-5)),
        (settings.speed_sigma, settings.spin_sigma),
        settings.mu_prior * second.mu(),
    )
    .with_model_noise(settings.model_noise)
    .with_other_mu_sigma(first_mu_sigma);
    let truth = PushedPlant::new(
        request.part.clone(),
        request.truth.clone(),
        SimulationSettings::default(),
    )?;
    let mut fb = TiltFeedback {
        hedge_sigmas: settings.hedge_sigmas,
        recourse_steps: SlideModel::steps(settings.recourse_time),
        hedge: Hedge::level(),
        part: request.part,
        model: request.model,
        goal: request.goal,
        limits: settings.limits,
        slide: SlideModel {
            mu1: request.model.mu(),
            mu2: second.mu(),
            g: request.model.gravity(),
            normal: second.normal(),
            offset: -second.distance(Vector2::zeros()),
            extent: extent(request.part, request.release.pose.theta, second.normal()),
            limits: settings.limits,
            pull_share: settings.pull_share,
            pivot: second.pivot(),
            change_weight: settings.change_weight,
        },
        g: request.model.gravity(),
        normal: second.normal(),
        sensors,
        noise,
        estimator,
        tilt: Tilt::LEVEL,
        actuators: TiltActuators::default(),
        target: Tilt::LEVEL,
        detail,
        samples: Vec::new(),
        peak_tilt: 0.0,
        peak_rate: 0.0,
        peak_accel: 0.0,
        entry: None,
        stopped: false,
        phase: Phase::Steer,
        level: settings.limits,
        level_share: settings.level_share,
        stop: None,
        restarts: 0,
        resting: false,
    };
    let rule = TickRule::new(settings.duration, sensors.camera_rate)?;
    let end = run_sampled(&truth, &rule, request.release, &mut fb)?;
    let duration = rule.time(end.ticks - 1) + rule.step(end.ticks - 1);
    let final_pose = end.state.pose;
    let position_error = (final_pose.position() - request.goal.position()).norm();
    let orientation_error = wrap_pi(final_pose.theta - request.goal.theta).abs();
    let status = if !fb.stopped {
        TiltStatus::Moving
    } else if position_error <= POSITION_TOLERANCE && orientation_error <= ORIENTATION_TOLERANCE {
        TiltStatus::Reached
    } else {
        TiltStatus::Missed
    };
    let mut identification = fb.estimator.identification();
    if !detail {
        identification.history = Vec::new();
    }
    Ok(TiltRun {
        status,
        final_pose,
        position_error,
        orientation_error,
        duration,
        entry: fb.entry,
        peak_tilt: fb.peak_tilt,
        peak_rate: fb.peak_rate,
        peak_accel: fb.peak_accel,
        stop: fb.stop,
        restarts: fb.restarts,
        creep: fb
            .stop
            .map_or(0.0, |s| (final_pose.position() - s.pose.position()).norm()),
        level_accel: if fb.phase == Phase::Level {
            fb.level.max_tilt_accel
        } else {
            0.0
        },
        identification,
        samples: fb.samples,
    })
}
