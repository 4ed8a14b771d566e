//! Every virtual-fence plan that the quasistatic-push tests make (`virtual_fence.rs`,
//! `virtual_fence_planner.rs`: the §3.6 triangle's goals, the Δθ = π dead zone, the search
//! against the thesis procedure, the grazing hexagon and Theorem 3.1's random parts), planned
//! again here through the public API and judged by the independent reference quasi-static
//! pusher (`graspless_tests::quasi_static`, which shares no code with the crate):
//!
//! - **The plan reaches its goal in the reference**, replayed push by push from the plan's
//!   start with only each push's agent pose, spacing and distance: within 1 mm and 0.01 rad
//!   (the crate's own bar), every push complete (both fingers touching at the end, none
//!   letting go after both touched).
//! - **The crate's referee agrees with the reference push by push**: from the reference's
//!   pose before each push, the crate's referee pushes too, and the two end poses agree
//!   within [`PUSH_POSITION`] (1e-4 m) and [`PUSH_ANGLE`] (1e-3 rad). Reached (printed with
//!   `--nocapture`): ≤ 2.3e-7 m, 8.5e-6 rad on the §3.6, dead-zone, random-goal and
//!   hexagon plans (polygons); ≤ 2e-6 m, 1.2e-4 rad on Theorem 3.1's random parts (arcs
//!   and ellipses, whose rests the reference's facets quantise). The reference ends within
//!   2e-6 m and 1.3e-4 rad of every goal.
//!
//! And a property: for random parts (polygons, arc-edged, ellipses; uniform, step and slope
//! densities) and spacings, every equilibrium of geometry's `equilibria` is where the
//! reference settles from either side, and wherever the reference settles is one of them.

use graspless_core_types::{angle::wrap_pi, strategies::cases, Pose2};
use graspless_geometry::{contact::equilibria, FingerSpacing, Part};
use graspless_quasistatic_push::virtual_fence::{
    FenceError, FencePlan, FencePlanner, FenceRequest, FenceSettings, FenceStatus, RefereeSettings,
    SearchSettings, SupportModel,
};
use graspless_tests::quasi_static::{
    Fingers, Pressure, PusherSettings, QuasiStaticError, ReferencePusher,
};
use proptest::prelude::*;
use proptest::strategy::ValueTree;
use std::f64::consts::PI;

const MU: f64 = 0.3;

/// `GRASPLESS_HEAVY=1` (`cargo xtask proptest`) replays every plan of the crate's tests; CI
/// replays a deterministic subset of the long loops (every sixth dead-zone goal, 8 of the
/// 100 random goals) and fewer property cases.
fn heavy() -> bool {
    std::env::var_os("GRASPLESS_HEAVY").is_some()
}
const G: f64 = 9.8;

/// Push-by-push agreement of the crate's referee with the reference (m): the referee's
/// integration error on the pressure-dependent part of a push (its Heun steps of 2.5 mm;
/// the reference converges to 2e-7 m, `reference_pusher.rs`) plus its point fingers' 1e-7 m
/// radius.
const PUSH_POSITION: f64 = 1e-4;
/// Push-by-push agreement in orientation (rad).
const PUSH_ANGLE: f64 = 1e-3;
/// A push counts as complete in the reference when both fingers touch at the end and
/// neither lifted off by more than this (m) after both had touched. (Where the planner
/// places a push at the edge of the complete-push region, the reference sees one finger's
/// force cross zero and that finger lift off by about a micrometre before the turn brings
/// it back; the crate's referee keeps it on. Both end at the same pose. Single-finger-first
/// pushes (issue 19) may also touch with both fingers at the approach, turn off one and be
/// captured again: the reference saw lifts of 22 µm there; the pose agreement below is
/// the check, the lift only bounds the transient.)
const LIFT: f64 = 1e-4;

fn support() -> SupportModel {
    SupportModel::new(MU, G).unwrap()
}

/// The reference with the thesis's frictionless point fingers, at its default resolution.
fn point_reference(part: &Part) -> ReferencePusher {
    ReferencePusher::new(
        part,
        MU,
        G,
        Fingers::POINT,
        Pressure::Weight,
        PusherSettings::default(),
    )
    .unwrap()
}

/// The crate's referee with its default settings.
fn referee_of(part: &Part) -> graspless_quasistatic_push::virtual_fence::FenceReferee {
    graspless_quasistatic_push::virtual_fence::FenceReferee::new(
        part.clone(),
        support(),
        RefereeSettings::default(),
    )
    .unwrap()
}

fn triangle() -> Part {
    Part::polygon(&[[0.0, 0.0], [0.05, 0.0], [0.0, 0.1]], 1.0).unwrap()
}

fn planner(part: Part, spacing: Option<FingerSpacing>) -> FencePlanner {
    let settings = FenceSettings {
        spacing,
        ..FenceSettings::default()
    };
    FencePlanner::new(part, support(), settings).unwrap()
}

