//! The fence-thrower agent: from a planned release (pose and velocity, ch. 4) to the
//! actuator speed ω, the lever l (4.67), the stopper position L (4.68), the release angle
//! (4.69) and the swing θ₁ (§4.3.2, steps 1–4), and the command stream that plays them.
//!
//! # The seat, exactly
//!
//! The fence turns about the actuator axis O at ω; the part rides on its leading side,
//! pushed by the fence and held against the centrifugal force by the stopper. Rigidly
//! co-rotating, its centre of mass o moves at `v = |ω| l` (4.67), perpendicular to `Oo`, and
//! it spins at ω — so the release spin sets ω (step 1), `l = v / |ω|` (step 2), and the
//! direction of the release velocity sets the direction of `Oo`: at angle
//! `φ_o = atan2(Ẏ, Ẋ) − sgn(ω) π/2`. The fence itself is offset from o by the part's
//! distance `oA` to the fence, so at release the fence points at
//! `φ_f = φ_o − sgn(ω) asin(oA / l)`, and the stopper sits at `L = sqrt(l² − oA²) + oB`
//! (4.68), `oB` the part's extent from o towards the stopper. With the part's orientation at
//! release fixed by the plan, `oA` and `oB` depend on the fence angle (which of the part's
//! sides faces the fence), so `φ_f` is a fixed point, found by iteration.
//!
//! The thesis's θ₂ = arcsin(Ẋ / v) (4.69) is the angle of `Oo` below the x-axis, −φ_o for a
//! CCW throw with Ẏ > 0; it is the fence's angle only when oA = 0 (see
//! [`ThrowSetup::thesis_release_angle`] against [`ThrowSetup::fence_angle`]).

use super::{FenceThrower, PdLoop};
use crate::backend::{CommandStream, Timed};
use crate::AgentError;
use graspless_core_types::{Pose2, Twist2};
use graspless_geometry::{Part, SupportModel};
use graspless_sliding_dynamics::{PlanRequest, PlannerSettings, ReleasePlan, ReleasePlanner};
use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

/// The agent name in command streams.
pub const AGENT: &str = "fence-thrower";

/// A thrower command.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ThrowerCommand {
    /// Mount the actuator with its axis at `base` (world, m) and clip the stopper at
    /// `stopper` (m from the axis along the fence); the part is placed at the stream's start
    /// pose, against the fence and the stopper.
    Setup {
        /// Actuator axis O in the world frame (m).
        base: [f64; 2],
        /// Stopper position L along the fence (m).
        stopper: f64,
    },
    /// Swing the fence from rest at `start_angle` to `stop_angle` (rad, world), ramping to
    /// `speed` (rad/s, signed) at `acceleration` (rad/s²), and stop there.
    Swing {
        /// Fence angle at rest before the swing (rad).
        start_angle: f64,
        /// Fence angle where the reference stops (rad).
        stop_angle: f64,
        /// Cruise speed ω (rad/s; its sign is the direction).
        speed: f64,
        /// Ramp acceleration (rad/s², > 0).
        acceleration: f64,
    },
}

/// The thrower's set-up for one release (§4.3.2 steps 1–4).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ThrowSetup {
    /// Actuator speed ω = θ̇(0) (rad/s, signed; step 1).
    pub omega: f64,
    /// Release speed v = sqrt(Ẋ² + Ẏ²) (m/s).
    pub speed: f64,
    /// Lever l = v / |ω| (m), eq. (4.67).
    pub lever: f64,
    /// oA: distance from the centre of mass to the fence (m).
    pub offset_fence: f64,
    /// oB: distance from the centre of mass to the stopper along the fence (m).
    pub offset_stopper: f64,
    /// Stopper position L = sqrt(l² − oA²) + oB (m), eq. (4.68).
    pub stopper: f64,
    /// The thesis's release angle θ₂ = arcsin(Ẋ / v) (rad), eq. (4.69).
    pub thesis_release_angle: f64,
    /// Angle of the line from the axis to the centre of mass at release, φ_o (rad, world).
    pub lever_angle: f64,
    /// The fence's angle at release, φ_f (rad, world).
    pub fence_angle: f64,
    /// Swing θ₁ (rad, ≥ 0).
    pub swing: f64,
    /// Fence angle at rest before the swing, φ_f − sgn(ω) θ₁ (rad).
    pub start_angle: f64,
    /// The actuator axis O in the world frame (m).
    pub base: [f64; 2],
    /// The part's pose in the fence frame (origin O, x along the fence).
    pub part_in_fence: Pose2,
    /// The part's pose before the swing (world).
    pub start_pose: Pose2,
    /// The planned release pose (world).
    pub release_pose: Pose2,
    /// The planned release velocity (world).
    pub release_velocity: Twist2,
    /// The torque the ramp needs by the rigid model (N·m).
    pub ramp_torque: f64,
}

