//! Planner checks: Theorem 3.4 against the LP (3.46)–(3.50) by clarabel, the cone test (3.45),
//! the Δθ = π dead zone, typed errors, and Theorem 3.1 (controllability) as a property test
//! whose plans are executed in the referee.

use graspless_core_types::{angle::wrap_pi, strategies::cases, Pose2};
use graspless_geometry::{FingerSpacing, Part};
use graspless_quasistatic_push::virtual_fence::planner::position::{
    equilibrium_lp, in_reachable_cone, optimal_equilibrium_pushes,
};
use graspless_quasistatic_push::virtual_fence::{
    FenceError, FencePlanner, FenceRequest, FenceSettings, FenceStatus, SearchSettings,
    SupportModel,
};
use nalgebra::Vector2;
use proptest::prelude::*;
use proptest::strategy::ValueTree;
use std::f64::consts::PI;

fn triangle() -> Part {
    Part::polygon(&[[0.0, 0.0], [0.05, 0.0], [0.0, 0.1]], 1.0).unwrap()
}

fn support() -> SupportModel {
    SupportModel::new(0.3, 9.8).unwrap()
}

fn unit(a: f64) -> Vector2<f64> {
    Vector2::new(a.cos(), a.sin())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(256)))]

    /// Theorem 3.4's two adjacent pushes have the LP's optimal cost, and both agree on
    /// feasibility.
    #[test]
    fn theorem_3_4_matches_the_lp(
        angles in proptest::collection::vec(-PI..PI, 1..9),
        b_angle in -PI..PI,
        b_len in 0.01f64..2.0,
    ) {
        let dirs: Vec<Vector2<f64>> = angles.iter().map(|&a| unit(a)).collect();
        let b = unit(b_angle) * b_len;
        let ours = optimal_equilibrium_pushes(&dirs, b);
        let lp = equilibrium_lp(&dirs, b).unwrap();
        match (ours, lp) {
            (Some(o), Some(m)) => {
                prop_assert!(o.len() <= 2);
                let co: f64 = o.iter().map(|p| p.1).sum();
                let cl: f64 = m.iter().sum();
                prop_assert!((co - cl).abs() < 1e-6 * (1.0 + cl), "ours {co} lp {cl}");
                let reach: Vector2<f64> = o.iter().map(|&(i, m)| dirs[i] * m).sum();
                prop_assert!((reach - b).norm() < 1e-9);
            }
            (None, None) => {}
            (o, l) => prop_assert!(false, "feasibility differs: ours {o:?} lp {l:?}"),
        }
    }

    /// Eq. (3.45) agrees with the analytic solution for sequences sweeping less than π.
    #[test]
    fn cone_test_3_45_agrees(a0 in -PI..PI, sweep in 0.05f64..3.0, n in 2usize..6, b_angle in -PI..PI) {
        let dirs: Vec<Vector2<f64>> = (0..n).map(|k| unit(a0 + sweep * k as f64 / (n - 1) as f64)).collect();
        let b = unit(b_angle);
        let inside = in_reachable_cone(dirs[0], dirs[n - 1], b);
        let edge = [dirs[0], dirs[n - 1]].iter().any(|d| (d.x * b.y - d.y * b.x).abs() < 1e-9);
        prop_assume!(!edge);
        prop_assert_eq!(inside, optimal_equilibrium_pushes(&dirs, b).is_some());
    }
}

#[test]
fn dead_zone_needs_reversal_pushes() {
    let sp = FingerSpacing::new(0.06, 0.0).unwrap();
    let no_rev = FenceSettings {
        spacing: Some(sp),
        search: SearchSettings {
            max_reversals: 0,
            ..SearchSettings::default()
        },
        ..FenceSettings::default()
    };
    let p0 = FencePlanner::new(triangle(), support(), no_rev).unwrap();
    let p = FencePlanner::new(
        triangle(),
        support(),
        FenceSettings {
            spacing: Some(sp),
            ..FenceSettings::default()
        },
    )
    .unwrap();
    // Δθ = π: some goal positions are out of both the CCW and the CW cone.
    let mut dead = 0;
    for k in 0..36 {
        let a = k as f64 * PI / 18.0;
        let goal = Pose2::new(0.3 * a.cos(), 0.3 * a.sin(), PI);
        let plain = p0.plan(&FenceRequest::new(Pose2::IDENTITY, goal)).unwrap();
        let full = p.plan(&FenceRequest::new(Pose2::IDENTITY, goal)).unwrap();
        assert_eq!(full.status, FenceStatus::Planned);
        if plain.status == FenceStatus::Infeasible {
            dead += 1;
            assert!(plain.pushes.is_empty());
            assert!(full.sequence != graspless_quasistatic_push::virtual_fence::SequenceKind::Ccw);
        }
    }
    assert!(dead > 0, "no dead zone found at Δθ = π");
}