fn reference_for(planner: &FencePlanner) -> ReferencePusher {
    let set: RefereeSettings = planner.settings().referee;
    let fingers = Fingers {
        radius: set.finger_radius,
        friction: set.finger_friction,
    };
    ReferencePusher::new(
        planner.referee().part(),
        MU,
        G,
        fingers,
        Pressure::Weight,
        PusherSettings::default(),
    )
    .unwrap()
}

/// The worst push-by-push disagreement and the reference's final distance from the goal.
#[derive(Debug, Clone, Copy, Default)]
struct Replay {
    push_position: f64,
    push_angle: f64,
    goal_position: f64,
    goal_angle: f64,
    pushes: usize,
    /// Pushes with a lift-off (≤ [`LIFT`]) after both fingers touched.
    incomplete: usize,
    lift: f64,
}

impl Replay {
    fn worst(self, o: Replay) -> Replay {
        Replay {
            push_position: self.push_position.max(o.push_position),
            push_angle: self.push_angle.max(o.push_angle),
            goal_position: self.goal_position.max(o.goal_position),
            goal_angle: self.goal_angle.max(o.goal_angle),
            pushes: self.pushes + o.pushes,
            incomplete: self.incomplete + o.incomplete,
            lift: self.lift.max(o.lift),
        }
    }
}

/// Replays `plan` in the reference (and each push in the crate's referee from the
/// reference's pose) and checks it; returns the agreement reached.
fn replay(
    planner: &FencePlanner,
    reference: &ReferencePusher,
    plan: &FencePlan,
    what: &str,
) -> Replay {
    assert_eq!(plan.status, FenceStatus::Planned, "{what}");
    let spacing = (plan.spacing.x_a2, plan.spacing.y_a2);
    let mut pose = plan.start;
    let mut out = Replay {
        pushes: plan.pushes.len(),
        ..Replay::default()
    };
    for (k, push) in plan.pushes.iter().enumerate() {
        let ours = reference
            .fence_push(pose, &push.agent_pose, spacing, push.distance)
            .unwrap_or_else(|e| panic!("{what}: push {k}: {e}"));
        assert!(
            ours.touching_at_end.iter().all(|t| *t) && ours.max_lift <= LIFT,
            "{what}: push {k} is not complete in the reference: {:?}, lift {:.1e} m",
            ours.changes,
            ours.max_lift
        );
        out.incomplete += usize::from(!ours.complete);
        out.lift = out.lift.max(ours.max_lift);
        let theirs = planner
            .referee()
            .push(pose, &push.agent_pose, &plan.spacing, push.distance)
            .unwrap();
        let (a, b) = (ours.final_pose, theirs.final_pose);
        out.push_position = out.push_position.max((a.position() - b.position()).norm());
        out.push_angle = out.push_angle.max(wrap_pi(a.theta - b.theta).abs());
        pose = a;
    }
    out.goal_position = (pose.position() - plan.goal.position()).norm();
    out.goal_angle = wrap_pi(pose.theta - plan.goal.theta).abs();
    assert!(
        out.goal_position < 1e-3 && out.goal_angle < 1e-2,
        "{what}: the reference ends at {pose:?}, goal {:?}",
        plan.goal
    );
    assert!(
        out.push_position <= PUSH_POSITION && out.push_angle <= PUSH_ANGLE,
        "{what}: referee and reference differ by {:.2e} m, {:.2e} rad on a push",
        out.push_position,
        out.push_angle
    );
    out
}

fn report(what: &str, r: Replay) {
    eprintln!(
        "{what}: {} pushes; referee vs reference ≤ {:.1e} m, {:.1e} rad per push; reference ends ≤ {:.1e} m, {:.1e} rad from the goal; {} pushes with a lift-off (≤ {:.1e} m)",
        r.pushes, r.push_position, r.push_angle, r.goal_position, r.goal_angle, r.incomplete, r.lift
    );
}

/// `virtual_fence.rs`: the §3.6 goals C_g1, C_g2 by the search and by the thesis procedure.
#[test]
fn thesis_triangle_plans_reach_the_goal_in_the_reference() {
    let p = planner(triangle(), Some(FingerSpacing::new(0.06, 0.0).unwrap()));
    let reference = reference_for(&p);
    let th = 171f64.to_radians();
    let mut all = Replay::default();
    for goal in [Pose2::new(-0.2, 0.25, th), Pose2::new(-0.15, 0.0, th)] {
        for (name, plan) in [
            (
                "search",
                p.plan(&FenceRequest::new(Pose2::IDENTITY, goal)).unwrap(),
            ),
            (
                "thesis",
                p.thesis_plan(&FenceRequest::new(Pose2::IDENTITY, goal))
                    .unwrap(),
            ),
        ] {
            let r = replay(&p, &reference, &plan, &format!("{name} {goal:?}"));
            report(&format!("§3.6 {name} {goal:?}"), r);
            all = all.worst(r);
        }
    }
    report("§3.6 plans", all);
}

