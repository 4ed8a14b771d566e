//! Stage 3 of Fig. 1.2 (issue 17): the part slides from the release over the boundary line
//! onto the second platform, whose tilt two actuators change under feedback from the camera.
//!
//! # API
//!
//! [`TiltController::new`]`(`[`TiltSettings`]`)?` then
//! [`run`](TiltController::run)`(&`[`TiltRequest`]`, detail)` → [`TiltRun`] with a
//! [`TiltStatus`]. The request holds the part, the controller's **model** support (both
//! platforms: the first's μ as identified while pushing, the second's nominal, which the run
//! identifies), the **truth** support the slide is simulated on (the sliding-dynamics
//! pushed-body plant on two tilted platforms, [`PushedPlant::advance_moving`] through the
//! workspace's one tick loop, `cooperative_control::run_sampled`: the truth takes the
//! platform's motion too — the rotating-frame terms about its tilt axes, with the actuators'
//! rate and the rate change of each tick spread over it; the controller's models neglect
//! them), the goal, the true release
//! state, the velocity the controller believes was released, the sensors and a seed. The
//! run refuses with a typed error: no second platform in the model or the truth, a goal not
//! beyond the boundary line, bad settings, more than [`MAX_TICKS`] ticks.
//!
//! ```
//! use graspless_core_types::{Pose2, Twist2};
//! use graspless_cooperative_control::PlantState;
//! use graspless_geometry::{Part, SupportModel};
//! use graspless_transfer::sensors::SensorSettings;
//! use graspless_transfer::stage3::{TiltController, TiltRequest, TiltSettings, TiltStatus};
//!
//! let part = Part::polygon(&[[-0.03, -0.02], [0.03, -0.02], [0.03, 0.02], [-0.03, 0.02]], 36.45)?;
//! let model = SupportModel::with_friction(0.1)?.with_second_platform([[0.2, 1.0], [0.2, -1.0]], 0.12)?;
//! let truth = model.with_second_mu(0.13)?; // 8 % more than the nominal
//! let release = PlantState { pose: Pose2::new(0.0, 0.0, 0.0), twist: Twist2::new(0.9, 0.0, 0.0) };
//! let request = TiltRequest {
//!     part: &part,
//!     model: &model,
//!     truth: &truth,
//!     goal: Pose2::new(0.36, 0.01, 0.0),
//!     release,
//!     believed_velocity: release.twist,
//!     sensors: SensorSettings::default(),
//!     seed: 1,
//!     first_mu_sigma: None,
//! };
//! let run = TiltController::new(TiltSettings::default())?.run(&request, false)?;
//! assert_eq!(run.status, TiltStatus::Reached);
//! assert!(run.position_error < 1e-3);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! # What the tilt can and cannot control (§7.2's open question)
//!
//! A uniform tilt adds the pull `m g_t` at the centre of mass of the cells beyond the line.
//! Wholly on one platform the part's equations are `m v̇ = μ N L(ξ) + m g_t`,
//! `I₀ ω̇ = μ N T(ξ)`: the tilt enters the translation directly but the spin only through the
//! friction torque `T`, which depends on the tilt only through the twist the pull changes.
//! For a part on its own weight a pure translation has `T = 0` (each cell's friction is
//! proportional to its mass, so the friction acts at the centre of mass), so once the spin
//! is zero it stays zero whatever the tilt: **the orientation of a translating part is not
//! controllable by a uniform tilt**. While the part spins the tilt can only speed or slow
//! the translation, which changes how fast the spin decays: a narrow band of final
//! orientations, and the band shrinks with the spin. The position, by contrast, is fully
//! controllable while the part moves: the pull along the velocity changes the stopping
//! distance (from `v²/(2g(μ + s))` to `v²/(2g(μ − s))`, s the sine of the tilt), the pull
//! across it bends the path. While the part straddles the line the pull acts on the cells
//! beyond it only and has a torque — a brief, weak handle on the orientation. Its one use
//! would be to cancel the torque of the friction step there (the cells beyond the line, mass
//! m₂ at r₂, take the other μ: `−m₂ g (μ₂ cos α cos β − μ₁) r₂ × v̂` for a translation), but
//! that needs μ₂ − μ₁ better than the estimates know it while the part straddles the line:
//! tried on the example task's Monte Carlo (100 runs), it doubled the orientation error
//! (median 3.2 against 1.6 mrad), so the controller does not use it. Stopped on a tilt below the friction angle, the part stays.
//! (The thesis, §1.1 and §7.2, proposes the second platform's tilt for the fine positioning
//! and leaves how to control it open; the close of ch. 4 notes that the slide's final pose
//! is sensitive to μ. This is our answer, not the thesis's.)
//!
//! So the design: **the release makes the orientation right, the tilt fixes the position.**
//! The transfer releasing at the goal's orientation with no spin (a translation slide) has
//! its orientation held by the physics, and the tilt steers the centre of mass to the goal;
//! the orientation errors left are the release's (what the tracking delivers) and the torque
//! of the μ step while the part straddles the line. A release at the start's orientation
//! (the slide does the turn) keeps the orientation error its spin decay makes of the friction
//! error: the tilt cannot remove it.
//!
//! # The controller
//!
//! Every camera frame (the control rate is the camera's):
//! 1. **Estimate.** A Kalman filter ([`crate::identify::FrictionEstimator`] on the second
//!    platform) corrects the state, μ₂ and μ₁ with the frame and predicts over the tick
//!    under the known pull of the tilt and, while the platform moves, what its motion adds:
//!    the in-plane rotating-frame terms and the change of the second platform's friction
//!    with the normal load (at the estimated μ₂). μ₁ is a state with the push's
//!    identification as its prior ([`TiltSettings::first_mu_sigma`]): taken as known, its
//!    error was read as μ₂'s while the part straddles the line (about δ₁ (1 − f)/f for the
//!    share f beyond it); estimated jointly, the filter splits a friction deficit between
//!    the two by their loads and variances, and the slide before the line identifies μ₁.
//! 2. **Guide.** A receding-horizon choice of the target tilt (α, β): the tilt to move
//!    to through the actuators' profile and then hold such that a point-mass model of the slide stops the
//!    centre of mass at the goal. The model integrates (10 ms steps)
//!    `v̇ = p_f − g (μ̂₁(1 − f) + μ̂₂ f n) v̂`, f the share of the footprint beyond the
//!    line (linear in the distance of the centre of mass over the footprint's extent), the
//!    pull `p_f = g_t` wholly beyond and its component along the line's normal, times f,
//!    while straddling, and `n` the normal load's share of the weight at the centre of mass:
//!    `cos α cos β` on a still platform, less the Euler and Coriolis terms of its motion
//!    (geometry's `PlatformMotion::on_point`, from the actuators' predicted rate and
//!    acceleration; its in-plane terms join the pull, times f). Without the motion in the
//!    model and the estimator the Monte Carlo's share within 1 mm fell from 100 % to
//!    91–95 % (200 runs); two Levenberg–Marquardt steps a tick on the two angles (finite
//!    differences, backtracking), warm-started from the last tick, projected on the limits:
//!    each angle within `max_tilt` and the pull at most [`TiltSettings::pull_share`] of
//!    μ̂₂ g (so the part always stops and, stopped, stays). They minimise the predicted
//!    stop's miss squared plus `w²` times the change of tilt from the last tick squared
//!    ([`TiltSettings::change_weight`]): as the part stops the stop's sensitivity to the
//!    tilt vanishes and the plain Gauss–Newton step blew up on the residual left (the
//!    command jumped to the pull's cap in the last ticks, 58 mrad a tick at the median of
//!    200 runs); with the penalty the change per tick is below the miss over `w` and goes
//!    to zero with the sensitivity (1.8 mrad a tick at the median). A penalty rather than a
//!    hold below a speed, since it needs no threshold and lets the tilt act as long as it
//!    can still move the stop. Re-planned every tick, so the
//!    model's errors (μ₁ known to a few per cent, the straddle) are fed back; the actuators'
//!    profile (rate and acceleration) is in the model, so the law does not ask for what the actuators cannot follow.
//!
//!    **The hedge** ([`TiltSettings::hedge_sigmas`], [`TiltSettings::recourse_time`]). μ₂
//!    is learnt on the second platform alone, over the slide's last half second or so (on
//!    the example task μ̂₂'s error when the footprint is first wholly beyond the line is
//!    still the prior's, 4.2 / 9.8 % median / p95 of 300 runs, and 0.18 / 0.50 % at the
//!    stop). Chosen at μ̂₂ alone (certainty equivalence), the tilt follows every early swing
//!    of the estimate, and actuators that are slow to reverse (at 2 rad/s² the rate limit
//!    takes 0.1 s to reach, a reversal of it 0.2 s) cannot undo it before the stop: on the
//!    example task's 1000-run Monte Carlo at 2 rad/s² 94.6 % landed within 1 mm, and 100 %
//!    when the guidance was given the true μ's (the estimate, not the model or the
//!    actuators' profile, was what missed; the worst runs' timelines: the example's
//!    `--worst`). So the law chooses over two friction scenarios μ̂₂ ∓ kσ̂ (k = 3) that
//!    share the first move: the actuators head for a first target for the recourse time
//!    (30 ms), then each scenario for its own target
//!    (the guidance's `choose_hedged`); the objective is the two scenarios'
//!    predicted misses squared plus `w²` times the first target's change from the last tick
//!    and each scenario's departure from the first target (six unknowns, one
//!    Levenberg–Marquardt step a tick, warm-started). The first target is applied: a tilt
//!    from which either scenario can still stop at the goal, rather than the tilt that bets
//!    on μ̂₂; it moves only while a scenario misses. As σ̂ shrinks the scenarios merge.
//!    Measured (1000 runs, share within 1 mm and 0.01 rad at 2 rad/s², with two steps a
//!    tick): k = 3 with a recourse after 20, 30, 50 ms 99.0, 99.5, 98.2 %; k = 2 after 30,
//!    50, 100 ms 98.7, 98.0, 95.0 %; k = 1 after 10, 50, 100, 200 ms 97.3, 96.6, 94.5,
//!    94.7 %; k = 4 after 50 ms 98.3 %. The default (k = 3, 30 ms, one step a tick):
//!    2 rad/s² 99.4 % (0.206 / 0.534 / 3.77 mm median / p95 / max), 5 rad/s² 99.8 %
//!    (0.159 / 0.362 / 1.17), 10 rad/s² 100 % (0.145 / 0.311 / 0.526; the law at μ̂₂ alone
//!    0.148 / 0.324 / 0.526). Two steps a tick gave 99.5 % and 100 % at 2 and 5 rad/s² for
//!    twice the guidance's work; one step costs about 9 % more instructions than the law
//!    at μ̂₂ alone in the whole example (callgrind, 20 runs a tilt row: 8.45 → 9.21 G, two
//!    steps 10.44 G; the guidance itself 0.66 → 1.39 G). Tried at 2 rad/s² and not kept:
//!    the change weight 0, 0.2, 0.5 m/rad (90.4, 93.2, 82.2 % against 94.6 % at 0.05),
//!    the estimator's model noise 0.02, 0.1 m/s² (93.7, 94.8 %), the pull's cap at 0.5 of
//!    μ̂₂ g (94.5 %: the cap never bound in the worst runs). `hedge_sigmas` 0 is the law
//!    before the hedge.
//! 3. **Apply.** Wholly on the second platform, the target. Before the line and while the
//!    part straddles it, only the target's pull along the direction without torque (the
//!    line's normal before it; the centroid of the cells beyond it while straddling): the
//!    tilt leaves the spin alone, since the release made the orientation right.
//! 4. **Actuate.** Each angle moves towards the command with its rate within
//!    `max_tilt_rate` and its acceleration within `max_tilt_accel`, braking in time to stop
//!    on it ([`actuators`], the profile the hardware agents' tilt platform runs too), linearly
//!    over the tick. The guidance predicts with the same profile from the actuators' angle
//!    and rate.
//!
//! # After the stop
//!
//! When the part comes to rest (the truth's stop stands for a rest detector: an
//! idealisation, a camera would see the stop some frames later) the platform may still be
//! moving, and it must be level again for the next part. What the controller does: it sets
//! the platform level at once, at the rate limit and at an acceleration bounded by the stick
//! condition on its model. As the platform levels the tilt's pull falls (after an axis
//! moving away from level has braked), and the Euler term of the angular acceleration `a`
//! changes the normal load at the centre of mass by at most `a (|ρ_x| + |ρ_y|)` (ρ from the
//! pivot), so the part stays while
//! `|p| + 2 r² |ρ| ≤ μ₂⁻ (g cos α cos β − a (|ρ_x| + |ρ_y|))`, p the pull per unit mass at the
//! largest tilt of the move (braking included), r the rate limit (the centrifugal pull), μ₂⁻
//! the estimate less two standard deviations; the controller spends
//! [`TiltSettings::level_share`] of that margin. (Finishing the last set-point first, the
//! other choice, braked at the full acceleration with the pull near its cap and restarted
//! parts in the screening of the example task.) The truth keeps running throughout: at rest
//! each tick the pushed-body plant checks the stick (its friction-limit test with the
//! platform's pull and motion load), and a part that breaks away slides again until it
//! stops ([`TiltRun::restarts`], [`TiltRun::creep`]). The run ends when the part rests on the
//! level, still platform, or at
//! [`TiltSettings::duration`] (status [`TiltStatus::Moving`]).

