//! The pushed-body plant: a part on its support under an external wrench (the agents'),
//! `m v̇ = F_support + Σ F_i`, `I₀ ω̇ = τ_support + Σ τ_i` — eq. (5.1) with the support
//! friction of eqs. (4.13)–(4.17), the plant of ch. 5–6 and of the accelerate stage. Free
//! sliding (eq. (4.18)) is this plant with a zero wrench.
//!
//! # Integration
//!
//! The state is integrated in physical time with the Dormand–Prince 5(4) pair of
//! [`crate::SlideSimulator`] and the same [`SimulationSettings`], on scaled variables
//! (lengths in units of the part's radius `L`, speeds in `V = sqrt(μ g L)`, times in `L/V`;
//! the spin as `k ω` with `k = sqrt(I₀/m)`). Coulomb friction depends only on the direction
//! of the twist, so the stop is the one delicate event:
//!
//! - **Stop.** While the scaled speed `s = |(v, k ω)|` falls, a step is never longer than
//!   half the predicted time to rest `s/|ṡ|`; once `s` is below
//!   [`SimulationSettings::closing_speed_ratio`]` · V`, the rest of the motion is closed
//!   analytically with the direction frozen and the deceleration constant (as the slide
//!   simulator closes its slides), and the part is at rest.
//! - **Slow motion at the friction limit.** Below a scaled speed of 1e-3 the direction
//!   equation is stiff (its rate is the friction over the speed): a motion opening from rest
//!   keeps its break-away direction up to that speed, and a motion that stays below it for
//!   100 accepted steps in a row — one near the friction limit, whose deceleration (the
//!   margin inside the limit) is small against the friction, so that the stiffness would hold
//!   the steps to a fraction of the speed until the budget ran out — is put on its slow
//!   manifold: the direction relaxes far faster than the speed changes, to where the net
//!   wrench has no component across the motion, a local maximiser over unit twists of the
//!   work rate `w · ξ − P(ξ)` (the stick test's function, on the sphere); the direction is
//!   frozen there and the speed follows the net wrench along it (stopping inside the limit,
//!   growing outside), decided again after as many steps if the motion stays slow.
//! - **Stick.** At rest, the part stays at rest as long as the external wrench `w` lies in
//!   the support's friction limit: `w · ξ ≤ P(ξ)` for every twist `ξ`, with `P` the power
//!   the support dissipates (maximum dissipation; for a force through the centre of mass of
//!   a part on its weight this is `|F| ≤ μ m g`). The test maximises the concave
//!   `w · ξ − P(ξ)` over the unit ball of scaled twists by projected gradient ascent (its
//!   gradient is the net wrench `w + F_support(ξ)`); a positive maximum means break-away,
//!   and its maximiser is the direction the part starts moving in, with the speed
//!   `closing_speed_ratio · V`. A wrench that changes while the part rests is checked at
//!   steps of one time unit `L/V` (or to the end of the interval), and a break-away inside
//!   a step is located by bisection on time. Before the ascent a sufficient condition from
//!   three loads (translations along x and y, the spin about the friction centroid) answers
//!   "stick" for wrenches well inside the limit (`dynamics::surely_sticks`, derived there);
//!   the ascent decides the rest, so the answer is the ascent's.
//!
//! Wrenches are world-frame forces and torques about the centre of mass; the state's twist
//! is the world-frame velocity of the centre of mass and the spin.
//!
//! ```
//! use graspless_core_types::{Pose2, Twist2, Wrench2};
//! use graspless_geometry::{Part, SupportModel};
//! use graspless_sliding_dynamics::plant::{PlantState, PushedPlant};
//! use graspless_sliding_dynamics::SimulationSettings;
//!
//! let part = Part::polygon(&[[0.0, 0.0], [0.1, 0.0], [0.1, 0.05], [0.0, 0.05]], 20.0).unwrap();
//! let support = SupportModel::new(0.3, 9.8).unwrap();
//! let plant = PushedPlant::new(part, support, SimulationSettings::default()).unwrap();
//! let m = plant.part().mass();
//! let rest = PlantState { pose: Pose2::IDENTITY, twist: Twist2::ZERO };
//! // A push of 2 μ m g along x through the COM: constant acceleration μ g.
//! let push = Wrench2::new(2.0 * 0.3 * m * 9.8, 0.0, 0.0);
//! let s = plant.advance(&rest, 0.0, 0.5, |_, _| push).unwrap();
//! assert!((s.pose.x - 0.5 * 0.3 * 9.8 * 0.25).abs() < 1e-9);
//! // Half of μ m g does not move it (stick).
//! let half = Wrench2::new(0.5 * 0.3 * m * 9.8, 0.0, 0.0);
//! assert_eq!(plant.advance(&rest, 0.0, 0.5, |_, _| half).unwrap(), rest);
//! ```