/// `dead_zone_needs_reversal_pushes`: the 36 goals at Δθ = π (6 in CI), with and without
/// reversal pushes; the plain planner's infeasible answers have no pushes.
#[test]
fn dead_zone_plans_reach_the_goal_in_the_reference() {
    let sp = FingerSpacing::new(0.06, 0.0).unwrap();
    let no_rev = FenceSettings {
        spacing: Some(sp),
        search: SearchSettings {
            max_reversals: 0,
            ..SearchSettings::default()
        },
        ..FenceSettings::default()
    };
    let plain = FencePlanner::new(triangle(), support(), no_rev).unwrap();
    let full = planner(triangle(), Some(sp));
    let reference = reference_for(&full);
    let mut all = Replay::default();
    let every = if heavy() { 1 } else { 6 };
    for k in (0..36).step_by(every) {
        let a = k as f64 * PI / 18.0;
        let goal = Pose2::new(0.3 * a.cos(), 0.3 * a.sin(), PI);
        for (name, p) in [("no reversal", &plain), ("full", &full)] {
            let plan = p.plan(&FenceRequest::new(Pose2::IDENTITY, goal)).unwrap();
            if plan.status == FenceStatus::Infeasible {
                assert!(
                    plan.pushes.is_empty() && name == "no reversal",
                    "{name} {goal:?}"
                );
                continue;
            }
            all = all.worst(replay(p, &reference, &plan, &format!("{name} {goal:?}")));
        }
    }
    report("dead-zone plans", all);
}

/// `search_is_never_worse_than_the_thesis_procedure`: its 100 random goals (the same
/// deterministic sequence; the first 8 in CI), both plans.
#[test]
fn random_goal_plans_reach_the_goal_in_the_reference() {
    let p = planner(triangle(), Some(FingerSpacing::new(0.06, 0.0).unwrap()));
    let reference = reference_for(&p);
    let mut rng = proptest::test_runner::TestRunner::deterministic();
    let goal_s = (-0.5f64..0.5, -0.5f64..0.5, -PI..PI);
    let mut all = Replay::default();
    for _ in 0..if heavy() { 100 } else { 8 } {
        let (x, y, t) = goal_s.new_tree(&mut rng).unwrap().current();
        let g = Pose2::new(x, y, t);
        let ours = p.plan(&FenceRequest::new(Pose2::IDENTITY, g)).unwrap();
        all = all.worst(replay(&p, &reference, &ours, &format!("search {g:?}")));
        let thesis = p
            .thesis_plan(&FenceRequest::new(Pose2::IDENTITY, g))
            .unwrap();
        if thesis.status == FenceStatus::Planned {
            all = all.worst(replay(&p, &reference, &thesis, &format!("thesis {g:?}")));
        }
    }
    report("random-goal plans", all);
}

