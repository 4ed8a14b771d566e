//! The thrower's simulated back end: the fence's rigid-body dynamics under the PD loop
//! (sampled at the servo rate, zero-order hold, torque saturated), the 2000-count encoder
//! that the loop reads (quantised angle, windowed-difference speed), the part riding the
//! fence until the fence would have to pull it (release), and the ch. 4 slide on the support.
//!
//! It reads only the stream: the axis, the stopper, the part's placed pose and the swing. It
//! works out for itself where the part sits on the fence and checks that it really touches
//! the fence and the stopper; it never evaluates (4.67)–(4.69).
//!
//! While the part rides the fence the two turn together about the axis O — sliding-dynamics'
//! [`PivotedPart`] integrates `(J + I₀ + m |Oo|²) θ̈ = τ − b θ̇ + T_O` (this back end only
//! samples the PD loop and reads the encoder); at rest the part sticks while the torque is
//! within `|T_O|`. The fence and the V-shaped stopper hold the part against the centrifugal
//! force but can only push it forward: the push they must give along the centre of mass's
//! direction of motion is the plant's inverse dynamics `N = (m a_o − F_support) · t̂`
//! ([`PivotedPart::push`]), and the part leaves the fence when N would turn negative
//! (the fence brakes faster than friction alone brakes the part) once the reference has
//! stopped. Before that the V-block is taken to cradle the part through the loop's small
//! speed ripples (encoder quantisation, ramp overshoot); the smallest N seen before the
//! stop is reported ([`ThrowRun::min_push`]), negative when a real part could have lifted
//! off the fence early.

use super::agent::{ThrowerCommand, AGENT};
use super::{FenceThrower, PdLoop};
use crate::backend::{Backend, CommandStream};
use crate::AgentError;
use graspless_core_types::{angle::wrap_pi, Pose2, Twist2};
use graspless_geometry::{Part, SupportModel};
use graspless_sliding_dynamics::plant::pivot::{PivotedPart, RotorState};
use graspless_sliding_dynamics::plant::PushedPlant;
use graspless_sliding_dynamics::{SimulationSettings, SlideSimulator};
use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

/// Tolerance (m) on the part touching the fence and the stopper.
pub const SEAT_TOLERANCE: f64 = 1e-6;

/// Time allowed after the reference stops for the part to leave (s).
const RELEASE_WINDOW: f64 = 2.0;

/// Sub-steps of the dynamics per servo period.
const SUBSTEPS: usize = 4;

/// The most servo ticks one throw may take (the swing's ramp, cruise and release window
/// times the servo rate): a throw asking for more (a crawling swing, a GHz servo) is refused
/// before any tick ([`AgentError::Setting`] on `servo_rate`).
pub const MAX_SERVO_TICKS: usize = 1_000_000;

/// How a throw ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ThrowStatus {
    /// The part left the fence and slid to rest.
    Released,
    /// The fence stopped with the part still on it.
    NotReleased,
}

/// One servo tick.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ServoSample {
    /// Time (s).
    pub t: f64,
    /// Fence angle (rad).
    pub angle: f64,
    /// Fence speed (rad/s).
    pub speed: f64,
    /// Reference angle (rad).
    pub reference: f64,
    /// Encoder angle (rad).
    pub measured: f64,
    /// Commanded torque (N·m, after saturation).
    pub torque: f64,
}

/// What a throw did.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ThrowRun {
    /// Released or not.
    pub status: ThrowStatus,
    /// When the part left the fence (s from the swing's start).
    pub release_time: f64,
    /// The fence angle at release (rad).
    pub release_angle: f64,
    /// The part's pose at release.
    pub release_pose: Pose2,
    /// The part's velocity at release (world).
    pub release_velocity: Twist2,
    /// Where the part stopped.
    pub final_pose: Pose2,
    /// The goal from the stream.
    pub goal: Pose2,
    /// |final − goal| position (m).
    pub position_error: f64,
    /// |final θ − goal θ| wrapped to [0, π] (rad).
    pub orientation_error: f64,
    /// Slide time after release (s).
    pub slide_time: f64,
    /// Largest |torque| commanded (N·m).
    pub peak_torque: f64,
    /// Smallest push N the fence gave the part along its motion before the reference
    /// stopped (N; negative: the part would have lifted off there).
    pub min_push: f64,
    /// Servo ticks, every tick until release.
    pub samples: Vec<ServoSample>,
}

/// The simulated thrower: hardware, loop, the part and the true support it slides on.
#[derive(Debug, Clone)]
pub struct ThrowerSimulator {
    thrower: FenceThrower,
    pd: PdLoop,
    part: Part,
    support: SupportModel,
}

impl ThrowerSimulator {
    /// The simulator (settings validated).
    pub fn new(
        thrower: FenceThrower,
        pd: PdLoop,
        part: Part,
        support: SupportModel,
    ) -> Result<Self, AgentError> {
        Ok(Self {
            thrower: thrower.validate()?,
            pd: pd.validate()?,
            part,
            support,
        })
    }
}

struct Swing {
    start: f64,
    stop: f64,
    speed: f64,
    accel: f64,
}