pub mod actuators;
mod guidance;
pub(crate) mod run;

pub use actuators::{TiltActuators, TiltLimits, MAX_TILT, MAX_TILT_ACCEL, MAX_TILT_RATE};

use crate::error::{positive, TransferError};
use crate::identify::{Identification, MU_PRIOR};
use crate::sensors::SensorSettings;
use graspless_cooperative_control::PlantState;
#[cfg(doc)]
use graspless_cooperative_control::PushedPlant;
use graspless_core_types::{Pose2, Twist2};
use graspless_geometry::support::Tilt;
use graspless_geometry::{Part, SupportModel};
use serde::{Deserialize, Serialize};

/// The longest stage-3 run (s): a ceiling on its work.
pub const MAX_DURATION: f64 = 60.0;
/// The most control ticks of one run (`duration × camera_rate`): a ceiling on its work.
pub const MAX_TICKS: usize = 200_000;

/// Settings of the stage-3 controller. Every field has a documented default.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TiltSettings {
    /// The actuators' limits (default [`TiltLimits::default`]).
    pub limits: TiltLimits,
    /// The longest run (s, in (0, [`MAX_DURATION`]]; default 20).
    pub duration: f64,
    /// The largest pull as a share of the second platform's friction deceleration μ̂₂ g (in
    /// (0, 1); default 0.8): below one the part always stops and, stopped, stays.
    pub pull_share: f64,
    /// The prior's standard deviation of μ₂ relative to its nominal value (default
    /// [`MU_PRIOR`], that of a uniform ±10 %).
    pub mu_prior: f64,
    /// Standard deviation of the believed release velocity (m/s; default 0.02).
    pub speed_sigma: f64,
    /// Standard deviation of the believed release spin (rad/s; default 0.2).
    pub spin_sigma: f64,
    /// The estimator's model noise on the acceleration (m/s²; default 0.05, about what the
    /// first platform's μ known to 5 % leaves unexplained).
    pub model_noise: f64,
    /// The share of the stick margin the leveling after the stop may spend on the Euler
    /// load of the platform's angular acceleration (in (0, 1]; default 0.5; see
    /// [the module docs](self#after-the-stop)).
    pub level_share: f64,
    /// The weight of the change of tilt against the predicted stop's miss in the guidance's
    /// objective (m/rad, ≥ 0; default 0.05: a change of 1 mrad is made only when it moves
    /// the predicted stop by more than about 50 µm, 1/20 of the 1 mm tolerance). It keeps
    /// the command from jumping as the part stops and the tilt loses its hold on the stop
    /// (see [the module docs](self#the-controller)); 0 is the plain Gauss–Newton step.
    pub change_weight: f64,
    /// The standard deviation of the first platform's μ as the stage-3 estimator's prior,
    /// relative to the model's (identified) μ₁ (≥ 0; default 0.045: the push identifies μ₁
    /// on the example task with σ 4.2–4.7 % of it and errors of median 3.0 %, p95 8.6 %,
    /// 200 runs): the estimator estimates μ₁ with μ₂ so that, while the part
    /// straddles the line, the friction error of the cells still on the first platform is
    /// not read as μ₂'s. 0 takes μ₁ as known. Used where the request brings no σ of its own
    /// ([`TiltRequest::first_mu_sigma`]; the transfer passes its identification's: on the
    /// example task's 1000-run Monte Carlo the two give the same errors, 0.148 / 0.324 /
    /// 0.526 mm median / p95 / max against 0.147 / 0.324 / 0.518, 100 % within).
    pub first_mu_sigma: f64,
    /// The hedge of the guidance against the μ₂ estimate's error, in its standard
    /// deviations (≥ 0; default 3): the law chooses the tilt to head for now such that
    /// both scenarios μ̂₂ ± 3σ̂ can still stop at the goal with their own tilt after
    /// [`Self::recourse_time`] (see [the module docs](self#the-controller)). 0 is the
    /// certainty-equivalent choice at μ̂₂ alone (the law before the hedge).
    pub hedge_sigmas: f64,
    /// When the hedge's scenarios may move to their own tilts (s, in (0, 1]; default 0.03,
    /// three camera frames at 100 Hz).
    pub recourse_time: f64,
}