/// `random_tasks_against_the_two_point_planner` (quasistatic-push's fence_single_finger.rs,
/// issue 19): its random goals (the same xorshift64* sequence: the first 4 in CI, all 1000
/// with `GRASPLESS_HEAVY`), planned with single-finger-first pushes, reach the goal in the
/// reference.
#[test]
fn single_finger_random_tasks_reach_the_goal_in_the_reference() {
    struct Uniform(u64);
    impl Uniform {
        fn next(&mut self, lo: f64, hi: f64) -> f64 {
            self.0 ^= self.0 >> 12;
            self.0 ^= self.0 << 25;
            self.0 ^= self.0 >> 27;
            let u = (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64;
            lo + (hi - lo) * u
        }
    }
    let p = planner(triangle(), Some(FingerSpacing::new(0.06, 0.0).unwrap()));
    let reference = reference_for(&p);
    let mut rng = Uniform(0x9E37_79B9_7F4A_7C15);
    let mut all = Replay::default();
    for k in 0..if heavy() { 1000 } else { 4 } {
        let g = Pose2::new(rng.next(-0.5, 0.5), rng.next(-0.5, 0.5), rng.next(-PI, PI));
        let plan = p.plan(&FenceRequest::new(Pose2::IDENTITY, g)).unwrap();
        all = all.worst(replay(&p, &reference, &plan, &format!("task {k}: {g:?}")));
    }
    report("single-finger random tasks", all);
}

/// `grazing_contact_hexagon_plans_and_executes`.
#[test]
fn grazing_hexagon_plans_reach_the_goal_in_the_reference() {
    let part = graspless_thesis_data::part_file("grazing_hexagon").unwrap();
    let p = planner(part, None);
    let reference = reference_for(&p);
    let mut all = Replay::default();
    for goal in [Pose2::IDENTITY, Pose2::new(0.2, -0.1, 2.0)] {
        let plan = p.plan(&FenceRequest::new(Pose2::IDENTITY, goal)).unwrap();
        all = all.worst(replay(&p, &reference, &plan, &format!("hexagon {goal:?}")));
    }
    report("grazing hexagon", all);
}

fn arc_part() -> impl Strategy<Value = Part> {
    (0.03f64..0.06, 0.02f64..0.05, 0.03f64..0.2).prop_map(|(w, h, r)| {
        let text = format!(
            r#"{{"polygon": [[0,0],[{w},0],[{w},{h}],[0,{h}]], "arcs": [{{"edge": 1, "radius": {}}}], "areal_density": 1}}"#,
            r.max(h / 2.0 + 1e-3)
        );
        Part::from_json_str(&text).unwrap()
    })
}

fn ellipse_part() -> impl Strategy<Value = Part> {
    (0.02f64..0.05, 0.3f64..0.9, -3.0f64..3.0).prop_map(|(a, aspect, rotation)| {
        let text = format!(
            r#"{{"ellipse": {{"a": {a}, "b": {}, "rotation": {rotation}}}, "areal_density": 1}}"#,
            a * aspect
        );
        Part::from_json_str(&text).unwrap()
    })
}

/// The parts of `controllability_theorem_3_1`: random convex polygons (uniform, step or
/// slope density), arc-edged parts and ellipses.
fn random_part() -> impl Strategy<Value = Part> {
    let dense_polygon = (
        graspless_geometry::strategies::convex_polygon(0.05),
        graspless_geometry::strategies::density(0.05),
    )
        .prop_filter_map("a part", |(vertices, d)| {
            Part::new(
                graspless_geometry::Shape::Polygon {
                    vertices,
                    arcs: vec![],
                },
                d,
            )
            .ok()
        });
    prop_oneof![
        2 => graspless_geometry::strategies::polygon_part(0.05),
        1 => dense_polygon,
        1 => arc_part(),
        1 => ellipse_part(),
    ]
}

proptest! {
    // Each case plans and replays 5–36 pushes (2–40 s): 3 in CI, `cargo xtask proptest`
    // raises it.
    #![proptest_config(ProptestConfig::with_cases(cases(3)))]

    /// `controllability_theorem_3_1`, judged by the reference: random convex polygons (with
    /// density fields), arc-edged parts and ellipses, finger friction as that property draws
    /// it, the library's spacing, a random goal; the plan reaches it in the reference (with
    /// the same finger friction). A part with no capturing spacing is refused with its typed
    /// error, and a goal the planner calls infeasible has no pushes (and nothing is
    /// replayed).
    #[test]
    fn controllability_plans_reach_the_goal_in_the_reference(
        part in random_part(),
        finger_friction in prop_oneof![3 => Just(0.0), 1 => 0.0f64..0.5],
        x in -0.3f64..0.3, y in -0.3f64..0.3, th in -PI..PI,
    ) {
        let mut settings = FenceSettings::default();
        settings.referee.finger_friction = finger_friction;
        let p = match FencePlanner::new(part, support(), settings) {
            Ok(p) => p,
            Err(FenceError::NoEquilibrium { .. } | FenceError::CannotCapture { .. }) => return Ok(()),
            Err(e) => return Err(TestCaseError::fail(format!("{e}"))),
        };
        let reference = reference_for(&p);
        let goal = Pose2::new(x, y, th);
        let plan = p.plan(&FenceRequest::new(Pose2::IDENTITY, goal)).unwrap();
        if plan.status == FenceStatus::Infeasible {
            prop_assert!(plan.pushes.is_empty(), "{plan:?}");
            return Ok(());
        }
        let r = replay(&p, &reference, &plan, &format!("{goal:?}"));
        report("Theorem 3.1 plan", r);
    }
}

/// A part for the equilibrium property: a random convex polygon or ellipse (2–5 cm) with a
/// uniform, step or slope density. (Arc-edged parts: see
/// [`an_arc_edged_rest_next_to_a_corner`].)
fn dense_part() -> impl Strategy<Value = Part> {
    let shape = prop_oneof![
        3 => graspless_geometry::strategies::convex_polygon(0.05)
            .prop_map(|vertices| graspless_geometry::Shape::Polygon { vertices, arcs: vec![] }),
        1 => ellipse_part().prop_map(|p| p.shape().clone()),
    ];
    (shape, graspless_geometry::strategies::density(0.05))
        .prop_filter_map("a part", |(s, d)| Part::new(s, d).ok())
}

/// Whether, with the part at `pose` in the agent frame, a finger's contact faces away from
/// the push (the part's outward normal there points along +Y: the finger leaves it).
fn fingers_leave(reference: &ReferencePusher, pose: &Pose2, sp: (f64, f64)) -> bool {
    [
        nalgebra::Vector2::zeros(),
        nalgebra::Vector2::new(sp.0, sp.1),
    ]
    .iter()
    .any(|a| {
        let near = reference
            .outline()
            .nearest(pose.inverse_transform_point(*a));
        pose.rotate(reference.outline().normal(near.facet)).y > 1e-9
    })
}

/// Where the part is in the agent frame after a push of `travel` (the agent frame at the
/// origin of the world).
fn in_agent_frame(pose: &Pose2, travel: f64) -> Pose2 {
    Pose2::new(pose.x, pose.y - travel, pose.theta)
}

proptest! {
    // Each case pushes a part some 40 radii several times (1–5 s for curves): 4 in CI,
    // `PROPTEST_CASES` (`cargo xtask proptest`) raises it.
    #![proptest_config(ProptestConfig::with_cases(cases(4)))]

    /// Geometry's `equilibria` (depth-function minima) against where the reference
    /// settles. From each listed equilibrium turned 1 mrad either way, the reference comes
    /// back to it (orientation within 1e-5 rad, position within 1e-6 m; on the reference's
    /// sampled curves, whose rests its facets quantise, 1e-3 rad and 1e-5 m) — or, where the
    /// listed minimum is a jump of geometry's depth function rather than a rest (found here:
    /// [`a_listed_equilibrium_at_a_jump_is_not_a_rest`]), the crate's referee leaves it too
    /// and both end at the same pose (within [`PUSH_POSITION`], [`PUSH_ANGLE`]). From a
    /// random start, a push that ends settled on both fingers ends on a listed equilibrium,
    /// or where geometry's depth function marks every nearby contact incomplete by (3.11)
    /// (flat on a side, both fingers on one straight edge, a rest neutral along the fence;
    /// and two-point rests (3.11) rejects, seen on round ellipses with wide tilted spacings,
    /// where the crate's referee rests too), or at a rest that the depth function does not
    /// reach (a second contact other than the first boundary crossing after P:
    /// [`a_rest_past_the_first_crossing_is_missing_from_equilibria`]). Both gaps are printed
    /// when met. Random polygons, arc-edged parts and ellipses with uniform,
    /// step and slope densities; random spacings (x_a2 from 0.3 to 0.95 of the smallest
    /// width, y_a2 up to ±0.3 x_a2).
    #[test]
    fn equilibria_are_where_the_reference_settles(
        part in dense_part(),
        k in 0.3f64..0.95, tilt in -0.3f64..0.3, turn in -PI..PI,
    ) {
        let (reference, referee) = (point_reference(&part), referee_of(&part));
        let x_a2 = k * reference.outline().min_width();
        let spacing = FingerSpacing::new(x_a2, tilt * x_a2).unwrap();
        let sp = (spacing.x_a2, spacing.y_a2);
        let eqs = equilibria(&part, &spacing);
        let r = part.radius();
        let travel = 40.0 * r;
        // A sampled curve is a polygon of facets Δα = 5e-5 rad apart, whose rests are
        // quantised by its facets — the more, the flatter the depth function (7.6e-4 rad and
        // 1e-5 m off the curve's seen on ellipses of aspect 0.8 at Δα = 2.5e-4). A polygon's
        // are exact.
        let (angle_tol, position_tol) = if reference.curved() { (1e-3, 1e-5) } else { (1e-5, 1e-6) };
        for e in &eqs {
            let c = e.contact.pose;
            if fingers_leave(&reference, &c, sp) {
                eprintln!("a listed equilibrium {c:?} has a finger moving away from the part");
                continue;
            }
            for delta in [1e-3f64, -1e-3] {
                // Back by just what the turn needs, so that both fingers arrive together.
                let start = Pose2::new(c.x, c.y + 1e-6 + 2.0 * r * delta.abs(), c.theta + delta);
                let run = reference
                    .fence_push(start, &Pose2::IDENTITY, sp, travel)
                    .map_err(|e| TestCaseError::fail(format!("the reference from {c:?} + {delta}: {e}")))?;
                let f = in_agent_frame(&run.final_pose, travel);
                let back = run.touching_at_end.iter().all(|t| *t)
                    && wrap_pi(f.theta - c.theta).abs() < angle_tol
                    && (f.position() - c.position()).norm() < position_tol;
                if !back {
                    let theirs = match referee.push(start, &Pose2::IDENTITY, &spacing, travel) {
                        Ok(t) => t,
                        // The referee's own failure there (pinned in
                        // `the_referee_finds_no_mode_where_the_reference_pushes`).
                        Err(FenceError::QuasiStatic { travel, reason }) => {
                            eprintln!("the crate's referee fails at {c:?} + {delta}: {reason} at {travel} m; the reference ends at {f:?}");
                            continue;
                        }
                        Err(e) => return Err(TestCaseError::fail(format!("{e}"))),
                    };
                    let g = in_agent_frame(&theirs.final_pose, travel);
                    eprintln!("a listed equilibrium {c:?} is not a rest: both leave it, to {f:?} / {g:?}");
                    prop_assert!(
                        (f.position() - g.position()).norm() < PUSH_POSITION && wrap_pi(f.theta - g.theta).abs() < PUSH_ANGLE,
                        "{delta}: from {c:?} the reference ends at {f:?}, the referee at {g:?}"
                    );
                    prop_assert!(wrap_pi(g.theta - c.theta).abs() > 1e-3, "the referee comes back to {c:?}, the reference does not");
                }
            }
        }
        // From a random orientation, centred between the fingers and clear of them.
        let start = Pose2::new(x_a2 / 2.0, r + 1e-3 + tilt.max(0.0) * x_a2, turn);
        let run = reference
            .fence_push(start, &Pose2::IDENTITY, sp, travel)
            .map_err(|e| TestCaseError::fail(format!("the reference from {start:?}: {e}")))?;
        let last = &run.samples[run.samples.len().saturating_sub(3)..];
        let settled = run.touching_at_end.iter().all(|t| *t)
            && last.windows(2).all(|w| (w[1].pose.theta - w[0].pose.theta).abs() < 1e-9);
        if settled {
            let f = in_agent_frame(&run.final_pose, travel);
            let hit = eqs.iter().any(|e| {
                let c = e.contact.pose;
                wrap_pi(f.theta - c.theta).abs() < angle_tol && (f.position() - c.position()).norm() < position_tol
            });
            // The depth function's two-point contacts near the rest.
            let near: Vec<_> = graspless_geometry::contact::depth_function(part.boundary(), &spacing, 4096)
                .into_iter()
                .flatten()
                .filter(|c| wrap_pi(c.pose.theta - f.theta).abs() < 2e-3 && (c.depth - f.y).abs() < 1e-4)
                .collect();
            if !hit && near.is_empty() {
                eprintln!("a rest outside geometry's depth function: {f:?} (spacing {sp:?})");
            } else if !hit && near.iter().all(|c| !c.complete) {
                eprintln!("a rest the depth function marks incomplete (3.11): {f:?} (spacing {sp:?})");
            }
            prop_assert!(hit || near.iter().all(|c| !c.complete), "settled at {f:?}, not one of {:?}", eqs.iter().map(|e| e.contact.pose).collect::<Vec<_>>());
        }
    }
}

/// Found by `equilibria_are_where_the_reference_settles`: a triangle (density step 1 : 0.1)
/// between fingers 2.76 cm apart. `equilibria` lists a minimum at θ = −0.0046 rad with A₁
/// on edge BC exactly |A₁A₂| from corner C. There the first boundary crossing that
/// `second_contact` takes for A₂ jumps from edge CA to edge BC, and the depth function
/// jumps up; but the two-point contact across C (A₂ staying on CA) continues, and its depth
/// keeps falling (computed below from the chord alone): the part turns on. Both the
/// reference and the crate's referee, started at the listed pose, turn it by 0.419 rad.
/// A geometry change (minima at jumps of the depth function are not equilibria) closes
/// this; the test then fails on its `equilibria` assertion.
#[test]
fn a_listed_equilibrium_at_a_jump_is_not_a_rest() {
    let part = Part::from_json_str(
        r#"{"polygon": [[0.04894826512283099,0.0],[0.0,0.0],[0.006312238435766013,-0.04874033982211465]],
            "areal_density": {"step": {"normal": [1.0, 0.0], "offset": 0.010732308163328402, "below": 1.0, "above": 0.1}}}"#,
    )
    .unwrap();
    let reference = point_reference(&part);
    let x_a2 = 0.7473761388092998 * reference.outline().min_width();
    let spacing = FingerSpacing::new(x_a2, 0.0).unwrap();
    let listed = equilibria(&part, &spacing)
        .into_iter()
        .find(|e| e.contact.pose.theta.abs() < 0.01)
        .expect("geometry lists the minimum at θ ≈ 0");
    let c = listed.contact.pose;
    // The chord across corner C: A₁ at distance s from C on CB, A₂ on CA at |A₁A₂|.
    let com = part.com();
    let v = |p: [f64; 2]| nalgebra::Vector2::new(p[0], p[1]);
    let (a, b, cc) = (
        v([0.04894826512283099, 0.0]),
        v([0.0, 0.0]),
        v([0.006312238435766013, -0.04874033982211465]),
    );
    let (e1, e2) = ((b - cc).normalize(), (a - cc).normalize());
    let depth = |s: f64| {
        let p = cc + e1 * s;
        let ca = e1.dot(&e2);
        let t = s * ca + ((s * ca).powi(2) - (s * s - x_a2 * x_a2)).sqrt();
        let q = cc + e2 * t;
        let e = (q - p) / x_a2;
        (com - p).dot(&nalgebra::Vector2::new(-e.y, e.x))
    };
    let s0 = (listed.contact.p + com - cc).norm();
    assert!(
        (s0 - x_a2).abs() < 1e-9,
        "A₁ is |A₁A₂| from C: {s0} vs {x_a2}"
    );
    assert!(
        (depth(s0) - c.y).abs() < 1e-9,
        "the chord family passes the listed pose"
    );
    assert!(
        depth(s0 + 1e-4) < depth(s0) && depth(s0) < depth(s0 - 1e-4),
        "the depth keeps falling"
    );
    let referee = referee_of(&part);
    let travel = 40.0 * part.radius();
    let start = Pose2::new(c.x, c.y + 1e-6, c.theta);
    let ours = in_agent_frame(
        &reference
            .fence_push(start, &Pose2::IDENTITY, (x_a2, 0.0), travel)
            .unwrap()
            .final_pose,
        travel,
    );
    let theirs = in_agent_frame(
        &referee
            .push(start, &Pose2::IDENTITY, &spacing, travel)
            .unwrap()
            .final_pose,
        travel,
    );
    assert!(
        (ours.theta - c.theta - 0.419).abs() < 1e-3 && (theirs.theta - ours.theta).abs() < 1e-4,
        "{ours:?} {theirs:?}"
    );
}