impl Swing {
    /// Reference (angle, speed) at time t: ramp, cruise, hold at the stop.
    fn reference(&self, t: f64) -> (f64, f64) {
        let s = self.speed.signum();
        let w = self.speed.abs();
        let t_ramp = w / self.accel;
        let span = (self.stop - self.start) * s; // ≥ 0
        let ramp_angle = 0.5 * self.accel * t_ramp * t_ramp;
        let travelled = if t < t_ramp {
            0.5 * self.accel * t * t
        } else {
            ramp_angle + w * (t - t_ramp)
        };
        if travelled >= span {
            (self.stop, 0.0)
        } else {
            (self.start + s * travelled, s * (self.accel * t).min(w))
        }
    }
}

impl Backend<ThrowerCommand> for ThrowerSimulator {
    type Report = ThrowRun;

    fn agent(&self) -> &str {
        AGENT
    }

    fn execute(&mut self, stream: &CommandStream<ThrowerCommand>) -> Result<ThrowRun, AgentError> {
        stream.validate()?;
        stream.expect_agent(AGENT)?;
        let mut base = None;
        let mut stopper = None;
        let mut swing = None;
        for (index, c) in stream.commands.iter().enumerate() {
            let bad = |reason: &str| AgentError::Stream {
                index,
                reason: reason.to_string(),
            };
            match c.command {
                ThrowerCommand::Setup {
                    base: b,
                    stopper: l,
                } => {
                    if !(b[0].is_finite() && b[1].is_finite() && l.is_finite() && l > 0.0) {
                        return Err(bad("set-up values must be finite, stopper > 0"));
                    }
                    if l > self.thrower.fence_length {
                        return Err(AgentError::StopperBeyondFence {
                            stopper: l,
                            reach: l,
                            fence: self.thrower.fence_length,
                        });
                    }
                    base = Some(Vector2::new(b[0], b[1]));
                    stopper = Some(l);
                }
                ThrowerCommand::Swing {
                    start_angle,
                    stop_angle,
                    speed,
                    acceleration,
                } => {
                    if !(start_angle.is_finite()
                        && stop_angle.is_finite()
                        && speed.is_finite()
                        && speed != 0.0
                        && acceleration.is_finite()
                        && acceleration > 0.0)
                    {
                        return Err(bad(
                            "swing values must be finite, speed ≠ 0, acceleration > 0",
                        ));
                    }
                    if (stop_angle - start_angle) * speed < 0.0 {
                        return Err(bad("the swing turns against its speed"));
                    }
                    if speed.abs() > self.thrower.max_speed {
                        return Err(AgentError::SpeedLimit {
                            speed: speed.abs(),
                            max: self.thrower.max_speed,
                        });
                    }
                    swing = Some(Swing {
                        start: start_angle,
                        stop: stop_angle,
                        speed,
                        accel: acceleration,
                    });
                }
            }
        }
        let n = stream.commands.len();
        let (Some(base), Some(stopper), Some(swing)) = (base, stopper, swing) else {
            return Err(AgentError::Stream {
                index: n,
                reason: "a throw needs a set-up and a swing".into(),
            });
        };
        let sigma = swing.speed.signum();
        // Where the part sits on the fence, from its placed pose.
        let fence0 = Pose2::new(base.x, base.y, swing.start);
        let seat = fence0.inverse().compose(&stream.start);
        let extent = |d: Vector2<f64>| {
            let db = Pose2::new(0.0, 0.0, seat.theta).inverse_rotate(d);
            self.part.boundary().support(db).1.dot(&db)
        };
        let gap_fence = sigma * seat.y - extent(Vector2::new(0.0, -sigma));
        let gap_stopper = stopper - (seat.x + extent(Vector2::new(1.0, 0.0)));
        if gap_fence.abs() > SEAT_TOLERANCE || gap_stopper.abs() > SEAT_TOLERANCE {
            return Err(AgentError::Stream {
                index: 0,
                reason: format!(
                    "the part is not seated: {gap_fence} m from the fence, {gap_stopper} m from the stopper"
                ),
            });
        }
        // The part riding the fence: sliding-dynamics' pivoted plant (fence frame).
        let plant = PushedPlant::new(
            self.part.clone(),
            self.support.clone(),
            SimulationSettings::default(),
        )?;
        let carried = PivotedPart::new(plant, seat, self.thrower.inertia, self.thrower.viscous)?;
        let tmax = self.thrower.max_torque;
        let ts = 1.0 / self.pd.servo_rate;
        let res = self.pd.resolution();
        let win = self.pd.velocity_window;
        let (mut th, mut w) = (swing.start, 0.0f64);
        let mut history = vec![swing.start; win + 1];
        let mut samples = Vec::new();
        let mut peak_torque = 0.0f64;
        let mut t = 0.0;
        let t_ramp = swing.speed.abs() / swing.accel;
        let t_end =
            t_ramp + ((swing.stop - swing.start).abs()) / swing.speed.abs() + RELEASE_WINDOW;
        let ticks = t_end * self.pd.servo_rate;
        if !(ticks <= MAX_SERVO_TICKS as f64) {
            return Err(AgentError::setting(
                "servo_rate",
                format!(
                    "the throw needs {ticks:.3e} servo ticks, the ceiling is {MAX_SERVO_TICKS}"
                ),
            ));
        }
        let mut released = None;
        let mut min_push = f64::INFINITY;
        let mut k = 0usize;
        while t < t_end {
            // The encoder counts from the start angle (truncating).
            let counts = ((th - swing.start) / res).floor();
            let measured = swing.start + counts * res;
            history.rotate_left(1);
            history[win] = measured;
            let span = win.min(k).max(1);
            let speed_est = (history[win] - history[win - span]) / (span as f64 * ts);
            let (r, rv) = swing.reference(t);
            let tau =
                (self.pd.kp * (r - measured) + self.pd.kd * (rv - speed_est)).clamp(-tmax, tmax);
            peak_torque = peak_torque.max(tau.abs());
            samples.push(ServoSample {
                t,
                angle: th,
                speed: w,
                reference: r,
                measured,
                torque: tau,
            });
            let h = ts / SUBSTEPS as f64;
            let stopped = rv == 0.0 && r == swing.stop;
            for _ in 0..SUBSTEPS {
                let a0 = carried.acceleration(tau, w, true);
                let push = carried.push(w, a0, sigma);
                if w * sigma > 0.0 && push < 0.0 && stopped {
                    released = Some((t, th, w));
                    break;
                }
                if !stopped && w * sigma > 0.0 {
                    min_push = min_push.min(push);
                }
                let next = carried.advance(
                    RotorState {
                        angle: th,
                        speed: w,
                    },
                    tau,
                    h,
                );
                (th, w) = (next.angle, next.speed);
                t += h;
            }
            if released.is_some() {
                break;
            }
            k += 1;
        }
        let fence_pose = |th: f64| Pose2::new(base.x, base.y, th);
        let Some((release_time, release_angle, w_rel)) = released else {
            let pose = fence_pose(th).compose(&seat);
            return Ok(ThrowRun {
                status: ThrowStatus::NotReleased,
                release_time: t,
                release_angle: th,
                release_pose: pose,
                release_velocity: Twist2::ZERO,
                final_pose: pose,
                goal: stream.goal,
                position_error: (pose.position() - stream.goal.position()).norm(),
                orientation_error: wrap_pi(pose.theta - stream.goal.theta).abs(),
                slide_time: 0.0,
                peak_torque,
                min_push,
                samples,
            });
        };
        let release_pose = fence_pose(release_angle).compose(&seat);
        let r_world = release_pose.position() - base;
        let release_velocity = Twist2::new(-w_rel * r_world.y, w_rel * r_world.x, w_rel);
        let slide = SlideSimulator::new(&self.part, self.support.clone())?
            .simulate(&release_pose, &release_velocity)?;
        let final_pose = slide.final_pose;
        Ok(ThrowRun {
            status: ThrowStatus::Released,
            release_time,
            release_angle,
            release_pose,
            release_velocity,
            final_pose,
            goal: stream.goal,
            position_error: (final_pose.position() - stream.goal.position()).norm(),
            orientation_error: wrap_pi(final_pose.theta - stream.goal.theta).abs(),
            slide_time: slide.travel_time,
            peak_torque,
            min_push,
            samples,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::backend::Timed;

    /// A disk seated on the fence at its start, swung at `speed` rad/s.
    fn throw(speed: f64) -> CommandStream<ThrowerCommand> {
        let (r, stopper) = (0.02, 0.1);
        let at = |t, command| Timed { t, command };
        CommandStream::new(
            AGENT,
            Pose2::new(stopper - r, r, 0.0),
            Pose2::IDENTITY,
            vec![
                at(
                    0.0,
                    ThrowerCommand::Setup {
                        base: [0.0, 0.0],
                        stopper,
                    },
                ),
                at(
                    0.0,
                    ThrowerCommand::Swing {
                        start_angle: 0.0,
                        stop_angle: 1.0,
                        speed,
                        acceleration: 10.0,
                    },
                ),
            ],
        )
        .unwrap()
    }

    /// A swing whose servo ticks exceed the ceiling is refused at once.
    #[test]
    fn throws_beyond_the_servo_tick_ceiling_are_refused() {
        let part = Part::disk(0.02, 10.0).unwrap();
        let support = SupportModel::new(0.3, 9.8).unwrap();
        let mut sim =
            ThrowerSimulator::new(FenceThrower::default(), PdLoop::default(), part, support)
                .unwrap();
        // 1 rad at 1e-4 rad/s: 1e4 s of swing at the default 1 kHz servo.
        let started = std::time::Instant::now();
        match sim.execute(&throw(1e-4)) {
            Err(AgentError::Setting { name, reason }) => {
                assert_eq!(name, "servo_rate");
                assert!(reason.contains("the ceiling is"), "{reason}");
            }
            other => panic!("{other:?}"),
        }
        assert!(started.elapsed().as_secs_f64() < 0.5);
    }
}
