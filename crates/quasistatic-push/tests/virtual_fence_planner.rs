//! Planner checks: Theorem 3.4 against the LP (3.46)–(3.50) by clarabel, the cone test (3.45),
//! the Δθ = π dead zone, typed errors, and Theorem 3.1 (controllability) as a property test
//! over densities and finger friction whose plans are executed in the referee.

use graspless_core_types::{angle::wrap_pi, strategies::cases, Pose2};
use graspless_geometry::{FingerSpacing, Part};
use graspless_quasistatic_push::virtual_fence::planner::position::{
    equilibrium_lp, in_reachable_cone, optimal_equilibrium_pushes,
};
use graspless_quasistatic_push::virtual_fence::{
    FenceError, FencePlanner, FenceRequest, FenceSettings, FenceStatus, SearchSettings,
    SequenceKind, SupportModel,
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

    /// Eq. (3.45) agrees with the analytic solution for sequences sweeping less than π,
    /// with the goal drawn anywhere or on the cone's edges: along the first or the last
    /// push (one push reaches it; the cone test may say either on its boundary), or against
    /// one (outside: neither reaches it).
    #[test]
    fn cone_test_3_45_agrees(
        a0 in -PI..PI, sweep in 0.05f64..3.0, n in 2usize..6, b_angle in -PI..PI,
        on in prop_oneof![4 => Just(None), 1 => (0usize..4).prop_map(Some)],
    ) {
        let dirs: Vec<Vector2<f64>> = (0..n).map(|k| unit(a0 + sweep * k as f64 / (n - 1) as f64)).collect();
        let b = match on {
            None => unit(b_angle),
            Some(0) => dirs[0] * 0.7,
            Some(1) => dirs[n - 1] * 1.3,
            Some(2) => -dirs[0],
            Some(_) => -dirs[n - 1],
        };
        let inside = in_reachable_cone(dirs[0], dirs[n - 1], b);
        let pushes = optimal_equilibrium_pushes(&dirs, b);
        let edge = [dirs[0], dirs[n - 1]].iter().any(|d| (d.x * b.y - d.y * b.x).abs() < 1e-9);
        if !edge {
            prop_assert_eq!(inside, pushes.is_some());
        } else if [dirs[0], dirs[n - 1]].iter().any(|d| d.dot(&b) > 0.0 && (d.x * b.y - d.y * b.x).abs() < 1e-9) {
            let p = pushes.expect("a goal along a push is reached");
            let reach: Vector2<f64> = p.iter().map(|&(i, m)| dirs[i] * m).sum();
            prop_assert!((reach - b).norm() < 1e-9, "{p:?}");
        } else {
            prop_assert!(!inside && pushes.is_none(), "{inside} {pushes:?}");
        }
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
            assert!(full.sequence != SequenceKind::Ccw);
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
    // The search's sizes have ceilings: one above each is too much work, naming the field.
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
            Err(e @ FenceError::TooMuchWork { what, value, .. }) => {
                assert_eq!(
                    (what, value),
                    (field, e.work_ceiling().unwrap().value.unwrap())
                );
            }
            other => panic!("{field}: expected TooMuchWork, got {other:?}"),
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

/// A convex polygon with a uniform, step or slope density (geometry's strategies).
fn density_polygon() -> impl Strategy<Value = Part> {
    (
        graspless_geometry::strategies::convex_polygon(0.05),
        graspless_geometry::strategies::density(0.05),
    )
        .prop_map(|(vertices, density)| {
            Part::new(
                graspless_geometry::Shape::Polygon {
                    vertices,
                    arcs: vec![],
                },
                density,
            )
            .expect("a convex polygon with a positive density")
        })
}

fn random_part() -> impl Strategy<Value = Part> {
    prop_oneof![
        3 => density_polygon(),
        1 => arc_part(),
        1 => ellipse_part(),
    ]
}

proptest! {
    // 12 cases in CI (about as long as 16 were on uniform polygons alone: a part no spacing
    // captures costs a full spacing search); `PROPTEST_CASES` raises it.
    #![proptest_config(ProptestConfig::with_cases(cases(12)))]

    /// Theorem 3.1: for random convex polygons (uniform, step and slope densities),
    /// arc-edged parts and ellipses, frictionless fingers or fingers with friction, with the
    /// library's spacing, a plan to a random goal is found and the referee, executing it push
    /// by push, ends within 1 mm and 0.01 rad of the goal. The one case the theorem excludes
    /// is a part with no usable basin — its hypothesis "θ_n(k) ∈ (θ₋, θ₊)" needs a
    /// non-equilibrium push that settles, on at least one side (with one side, the proof's
    /// 2π periodicity turns the part a full turn more): such a part is refused by
    /// `FencePlanner::new` with its typed error (`NoEquilibrium`, `CannotCapture`: most
    /// often with finger friction). Once a planner exists every goal must be `Planned`, on
    /// any density ([`step_density_pentagon_plans_one_sided_basin`]): `Infeasible` fails.
    #[test]
    fn controllability_theorem_3_1(
        part in random_part(),
        finger_friction in prop_oneof![3 => Just(0.0), 1 => 0.0f64..0.5],
        x in -0.3f64..0.3, y in -0.3f64..0.3, th in -PI..PI,
    ) {
        let mut settings = FenceSettings::default();
        settings.referee.finger_friction = finger_friction;
        let p = match FencePlanner::new(part, support(), settings) {
            Ok(p) => p,
            Err(e) => {
                prop_assert!(
                    matches!(e, FenceError::NoEquilibrium { .. } | FenceError::CannotCapture { .. }),
                    "{e}"
                );
                return Ok(());
            }
        };
        let goal = Pose2::new(x, y, th);
        let plan = p.plan(&FenceRequest::new(Pose2::IDENTITY, goal)).unwrap();
        prop_assert_eq!(plan.status, FenceStatus::Planned, "usable {:?}", p.edge().usable());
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
        assert_referee_reaches(&p, &plan, &goal);
    }
}

/// The referee, executing the plan push by push, ends within 1 mm and 0.01 rad of the goal.
fn assert_referee_reaches(
    p: &FencePlanner,
    plan: &graspless_quasistatic_push::virtual_fence::FencePlan,
    goal: &Pose2,
) {
    let run = p
        .referee()
        .execute(plan.start, &plan.spacing, &plan.pushes)
        .unwrap();
    let f = run.final_pose;
    assert!(
        (f.position() - goal.position()).norm() < 1e-3,
        "{f:?} vs {goal:?}"
    );
    assert!(
        wrap_pi(f.theta - goal.theta).abs() < 1e-2,
        "{f:?} vs {goal:?}"
    );
}

/// Found by `controllability_theorem_3_1` once it drew density fields (issue 15): a
/// pentagon with a density step 1 : 8.9 between frictionless fingers at the library's
/// spacing. The referee confirms no CW push at the planner's equilibrium (usable basin
/// [0, 0.71] rad), so there are no CW or reversal sequences, and the CCW sequence of
/// Δθ = 0.309 rad sweeps a cone that misses the goal: the planner once reported it
/// `Infeasible`. Theorem 3.1's proof turns the part a full turn more (2π periodicity); the
/// planner now does when one side is unusable. The plan turns CCW by Δθ + 2π and the
/// referee, push by push, reaches the goal within 1 mm / 0.01 rad.
#[test]
fn step_density_pentagon_plans_one_sided_basin() {
    let part = Part::from_json_str(
        r#"{"polygon": [[0.04714325008035124, -0.034752794505987734], [-0.016333437801627312, 0.04759053125677312],
            [-0.043411607598608175, 0.018692785247520074], [-0.04854393609486087, -0.020706655172169318],
            [-0.020950929387467846, -0.04648943789402659]],
            "areal_density": {"step": {"normal": [0.9569307785112863, -0.29031618132268067], "offset": 0.0,
            "below": 1.0, "above": 8.881591479378915}}}"#,
    )
    .unwrap();
    let p = FencePlanner::new(part, support(), FenceSettings::default()).unwrap();
    let (cw, ccw) = p.edge().usable();
    assert!(cw == 0.0 && ccw > 0.5, "the one-sided basin: [{cw}, {ccw}]");
    let goal = Pose2::new(0.0, 0.0, 0.30880037201557864);
    let plan = p.plan(&FenceRequest::new(Pose2::IDENTITY, goal)).unwrap();
    assert_eq!(plan.status, FenceStatus::Planned);
    assert_eq!(plan.sequence, SequenceKind::Ccw);
    let turned: f64 = plan.pushes.iter().map(|q| q.reorientation).sum();
    assert!(
        (turned - (goal.theta + 2.0 * PI)).abs() < 1e-9,
        "turned {turned}"
    );
    assert_referee_reaches(&p, &plan, &goal);
    // The thesis's procedure (CCW, CW, CW-CCW, CCW-CW with the fewest pushes) has no such
    // sequence: with the CW side unusable it has only the CCW one, whose cone misses.
    let thesis = p
        .thesis_plan(&FenceRequest::new(Pose2::IDENTITY, goal))
        .unwrap();
    assert_eq!(thesis.status, FenceStatus::Infeasible);
}

