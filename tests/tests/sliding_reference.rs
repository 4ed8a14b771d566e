//! Chapter 4 judged by the independent reference slider (`graspless_tests::reference`): the
//! simulator's final poses on asymmetric parts, and every sliding-planner test's plan
//! (crates/sliding-dynamics/tests/planner.rs, sliding_random_parts.rs) re-simulated there,
//! for all four methods (`Method::ALL`), with goals the simulator did not make (the thesis's
//! tables, or where the reference itself rested).
//!
//! Agreement required: 0.1 mm and 1 mrad per metre of slide (and per radian of turn), at
//! least 0.1 mm and 1 mrad — the issue's bar for a 1 m-scale slide — plus 3e-4 of the
//! part's radius per radian turned in position. Reached over the 52 fixed comparisons (the
//! six thesis parts from Table 4.1's velocities and from 1 m-scale releases, an ellipse and
//! an arc-edged step part, every planner test's plan, the methods rotating): ≤ 3.4e-7 m and
//! ≤ 2.2e-4 rad (printed with `--nocapture`; the angle on the arc-edged step part at
//! 15 rad/s, then 1.8e-4 rad on the slope part's 1 m-scale spin). Issue 15's hunt and its
//! failures are in `sliding_reference_hunt.rs`.
//! `GRASPLESS_HEAVY=1` (`cargo xtask proptest`) re-simulates every method's plans too.

use graspless_core_types::strategies::cases;
use graspless_core_types::{Pose2, Twist2};
use graspless_geometry::Part;
use graspless_sliding_dynamics::{
    GoalOrientation, Method, PlanRequest, PlanStatus, PlannerSettings, ReleasePlanner,
    SlideSimulator, SupportModel as Support,
};
use graspless_tests::reference::ReferenceSlider;
use graspless_thesis_data::ch4 as thesis;
use proptest::prelude::*;

fn support() -> Support {
    Support::new(thesis::MU, thesis::G).unwrap()
}

fn heavy() -> bool {
    std::env::var_os("GRASPLESS_HEAVY").is_some()
}

fn part(name: &str) -> Part {
    thesis::part(name).unwrap().unwrap()
}

/// The tolerance on a slide of a part of radius `radius` from `start` to `end`: 0.05 mm per
/// metre travelled (at least 0.05 mm) plus, in position, 1.5e-4 of the part's radius per
/// radian turned, and 0.5 mrad per radian turned (at least 0.5 mrad). Half of what it was
/// while the reference's cells were squares kept by their centres (a centre of mass off by
/// ~1e-5 R): with the cells clipped to the outline the reference converges at second order
/// (sliding_reference_hunt.rs), its worst case over 600 fresh random parts was 0.15 of the
/// old bar, and the 52 fixed comparisons agree to 3.4e-7 m and 2.2e-4 rad.
pub(crate) fn tolerance(radius: f64, start: &Pose2, end: &Pose2) -> (f64, f64) {
    let travel = (end.position() - start.position()).norm();
    let turn = (end.theta - start.theta).abs();
    (
        5e-5 * travel.max(1.0) + 1.5e-4 * radius * turn,
        5e-4 * turn.max(1.0),
    )
}

/// Where the reference slider brings `part` from `start` with `v`, and its distance from
/// `expected` (position, angle).
pub(crate) fn reference_error(
    reference: &ReferenceSlider,
    start: &Pose2,
    v: &Twist2,
    expected: &Pose2,
) -> (f64, f64) {
    assert!(
        reference.cloud().converged,
        "the reference did not resolve the part"
    );
    let r = reference.simulate(start, v).final_pose;
    (
        (r.position() - expected.position()).norm(),
        (r.theta - expected.theta).abs(),
    )
}

/// Whether the reference judges `part`. It declines only a sliver, and says so: its
/// default cloud would need more than [`ReferenceSlider::MAX_POINTS`] points (a part
/// thinner than 1/390 of its length), and the part's area is below a tenth of its radius
/// squared. Anything else it declines fails the test.
fn resolves(reference: &ReferenceSlider, part: &Part) -> Result<bool, TestCaseError> {
    if reference.cloud().converged {
        return Ok(true);
    }
    let area: f64 = reference.cloud().areas.iter().sum();
    let r = part.radius();
    prop_assert!(
        area < 0.1 * r * r,
        "the reference declined a part that is no sliver: area {area:e} m², radius {r} m"
    );
    Ok(false)
}