mod dynamics;
pub mod pivot;

use crate::body::{finite_twist, BodyScales};
use crate::{IntegrationStats, SimulationSettings, SlidingError};
use graspless_core_types::{Pose2, Twist2, Wrench2};
use graspless_geometry::support::{PlatformMotion, Tilt};
use graspless_geometry::{Part, SupportModel};
use serde::{Deserialize, Serialize};

/// The plant's state: pose of the centre of mass and orientation, and the world-frame
/// velocity of the centre of mass with the spin.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PlantState {
    /// Pose (world frame).
    pub pose: Pose2,
    /// COM velocity (world frame, m/s) and spin (rad/s).
    pub twist: Twist2,
}

impl Default for PlantState {
    /// At rest at the origin.
    fn default() -> Self {
        Self::at_rest(Pose2::IDENTITY)
    }
}

impl PlantState {
    /// At rest at `pose`.
    pub fn at_rest(pose: Pose2) -> Self {
        Self {
            pose,
            twist: Twist2::ZERO,
        }
    }
}

/// One sample of a plant trajectory.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PlantSample {
    /// Time (s).
    pub time: f64,
    /// The state at that time.
    pub state: PlantState,
}

/// A simulated plant trajectory.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlantTrajectory {
    /// Samples from the start (first) to the end (last): one per integration step, or per
    /// [`SimulationSettings::sample_interval`], plus both ends.
    pub samples: Vec<PlantSample>,
    /// The state at the end.
    pub final_state: PlantState,
    /// Work done by the external wrench (J).
    pub external_work: f64,
    /// Energy dissipated by the support friction (J, ≥ 0).
    pub dissipated_energy: f64,
    /// Work counters.
    pub stats: IntegrationStats,
}

/// The part on its support under an external wrench.
#[derive(Debug, Clone)]
pub struct PushedPlant {
    part: Part,
    support: SupportModel,
    settings: SimulationSettings,
    props: BodyScales,
    scales: dynamics::Scales,
}

impl PushedPlant {
    /// Validates the settings and the part's mass properties.
    pub fn new(
        part: Part,
        support: SupportModel,
        settings: SimulationSettings,
    ) -> Result<Self, SlidingError> {
        let settings = settings.validate()?;

        let props = BodyScales::of(&part)?;
        let scales = dynamics::Scales::new(&part, &support, &props);
        Ok(Self {
            part,
            support,
            settings,
            props,
            scales,
        })
    }

    /// The part.
    pub fn part(&self) -> &Part {
        &self.part
    }

    /// The support.
    pub fn support(&self) -> &SupportModel {
        &self.support
    }

    /// The settings.
    pub fn settings(&self) -> &SimulationSettings {
        &self.settings
    }

    /// The part's mass properties.
    pub fn mass_properties(&self) -> &BodyScales {
        &self.props
    }

