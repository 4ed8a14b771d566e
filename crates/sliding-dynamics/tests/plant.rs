//! The pushed-body plant against closed forms (a block pushed through its centre of mass),
//! the stick rule, the free-sliding simulator, and its own energy balance.

use graspless_core_types::{Pose2, Twist2, Wrench2};
use graspless_geometry::{Part, SupportModel};
use graspless_sliding_dynamics::plant::{PlantState, PushedPlant};
use graspless_sliding_dynamics::{SimulationSettings, SlideSimulator, SlidingError};

const MU: f64 = 0.3;
const G: f64 = 9.8;

fn block() -> Part {
    Part::polygon(&[[0.0, 0.0], [0.1, 0.0], [0.1, 0.05], [0.0, 0.05]], 20.0).unwrap()
}

fn plant(part: Part) -> PushedPlant {
    PushedPlant::new(
        part,
        SupportModel::new(MU, G).unwrap(),
        SimulationSettings::default(),
    )
    .unwrap()
}

fn rest() -> PlantState {
    PlantState::at_rest(Pose2::new(0.2, -0.1, 0.3))
}

/// A constant force F > μ m g through the centre of mass, from rest and from a moving
/// start along the force: x(t) = v₀ t + ½ (F − μ m g)/m t², no turn.
#[test]
fn constant_push_on_a_block_is_the_closed_form() {
    let p = plant(block());
    let m = p.part().mass();
    for (ratio, angle, v0) in [(2.0, 0.0, 0.0), (1.3, 0.7, 0.0), (3.0, -2.0, 0.4)] {
        let f = ratio * MU * m * G;
        let dir = nalgebra::Vector2::new(f64::cos(angle), f64::sin(angle));
        let w = Wrench2::new(f * dir.x, f * dir.y, 0.0);
        let start = PlantState {
            pose: rest().pose,
            twist: Twist2::new(v0 * dir.x, v0 * dir.y, 0.0),
        };
        let a = (f - MU * m * G) / m;
        for t in [0.01, 0.3, 1.0] {
            let s = p.advance(&start, 2.0, t, |_, _| w).unwrap();
            let d = v0 * t + 0.5 * a * t * t;
            let expect = start.pose.position() + d * dir;
            assert!(
                (s.pose.position() - expect).norm() < 1e-9 * (1.0 + d),
                "{ratio} {angle} {t}: {:?} vs {expect:?}",
                s.pose
            );
            assert!((s.pose.theta - start.pose.theta).abs() < 1e-9);
            let v = s.twist.linear();
            assert!((v - (v0 + a * t) * dir).norm() < 1e-9, "{v:?}");
            assert!(s.twist.omega.abs() < 1e-9);
        }
    }
}

/// Below the friction limit the part sticks: forces through the COM up to μ m g, and
/// torques below μ g ∫∫ ρ |r| dA; just above, it moves.
#[test]
fn wrenches_inside_the_friction_limit_leave_it_at_rest() {
    let p = plant(block());
    let m = p.part().mass();
    let spin_limit = MU * G * p.part().integrate(|r| r.norm());
    for w in [
        Wrench2::new(0.99 * MU * m * G, 0.0, 0.0),
        Wrench2::new(0.0, -0.7 * MU * m * G, 0.0),
        Wrench2::new(0.0, 0.0, 0.95 * spin_limit),
        Wrench2::new(0.3 * MU * m * G, 0.2 * MU * m * G, 0.3 * spin_limit),
        Wrench2::ZERO,
    ] {
        let s = p.advance(&rest(), 0.0, 0.5, |_, _| w).unwrap();
        assert_eq!(s, rest(), "{w:?}");
    }
    for w in [
        Wrench2::new(1.01 * MU * m * G, 0.0, 0.0),
        Wrench2::new(0.0, 0.0, 1.05 * spin_limit),
    ] {
        let s = p.advance(&rest(), 0.0, 0.5, |_, _| w).unwrap();
        assert!(s.twist.norm() > 1e-4, "{w:?}: {s:?}");
    }
}

/// A force growing linearly, F = c t, breaks the part away at t* = μ m g / c; then
/// x = c (t − t*)³ / (6 m).
#[test]
fn a_growing_push_breaks_away_when_it_reaches_the_limit() {
    let p = plant(block());
    let m = p.part().mass();
    let c = 2.0 * MU * m * G; // N/s: t* = 0.5 s
    let t_star = MU * m * G / c;
    let s = p
        .advance(&rest(), 0.0, 1.2, |t, _| Wrench2::new(c * t, 0.0, 0.0))
        .unwrap();
    let expect = c * (1.2 - t_star).powi(3) / (6.0 * m);
    let got = s.pose.x - rest().pose.x;
    assert!((got - expect).abs() < 1e-7, "{got} vs {expect}");
}

