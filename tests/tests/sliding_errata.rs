//! Regression tests for the chapter 4 errata (ERRATA 9, 10, 12, 13 and the fixed-time
//! shooting erratum found while implementing §4.2, see `docs/sliding.md`).

use graspless_core_types::{Pose2, Twist2};
use graspless_sliding_dynamics::{
    Method, PlanRequest, PlanStatus, PlannerSettings, ReleasePlanner, SlideSimulator, SupportModel,
};
use graspless_thesis_data::ch4 as thesis;

fn support() -> SupportModel {
    SupportModel::new(thesis::MU, thesis::G).unwrap()
}

/// ERRATA 10: (4.63) is a per-axis bound and reproduces the thesis's 0.5873 and 0.3506 m/s.
/// ERRATA 9: (4.64) needs the integral inside the square root to give ~10.885 rad/s.
#[test]
fn errata_9_and_10_bounds() {
    let part = thesis::part("curved").unwrap().unwrap();
    let planner = ReleasePlanner::new(&part, support(), PlannerSettings::default()).unwrap();
    let goal = Pose2::from(thesis::table_4_2_goal());
    let b = planner.bounds(&Pose2::IDENTITY, &goal);
    assert!((b.vx - 0.5873).abs() < 5e-5 && (b.vy - 0.3506).abs() < 5e-5);
    assert!((b.omega - 10.885).abs() / 10.885 < 5e-3, "{}", b.omega);
    // Per axis, not along the displacement: the diagonal translation speed is smaller.
    let diagonal = (2.0 * thesis::MU * thesis::G * goal.x.hypot(goal.y)).sqrt();
    assert!(diagonal < b.vx.hypot(b.vy));
}

/// ERRATA 12: the curved part is close to the thesis's m and I₀.
#[test]
fn erratum_12_curved_part_mass_properties() {
    let part = thesis::part("curved").unwrap().unwrap();
    assert!((part.mass() - thesis::CURVED_MASS).abs() / thesis::CURVED_MASS < 0.01);
    assert!((part.inertia() - thesis::CURVED_INERTIA).abs() / thesis::CURVED_INERTIA < 0.01);
    for name in thesis::PART_NAMES {
        let p = thesis::part(name).unwrap().unwrap();
        assert_eq!(p.support().map(|s| s.mu()), Some(thesis::MU), "{name}");
        assert!(p.mass() > 0.09 && p.mass() < 0.13, "{name}: {}", p.mass());
    }
}

/// ERRATA 13: the `v_f ≤ ε` stop (4.21) comes early; the event-based stop is where the part
/// really rests, and the difference shrinks with ε like ε²/(2μg) in distance.
#[test]
fn erratum_13_epsilon_stop_is_early() {
    let part = thesis::part("rectangle").unwrap().unwrap();
    let sim = SlideSimulator::new(&part, support()).unwrap();
    // A pure translation, where v_f is the speed: stop after exactly v²/(2μg).
    let v = Twist2::new(0.7, 0.0, 0.0);
    let rest = sim.simulate(&Pose2::IDENTITY, &v).unwrap();
    let mug = thesis::MU * thesis::G;
    for eps in [1e-2, 1e-3] {
        let t = sim.time_to_speed(&Pose2::IDENTITY, &v, eps).unwrap();
        let at_eps = sim.state_at(&Pose2::IDENTITY, &v, t).unwrap();
        assert!((rest.travel_time - t - eps / mug).abs() < 5e-9);
        let short = rest.final_pose.x - at_eps.pose.x;
        assert!((short - eps * eps / (2.0 * mug)).abs() < 1e-10, "{short}");
    }
}

/// Fixed-time shots past the stop (found here): the shooting residual's v_f must continue
/// through zero, or G₄ freezes at −ε and the Jacobian's T_f column vanishes. Before the fix,
/// Algorithm 1 diverged and Algorithms 2–3 stalled on this goal from the default guess.
#[test]
fn fixed_time_shots_past_the_stop_continue_smoothly() {
    let part = thesis::part("rectangle").unwrap().unwrap();
    let sim = SlideSimulator::new(&part, support()).unwrap();
    let v = Twist2::new(0.65, 0.37, 3.9);
    let rest = sim.simulate(&Pose2::IDENTITY, &v).unwrap();
    let before = sim
        .state_at(&Pose2::IDENTITY, &v, rest.travel_time - 1e-4)
        .unwrap();
    let after = sim
        .state_at(&Pose2::IDENTITY, &v, rest.travel_time + 1e-4)
        .unwrap();
    assert!(!before.stopped && after.stopped);
    assert_eq!(after.velocity, Twist2::ZERO);
    // The continuation mirrors the last motion: about the same size, opposite direction.
    let (b, a) = (before.velocity, after.overrun_velocity);
    let (nb, na) = (
        b.vx.hypot(b.vy).hypot(b.omega),
        a.vx.hypot(a.vy).hypot(a.omega),
    );
    assert!((na / nb - 1.0).abs() < 0.1, "{a:?} vs {b:?}");
    assert!((a.vx * b.vx + a.vy * b.vy + a.omega * b.omega) / (na * nb) < -0.99);
    assert!((after.overrun - 1e-4).abs() < 1e-12);

    let goal = Pose2::new(0.228, 0.131, 1.786);
    for method in [Method::BasicShooting, Method::Broyden, Method::LineSearch] {
        let planner =
            ReleasePlanner::new(&part, support(), PlannerSettings::with_method(method)).unwrap();
        let plan = planner.plan(&PlanRequest::from_origin(goal)).unwrap();
        assert_eq!(plan.status, PlanStatus::Converged, "{method}");
        assert!(
            plan.position_error() < 1e-6 && plan.angle_error() < 1e-6,
            "{method}"
        );
        assert!(
            plan.shooting_residual.unwrap()[3].abs() < 1e-8,
            "{method}: G₄"
        );
    }
}