    /// The support friction on the part in `state`: world-frame force and torque about the
    /// centre of mass, eqs. (4.13)–(4.17) of the state's twist. Zero at rest (static friction
    /// is not a function of the twist; see the stick rule in the module docs).
    pub fn support_wrench(&self, state: &PlantState) -> Wrench2 {
        self.support_wrench_tilted(state, &Tilt::LEVEL)
    }

    /// [`PushedPlant::support_wrench`] with the support's second platform tilted by `tilt`
    /// (each cell under the part with its own platform's μ and normal load; see geometry's
    /// `support::platform`).
    pub fn support_wrench_tilted(&self, state: &PlantState, tilt: &Tilt) -> Wrench2 {
        self.support_wrench_moving(state, &PlatformMotion::still(*tilt))
    }

    /// [`PushedPlant::support_wrench_tilted`] with the second platform in `motion`: each
    /// cell on it with the normal load its rotating-frame terms leave (Euler from the
    /// platform's angular acceleration, Coriolis from the cell's velocity; geometry's
    /// `SupportModel::load_moving`).
    pub fn support_wrench_moving(&self, state: &PlantState, motion: &PlatformMotion) -> Wrench2 {
        let body = state.twist.world_to_body(&state.pose);
        if body.vx == 0.0 && body.vy == 0.0 && body.omega == 0.0 {
            return Wrench2::ZERO;
        }
        self.support
            .load_moving(&self.part, &state.pose, &body, motion, &body)
            .body_to_world(&state.pose)
    }

    /// The pull of gravity along the tilted second platform on the part at `pose` (world
    /// force and torque about the centre of mass; zero on a level or single platform).
    pub fn gravity_wrench(&self, pose: &Pose2, tilt: &Tilt) -> Wrench2 {
        self.support.gravity_at(&self.part, pose, tilt)
    }

    /// The in-plane pull on the part in `state` of the second platform in `motion`: gravity's
    /// and the in-plane rotating-frame terms' (centrifugal, Euler, Coriolis; geometry's
    /// `SupportModel::pull_moving`), world force and torque about the centre of mass.
    pub fn pull_wrench(&self, state: &PlantState, motion: &PlatformMotion) -> Wrench2 {
        let body = state.twist.world_to_body(&state.pose);
        self.support
            .pull_moving(&self.part, &state.pose, motion, &body)
    }

    /// Inverse dynamics, eq. (5.1) solved for the input: the external world-frame wrench
    /// about the centre of mass that gives the part in `state` the world-frame
    /// `acceleration` (COM acceleration, angular acceleration) on this support,
    /// `(m a − F_s, I₀ α − T_s)` with `(F_s, T_s)` = [`PushedPlant::support_wrench`]. The one
    /// inverse dynamics of the workspace: the feed-forward of the control laws, the contact
    /// placement, the transfer's trajectory check and the fence thrower's push all call it.
    pub fn required_wrench(&self, state: &PlantState, acceleration: &Twist2) -> Wrench2 {
        self.required_wrench_against(acceleration, &self.support_wrench(state))
    }

    /// [`PushedPlant::required_wrench`] against a support wrench already known (e.g. one
    /// cached for a motion whose velocity directions do not change): `(m a − F_s, I₀ α − T_s)`,
    /// every vector in one frame.
    pub fn required_wrench_against(&self, acceleration: &Twist2, support: &Wrench2) -> Wrench2 {
        let (m, i0) = (self.props.mass(), self.props.inertia());
        Wrench2::new(
            m * acceleration.vx - support.fx,
            m * acceleration.vy - support.fy,
            i0 * acceleration.omega - support.torque,
        )
    }

    /// Kinetic energy ½ m v² + ½ I₀ ω² of a state (J).
    pub fn kinetic_energy(&self, state: &PlantState) -> f64 {
        let v = state.twist;
        0.5 * self.props.mass() * (v.vx * v.vx + v.vy * v.vy)
            + 0.5 * self.props.inertia() * v.omega * v.omega
    }

