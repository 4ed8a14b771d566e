//! The release-velocity planners (§4.1.2–4.2): Table 4.1 for every method, Table 4.2's
//! eight guesses, goal branches, iteration counts, statuses and bad input.
//!
//! The plans here are checked for *consistency* with the crate's own simulator — the one the
//! planner shoots with, so that check says the plan reports what it shot, not that the
//! physics reaches the goal. The judge that did not make the plans is the independent
//! reference slider: every test's plan here (all four methods) is re-simulated there in
//! `tests/tests/sliding_reference.rs`, with goals the simulator did not make (the thesis's
//! tables, or where the reference itself rested: its property replaces the
//! simulator-made-goal property that was here).

use graspless_core_types::strategies::cases;
use graspless_core_types::{Pose2, Twist2};
use graspless_geometry::Part;
use graspless_sliding_dynamics::{
    GoalOrientation, Method, PlanRequest, PlanStatus, PlannerSettings, ReleasePlan, ReleasePlanner,
    SimulationSettings, SlideSimulator, SlidingError, SupportModel,
};
use graspless_thesis_data::ch4 as thesis;
use proptest::prelude::*;

/// The bar: the pose at rest matches the goal within 1e-6 m and 1e-6 rad.
const POSITION_TOL: f64 = 1e-6;
const ANGLE_TOL: f64 = 1e-6;

fn support() -> SupportModel {
    SupportModel::new(thesis::MU, thesis::G).unwrap()
}

/// The plan's consistency with the crate's simulator (default settings): the planned
/// velocity rests at the goal there, after the plan's travel time, at the pose the plan
/// reports. (The independent judge is `tests/tests/sliding_reference.rs`.)
fn check_by_simulation(part: &Part, start: &Pose2, plan: &ReleasePlan, goal: &Pose2, what: &str) {
    assert_eq!(plan.status, PlanStatus::Converged, "{what}: {plan:?}");
    let sim = SlideSimulator::new(part, support()).unwrap();
    let s = sim.simulate(start, &plan.release_velocity).unwrap();
    let p = s.final_pose;
    assert!(
        (p.x - goal.x).abs() < POSITION_TOL && (p.y - goal.y).abs() < POSITION_TOL,
        "{what}: rests at {p:?}, goal {goal:?}"
    );
    assert!(
        (p.theta - goal.theta).abs() < ANGLE_TOL,
        "{what}: θ {} vs {}",
        p.theta,
        goal.theta
    );
    assert!(
        (s.travel_time - plan.travel_time).abs() < 1e-9,
        "{what}: travel time"
    );
    assert_eq!(
        plan.final_pose, p,
        "{what}: the plan reports the simulated pose"
    );
}

fn part(name: &str) -> Part {
    thesis::part(name).unwrap().unwrap()
}

/// Table 4.1: every part, every method, from our default guess and from the thesis's.
#[test]
fn table_4_1_every_method_reaches_the_goal() {
    for row in thesis::table_4_1() {
        let p = part(&row.part);
        let goal = Pose2::from(row.goal);
        for method in Method::ALL {
            let planner =
                ReleasePlanner::new(&p, support(), PlannerSettings::with_method(method)).unwrap();
            for guess in [
                None,
                Some(Twist2::new(row.guess[0], row.guess[1], row.guess[2])),
            ] {
                let request = PlanRequest {
                    start: Pose2::IDENTITY,
                    goal,
                    initial_guess: guess,
                };
                let plan = planner.plan(&request).unwrap();
                let what = format!("{} {method} guess {guess:?}", row.part);
                check_by_simulation(&p, &Pose2::IDENTITY, &plan, &goal, &what);
                assert!(
                    plan.iterations <= 25,
                    "{what}: {} iterations",
                    plan.iterations
                );
                if method == Method::TrustRegion && guess.is_none() {
                    assert!(
                        plan.iterations <= 4,
                        "{what}: {} iterations",
                        plan.iterations
                    );
                }
            }
        }
    }
}