/// Found by `controllability_theorem_3_1` once it drew finger friction (issue 15): a
/// near-triangular uniform kite between fingers with friction 0.15 has a usable basin of
/// only ±0.126 rad, so the plan to (0, 0, −1.943) takes 41 pushes. With friction the settled
/// part slides less along the pushed edge than the net motion (3.25) says (≈ 1e-4 m a push),
/// and with (3.25) the plan landed ≈ 2 mm off in the referee. The planner takes each
/// non-equilibrium push's motion from the referee's push of that θ_n: the plan reaches the
/// goal within 1 mm / 0.01 rad, and the referee ends where the plan says (1e-5 m).
#[test]
fn finger_friction_kite_reaches_the_goal_with_the_referee_motion() {
    let part = Part::from_json_str(
        r#"{"polygon": [[0.05, 0], [0, 5e-5], [-0.05, 0], [0, -0.05]], "areal_density": 1}"#,
    )
    .unwrap();
    let mut settings = FenceSettings::default();
    settings.referee.finger_friction = 0.1518;
    let p = FencePlanner::new(part, support(), settings).unwrap();
    let goal = Pose2::new(0.0, 0.0, -1.943);
    let plan = p.plan(&FenceRequest::new(Pose2::IDENTITY, goal)).unwrap();
    assert_eq!(plan.status, FenceStatus::Planned);
    let run = p
        .referee()
        .execute(plan.start, &plan.spacing, &plan.pushes)
        .unwrap();
    let miss = (run.final_pose.position() - goal.position()).norm();
    let turn_miss = wrap_pi(run.final_pose.theta - goal.theta).abs();
    let planned_miss = (run.final_pose.position() - plan.planned_final_pose.position()).norm();
    eprintln!(
        "{} pushes, miss {miss:.3e} m, {turn_miss:.3e} rad, from the planned pose {planned_miss:.3e} m",
        plan.pushes.len()
    );
    assert!(plan.pushes.len() > 20, "{}", plan.pushes.len());
    assert!(miss < 1e-3, "{miss}");
    assert!(turn_miss < 0.01, "{turn_miss}");
    assert!(planned_miss < 1e-5, "{planned_miss}");
}