    /// The state at `t0 + dt` from `state` at `t0`, under the external world-frame wrench
    /// `wrench(t, state)` about the centre of mass (see the module docs for the stop and
    /// stick rules).
    pub fn advance(
        &self,
        state: &PlantState,
        t0: f64,
        dt: f64,
        wrench: impl FnMut(f64, &PlantState) -> Wrench2,
    ) -> Result<PlantState, SlidingError> {
        self.advance_tilted(state, t0, dt, |_| Tilt::LEVEL, wrench)
    }

    /// [`PushedPlant::advance`] with the support's second platform tilted by `tilt(t)`, held
    /// still at each instant: its in-plane pull of gravity joins the external wrench and its
    /// normal load is reduced by the cosine (per cell while the part straddles the boundary
    /// line). Without the platform's own motion: see [`PushedPlant::advance_moving`].
    pub fn advance_tilted(
        &self,
        state: &PlantState,
        t0: f64,
        dt: f64,
        tilt: impl Fn(f64) -> Tilt,
        wrench: impl FnMut(f64, &PlantState) -> Wrench2,
    ) -> Result<PlantState, SlidingError> {
        self.advance_moving(state, t0, dt, |t| PlatformMotion::still(tilt(t)), wrench)
    }

    /// [`PushedPlant::advance_tilted`] with the second platform in `motion(t)` (its tilt, rates
    /// and accelerations): the rotating-frame terms of its motion about its tilt axes
    /// (geometry's `support::platform`: Euler and Coriolis change each cell's normal load,
    /// the in-plane centrifugal, Euler and Coriolis terms join the pull). The schedule's
    /// rates and accelerations are taken as given (not checked against its angles).
    pub fn advance_moving(
        &self,
        state: &PlantState,
        t0: f64,
        dt: f64,
        motion: impl Fn(f64) -> PlatformMotion,
        wrench: impl FnMut(f64, &PlantState) -> Wrench2,
    ) -> Result<PlantState, SlidingError> {
        let run = self.integrate(state, t0, dt, wrench, motion, |_, _| {})?;
        Ok(run.state)
    }

    /// The trajectory over `[0, duration]` from `state` under `wrench(t, state)`.
    pub fn simulate(
        &self,
        state: &PlantState,
        duration: f64,
        mut wrench: impl FnMut(f64, &PlantState) -> Wrench2,
    ) -> Result<PlantTrajectory, SlidingError> {
        let mut samples = vec![PlantSample {
            time: 0.0,
            state: *state,
        }];
        let run = match self.settings.sample_interval {
            None => self.integrate(
                state,
                0.0,
                duration,
                &mut wrench,
                |_| PlatformMotion::default(),
                |time, s| samples.push(PlantSample { time, state: *s }),
            )?,
            Some(h) => {
                let mut total = dynamics::Run {
                    state: *state,
                    ..dynamics::Run::default()
                };
                let n = (duration / h).ceil().max(1.0) as usize;
                for k in 0..n {
                    let (a, b) = (k as f64 * h, ((k + 1) as f64 * h).min(duration));
                    let r = self.integrate(
                        &total.state,
                        a,
                        b - a,
                        &mut wrench,
                        |_| PlatformMotion::default(),
                        |_, _| {},
                    )?;
                    total.add(&r);
                    samples.push(PlantSample {
                        time: b,
                        state: r.state,
                    });
                }
                total
            }
        };
        if samples.last().is_none_or(|s| s.time < duration) {
            samples.push(PlantSample {
                time: duration,
                state: run.state,
            });
        }
        Ok(PlantTrajectory {
            samples,
            final_state: run.state,
            external_work: run.external_work,
            dissipated_energy: run.dissipated_energy,
            stats: run.stats,
        })
    }