impl Default for TiltSettings {
    fn default() -> Self {
        Self {
            limits: TiltLimits::default(),
            duration: 20.0,
            pull_share: 0.8,
            mu_prior: MU_PRIOR,
            speed_sigma: 0.02,
            spin_sigma: 0.2,
            model_noise: 0.05,
            level_share: 0.5,
            change_weight: 0.05,
            first_mu_sigma: 0.045,
            hedge_sigmas: 3.0,
            recourse_time: 0.03,
        }
    }
}

impl TiltSettings {
    /// Checks every field.
    pub fn validate(&self) -> Result<Self, TransferError> {
        self.limits.validate()?;
        positive("stage3.duration", self.duration)?;
        if self.duration > MAX_DURATION {
            return Err(TransferError::setting(
                "stage3.duration",
                format!("must be at most {MAX_DURATION} s"),
            ));
        }
        positive("stage3.pull_share", self.pull_share)?;
        if self.pull_share >= 1.0 {
            return Err(TransferError::setting(
                "stage3.pull_share",
                "must be below 1 (else the pull may beat the friction)",
            ));
        }
        positive("stage3.mu_prior", self.mu_prior)?;
        positive("stage3.speed_sigma", self.speed_sigma)?;
        positive("stage3.spin_sigma", self.spin_sigma)?;
        positive("stage3.model_noise", self.model_noise)?;
        positive("stage3.level_share", self.level_share)?;
        if self.level_share > 1.0 {
            return Err(TransferError::setting(
                "stage3.level_share",
                "must be at most 1 (the whole stick margin)",
            ));
        }
        for (name, v) in [
            ("stage3.change_weight", self.change_weight),
            ("stage3.first_mu_sigma", self.first_mu_sigma),
            ("stage3.hedge_sigmas", self.hedge_sigmas),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(TransferError::setting(
                    name,
                    "must be finite and non-negative",
                ));
            }
        }
        positive("stage3.recourse_time", self.recourse_time)?;
        if self.recourse_time > 1.0 {
            return Err(TransferError::setting(
                "stage3.recourse_time",
                "must be at most 1 s",
            ));
        }
        Ok(*self)
    }
}