/// A release plan and the throw that realises it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ThrowPlan {
    /// The ch. 4 release-velocity plan.
    pub release: ReleasePlan,
    /// The thrower's set-up.
    pub setup: ThrowSetup,
    /// The commands.
    pub stream: CommandStream<ThrowerCommand>,
}

/// A fence thrower throwing one part onto one support.
#[derive(Debug, Clone)]
pub struct FenceThrowerAgent {
    thrower: FenceThrower,
    pd: PdLoop,
    part: Part,
    support: SupportModel,
}

/// Largest fixed-point iterations for the fence angle.
const SEAT_ITERATIONS: usize = 200;

impl FenceThrowerAgent {
    /// The agent (settings validated).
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

    /// The hardware.
    pub fn thrower(&self) -> &FenceThrower {
        &self.thrower
    }

    /// The loop settings.
    pub fn pd(&self) -> &PdLoop {
        &self.pd
    }

    /// Plans the release velocity from `release_pose` to `goal` (ch. 4, default planner
    /// settings) and the throw; a plan that does not converge is refused.
    pub fn plan(
        &self,
        release_pose: &Pose2,
        goal: &Pose2,
        swing: f64,
    ) -> Result<ThrowPlan, AgentError> {
        let planner =
            ReleasePlanner::new(&self.part, self.support.clone(), PlannerSettings::default())?;
        let release = planner.plan(&PlanRequest {
            start: *release_pose,
            goal: *goal,
            initial_guess: None,
        })?;
        if !release.converged() {
            return Err(AgentError::ReleasePlan {
                status: format!("{:?}", release.status),
            });
        }
        let setup = self.setup(release_pose, &release.release_velocity, swing)?;
        let stream = self.commands(&setup, goal)?;
        Ok(ThrowPlan {
            release,
            setup,
            stream,
        })
    }

    /// The set-up that releases the part at `release_pose` with `velocity` (world), after a
    /// swing of `swing` rad (the thesis uses π/2). Refuses what the fence or the actuator
    /// cannot do.
    pub fn setup(
        &self,
        release_pose: &Pose2,
        velocity: &Twist2,
        swing: f64,
    ) -> Result<ThrowSetup, AgentError> {
        release_pose.validate()?;
        let velocity = Twist2::try_new(velocity.vx, velocity.vy, velocity.omega)?;
        crate::error::finite("swing", swing)?;
        let omega = velocity.omega;
        let th = &self.thrower;
        if !(omega.abs() >= th.min_speed) {
            return Err(AgentError::NoSpin {
                omega,
                min: th.min_speed,
            });
        }
        if omega.abs() > th.max_speed {
            return Err(AgentError::SpeedLimit {
                speed: omega.abs(),
                max: th.max_speed,
            });
        }
        let sigma = omega.signum();
        let speed = velocity.vx.hypot(velocity.vy);
        let lever = speed / omega.abs(); // (4.67)
        let thesis_release_angle = if speed > 0.0 {
            (velocity.vx / speed).clamp(-1.0, 1.0).asin() // (4.69)
        } else {
            0.0
        };
        let lever_angle = velocity.vy.atan2(velocity.vx) - sigma * std::f64::consts::FRAC_PI_2;
        // Fixed point φ_f = φ_o − σ asin(oA(φ_f) / l).
        let mut fence_angle = lever_angle;
        let mut converged = false;
        let mut offs = (0.0, 0.0, 0.0);
        for _ in 0..SEAT_ITERATIONS {
            offs = self.offsets(release_pose.theta, fence_angle, sigma);
            if offs.0 >= lever {
                return Err(AgentError::LeverTooShort {
                    lever,
                    offset: offs.0,
                });
            }
            let next = lever_angle - sigma * (offs.0 / lever).asin();
            let done = (next - fence_angle).abs() < 1e-13;
            // Damped to settle a two-sided seat (a vertex that swaps sides).
            fence_angle = if done {
                next
            } else {
                0.5 * (fence_angle + next)
            };
            if done {
                converged = true;
                break;
            }
        }
        if !converged {
            // Where the lever is barely longer than the offset the map is steep and the
            // damped iteration oscillates: bracket the seat instead.
            (fence_angle, offs) =
                self.bracket_seat(release_pose.theta, lever_angle, lever, sigma)?;
        }
        let (oa, ob, oc) = offs;
        let along = (lever * lever - oa * oa).sqrt();
        let stopper = along + ob; // (4.68)
        if stopper > th.fence_length {
            return Err(AgentError::StopperBeyondFence {
                stopper,
                reach: stopper,
                fence: th.fence_length,
            });
        }
        if along - oc < 0.0 {
            return Err(AgentError::PartBehindAxis { inner: oc - along });
        }
        let ramp_angle = omega * omega / (2.0 * self.pd.ramp_acceleration);
        let needed = ramp_angle + self.pd.settle_angle;
        if !(swing >= needed) {
            return Err(AgentError::SwingTooShort { swing, needed });
        }
        if swing > std::f64::consts::TAU {
            return Err(AgentError::setting(
                "swing",
                format!("at most 2π, got {swing}"),
            ));
        }
        let m = self.part.mass();
        let inertia = th.inertia + self.part.inertia() + m * lever * lever;
        let friction =
            self.support.mu() * self.support.gravity() * m * (lever + self.part.radius());
        let ramp_torque = inertia * self.pd.ramp_acceleration + th.viscous * omega.abs() + friction;
        if ramp_torque > th.max_torque {
            return Err(AgentError::TorqueLimit {
                torque: ramp_torque,
                max: th.max_torque,
            });
        }
        let part_in_fence = Pose2::new(along, sigma * oa, release_pose.theta - fence_angle);
        let fence_at_release = Pose2::new(0.0, 0.0, fence_angle);
        let com_from_axis = fence_at_release.rotate(part_in_fence.position());
        let base_v = release_pose.position() - com_from_axis;
        let base = Pose2::new(base_v.x, base_v.y, 0.0);
        let start_angle = fence_angle - sigma * swing;
        let start_pose = Pose2::new(base.x, base.y, start_angle).compose(&part_in_fence);
        Ok(ThrowSetup {
            omega,
            speed,
            lever,
            offset_fence: oa,
            offset_stopper: ob,
            stopper,
            thesis_release_angle,
            lever_angle,
            fence_angle,
            swing,
            start_angle,
            base: [base.x, base.y],
            part_in_fence,
            start_pose,
            release_pose: *release_pose,
            release_velocity: velocity,
            ramp_torque,
        })
    }