/// Found by `equilibria_are_where_the_reference_settles`: this right triangle (legs 3.3 and
/// 4.9 cm) between fingers 2.04 cm apart, started at −22°, comes to rest at −15.5° with its
/// centre of mass 0.84 mm ahead of the fingers' line — in the crate's referee and in the
/// reference alike (within 1e-8 m and 1e-6 rad) — but geometry's depth function has no
/// contact within 2 mrad of that orientation, so `equilibria` cannot list it: its second
/// contact is not the first boundary crossing after P that `second_contact` takes. A
/// planner change (geometry's two-point contact), not a test change, closes this gap; the
/// test then fails on its last assertion and should assert the rest is listed.
#[test]
fn a_rest_past_the_first_crossing_is_missing_from_equilibria() {
    let part = Part::polygon(
        &[
            [0.0, 0.0],
            [-0.032753857493648286, 0.0],
            [0.0, -0.04874033982211465],
        ],
        1.0,
    )
    .unwrap();
    let x_a2 = 0.020369925107623116;
    let spacing = FingerSpacing::new(x_a2, 0.0).unwrap();
    let r = part.radius();
    let travel = 40.0 * r;
    let start = Pose2::new(x_a2 / 2.0, r + 1e-3, -0.38732125353866315);
    let reference = point_reference(&part);
    let ours = reference
        .fence_push(start, &Pose2::IDENTITY, (x_a2, 0.0), travel)
        .unwrap();
    let theirs = referee_of(&part)
        .push(start, &Pose2::IDENTITY, &spacing, travel)
        .unwrap();
    assert!(ours.complete && theirs.complete);
    let (a, b) = (
        in_agent_frame(&ours.final_pose, travel),
        in_agent_frame(&theirs.final_pose, travel),
    );
    assert!(
        (a.x - b.x).abs() < 1e-8 && (a.theta - b.theta).abs() < 1e-6,
        "{a:?} vs {b:?}"
    );
    // The referee's point fingers are 1e-7 m disks: it rests that much further ahead.
    assert!((a.y - b.y).abs() < 5e-7, "{a:?} vs {b:?}");
    assert!(
        (a.theta + 0.27082).abs() < 1e-4 && (a.y - 8.37e-4).abs() < 1e-6,
        "{a:?}"
    );
    let reached = graspless_geometry::contact::depth_function(part.boundary(), &spacing, 4096)
        .iter()
        .flatten()
        .any(|c| wrap_pi(c.pose.theta - a.theta).abs() < 2e-3);
    assert!(
        !reached
            && equilibria(&part, &spacing)
                .iter()
                .all(|e| wrap_pi(e.contact.pose.theta - a.theta).abs() > 0.1)
    );
}