/// What one stage-3 run starts from and knows.
#[derive(Debug, Clone, Copy)]
pub struct TiltRequest<'a> {
    /// The part.
    pub part: &'a Part,
    /// The controller's model: both platforms, the first's μ as identified, the second's
    /// nominal (the prior of its identification).
    pub model: &'a SupportModel,
    /// The true support the slide is simulated on (both platforms).
    pub truth: &'a SupportModel,
    /// The goal (on the second platform).
    pub goal: Pose2,
    /// The true state at release.
    pub release: PlantState,
    /// The release velocity the controller believes (e.g. the commanded one): the mean of
    /// its prior; the pose's prior is the first camera frame.
    pub believed_velocity: Twist2,
    /// The camera (its noise and rate; the control rate is the camera's).
    pub sensors: SensorSettings,
    /// Seed of the camera noise.
    pub seed: u64,
    /// The standard deviation of the model's μ₁ (absolute): the push's identification's σ
    /// when there was one (the transfer passes it). `None` takes
    /// [`TiltSettings::first_mu_sigma`] × μ₁.
    pub first_mu_sigma: Option<f64>,
}

/// How a stage-3 run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TiltStatus {
    /// At rest within 1 mm and 0.01 rad of the goal.
    Reached,
    /// At rest outside them.
    Missed,
    /// Still moving at the run's duration (the ceiling).
    Moving,
}