#[test]
fn typed_errors() {
    let sp = FingerSpacing::new(0.06, 0.0).unwrap();
    let s = FenceSettings {
        spacing: Some(sp),
        ..FenceSettings::default()
    };
    let p = FencePlanner::new(triangle(), support(), s).unwrap();
    assert!(matches!(
        p.plan(&FenceRequest::new(
            Pose2::IDENTITY,
            Pose2::new(f64::NAN, 0.0, 0.0)
        )),
        Err(FenceError::NonFinitePose { which: "goal", .. })
    ));
    assert!(matches!(
        p.plan(&FenceRequest::new(
            Pose2::new(0.0, f64::INFINITY, 0.0),
            Pose2::IDENTITY
        )),
        Err(FenceError::NonFinitePose { which: "start", .. })
    ));
    // A disk has no equilibrium orientation.
    let disk = FencePlanner::new(
        Part::disk(0.03, 1.0).unwrap(),
        support(),
        FenceSettings {
            spacing: Some(FingerSpacing::new(0.03, 0.0).unwrap()),
            ..FenceSettings::default()
        },
    );
    assert!(
        matches!(disk, Err(FenceError::NoEquilibrium { .. })),
        "{disk:?}"
    );
    // Fingers wider apart than the part: no two-point contact.
    let wide = FencePlanner::new(
        triangle(),
        support(),
        FenceSettings {
            spacing: Some(FingerSpacing::new(0.5, 0.0).unwrap()),
            ..FenceSettings::default()
        },
    );
    assert!(
        matches!(wide, Err(FenceError::CannotCapture { .. })),
        "{wide:?}"
    );
    let bad = FenceSettings {
        setup_cost: -1.0,
        ..FenceSettings::default()
    };
    assert!(matches!(
        FencePlanner::new(triangle(), support(), bad),
        Err(FenceError::InvalidSetting { .. })
    ));
    // The search's sizes have ceilings: one above each is refused, naming the field.
    let at = SearchSettings {
        extra_pushes: SearchSettings::MAX_EXTRA_PUSHES,
        max_reversals: SearchSettings::MAX_REVERSALS,
        angle_grid: SearchSettings::MAX_ANGLE_GRID,
        refine_sweeps: SearchSettings::MAX_REFINE_SWEEPS,
    };
    assert_eq!(at.validate().unwrap(), at);
    for (over, field) in [
        (
            SearchSettings {
                extra_pushes: at.extra_pushes + 1,
                ..at
            },
            "search.extra_pushes",
        ),
        (
            SearchSettings {
                max_reversals: at.max_reversals + 1,
                ..at
            },
            "search.max_reversals",
        ),
        (
            SearchSettings {
                angle_grid: at.angle_grid + 1,
                ..at
            },
            "search.angle_grid",
        ),
        (
            SearchSettings {
                refine_sweeps: at.refine_sweeps + 1,
                ..at
            },
            "search.refine_sweeps",
        ),
    ] {
        let settings = FenceSettings {
            search: over,
            ..FenceSettings::default()
        };
        match FencePlanner::new(triangle(), support(), settings) {
            Err(FenceError::InvalidSetting { name, .. }) => assert_eq!(name, field),
            other => panic!("{field}: expected InvalidSetting, got {other:?}"),
        }
    }
}

