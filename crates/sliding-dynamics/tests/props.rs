//! Property tests of the sliding crate's inputs: arbitrary numbers (NaN, infinities, zero,
//! huge) reach validation through every constructor and entry point and come back as the
//! right error kind, never a panic; hard parts (slivers, arcs, ellipses, step and slope
//! densities, 1 mm to 1 m) slide to rest with falling energy. `PROPTEST_CASES` raises the
//! counts (`cargo xtask proptest`).

use graspless_core_types::strategies::{any_f64, cases, signed_speed};
use graspless_core_types::{Pose2, Twist2};
use graspless_geometry::strategies::part;
use graspless_sliding_dynamics::{
    PlanRequest, PlanStatus, PlannerSettings, ReleasePlanner, SimulationSettings, SlideSimulator,
    SlidingError, SupportModel as Support,
};
use graspless_thesis_data::ch4 as thesis;
use proptest::prelude::*;

fn finite(xs: &[f64]) -> bool {
    xs.iter().all(|x| x.is_finite())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(256)))]

    /// `SupportModel::new`: a non-finite or non-positive μ or g is a quantity error.
    #[test]
    fn support_validates(mu in any_f64(), g in any_f64()) {
        match Support::new(mu, g) {
            Ok(s) => prop_assert!(s.mu() > 0.0 && s.gravity() > 0.0 && finite(&[s.mu(), s.gravity()])),
            Err(e) => {
                prop_assert!(matches!(e, graspless_geometry::GeometryError::Quantity(_)), "{:?}", e);
                prop_assert!(!(finite(&[mu, g]) && mu > 0.0 && g > 0.0), "{} {}", mu, g);
            }
        }
    }

    /// Simulation settings out of their documented ranges are `InvalidSetting`.
    #[test]
    fn settings_validate(tol in any_f64(), step in any_f64(), closing in any_f64()) {
        let s = SimulationSettings { tolerance: tol, fixed_step: Some(step), closing_speed_ratio: closing, ..Default::default() };
        let ok = |v: f64, hi: f64| v.is_finite() && v > 0.0 && v <= hi;
        match s.validate() {
            Ok(_) => prop_assert!(ok(tol, 1e-2) && ok(step, 10.0) && ok(closing, 1e-3)),
            Err(e) => prop_assert!(matches!(e, SlidingError::InvalidSetting { .. }), "{:?}", e),
        }
    }

    /// A non-finite release pose or velocity is a quantity error; a finite one slides to
    /// rest or is refused as too fast, never a panic.
    #[test]
    fn simulate_validates(x in any_f64(), th in any_f64(), vx in any_f64(), w in any_f64()) {
        let p = thesis::part("triangle").unwrap().unwrap();
        let sim = SlideSimulator::new(&p, Support::new(thesis::MU, thesis::G).unwrap()).unwrap();
        match sim.simulate(&Pose2::new(x, 0.0, th), &Twist2::new(vx, 0.1, w)) {
            Ok(s) => {
                prop_assert!(finite(&[x, th, vx, w]));
                prop_assert!(s.final_pose.validate().is_ok() && s.travel_time.is_finite());
            }
            Err(e) => {
                if !finite(&[x, th, vx, w]) {
                    prop_assert!(matches!(e, SlidingError::Quantity(_)), "{:?}", e);
                }
            }
        }
    }

    /// A non-finite goal, start or guess is a quantity error; anything else is a plan with
    /// a status.
    #[test]
    fn plan_validates(x in any_f64(), y in any_f64(), th in any_f64(), w in any_f64()) {
        let p = thesis::part("rectangle").unwrap().unwrap();
        let planner = ReleasePlanner::new(&p, Support::new(thesis::MU, thesis::G).unwrap(),
            PlannerSettings { max_iterations: 4, ..Default::default() }).unwrap();
        let r = PlanRequest { start: Pose2::IDENTITY, goal: Pose2::new(x, y, th), initial_guess: Some(Twist2::new(0.3, 0.1, w)) };
        match planner.plan(&r) {
            Ok(plan) => {
                prop_assert!(finite(&[x, y, th, w]));
                prop_assert!(plan.goal_error.is_finite() || plan.status != PlanStatus::Converged);
            }
            Err(e) => {
                if !finite(&[x, y, th, w]) {
                    prop_assert!(matches!(e, SlidingError::Quantity(_)), "{:?}", e);
                }
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(64)))]

    /// Hard parts released at speeds up to 2 m/s and spins up to 50 rad/s (either sign,
    /// down to a millionth of that) stop in finite time with the kinetic energy falling.
    #[test]
    fn hard_parts_slide_to_rest(
        p in part(),
        vx in signed_speed(2.0), vy in signed_speed(2.0), w in signed_speed(50.0),
        mu in 0.05f64..1.0,
    ) {
        let sim = SlideSimulator::new(&p, Support::new(mu, 9.8).unwrap()).unwrap();
        let s = sim.simulate(&Pose2::IDENTITY, &Twist2::new(vx, vy, w)).unwrap();
        prop_assert!(s.travel_time.is_finite() && s.travel_time >= 0.0);
        prop_assert_eq!(s.trajectory.last().unwrap().kinetic_energy, 0.0);
        for pair in s.trajectory.windows(2) {
            prop_assert!(pair[1].kinetic_energy <= pair[0].kinetic_energy * (1.0 + 1e-12));
        }
        // Friction is at most μ m g: the part cannot travel farther than v²/(2μg) would
        // allow a translation with all the kinetic energy.
        let e0 = 0.5 * p.mass() * (vx * vx + vy * vy) + 0.5 * p.inertia() * w * w;
        let travel = s.final_pose.position().norm();
        prop_assert!(travel <= e0 / (mu * p.mass() * 9.8) * (1.0 + 1e-6) + 1e-12, "{} vs {}", travel, e0);
    }
}