/// One control tick.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TiltSample {
    /// Time since release (s).
    pub t: f64,
    /// The true pose at the start of the tick.
    pub pose: Pose2,
    /// The estimated pose (after the frame).
    pub estimate: Pose2,
    /// The tilt at the start of the tick.
    pub tilt: Tilt,
    /// The tilt the law asked for (before the actuators' rate limit).
    pub command: Tilt,
    /// The estimated μ₂.
    pub mu: f64,
    /// Its standard deviation.
    pub sigma: f64,
    /// Where the guidance's model predicts the centre of mass stops under the command
    /// (world x, y; `None` after the stop, below the hold speed or with no stop in the
    /// horizon).
    pub predicted_stop: Option<[f64; 2]>,
}

/// A moment of the run: when and where.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StageMark {
    /// Time since release (s).
    pub t: f64,
    /// The true pose.
    pub pose: Pose2,
}

/// A stage-3 run: from release to rest under tilt feedback.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TiltRun {
    /// How it ended.
    pub status: TiltStatus,
    /// Where the part rests at the end, the platform level and still (or where it was at
    /// the duration).
    pub final_pose: Pose2,
    /// Distance to the goal (m).
    pub position_error: f64,
    /// Orientation error wrapped to [0, π] (rad).
    pub orientation_error: f64,
    /// Time from release to the end (s): the part at rest on the level, still platform.
    pub duration: f64,
    /// When and where the part first came to rest (`None`: it never did).
    pub stop: Option<StageMark>,
    /// How often the part started sliding again after a stop (the platform's leveling
    /// beat the static friction).
    pub restarts: usize,
    /// How far the centre of mass moved from the first stop to the end (m).
    pub creep: f64,
    /// The acceleration the platform was levelled with after the stop (rad/s²; 0 if the
    /// run did not get to level it).
    pub level_accel: f64,
    /// When the footprint first reached the second platform (`None`: never).
    pub entry: Option<StageMark>,
    /// The largest |α|, |β| the actuators reached (rad).
    pub peak_tilt: f64,
    /// The largest rate of either angle (rad/s).
    pub peak_rate: f64,
    /// The largest acceleration of either angle (rad/s², rate change over a tick).
    pub peak_accel: f64,
    /// The second platform's μ identified on the way (its history with `detail`).
    pub identification: Identification,
    /// Every tick (with `detail`; else empty).
    pub samples: Vec<TiltSample>,
}

/// The stage-3 controller (see the module docs).
#[derive(Debug, Clone, Copy)]
pub struct TiltController {
    settings: TiltSettings,
}

impl TiltController {
    /// The controller with validated `settings`.
    pub fn new(settings: TiltSettings) -> Result<Self, TransferError> {
        Ok(Self {
            settings: settings.validate()?,
        })
    }

    /// The settings.
    pub fn settings(&self) -> &TiltSettings {
        &self.settings
    }

    /// Runs the controlled slide of `request` on its truth; with `detail`, every tick and the
    /// estimate's history are kept.
    pub fn run(&self, request: &TiltRequest<'_>, detail: bool) -> Result<TiltRun, TransferError> {
        run::run(&self.settings, request, detail)
    }
}

#[cfg(test)]
mod tests;