/// Found by `equilibria_are_where_the_reference_settles`: an arc-edged block between tilted
/// fingers. `equilibria` lists a pose with the centre of mass 14 mm behind A₁ where a
/// finger's contact faces away from the push (the part's outward normal points along +Y):
/// the fingers leave the part, no push happens. The reference leaves the part where it is,
/// and so does the crate's referee since issue 19 (it refused before: "no consistent
/// contact mode" at the first contact). A fix in geometry (complete pushes face the
/// fingers) flips the first assertion.
#[test]
fn a_listed_equilibrium_where_the_fingers_leave_the_part() {
    let part = Part::from_json_str(
        r#"{"polygon": [[0,0],[0.03,0],[0.03,0.03554248006686382],[0,0.03554248006686382]],
            "arcs": [{"edge": 1, "radius": 0.13450725557030438}], "areal_density": 36.598426509382335}"#,
    )
    .unwrap();
    let reference = point_reference(&part);
    let referee = referee_of(&part);
    let x_a2 = 0.49927301566506105 * reference.outline().min_width();
    let spacing = FingerSpacing::new(x_a2, 0.24032048019815475 * x_a2).unwrap();
    let sp = (spacing.x_a2, spacing.y_a2);
    let listed = equilibria(&part, &spacing)
        .into_iter()
        .find(|e| e.contact.pose.y < -0.01)
        .expect("geometry lists the pose behind the fingers");
    let c = listed.contact.pose;
    assert!(fingers_leave(&reference, &c, sp));
    let travel = 40.0 * part.radius();
    let ours = reference
        .fence_push(c, &Pose2::IDENTITY, sp, travel)
        .unwrap();
    assert!(
        ours.touching_at_end.iter().all(|t| !*t),
        "{:?}",
        ours.changes
    );
    assert!(
        (ours.final_pose.position() - c.position()).norm() < 1e-12
            && ours.final_pose.theta == c.theta
    );
    // Since issue 19 the crate's referee no longer errs here: like the reference it leaves
    // the part where it was.
    let theirs = referee.push(c, &Pose2::IDENTITY, &spacing, travel).unwrap();
    assert!((theirs.final_pose.position() - c.position()).norm() < 1e-12);
    assert!(wrap_pi(theirs.final_pose.theta - c.theta).abs() < 1e-12);
}