    /// The command stream of a set-up, expecting the part to stop at `goal`.
    pub fn commands(
        &self,
        setup: &ThrowSetup,
        goal: &Pose2,
    ) -> Result<CommandStream<ThrowerCommand>, AgentError> {
        CommandStream::new(
            AGENT,
            setup.start_pose,
            *goal,
            vec![
                Timed::new(
                    0.0,
                    ThrowerCommand::Setup {
                        base: setup.base,
                        stopper: setup.stopper,
                    },
                ),
                Timed::new(
                    0.0,
                    ThrowerCommand::Swing {
                        start_angle: setup.start_angle,
                        stop_angle: setup.fence_angle,
                        speed: setup.omega,
                        acceleration: self.pd.ramp_acceleration,
                    },
                ),
            ],
        )
    }

    /// (oA, oB, oC) for the part at orientation `theta` on a fence at `fence_angle` turning
    /// with sign `sigma`: its extents from the centre of mass towards the fence, towards the
    /// stopper (along the fence, outwards) and towards the axis (along the fence, inwards).
    /// The seat by bracketing: with `ψ = σ (φ_o − φ_f)` the fixed point is a root of
    /// `G(ψ) = ψ − asin(oA(φ_f) / l)` on `[0, π/2]` (`G(0) ≤ 0 ≤ G(π/2)`, `G` continuous as
    /// the support function is); the root nearest the lever line (the first sign change of
    /// a scan) is bisected to 1e-13 rad.
    fn bracket_seat(
        &self,
        theta: f64,
        lever_angle: f64,
        lever: f64,
        sigma: f64,
    ) -> Result<(f64, (f64, f64, f64)), AgentError> {
        let at = |psi: f64| {
            let phi = lever_angle - sigma * psi;
            let offs = self.offsets(theta, phi, sigma);
            (psi - (offs.0 / lever).clamp(-1.0, 1.0).asin(), phi, offs)
        };
        const SCAN: usize = 256;
        let mut lo = 0.0;
        let mut g_lo = at(lo).0;
        let mut hi = None;
        for k in 1..=SCAN {
            let psi = std::f64::consts::FRAC_PI_2 * k as f64 / SCAN as f64;
            let g = at(psi).0;
            if g_lo <= 0.0 && g >= 0.0 {
                hi = Some(psi);
                break;
            }
            (lo, g_lo) = (psi, g);
        }
        let mut hi = hi.ok_or(AgentError::SeatNotConverged)?;
        for _ in 0..80 {
            if hi - lo < 1e-13 {
                break;
            }
            let mid = 0.5 * (lo + hi);
            if at(mid).0 <= 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let (g, phi, offs) = at(0.5 * (lo + hi));
        if !(g.abs() < 1e-9) || offs.0 >= lever {
            return Err(AgentError::SeatNotConverged);
        }
        Ok((phi, offs))
    }

    fn offsets(&self, theta: f64, fence_angle: f64, sigma: f64) -> (f64, f64, f64) {
        let (s, c) = fence_angle.sin_cos();
        let u = Vector2::new(c, s);
        let lead = sigma * Vector2::new(-s, c);
        let body = Pose2::new(0.0, 0.0, theta);
        let extent = |d: Vector2<f64>| {
            let db = body.inverse_rotate(d);
            self.part.boundary().support(db).1.dot(&db)
        };
        (extent(-lead), extent(u), extent(-u))
    }
}