    fn integrate(
        &self,
        state: &PlantState,
        t0: f64,
        dt: f64,
        wrench: impl FnMut(f64, &PlantState) -> Wrench2,
        motion: impl Fn(f64) -> PlatformMotion,
        observe: impl FnMut(f64, &PlantState),
    ) -> Result<dynamics::Run, SlidingError> {
        state.pose.validate()?;
        finite_twist("plant twist", &state.twist)?;
        graspless_core_types::ensure_finite("t0", t0)?;
        if !(dt.is_finite() && dt >= 0.0) {
            return Err(SlidingError::setting(
                "dt",
                format!("must be finite and non-negative, got {dt}"),
            ));
        }
        dynamics::Integration::new(self, wrench, motion).run(state, t0, dt, observe)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A plate translating along x wholly on the second platform (level, μ₂ = 0.2) while the
    /// platform turns about the y axis through `x_p` at the rate β̇ and accelerates by β̈
    /// (the schedule's angles held at zero: only the rotating-frame terms act). Per unit mass
    /// the normal load is `g − 2 β̇ ẋ − β̈ (x − x_p)` (Coriolis and Euler) and the in-plane
    /// centrifugal pull `β̇² (x − x_p)`, so `ẍ = −μ₂ (g − 2 β̇ ẋ − β̈ (x − x_p)) + β̇² (x − x_p)`
    /// until the stop: against a fine RK4 of that equation.
    #[test]
    fn a_translation_on_a_turning_platform_follows_the_rotating_frame_terms() {
        let part = Part::polygon(
            &[[-0.03, -0.02], [0.03, -0.02], [0.03, 0.02], [-0.03, 0.02]],
            36.45,
        )
        .unwrap();
        let (mu2, g, xp) = (0.2, 9.8, 0.4);
        let support = SupportModel::new(0.1, g)
            .unwrap()
            .with_second_platform([[0.2, 1.0], [0.2, -1.0]], mu2)
            .unwrap()
            .with_platform_pivot([xp, 0.0])
            .unwrap();
        let plant = PushedPlant::new(part, support, SimulationSettings::default()).unwrap();
        let (db, ddb) = (0.2, 5.0);
        let motion = PlatformMotion {
            rate: [0.0, db],
            acceleration: [0.0, ddb],
            ..PlatformMotion::default()
        };
        let start = PlantState {
            pose: Pose2::new(0.3, 0.0, 0.0),
            twist: Twist2::new(0.5, 0.0, 0.0),
        };
        let t = 0.2;
        let end = plant
            .advance_moving(&start, 0.0, t, |_| motion, |_, _| Wrench2::ZERO)
            .unwrap();
        let acc = |x: f64, v: f64| -mu2 * (g - 2.0 * db * v - ddb * (x - xp)) + db * db * (x - xp);
        let (mut x, mut v) = (0.3, 0.5);
        let n = 20_000;
        let h = t / n as f64;
        for _ in 0..n {
            let (k1x, k1v) = (v, acc(x, v));
            let (k2x, k2v) = (v + 0.5 * h * k1v, acc(x + 0.5 * h * k1x, v + 0.5 * h * k1v));
            let (k3x, k3v) = (v + 0.5 * h * k2v, acc(x + 0.5 * h * k2x, v + 0.5 * h * k2v));
            let (k4x, k4v) = (v + h * k3v, acc(x + h * k3x, v + h * k3v));
            x += h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
            v += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
        }
        assert!(v > 0.0, "still moving at the end: {v}");
        assert!((end.pose.x - x).abs() < 1e-8, "{} vs {x}", end.pose.x);
        assert!((end.twist.vx - v).abs() < 1e-8, "{} vs {v}", end.twist.vx);
        assert!(
            end.pose.y.abs() < 1e-12 && end.pose.theta.abs() < 1e-12,
            "{end:?}"
        );
        // The terms act: the still platform ends elsewhere (by more than 0.1 mm).
        let still = plant
            .advance_tilted(&start, 0.0, t, |_| Tilt::LEVEL, |_, _| Wrench2::ZERO)
            .unwrap();
        assert!((still.pose.x - x).abs() > 1e-4, "{} vs {x}", still.pose.x);
    }
}