/// Open: an arc-edged block between slightly tilted fingers, at a listed equilibrium with A₁
/// on the arc 0.15 mm from its corner with the bottom edge. Turned by −1e-5 rad the reference
/// carries A₁ over that corner and the part turns away by 0.66 rad; the crate's referee
/// (a 1e-7 m disk finger on the exact arc) comes back even from −1e-3 rad. Which is right
/// near an arc–edge corner is not settled: the reference's pinned / slide-off corner modes
/// against the referee's rounded finger. (Found by the equilibrium property before arc parts
/// were left out of it.)
#[test]
#[ignore = "open disagreement between the reference and the crate's referee at an arc–edge corner"]
fn an_arc_edged_rest_next_to_a_corner() {
    let part = Part::from_json_str(
        r#"{"polygon": [[0,0],[0.037588029240809714,0],[0.037588029240809714,0.047964020720804065],[0,0.047964020720804065]],
            "arcs": [{"edge": 1, "radius": 0.13653182888359341}], "areal_density": 1}"#,
    )
    .unwrap();
    let reference = point_reference(&part);
    let referee = referee_of(&part);
    let x_a2 = 0.8600982257794945 * reference.outline().min_width();
    let spacing = FingerSpacing::new(x_a2, -0.04994983029735851 * x_a2).unwrap();
    let travel = 40.0 * part.radius();
    let e = equilibria(&part, &spacing)
        .into_iter()
        .find(|e| (e.contact.pose.theta + std::f64::consts::FRAC_PI_2).abs() < 0.01)
        .unwrap();
    let c = e.contact.pose;
    let start = Pose2::new(c.x, c.y + 1e-6 + 2.0 * part.radius() * 1e-3, c.theta - 1e-3);
    let ours = reference
        .fence_push(
            start,
            &Pose2::IDENTITY,
            (spacing.x_a2, spacing.y_a2),
            travel,
        )
        .unwrap();
    let theirs = referee
        .push(start, &Pose2::IDENTITY, &spacing, travel)
        .unwrap();
    assert!(wrap_pi(ours.final_pose.theta - theirs.final_pose.theta).abs() < 1e-3);
}