/// A fresh-seed case of `hard_parts_slide_to_rest` (2026-12-18): a needle (an ellipse of
/// aspect 1/92) spun about its centre at μ = 0.05. It used to need 35 423 steps (11 752
/// accepted, 23 671 rejected) and was refused as `DidNotStop` at the default 20 000: the
/// support load's boundary rule was graded toward only one long side, so the force carried a
/// spurious 7e-5 μmg that flipped sign as the centre of rotation crossed the long axis, and
/// the step control chattered on the jump. Graded toward both sides it takes under 100 steps.
/// The angle is the closed form for a pure spin: ω₀²/(2 θ̈) with the torque
/// μ m g ∫∫ r dA/A (= 0.068928631817720 m on this ellipse, by adaptive quadrature).
#[test]
fn a_spinning_needle_stops_within_the_default_budget() {
    let (a, b) = (0.16235698632504042, 0.0017723284758832507);
    let p = graspless_geometry::Part::from_json_str(&format!(
        r#"{{"ellipse": {{"a": {a}, "b": {b}}}, "areal_density": 1.0}}"#
    ))
    .unwrap();
    let (mu, g, w0) = (0.05, 9.8, -14.246753696678638);
    let sim = SlideSimulator::new(&p, Support::new(mu, g).unwrap()).unwrap();
    let s = sim
        .simulate(&Pose2::IDENTITY, &Twist2::new(0.0, 0.0, w0))
        .unwrap();
    let k2 = p.inertia() / p.mass();
    let alpha = mu * g * 0.068_928_631_817_720 / k2;
    let theta = -w0 * w0 / (2.0 * alpha);
    assert!(
        (s.final_pose.theta - theta).abs() < 1e-8 * theta.abs(),
        "{:?} vs {theta}",
        s.final_pose
    );
    assert!((s.travel_time - w0.abs() / alpha).abs() < 1e-8 * s.travel_time);
    assert!(s.final_pose.position().norm() < 1e-12, "{:?}", s.final_pose);
    assert!(
        s.stats.steps + s.stats.rejected_steps < 200,
        "{:?}",
        s.stats
    );
}

/// A thin part: an ellipse or a rectangle of half-length `a` and aspect `aspect`, turned
/// by `rot` in its file.
fn sliver(a: f64, aspect: f64, rot: f64, ellipse: bool) -> graspless_geometry::Part {
    let b = a * aspect;
    let json = if ellipse {
        format!(
            r#"{{"ellipse": {{"a": {a}, "b": {b}, "rotation": {rot}, "center": [0.3, -0.2]}}, "areal_density": 2.0}}"#
        )
    } else {
        let (s, c) = rot.sin_cos();
        let v: Vec<[f64; 2]> = [(-a, -b), (a, -b), (a, b), (-a, b)]
            .iter()
            .map(|&(x, y)| [c * x - s * y + 0.3, s * x + c * y - 0.2])
            .collect();
        format!(r#"{{"polygon": {v:?}, "areal_density": 2.0}}"#)
    };
    graspless_geometry::Part::from_json_str(&json).unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(24)))]

    /// Needles and thin ellipses (1 mm to 0.5 m, aspect 1/5 to 1/1000) spun about a point
    /// within two widths of their centre stop well within the default step budget (the
    /// spinning needle above, on random slivers).
    #[test]
    fn spun_slivers_stop_within_the_default_budget(
        a in 1e-3f64..0.5, aspect_exp in 0.7f64..3.0, rot in -3.2f64..3.2, ellipse in any::<bool>(),
        w in signed_speed(50.0), cx in -2.0f64..2.0, cy in -2.0f64..2.0,
        th in -3.2f64..3.2, mu in 0.05f64..1.0,
    ) {
        let aspect = 10f64.powf(-aspect_exp);
        let p = sliver(a, aspect, rot, ellipse);
        // The centre of rotation within a width of the centre, in the part's own axes
        // (the file's rotated by `rot`), as a world twist at the release pose `th`.
        let b = a * aspect;
        let (s, c) = (rot + th).sin_cos();
        let (x, y) = (cx * b, cy * b);
        let cor = (c * x - s * y, s * x + c * y);
        let v = Twist2::new(w * cor.1, -w * cor.0, w);
        let sim = SlideSimulator::new(&p, Support::new(mu, 9.8).unwrap()).unwrap();
        let slide = sim.simulate(&Pose2::new(0.0, 0.0, th), &v);
        prop_assert!(slide.is_ok(), "{:?}", slide.err());
        let slide = slide.unwrap();
        // Off the centre the world-frame velocity turns with the part: the steps follow
        // the turns, on top of the slide's own hundred or so: about 11 a turn, and where the
        // centre of rotation keeps crossing the outline (the load's second derivative is
        // log-singular there) each crossing is a step cut to end on it, the step after it
        // growing back from the cut size: up to 133 a turn, a fifth rejected, on 400 random
        // slivers (150 a turn as the bound; 35 before the slide stepped onto its crossings,
        // when such slides carried up to 130 τ of orientation error). A 140-turn spin takes
        // about 15 000 of the default 20 000 steps: spins of a few hundred turns end in a
        // typed `DidNotStop`.
        let turns = (slide.final_pose.theta - th).abs() / std::f64::consts::TAU;
        let st = slide.stats;
        prop_assert!(((st.steps + st.rejected_steps) as f64) < 200.0 + 150.0 * turns, "{:?} {}", st, turns);
    }
}
