//! # graspless-quasistatic-push
//!
//! Quasi-static pushing (thesis ch. 2 and 3) and the workspace's one quasi-static pusher
//! simulator.
//!
//! ## The quasi-static pusher ([`pusher`])
//!
//! A part on its support pushed by round fingers (radius, friction μ_f) moving along
//! polylines in a rigid frame: approach to the first contact, contacts made and broken, each
//! contact sticking, sliding left or right, or separating, solved exactly at each step from
//! the support's friction load behind one trait
//! ([`pusher::LimitSurface`]: the exact integral, its table, or a fitted ellipsoid). Mason's
//! minimum-power principle: the twist `ξ` balances the support load `F(ξ)` against the
//! contact forces, `F(ξ) + Σ_i λ_i w_i = 0`, `λ_i` in the friction cones, complementary with
//! the contacts' velocity constraints. The fence referee below is a use of it, and so is the
//! measured-push benchmark (`cargo xtask measured-pushes`, `docs/measured-pushes.md`).
//!
//! ```
//! use graspless_core_types::Pose2;
//! use graspless_geometry::{Part, SupportModel};
//! use graspless_quasistatic_push::pusher::{
//!     ExactLimitSurface, Finger, PushSettings, PushSimulator, Pusher,
//! };
//! use nalgebra::Vector2;
//!
//! // A 90 × 60 mm plate pushed 5 cm at the middle of its long side: it translates.
//! let part = Part::polygon(&[[-0.045, -0.03], [0.045, -0.03], [0.045, 0.03], [-0.045, 0.03]], 10.0)
//!     .unwrap();
//! let surface = ExactLimitSurface::new(&part, &SupportModel::with_friction(0.3).unwrap()).unwrap();
//! let sim = PushSimulator::new(part, surface, PushSettings::default())?;
//! let finger = Finger::new(0.00475, 0.25)?;
//! let path = vec![Vector2::new(0.0, -0.05), Vector2::new(0.0, 0.0)];
//! let run = sim.simulate(Pose2::IDENTITY, &Pusher::single(finger, path)?)?;
//! let moved = 0.05 - (0.05 - 0.03 - 0.00475);
//! assert!((run.final_pose.y - moved).abs() < 1e-8 && run.final_pose.theta.abs() < 1e-9);
//! # Ok::<(), graspless_quasistatic_push::pusher::PushError>(())
//! ```
//!
//! ## Time-optimal stable pushing ([`stable_push`], ch. 2)
//!
//! A robot that can only run two stable pushes moves a part between two poses in the
//! obstacle-free plane. With the part pose `q = (x, y, θ)` and the switching signal
//! `u₁ ∈ {0, 1}`, the switched system is eq. (2.52) (with ERRATA 5):
//!
//! ```text
//! q̇ = u₁ (−rω sin θ, rω cos θ, ω) + (1 − u₁) v (−sin θ, cos θ, 0)
//! ```
//!
//! an **R** motion (`u₁ = 1`) turns the part counter-clockwise on a circle of radius `r` at
//! angular speed `ω`, a **P** motion (`u₁ = 0`) pushes it forward, tangent to that circle, at
//! speed `v`. Neither can run backwards. The planner minimises the time `J = ∫ 1 dt`
//! (eq. (2.8)) to reach the goal: the optimum is an RPR or a PRP sequence or one of their
//! degenerate forms (Theorem 2.2), computed in closed form.
//!
//! ```
//! use graspless_core_types::Pose2;
//! use graspless_quasistatic_push::stable_push::{
//!     Family, Motion, PushPrimitives, StablePushPlanner, StablePushRequest, StablePushSettings,
//! };
//! use std::f64::consts::PI;
//!
//! // §2.4, first example: from the origin to (5, 0, 3π/2) with r = ω = v = 1.
//! let planner = StablePushPlanner::new(StablePushSettings::default())?;
//! let p = planner.plan(&StablePushRequest::new(Pose2::IDENTITY, Pose2::new(5.0, 0.0, 1.5 * PI)))?;
//! assert_eq!(p.sequence.to_string(), "PRP");
//! let motions: Vec<Motion> = p.segments().iter().map(|s| s.motion).collect();
//! assert_eq!(motions, [Motion::P, Motion::R, Motion::P]);
//! // P 1.0, R 3π/2, P 6.0 (ERRATA 3): 11.712 s; the RPR candidate takes 17.078 s.
//! assert!((p.total_time - 11.712).abs() < 1e-3);
//! assert!((p.candidate(Family::Rpr).unwrap().total_time - 17.078).abs() < 1e-3);
//! // The sampler: the pose at the first switch, then the goal.
//! assert!(p.pose_at(1.0).distance(&Pose2::new(0.0, 1.0, 0.0)) < 1e-12);
//! assert!(p.pose_at(p.total_time).distance(&p.goal) < 1e-12);
//!
//! // General primitives and start: r = 0.15 m, ω = 2 rad/s, v = 0.1 m/s.
//! let prims = PushPrimitives::new(0.15, 2.0, 0.1)?;
//! let start = Pose2::new(1.0, -0.5, 0.3);
//! let goal = Pose2::new(0.2, 0.4, -2.0);
//! let q = StablePushPlanner::new(StablePushSettings::new(prims))?
//!     .plan(&StablePushRequest::new(start, goal))?;
//! assert!(q.goal_error.position < 1e-12 && q.goal_error.orientation < 1e-12);
//! assert_eq!(q.status, graspless_quasistatic_push::stable_push::StablePushStatus::Optimal);
//! assert!(q.candidates.iter().all(|c| c.total_time >= q.total_time));
//! # Ok::<(), graspless_quasistatic_push::stable_push::StablePushError>(())
//! ```
//!
//! Errors ([`stable_push::StablePushError`]) are only for invalid input: non-finite poses,
//! non-positive r, ω, v, or a plan that overflows `f64`. A goal equal to the start is the
//! empty plan.
//!
//! ### Are the primitives stable pushes?
//!
//! The thesis assumes the part sticks to the pusher. [`stable_push::StabilityCheck`] tests
//! it: the wrench the pusher must supply against the support friction of the motion
//! (from `graspless_geometry::SupportModel::load`) must lie strictly inside the friction
//! cone of wrenches of the flat contact edge.
//!
//! ```
//! use graspless_geometry::{Part, SupportModel};
//! use graspless_quasistatic_push::stable_push::{PusherEdge, StabilityCheck};
//! use nalgebra::Vector2;
//!
//! // A 1 m square pushed on its whole bottom edge with μ_c = 1.
//! let part = Part::polygon(&[[-0.5, -0.5], [0.5, -0.5], [0.5, 0.5], [-0.5, 0.5]], 1.0).unwrap();
//! let edge = PusherEdge::new(&part, Vector2::new(-0.5, -0.5), Vector2::new(0.5, -0.5), 1.0)?;
//! let support = SupportModel::new(0.3, 9.8).unwrap();
//! let check = StabilityCheck::new(&part, edge, &support)?;
//! assert!(check.push().stable);
//! let radii = check.stable_radii(0.01, 100.0, 60)?;
//! let r_min = radii.min_stable_radius().unwrap();
//! assert!(r_min > 0.1 && r_min < 0.5 && radii.intervals[0].open_above);
//! assert!(!check.rotation(0.05).stable); // turning about a point inside the part
//! # Ok::<(), graspless_quasistatic_push::stable_push::StablePushError>(())
//! ```
//!
//! ## Two-finger virtual-fence pushing ([`virtual_fence`], ch. 3)
//!
//! Two fingers at a fixed spacing push a part into an equilibrium orientation between them
//! (the virtual fence); equilibrium pushes translate it (3.15), non-equilibrium pushes turn it
//! by up to θ₊ / θ₋ (3.26). The planner solves the switched system (3.27)–(3.30) with a
//! documented cost; every plan can be replayed in the quasi-static referee, which never uses
//! the planner's formulas. See `docs/virtual-fence.md`.
//!
//! ```
//! use graspless_core_types::Pose2;
//! use graspless_geometry::{FingerSpacing, Part, SupportModel};
//! use graspless_quasistatic_push::virtual_fence::{FencePlanner, FenceRequest, FenceSettings, FenceStatus};
//!
//! // The §3.6 triangle, x_a2 = 0.06 m, y_a2 = 0.
//! let part = Part::polygon(&[[0.0, 0.0], [0.05, 0.0], [0.0, 0.1]], 1.0).unwrap();
//! let settings = FenceSettings {
//!     spacing: Some(FingerSpacing::new(0.06, 0.0).unwrap()),
//!     ..FenceSettings::default()
//! };
//! let planner = FencePlanner::new(part, SupportModel::new(0.3, 9.8).unwrap(), settings)?;
//! assert!((planner.edge().theta_o().to_degrees() - 53.04).abs() < 0.01);
//! let goal = Pose2::new(-0.2, 0.25, 171f64.to_radians());
//! let plan = planner.plan(&FenceRequest::new(Pose2::IDENTITY, goal))?;
//! assert_eq!(plan.status, FenceStatus::Planned);
//! // The referee executes the pushes from their agent poses and distances alone.
//! let run = planner.referee().execute(plan.start, &plan.spacing, &plan.pushes)?;
//! assert!((run.final_pose.position() - goal.position()).norm() < 1e-3);
//! assert!((run.final_pose.theta - goal.theta).abs() < 1e-2);
//! # Ok::<(), graspless_quasistatic_push::virtual_fence::FenceError>(())
//! ```
//!
//! Example program: `cargo run -p graspless-quasistatic-push --example stable_push` (the §2.4 time-optimal stable-push plan).

pub mod pusher;
pub mod stable_push;
pub mod virtual_fence;