pub(crate) fn assert_within(
    part: &Part,
    start: &Pose2,
    expected: &Pose2,
    err: (f64, f64),
    what: &str,
) {
    let (tp, ta) = tolerance(part.radius(), start, expected);
    eprintln!(
        "{what}: reference differs by {:.2e} m, {:.2e} rad",
        err.0, err.1
    );
    assert!(
        err.0 <= tp && err.1 <= ta,
        "{what}: reference differs by {:.3e} m (tol {tp:.1e}), {:.3e} rad (tol {ta:.1e})",
        err.0,
        err.1
    );
}

/// The simulator's final poses on the six thesis parts (asymmetric ones included: the step
/// and slope densities, the arc-edged curved part), from Table 4.1's planned velocities and
/// from a 1 m-scale release, agree with the reference.
#[test]
fn simulator_final_poses_match_the_reference_on_the_thesis_parts() {
    for row in thesis::table_4_1() {
        let p = part(&row.part);
        let sim = SlideSimulator::new(&p, support()).unwrap();
        let reference = ReferenceSlider::new(&p, thesis::MU, thesis::G);
        let start = Pose2::new(0.3, -0.2, 0.9);
        for (v, label) in [
            (
                Twist2::new(row.planned[0], row.planned[1], row.planned[2]),
                "Table 4.1 P",
            ),
            (Twist2::new(-1.2, 0.8, -9.0), "1 m-scale"),
        ] {
            let ours = sim.simulate(&start, &v).unwrap().final_pose;
            let err = reference_error(&reference, &start, &v, &ours);
            assert_within(&p, &start, &ours, err, &format!("{} {label}", row.part));
        }
    }
}

/// An ellipse and an arc-edged part with a step across it, thin and turned.
#[test]
fn simulator_final_poses_match_the_reference_on_ellipses_and_arcs() {
    let parts = [
        r#"{"ellipse": {"a": 0.06, "b": 0.015, "center": [0.01, 0.02], "rotation": 0.4},
            "areal_density": {"linear": {"at_origin": 20, "gradient": [150, -60]}}}"#,
        r#"{"polygon": [[0,0],[0.09,0.01],[0.07,0.05],[0.0,0.03]], "arcs": [{"edge": 1, "radius": 0.05}],
            "areal_density": {"step": {"normal": [1, 0.5], "offset": 0.04, "below": 10, "above": 40}}}"#,
    ];
    for (i, json) in parts.iter().enumerate() {
        let p = Part::from_json_str(json).unwrap();
        let sim = SlideSimulator::new(&p, support()).unwrap();
        let reference = ReferenceSlider::new(&p, thesis::MU, thesis::G);
        for v in [Twist2::new(0.6, 0.3, 6.0), Twist2::new(-0.3, 0.9, -15.0)] {
            let ours = sim.simulate(&Pose2::IDENTITY, &v).unwrap().final_pose;
            let err = reference_error(&reference, &Pose2::IDENTITY, &v, &ours);
            assert_within(&p, &Pose2::IDENTITY, &ours, err, &format!("part {i} {v:?}"));
        }
    }
}

/// Re-simulates a converged plan in the reference and requires the goal.
fn plan_reaches_goal_in_reference(
    part: &Part,
    reference: &ReferenceSlider,
    start: &Pose2,
    plan: &graspless_sliding_dynamics::ReleasePlan,
    goal: &Pose2,
    what: &str,
) {
    assert_eq!(plan.status, PlanStatus::Converged, "{what}");
    let err = reference_error(reference, start, &plan.release_velocity, goal);
    assert_within(part, start, goal, err, what);
}