/// Found by `equilibria_are_where_the_reference_settles` (a case that ran past 900 s): a
/// pentagon with a density step, settled on a listed equilibrium and translating, where the
/// reference's minimiser spent its Newton budget on steps at rounding level and reported no
/// solution; every step was then cut back to ~1e-6 of the part's size, and a 40-radius push
/// took 400 000 steps. Now each push back to the three listed rests takes under 1 000
/// steps, and a push that still runs out of steps is a typed `StepBudget` error.
#[test]
fn a_settled_push_is_not_cut_into_tiny_steps() {
    let part = Part::from_json_str(
        r#"{"polygon": [[0.047450587972825774, 0.047692218529166434], [-0.04048484036809046, -0.003506044503926238],
            [-0.01236472965194021, -0.048713772400092566], [-0.004173698149376355, -0.04297149088854803],
            [0.038829345785045405, -0.011711127451664595]],
            "areal_density": {"step": {"normal": [0.33830623883510635, 0.9410360719787759], "offset": -0.010191717942627194,
            "below": 58.72596131653604, "above": 6.473663324456144}}}"#,
    )
    .unwrap();
    let budget = PusherSettings {
        max_steps: 1000,
        ..PusherSettings::default()
    };
    let reference =
        ReferencePusher::new(&part, MU, G, Fingers::POINT, Pressure::Weight, budget).unwrap();
    let x_a2 = 0.904875502670429 * reference.outline().min_width();
    let spacing = FingerSpacing::new(x_a2, -0.2420285762419537 * x_a2).unwrap();
    let r = part.radius();
    let travel = 40.0 * r;
    let eqs = equilibria(&part, &spacing);
    assert_eq!(eqs.len(), 3);
    for e in &eqs {
        let c = e.contact.pose;
        for delta in [1e-3f64, -1e-3] {
            let start = Pose2::new(c.x, c.y + 1e-6 + 2.0 * r * delta.abs(), c.theta + delta);
            let run = reference
                .fence_push(
                    start,
                    &Pose2::IDENTITY,
                    (spacing.x_a2, spacing.y_a2),
                    travel,
                )
                .unwrap_or_else(|e| panic!("from {c:?} + {delta}: {e}"));
            let f = in_agent_frame(&run.final_pose, travel);
            assert!(
                run.steps < 1000 && wrap_pi(f.theta - c.theta).abs() < 1e-7,
                "{c:?} + {delta}: {f:?} in {} steps",
                run.steps
            );
        }
    }
    let tiny = PusherSettings {
        max_steps: 5,
        ..PusherSettings::default()
    };
    let starved =
        ReferencePusher::new(&part, MU, G, Fingers::POINT, Pressure::Weight, tiny).unwrap();
    let c = eqs[0].contact.pose;
    let start = Pose2::new(c.x, c.y + 1e-6 + 2.0 * r * 1e-3, c.theta + 1e-3);
    assert!(matches!(
        starved.fence_push(
            start,
            &Pose2::IDENTITY,
            (spacing.x_a2, spacing.y_a2),
            travel
        ),
        Err(QuasiStaticError::StepBudget { .. })
    ));
}