/// Table 4.2: the eight initial guesses for the curved part. Ours converges from all of them
/// (the thesis needs 3 to 184 iterations); whatever any method reports as converged is
/// confirmed by simulation.
#[test]
fn table_4_2_eight_guesses_for_the_curved_part() {
    let p = part("curved");
    let goal = Pose2::from(thesis::table_4_2_goal());
    for method in Method::ALL {
        let planner =
            ReleasePlanner::new(&p, support(), PlannerSettings::with_method(method)).unwrap();
        for row in thesis::table_4_2() {
            let guess = Twist2::new(row.guess[0], row.guess[1], row.guess[2]);
            let plan = planner
                .plan(&PlanRequest::from_origin(goal).with_guess(guess))
                .unwrap();
            let what = format!("case {} {method}", row.case);
            if method == Method::TrustRegion {
                assert!(
                    plan.iterations <= 12,
                    "{what}: {} iterations",
                    plan.iterations
                );
            }
            if method == Method::TrustRegion || plan.converged() {
                check_by_simulation(&p, &Pose2::IDENTITY, &plan, &goal, &what);
            }
        }
    }
}

/// The plan's history starts at the guess and ends at the plan (Fig. 4.3).
#[test]
fn history_records_every_iterate() {
    let p = part("rectangle");
    let row = thesis::table_4_1_row("rectangle").unwrap();
    for method in Method::ALL {
        let planner =
            ReleasePlanner::new(&p, support(), PlannerSettings::with_method(method)).unwrap();
        let guess = Twist2::new(row.guess[0], row.guess[1], row.guess[2]);
        let plan = planner
            .plan(&PlanRequest::from_origin(Pose2::from(row.goal)).with_guess(guess))
            .unwrap();
        let first = plan.history.first().unwrap().release_velocity;
        assert!(
            (first.vx - guess.vx).abs()
                + (first.vy - guess.vy).abs()
                + (first.omega - guess.omega).abs()
                < 1e-12
        );
        assert_eq!(
            plan.history.last().unwrap().release_velocity,
            plan.release_velocity
        );
        assert_eq!(plan.initial_guess, guess);
        assert!(plan.simulations >= plan.iterations);
    }
}

/// From a start pose other than the origin, and with multiple turns taken exactly.
#[test]
fn general_start_poses_and_exact_turns() {
    let p = part("step");
    let planner = ReleasePlanner::new(&p, support(), PlannerSettings::default()).unwrap();
    let start = Pose2::new(0.5, -0.2, 2.0);
    for goal in [
        Pose2::new(0.3, 0.0, 3.5),
        Pose2::new(0.7, -0.1, 2.0 + 2.0 * std::f64::consts::PI),
        Pose2::new(0.45, -0.25, 1.0),
    ] {
        let plan = planner
            .plan(&PlanRequest {
                start,
                goal,
                initial_guess: None,
            })
            .unwrap();
        check_by_simulation(&p, &start, &plan, &goal, &format!("{goal:?}"));
    }
}

/// Modulo 2π: the cheaper of the two branches nearest to the start.
#[test]
fn modulo_two_pi_picks_the_cheapest_branch() {
    let p = part("rectangle");
    let sim = SlideSimulator::new(&p, support()).unwrap();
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
    let b = wrapped.plan(&PlanRequest::from_origin(goal)).unwrap();
    check_by_simulation(&p, &Pose2::IDENTITY, &a, &goal, "exact");
    let branch = Pose2::new(goal.x, goal.y, 1.786);
    assert!((b.goal.theta - 1.786).abs() < 1e-12, "{:?}", b.goal);
    check_by_simulation(&p, &Pose2::IDENTITY, &b, &branch, "modulo 2π");
    assert!(sim.kinetic_energy(&b.release_velocity) < sim.kinetic_energy(&a.release_velocity));
}