/// Table 4.1 (planner.rs's `table_4_1_every_method_reaches_the_goal`): every method from
/// both guesses when heavy; in CI two plans a part, the methods rotating over the six parts
/// so that each of the four methods is judged from our default guess and from the
/// thesis's. The goals are the thesis's, not made by the simulator.
#[test]
fn table_4_1_plans_reach_the_goal_in_the_reference() {
    for (i, row) in thesis::table_4_1().iter().enumerate() {
        let p = part(&row.part);
        let reference = ReferenceSlider::new(&p, thesis::MU, thesis::G);
        let goal = Pose2::from(row.goal);
        let thesis_guess = Twist2::new(row.guess[0], row.guess[1], row.guess[2]);
        let runs: Vec<(Method, Option<Twist2>)> = if heavy() {
            Method::ALL
                .iter()
                .flat_map(|m| [(*m, None), (*m, Some(thesis_guess))])
                .collect()
        } else {
            vec![
                (Method::ALL[i % 4], None),
                (Method::ALL[(i + 1) % 4], Some(thesis_guess)),
            ]
        };
        for (method, guess) in runs {
            let planner =
                ReleasePlanner::new(&p, support(), PlannerSettings::with_method(method)).unwrap();
            let plan = planner
                .plan(&PlanRequest {
                    start: Pose2::IDENTITY,
                    goal,
                    initial_guess: guess,
                })
                .unwrap();
            let what = format!("{} {method} guess {guess:?}", row.part);
            plan_reaches_goal_in_reference(&p, &reference, &Pose2::IDENTITY, &plan, &goal, &what);
        }
    }
}

/// Table 4.2 (`table_4_2_eight_guesses_for_the_curved_part`): our method from all eight
/// guesses, and the thesis methods (every one from every guess when heavy; in CI one a
/// guess, rotating). Ours must converge; a thesis method may end in its typed status
/// `MaxIterations` or `Diverged` from a far guess (the thesis needs up to 184 iterations),
/// which claims no pose; what it reports as converged is judged.
#[test]
fn table_4_2_plans_reach_the_goal_in_the_reference() {
    let p = part("curved");
    let reference = ReferenceSlider::new(&p, thesis::MU, thesis::G);
    let goal = Pose2::from(thesis::table_4_2_goal());
    let planners: Vec<_> = Method::ALL
        .iter()
        .map(|m| ReleasePlanner::new(&p, support(), PlannerSettings::with_method(*m)).unwrap())
        .collect();
    let (mut judged, mut refused) = (0, 0);
    for (i, row) in thesis::table_4_2().iter().enumerate() {
        let guess = Twist2::new(row.guess[0], row.guess[1], row.guess[2]);
        let methods: Vec<usize> = if heavy() {
            (0..4).collect()
        } else {
            vec![0, 1 + i % 3]
        };
        for m in methods {
            let plan = planners[m]
                .plan(&PlanRequest::from_origin(goal).with_guess(guess))
                .unwrap();
            let what = format!("Table 4.2 case {} {}", row.case, Method::ALL[m]);
            if m > 0
                && matches!(
                    plan.status,
                    PlanStatus::MaxIterations | PlanStatus::Diverged
                )
            {
                eprintln!("{what}: {:?}", plan.status);
                refused += 1;
                continue;
            }
            plan_reaches_goal_in_reference(&p, &reference, &Pose2::IDENTITY, &plan, &goal, &what);
            judged += 1;
        }
    }
    eprintln!("Table 4.2: {judged} plans judged, {refused} thesis-method plans not converged");
}