/// The search never costs more than the thesis's procedure (it contains it).
#[test]
fn search_is_never_worse_than_the_thesis_procedure() {
    let p = FencePlanner::new(
        triangle(),
        support(),
        FenceSettings {
            spacing: Some(FingerSpacing::new(0.06, 0.0).unwrap()),
            ..FenceSettings::default()
        },
    )
    .unwrap();
    let mut rng = proptest::test_runner::TestRunner::deterministic();
    let goal_s = (-0.5f64..0.5, -0.5f64..0.5, -PI..PI);
    for _ in 0..100 {
        let (x, y, t) = goal_s.new_tree(&mut rng).unwrap().current();
        let g = Pose2::new(x, y, t);
        let ours = p.plan(&FenceRequest::new(Pose2::IDENTITY, g)).unwrap();
        let thesis = p
            .thesis_plan(&FenceRequest::new(Pose2::IDENTITY, g))
            .unwrap();
        assert_eq!(ours.status, FenceStatus::Planned);
        if thesis.status == FenceStatus::Planned {
            assert!(ours.cost <= thesis.cost + 1e-9);
        }
    }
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

/// An ellipse of 2–5 cm, aspect 0.3 to 0.9, turned (thinner ones have no spacing that
/// captures them: their virtual edges' basins shrink to nothing).
fn ellipse_part() -> impl Strategy<Value = Part> {
    (0.02f64..0.05, 0.3f64..0.9, -3.0f64..3.0).prop_map(|(a, aspect, rotation)| {
        let text = format!(
            r#"{{"ellipse": {{"a": {a}, "b": {}, "rotation": {rotation}}}, "areal_density": 1}}"#,
            a * aspect
        );
        Part::from_json_str(&text).unwrap()
    })
}

fn random_part() -> impl Strategy<Value = Part> {
    prop_oneof![
        3 => graspless_geometry::strategies::polygon_part(0.05),
        1 => arc_part(),
        1 => ellipse_part(),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(16)))]

    /// Theorem 3.1: for random convex polygons, arc-edged parts and ellipses, with the
    /// library's spacing, a plan to a random goal is found and the referee, executing it push
    /// by push, ends within 1 mm and 0.01 rad of the goal.
    #[test]
    fn controllability_theorem_3_1(
        part in random_part(),
        x in -0.3f64..0.3, y in -0.3f64..0.3, th in -PI..PI,
    ) {
        let p = match FencePlanner::new(part, support(), FenceSettings::default()) {
            Ok(p) => p,
            // A part whose every spacing candidate fails is reported, not planned.
            Err(FenceError::NoEquilibrium { .. } | FenceError::CannotCapture { .. }) => {
                return Err(TestCaseError::reject("no capturing spacing"));
            }
            Err(e) => return Err(TestCaseError::fail(format!("{e}"))),
        };
        let goal = Pose2::new(x, y, th);
        let plan = p.plan(&FenceRequest::new(Pose2::IDENTITY, goal)).unwrap();
        prop_assert_eq!(plan.status, FenceStatus::Planned);
        let run = p.referee().execute(plan.start, &plan.spacing, &plan.pushes).unwrap();
        let f = run.final_pose;
        prop_assert!((f.position() - goal.position()).norm() < 1e-3, "{f:?} vs {goal:?}");
        prop_assert!(wrap_pi(f.theta - goal.theta).abs() < 1e-2);
    }
}

/// CI regression: a hexagon whose minimum-push trajectory has a grazing contact (a finger
/// touching but not carrying while the part spins fast). The referee once shortened its steps
/// to nothing there and ran out of its step budget; it must plan and execute a plan.
#[test]
fn grazing_contact_hexagon_plans_and_executes() {
    let part = graspless_thesis_data::part_file("grazing_hexagon").unwrap();
    let p = FencePlanner::new(part, support(), FenceSettings::default()).unwrap();
    for goal in [Pose2::IDENTITY, Pose2::new(0.2, -0.1, 2.0)] {
        let plan = p.plan(&FenceRequest::new(Pose2::IDENTITY, goal)).unwrap();
        assert_eq!(plan.status, FenceStatus::Planned);
        let run = p
            .referee()
            .execute(plan.start, &plan.spacing, &plan.pushes)
            .unwrap();
        let f = run.final_pose;
        assert!(
            (f.position() - goal.position()).norm() < 1e-3,
            "{f:?} vs {goal:?}"
        );
        assert!(wrap_pi(f.theta - goal.theta).abs() < 1e-2);
    }
}