/// Statuses are data: a zero goal needs no throw, a tiny budget runs out, a body whose load
/// fails makes the iterates diverge.
#[test]
fn statuses() {
    let p = part("triangle");
    let goal = Pose2::new(0.158, 0.09, 1.19);
    let planner = ReleasePlanner::new(&p, support(), PlannerSettings::default()).unwrap();
    let still = planner
        .plan(&PlanRequest::from_origin(Pose2::IDENTITY))
        .unwrap();
    assert_eq!(
        (still.status, still.release_velocity, still.iterations),
        (PlanStatus::Converged, Twist2::ZERO, 0)
    );
    for method in Method::ALL {
        let tight = ReleasePlanner::new(
            &p,
            support(),
            PlannerSettings {
                max_iterations: 1,
                ..PlannerSettings::with_method(method)
            },
        )
        .unwrap();
        let far = Twist2::new(0.1, 0.1, 8.0);
        let plan = tight
            .plan(&PlanRequest::from_origin(goal).with_guess(far))
            .unwrap();
        assert_eq!(plan.status, PlanStatus::MaxIterations, "{method}");
        assert!(plan.goal_error.is_finite());
    }
    // A simulation budget too small for any slide: every shot fails, the plan diverges.
    let starved = ReleasePlanner::new(
        &p,
        support(),
        PlannerSettings {
            simulation: SimulationSettings {
                max_steps: 2,
                ..Default::default()
            },
            ..Default::default()
        },
    )
    .unwrap();
    for method in Method::ALL {
        let plan = starved
            .clone()
            .with_method(method)
            .plan(&PlanRequest::from_origin(goal))
            .unwrap();
        assert_eq!(plan.status, PlanStatus::Diverged, "{method}");
    }
}

#[test]
fn bad_input_is_a_typed_error() {
    let p = part("pentagon");
    let planner = ReleasePlanner::new(&p, support(), PlannerSettings::default()).unwrap();
    for bad in [f64::NAN, f64::INFINITY] {
        let r = PlanRequest::from_origin(Pose2::new(0.1, bad, 0.0));
        assert!(matches!(planner.plan(&r), Err(SlidingError::Quantity(_))));
        let r = PlanRequest::from_origin(Pose2::new(0.1, 0.0, 0.0))
            .with_guess(Twist2::new(bad, 0.0, 0.0));
        assert!(planner.plan(&r).is_err());
        let r = PlanRequest {
            start: Pose2::new(bad, 0.0, 0.0),
            goal: Pose2::IDENTITY,
            initial_guess: None,
        };
        assert!(planner.plan(&r).is_err());
    }
    for s in [
        PlannerSettings {
            max_iterations: 0,
            ..Default::default()
        },
        PlannerSettings {
            position_tolerance: 0.0,
            ..Default::default()
        },
        PlannerSettings {
            angle_tolerance: f64::NAN,
            ..Default::default()
        },
        PlannerSettings {
            epsilon: -1.0,
            ..Default::default()
        },
        PlannerSettings {
            difference_step: 0.5,
            ..Default::default()
        },
        PlannerSettings {
            simulation: SimulationSettings {
                tolerance: 1.0,
                ..Default::default()
            },
            ..Default::default()
        },
    ] {
        assert!(matches!(
            ReleasePlanner::new(&p, support(), s),
            Err(SlidingError::InvalidSetting { .. })
        ));
    }
    assert!(matches!(
        "newton-raphson".parse::<Method>(),
        Err(SlidingError::UnknownMethod(_))
    ));
    for m in Method::ALL {
        assert_eq!(m.name().parse::<Method>().unwrap(), m);
    }
    assert_eq!("alg3".parse::<Method>().unwrap(), Method::LineSearch);
}