/// `general_start_poses_and_exact_turns` and `modulo_two_pi_picks_the_cheapest_branch`; the
/// start-pose goals by every method.
#[test]
fn start_poses_turns_and_branches_reach_the_goal_in_the_reference() {
    let p = part("step");
    let reference = ReferenceSlider::new(&p, thesis::MU, thesis::G);
    let start = Pose2::new(0.5, -0.2, 2.0);
    let goals = [
        Pose2::new(0.3, 0.0, 3.5),
        Pose2::new(0.7, -0.1, 2.0 + 2.0 * std::f64::consts::PI),
        Pose2::new(0.45, -0.25, 1.0),
    ];
    let runs: Vec<(Method, Pose2)> = if heavy() {
        Method::ALL
            .iter()
            .flat_map(|m| goals.map(|g| (*m, g)))
            .collect()
    } else {
        // Each goal by our method and one thesis method, the three thesis methods rotating.
        goals
            .iter()
            .enumerate()
            .flat_map(|(k, g)| [(Method::TrustRegion, *g), (Method::ALL[k + 1], *g)])
            .collect()
    };
    for (method, goal) in runs {
        let planner =
            ReleasePlanner::new(&p, support(), PlannerSettings::with_method(method)).unwrap();
        let plan = planner
            .plan(&PlanRequest {
                start,
                goal,
                initial_guess: None,
            })
            .unwrap();
        plan_reaches_goal_in_reference(
            &p,
            &reference,
            &start,
            &plan,
            &goal,
            &format!("{method} {goal:?}"),
        );
    }
    let p = part("rectangle");
    let reference = ReferenceSlider::new(&p, thesis::MU, thesis::G);
    let goal = Pose2::new(0.228, 0.131, 1.786 - 2.0 * std::f64::consts::PI);
    let exact = ReleasePlanner::new(&p, support(), PlannerSettings::default()).unwrap();
    let wrapped = ReleasePlanner::new(
        &p,
        support(),
        PlannerSettings {
            orientation: GoalOrientation::Modulo2Pi,
            ..Default::default()
        },
    )
    .unwrap();
    let a = exact.plan(&PlanRequest::from_origin(goal)).unwrap();
    plan_reaches_goal_in_reference(&p, &reference, &Pose2::IDENTITY, &a, &goal, "exact turn");
    let b = wrapped.plan(&PlanRequest::from_origin(goal)).unwrap();
    let branch = Pose2::new(goal.x, goal.y, 1.786);
    plan_reaches_goal_in_reference(&p, &reference, &Pose2::IDENTITY, &b, &branch, "modulo 2π");
}

proptest! {
    // Each case slides the reference (~1 s): `PROPTEST_CASES` is capped at 200 here.
    #![proptest_config(ProptestConfig { cases: cases(16).min(200), ..ProptestConfig::default() })]

    /// The simulator's final pose on random parts (polygons, slivers, ellipses, arcs; step
    /// and slope densities; 1 cm to 30 cm) agrees with the reference.
    #[test]
    fn random_parts_slide_like_the_reference(
        p in graspless_geometry::strategies::part_of_size(0.01, 0.3),
        mu in graspless_core_types::strategies::friction(),
        v in graspless_core_types::strategies::release_twist(1.0, 30.0),
        start in graspless_core_types::strategies::pose(1.0),
    ) {
        let support = Support::new(mu, 9.8).unwrap();
        let ours = SlideSimulator::new(&p, support).unwrap().simulate(&start, &v).unwrap().final_pose;
        let reference = ReferenceSlider::new(&p, mu, 9.8);
        if !resolves(&reference, &p)? {
            return Ok(());
        }
        let err = reference_error(&reference, &start, &v, &ours);
        let (tp, ta) = tolerance(p.radius(), &start, &ours);
        eprintln!("error ÷ bar {:.4} ({:.2e} m / {tp:.1e}, {:.2e} rad / {ta:.1e}), R {:.3}, μ {mu:.3}, v {v:?}",
            (err.0 / tp).max(err.1 / ta), err.0, err.1, p.radius());
        prop_assert!(err.0 <= tp && err.1 <= ta,
            "reference differs by {:.3e} m (tol {tp:.1e}), {:.3e} rad (tol {ta:.1e})", err.0, err.1);
    }

}