/// With no wrench the plant is free sliding: the same pose at rest as the slide
/// simulator, and at rest after the slide's travel time.
#[test]
fn zero_wrench_reproduces_the_slide_simulator() {
    let support = SupportModel::new(MU, G).unwrap();
    for (text, v) in [
        (
            r#"{"polygon": [[0,0],[0.1,0],[0.1,0.05],[0,0.05]], "areal_density": 20}"#,
            Twist2::new(0.6, 0.35, 4.0),
        ),
        (
            r#"{"polygon": [[0,0],[0.08,0],[0.08,0.05],[0,0.05]], "arcs": [{"edge": 1, "radius": 0.03}], "areal_density": 8.1}"#,
            Twist2::new(-0.3, 0.5, -9.0),
        ),
        (
            r#"{"ellipse": {"a": 0.05, "b": 0.02}, "areal_density": 8.1}"#,
            Twist2::new(0.5, 0.0, 0.0),
        ),
    ] {
        let part = Part::from_json_str(text).unwrap();
        let slide = SlideSimulator::new(&part, support.clone())
            .unwrap()
            .simulate(&Pose2::new(0.1, 0.2, -0.4), &v)
            .unwrap();
        let p = PushedPlant::new(part, support.clone(), SimulationSettings::default()).unwrap();
        let start = PlantState {
            pose: Pose2::new(0.1, 0.2, -0.4),
            twist: v,
        };
        let run = p
            .simulate(&start, slide.travel_time * 1.5, |_, _| Wrench2::ZERO)
            .unwrap();
        let end = run.final_state;
        assert_eq!(end.twist, Twist2::ZERO, "{text}");
        let dp = (end.pose.position() - slide.final_pose.position()).norm();
        let dth = (end.pose.theta - slide.final_pose.theta).abs();
        assert!(dp < 1e-7 && dth < 1e-6, "{text}: {dp} m, {dth} rad");
        // At rest by the slide's travel time (to the closing's precision).
        let at = p
            .advance(&start, 0.0, slide.travel_time * (1.0 + 1e-6), |_, _| {
                Wrench2::ZERO
            })
            .unwrap();
        assert_eq!(at.twist, Twist2::ZERO, "{text}");
        // Energy: all the kinetic energy dissipated.
        let ke = p.kinetic_energy(&start);
        assert!((run.dissipated_energy - ke).abs() < 1e-8 * ke, "{text}");
        assert_eq!(run.external_work, 0.0);
    }
}

/// Kinetic energy change = external work − dissipation, under a turning, time-varying push.
#[test]
fn energy_balance_under_a_varying_wrench() {
    let p = plant(block());
    let m = p.part().mass();
    let start = PlantState {
        pose: Pose2::IDENTITY,
        twist: Twist2::new(0.1, 0.0, 1.0),
    };
    let wrench = |t: f64, s: &PlantState| {
        let f = 1.5 * MU * m * G * (1.0 + 0.5 * (3.0 * t).sin());
        let th = s.pose.theta;
        Wrench2::new(f * th.cos(), f * th.sin(), 0.002 * (5.0 * t).cos())
    };
    let run = p.simulate(&start, 1.5, wrench).unwrap();
    let dke = p.kinetic_energy(&run.final_state) - p.kinetic_energy(&start);
    let balance = run.external_work - run.dissipated_energy;
    assert!(run.dissipated_energy > 0.0 && run.external_work > 0.0);
    assert!(
        (dke - balance).abs() < 1e-8 * run.external_work,
        "ΔKE {dke} vs W − D {balance}"
    );
    assert!(run.samples.len() > 2);
    assert!(run.samples.windows(2).all(|w| w[1].time >= w[0].time));
    // Advancing in ticks (a sampled controller) gives the same end state.
    let mut s = start;
    let mut w = wrench;
    for k in 0..150 {
        s = p.advance(&s, k as f64 * 0.01, 0.01, &mut w).unwrap();
    }
    let e = &run.final_state;
    assert!(
        (s.pose.position() - e.pose.position()).norm() < 1e-8,
        "{s:?} {e:?}"
    );
    assert!((s.pose.theta - e.pose.theta).abs() < 1e-8);
}

#[test]
fn bad_input_is_a_typed_error() {
    let p = plant(block());
    let nan = |_: f64, _: &PlantState| Wrench2::new(f64::NAN, 0.0, 0.0);
    assert!(matches!(
        p.advance(&rest(), 0.0, 0.1, nan),
        Err(SlidingError::Quantity(_))
    ));
    let moving = PlantState {
        pose: Pose2::IDENTITY,
        twist: Twist2::new(0.3, 0.0, 0.0),
    };
    assert!(p.advance(&moving, 0.0, 0.1, nan).is_err());
    let zero = |_: f64, _: &PlantState| Wrench2::ZERO;
    assert!(p.advance(&rest(), 0.0, -0.1, zero).is_err());
    assert!(p.advance(&rest(), 0.0, f64::NAN, zero).is_err());
    assert!(p.advance(&rest(), f64::INFINITY, 0.1, zero).is_err());
    let bad = PlantState {
        pose: Pose2::new(f64::NAN, 0.0, 0.0),
        twist: Twist2::ZERO,
    };
    assert!(p.advance(&bad, 0.0, 0.1, zero).is_err());
    let bad = PlantState {
        pose: Pose2::IDENTITY,
        twist: Twist2::new(0.0, f64::INFINITY, 0.0),
    };
    assert!(p.advance(&bad, 0.0, 0.1, zero).is_err());
    let settings = SimulationSettings {
        tolerance: -1.0,
        ..SimulationSettings::default()
    };
    assert!(PushedPlant::new(block(), SupportModel::new(MU, G).unwrap(), settings).is_err());
    // A zero-length step is the identity.
    assert_eq!(p.advance(&moving, 0.0, 0.0, zero).unwrap(), moving);
}