/// The bounds (4.63)–(4.65): the thesis's curved-part numbers (4.66), ERRATA 9–10.
#[test]
fn bounds_reproduce_the_thesis_curved_part_numbers() {
    let p = part("curved");
    let planner = ReleasePlanner::new(&p, support(), PlannerSettings::default()).unwrap();
    let b = planner.bounds(&Pose2::IDENTITY, &Pose2::from(thesis::table_4_2_goal()));
    let [vx, vy, w] = thesis::CURVED_BOUNDS;
    assert!(
        (b.vx - vx).abs() < 5e-5 && (b.vy - vy).abs() < 5e-5,
        "{b:?}"
    );
    // Our curved part is fitted to the radius the thesis's 10.885 rad/s implies (ERRATA 9).
    assert!((b.omega - w).abs() < 0.05, "{b:?}");
    // The printed (4.64), integral outside the root, is far off.
    let props = planner.simulator().mass_properties();
    let printed = (2.0 * thesis::MU * thesis::G * thesis::table_4_2_goal()[2]).sqrt()
        * (props.mean_radius * props.mass())
        / props.inertia();
    assert!(printed > 5.0 * w, "printed form gives {printed}");
    // The default guess lies inside the box (4.65).
    let g = planner.default_guess(&Pose2::IDENTITY, &Pose2::from(thesis::table_4_2_goal()));
    assert!(
        g.vx > 0.0
            && g.vx <= b.vx
            && g.vy > 0.0
            && g.vy <= b.vy
            && g.omega > 0.0
            && g.omega <= b.omega
    );
}

/// The default guess (the point model's Newton step, issue 17 §2) lands near each Table 4.1
/// goal: one slide at 1e-12 from it rests within 2.5e-4 m per axis and the per-part angle
/// below (measured: 1.2e-5–1.7e-4 m; 1.3e-3, 1.4e-3, 1.7e-3, 1.3e-2, 3.8e-3, 3.4e-3 rad).
/// The fast-translation guess it replaced fails every row: 1.2e-3–3.7e-3 m along the
/// motion (5–15× the bound) and 3.7e-2, 7.6e-3, 6.6e-3, 2.9e-2, 2.1e-2, 1.3e-2 rad.
#[test]
fn default_guess_lands_near_the_table_4_1_goals() {
    let angle_bounds = [
        ("triangle", 2e-3),
        ("rectangle", 2e-3),
        ("pentagon", 2.5e-3),
        ("curved", 2e-2),
        ("step", 6e-3),
        ("slope", 5e-3),
    ];
    for (name, angle) in angle_bounds {
        let part = part(name);
        let goal = Pose2::from(thesis::table_4_1_row(name).unwrap().goal);
        let planner = ReleasePlanner::new(&part, support(), PlannerSettings::default()).unwrap();
        let guess = planner.default_guess(&Pose2::IDENTITY, &goal);
        let exact = planner.simulator().with_tolerance(1e-12).unwrap();
        let (p, _) = exact.final_pose(&Pose2::IDENTITY, &guess).unwrap();
        let (dx, dy, dth) = (p.x - goal.x, p.y - goal.y, p.theta - goal.theta);
        assert!(
            dx.abs() < 2.5e-4 && dy.abs() < 2.5e-4 && dth.abs() < angle,
            "{name}: guess {guess:?} rests {dx:e} m, {dy:e} m, {dth:e} rad from the goal"
        );
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(24), ..ProptestConfig::default() })]

    /// No input makes the planner panic.
    #[test]
    fn no_panic_on_any_input(
        x in graspless_core_types::strategies::any_f64(),
        y in graspless_core_types::strategies::any_f64(),
        th in graspless_core_types::strategies::any_f64(),
        w in graspless_core_types::strategies::any_f64(),
    ) {
        let p = part("triangle");
        let planner = ReleasePlanner::new(&p, support(), PlannerSettings { max_iterations: 5, ..Default::default() }).unwrap();
        let r = PlanRequest { start: Pose2::IDENTITY, goal: Pose2::new(x, y, th), initial_guess: Some(Twist2::new(0.3, 0.1, w)) };
        let _ = planner.plan(&r);
        let sim = SlideSimulator::new(&p, support()).unwrap();
        let _ = sim.simulate(&Pose2::IDENTITY, &Twist2::new(x, y, w));
        let _ = sim.state_at(&Pose2::IDENTITY, &Twist2::new(0.2, y, w), th);
    }
}