proptest! {
    // Each case slides the reference twice and plans (about 2 s: 37 s for the 16 in the
    // test profile on a loaded machine; the slope part's former cloud had a million points,
    // the clipped one 16 000): 16 in CI on the five other parts (the slope part is judged by
    // the reference in the fixed tests above), `cargo xtask proptest` runs up to 100 on all
    // six.
    #![proptest_config(ProptestConfig { cases: cases(16).min(100), ..ProptestConfig::default() })]

    /// `random_reachable_goals_are_planned` with goals the simulator did not make, for all
    /// four methods: the reference slides a random release velocity, the planner plans back
    /// to where it rested from its default guess, and the plan, slid in the reference, rests
    /// there too. Our default method must converge; a thesis method (§4.1.2) may instead
    /// end in its typed status `MaxIterations` or `Diverged` (planner.rs only requires the
    /// default method here), which claims no pose and is counted, not judged.
    #[test]
    fn goals_made_by_the_reference_are_planned(
        method in proptest::sample::select(Method::ALL.to_vec()),
        part_index in 0usize..if heavy() { 6 } else { 5 },
        fx in 0.5f64..1.5, fy in 0.5f64..1.5, fw in 0.5f64..1.5,
        heading in -0.5f64..0.5,
    ) {
        let row = &thesis::table_4_1()[part_index];
        let p = part(&row.part);
        let (c, s) = heading.sin_cos();
        let v = Twist2::new(row.planned[0] * fx * s - row.planned[1] * fy * c,
                            row.planned[0] * fx * c + row.planned[1] * fy * s,
                            row.planned[2] * fw);
        let start = Pose2::new(0.1, 0.2, heading);
        let reference = ReferenceSlider::new(&p, thesis::MU, thesis::G);
        let goal = reference.simulate(&start, &v).final_pose;
        let planner = ReleasePlanner::new(&p, support(), PlannerSettings::with_method(method)).unwrap();
        let plan = planner.plan(&PlanRequest { start, goal, initial_guess: None }).unwrap();
        if method != Method::TrustRegion && matches!(plan.status, PlanStatus::MaxIterations | PlanStatus::Diverged) {
            eprintln!("{}: {method} ends {:?}", row.part, plan.status);
            return Ok(());
        }
        prop_assert_eq!(plan.status, PlanStatus::Converged, "{} {}", row.part, method);
        if method == Method::TrustRegion {
            // Ours from its default guess (planner.rs's bound on goals the simulator made).
            prop_assert!(plan.iterations <= 8, "{} iterations", plan.iterations);
        }
        let err = reference_error(&reference, &start, &plan.release_velocity, &goal);
        let (tp, ta) = tolerance(p.radius(), &start, &goal);
        prop_assert!(err.0 <= tp && err.1 <= ta,
            "{} {}: plan rests {:.3e} m, {:.3e} rad from the reference's goal", row.part, method, err.0, err.1);
    }
}

proptest! {
    // Each case slides the reference twice and plans (1–20 s): 4 in CI, `cargo xtask
    // proptest` runs up to 100.
    #![proptest_config(ProptestConfig { cases: cases(4).min(100), ..ProptestConfig::default() })]

    /// `random_parts_plans_are_confirmed` (sliding_random_parts.rs, judged there by the
    /// simulator) with the reference as the judge: random convex polygons with uniform,
    /// step and slope densities, a random release slid in the reference makes the goal, our
    /// default method plans it, and the plan rests there in the reference.
    #[test]
    fn random_part_goals_made_by_the_reference_are_planned(
        shape in graspless_geometry::strategies::convex_polygon(0.05),
        density in graspless_geometry::strategies::density(0.05),
        mu in graspless_core_types::strategies::friction(),
        v in graspless_core_types::strategies::release_twist(0.8, 8.0),
    ) {
        let p = Part::new(graspless_geometry::Shape::Polygon { vertices: shape, arcs: vec![] }, density)
            .map_err(|e| TestCaseError::fail(format!("{e}")))?;
        let reference = ReferenceSlider::new(&p, mu, thesis::G);
        if !resolves(&reference, &p)? {
            return Ok(());
        }
        let goal = reference.simulate(&Pose2::IDENTITY, &v).final_pose;
        let support = Support::new(mu, thesis::G).unwrap();
        let planner = ReleasePlanner::new(&p, support, PlannerSettings::default()).unwrap();
        let plan = planner.plan(&PlanRequest::from_origin(goal)).unwrap();
        prop_assert_eq!(plan.status, PlanStatus::Converged, "{:?}", plan);
        let err = reference_error(&reference, &Pose2::IDENTITY, &plan.release_velocity, &goal);
        let (tp, ta) = tolerance(p.radius(), &Pose2::IDENTITY, &goal);
        prop_assert!(err.0 <= tp && err.1 <= ta,
            "plan rests {:.3e} m, {:.3e} rad from the reference's goal", err.0, err.1);
    }
}
