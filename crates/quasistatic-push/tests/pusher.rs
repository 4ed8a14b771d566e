//! The quasi-static pusher against known answers: a disk pushed through its centre and a
//! rectangle pushed at the middle of a side translate with the finger; pushed off-centre a
//! part turns toward the stable orientation (its centre of mass falls in line behind the
//! finger); a frictionless finger pushes along the contact normal; the stick/slide switch
//! of one finger on a part with an ellipsoidal limit surface happens at the edge of Mason's
//! motion cone (closed form); bad input and work beyond the ceilings are typed refusals.

use graspless_core_types::{strategies::cases, Pose2};
use graspless_geometry::math::cross;
use graspless_geometry::{Part, SupportModel};
use graspless_quasistatic_push::pusher::{
    ContactMode, EllipsoidLimitSurface, ExactLimitSurface, Finger, LimitSurface, PushError,
    PushSettings, PushSimulator, Pusher, TabulatedLimitSurface,
};
use nalgebra::{Matrix3, Vector2, Vector3};
use proptest::prelude::*;

fn rectangle(w: f64, h: f64) -> Part {
    let (a, b) = (w / 2.0, h / 2.0);
    Part::polygon(&[[-a, -b], [a, -b], [a, b], [-a, b]], 10.0).unwrap()
}

fn exact(part: &Part) -> ExactLimitSurface {
    ExactLimitSurface::new(part, &SupportModel::new(0.4, 9.8).unwrap()).unwrap()
}

fn sim(part: Part) -> PushSimulator<ExactLimitSurface> {
    let s = exact(&part);
    PushSimulator::new(part, s, PushSettings::default()).unwrap()
}

fn straight(finger: Finger, from: [f64; 2], to: [f64; 2]) -> Pusher {
    Pusher::single(finger, vec![Vector2::from(from), Vector2::from(to)]).unwrap()
}

/// A disk pushed through its centre moves straight with the finger, whatever the finger's
/// radius and friction.
#[test]
fn disk_through_its_centre_translates() {
    for (radius, mu) in [(0.0, 0.0), (0.004, 0.0), (0.004, 0.5), (0.01, 1.0)] {
        let s = sim(Part::disk(0.05, 10.0).unwrap());
        let run = s
            .simulate(
                Pose2::new(0.2, 0.1, 0.3),
                &straight(Finger::new(radius, mu).unwrap(), [0.2, 0.0], [0.2, 0.08]),
            )
            .unwrap();
        let gap = 0.1 - 0.05 - radius.max(Finger::POINT_RADIUS);
        assert!(
            (run.first_contact.unwrap() - gap).abs() < 1e-8,
            "{radius} {mu}"
        );
        let f = run.final_pose;
        assert!(
            (f.x - 0.2).abs() < 1e-9 && (f.theta - 0.3).abs() < 1e-9,
            "{f:?}"
        );
        assert!((f.y - (0.1 + 0.08 - gap)).abs() < 1e-8, "{f:?}");
        assert!(run
            .samples
            .iter()
            .skip(2)
            .all(|p| p.modes[0] == ContactMode::Stick));
    }
}

/// A rectangle pushed at the middle of a side translates (the push line through the centre
/// of mass), also with the tabulated surface.
#[test]
fn rectangle_pushed_at_the_middle_of_a_side_translates() {
    let part = rectangle(0.09, 0.112);
    let table = TabulatedLimitSurface::new(&exact(&part), 48).unwrap();
    let tab = PushSimulator::new(part.clone(), table, PushSettings::default()).unwrap();
    let ex = sim(part);
    for mu in [0.0, 0.25] {
        let p = straight(
            Finger::new(0.00475, mu).unwrap(),
            [0.0, -0.07],
            [0.0, -0.02],
        );
        for run in [
            ex.simulate(Pose2::IDENTITY, &p),
            tab.simulate(Pose2::IDENTITY, &p),
        ] {
            let f = run.unwrap().final_pose;
            assert!(f.x.abs() < 1e-9 && f.theta.abs() < 1e-9, "{f:?}");
            // Contact after 70 − 56 − 4.75 mm; then 50 − 9.25 mm with the finger.
            assert!(
                (f.y - (0.05 - (0.07 - 0.056 - 0.00475))).abs() < 1e-8,
                "{f:?}"
            );
        }
    }
}

/// Pushed off-centre a part turns toward its stable orientation. For one frictionless point
/// finger, the contact force is along the normal; an ellipse pushed near the end of its
/// minor axis meets a restoring torque `−b θ (1 − b²/a²)` (to first order in its turn θ, the
/// contact normal at the finger leans by `θ (1 − b²/a²)`), so it turns back toward the
/// orientation with its long side facing the finger; near the end of its major axis the
/// torque has the other sign and it turns away. (The turn reverses later, as the part
/// drifts sideways off the frictionless finger: no single point holds a part stably.) The
/// rectangle pushed right of its centre turns counter-clockwise, the sense of the push's
/// torque about the centre of mass (Mason's voting theorem with both cone edges right of
/// it).
#[test]
fn off_centre_push_turns_toward_the_stable_orientation() {
    let ellipse =
        Part::from_json_str(r#"{"ellipse": {"a": 0.06, "b": 0.03}, "areal_density": 10}"#).unwrap();
    let s = sim(ellipse);
    let finger = Finger::new(0.0, 0.0).unwrap();
    for th0 in [0.1, -0.2, 0.4] {
        // Long side toward the finger: the turn shrinks over the first 2 cm of pushing.
        let run = s
            .simulate(
                Pose2::new(0.0, 0.04, th0),
                &straight(finger, [0.0, 0.0], [0.0, 0.03]),
            )
            .unwrap();
        let th: Vec<f64> = run.samples.iter().map(|p| p.pose.theta.abs()).collect();
        assert!(
            th.windows(2).all(|w| w[1] <= w[0] + 1e-12),
            "θ₀ = {th0}: not turning back"
        );
        assert!(
            th.last().unwrap() < &(0.9 * th0.abs()),
            "θ₀ = {th0}: {th:?}"
        );
        // Short end toward the finger: it turns away.
        let up = std::f64::consts::FRAC_PI_2;
        let run = s
            .simulate(
                Pose2::new(0.0, 0.07, up + th0),
                &straight(finger, [0.0, 0.0], [0.0, 0.03]),
            )
            .unwrap();
        assert!(
            (run.final_pose.theta - up).abs() > 1.1 * th0.abs(),
            "θ₀ = {th0}: {:?}",
            run.final_pose
        );
    }
    for mu in [0.0, 0.3] {
        let s = sim(rectangle(0.09, 0.06));
        let run = s
            .simulate(
                Pose2::IDENTITY,
                &straight(Finger::new(0.002, mu).unwrap(), [0.03, -0.05], [0.03, 0.05]),
            )
            .unwrap();
        let th: Vec<f64> = run.samples.iter().map(|p| p.pose.theta).collect();
        assert!(th.windows(2).all(|w| w[1] >= w[0] - 1e-12), "μ_f = {mu}");
        assert!(
            run.final_pose.theta > 0.3,
            "μ_f = {mu}: {:?}",
            run.final_pose
        );
    }
}

/// With μ_f = 0 the contact force is along the contact normal (for a round finger: from its
/// centre through the contact point); with friction it may lean, by at most atan μ_f.
#[test]
fn frictionless_finger_pushes_along_the_normal() {
    let part = rectangle(0.09, 0.06);
    for (mu, radius) in [(0.0, 0.005), (0.0, 0.0), (0.3, 0.005)] {
        let s = sim(part.clone());
        let p = straight(
            Finger::new(radius, mu).unwrap(),
            [0.025, -0.05],
            [0.05, 0.1],
        );
        let run = s.simulate(Pose2::IDENTITY, &p).unwrap();
        let mut checked = 0;
        for w in run.samples.windows(2) {
            let (before, sample) = (&w[0], &w[1]);
            if sample.modes[0] == ContactMode::Separate {
                continue;
            }
            // The contact normal at the start of the step: from the finger's centre to the
            // nearest boundary point of the part (inward), in world axes.
            let finger = Vector2::new(0.025, -0.05)
                + (Vector2::new(0.05, 0.1) - Vector2::new(0.025, -0.05)).normalize()
                    * before.travel;
            let pb = before.pose.inverse_transform_point(finger);
            let (t, _) = part.boundary().nearest(pb);
            let c = before.pose.transform_point(part.boundary().point(t));
            let n = if radius > 0.0 {
                (c - finger).normalize()
            } else {
                before.pose.rotate(-part.boundary().at(t).normal)
            };
            let f = sample.forces[0];
            assert!(f.dot(&n) > 0.0);
            let lean = cross(n, f).atan2(n.dot(&f)).abs();
            assert!(lean <= mu.atan() + 1e-6, "μ_f = {mu}: force leans {lean}");
            if mu == 0.0 {
                assert!(lean < 1e-6, "frictionless force leans {lean}");
            }
            checked += 1;
        }
        assert!(checked > 10);
    }
}

/// The motion-cone closed form (Mason; Lynch): with an ellipsoidal limit surface, twists are
/// `ξ ∝ A w` (scaled units), so the edges of the motion cone of a contact with friction μ_f
/// are `A w(n ± μ_f t)`; a finger moving inside the cone of contact-point velocities sticks,
/// outside it slides. The pusher's direction is set just inside and just outside each edge.
#[test]
fn stick_slide_switch_at_the_motion_cone() {
    let part = rectangle(0.09, 0.06);
    let ell = EllipsoidLimitSurface::fit(&exact(&part), 12).unwrap();
    let a: Matrix3<f64> = ell.inverse_matrix().try_inverse().unwrap();
    let l = ell.length_scale();
    let mu = 0.3;
    // Contact at (0.01, −0.03), inward normal +y, tangent −x.
    let r = Vector2::new(0.01, -0.03);
    let (n, t) = (Vector2::new(0.0, 1.0), Vector2::new(-1.0, 0.0));
    let edge_velocity = |f: Vector2<f64>| {
        let w = Vector3::new(f.x, f.y, cross(r, f) / l);
        let x = a * w;
        let (v, omega) = (Vector2::new(x.x, x.y), x.z / l);
        v + Vector2::new(-omega * r.y, omega * r.x)
    };
    let s = PushSimulator::new(part, ell, PushSettings::default()).unwrap();
    for sign in [1.0, -1.0] {
        let v = edge_velocity(n + t * (sign * mu));
        let edge = v.y.atan2(v.x);
        for (delta, expect_stick) in [(-sign * 0.02, true), (sign * 0.02, false)] {
            // Rotate the edge direction by δ toward (stick) or away from (slide) the normal.
            let a = edge + delta;
            let dir = Vector2::new(a.cos(), a.sin());
            let start = r - dir * 0.01 - Vector2::new(0.0, 1e-4);
            let p = Pusher::single(
                Finger::new(0.0, mu).unwrap(),
                vec![start, start + dir * 0.02],
            )
            .unwrap();
            let run = s.simulate(Pose2::IDENTITY, &p).unwrap();
            let mode = run
                .samples
                .iter()
                .find(|p| p.modes[0] != ContactMode::Separate)
                .unwrap()
                .modes[0];
            assert_eq!(
                mode == ContactMode::Stick,
                expect_stick,
                "edge {sign}: direction {a} (edge {edge}) gave {mode:?}"
            );
        }
    }
}

/// Polylines: the finger's turn at a corner of its path is followed, and the travel is the
/// path's length.
#[test]
fn polyline_paths_and_ceilings() {
    let s = sim(Part::disk(0.03, 10.0).unwrap());
    let f = Finger::new(0.0, 0.0).unwrap();
    let p = Pusher::single(
        f,
        vec![
            Vector2::new(0.0, -0.05),
            Vector2::new(0.0, 0.0),
            Vector2::new(0.0, 0.02),
        ],
    )
    .unwrap();
    assert!((p.length() - 0.07).abs() < 1e-15);
    let run = s.simulate(Pose2::IDENTITY, &p).unwrap();
    assert!((run.final_pose.y - (0.05 + Finger::POINT_RADIUS)).abs() < 1e-8);
    assert!(matches!(
        Pusher::new(vec![(Vector2::zeros(), f); 5], vec![Vector2::zeros()]),
        Err(PushError::Ceiling {
            what: "fingers",
            ..
        })
    ));
    assert!(matches!(
        Pusher::single(f, vec![Vector2::zeros(); Pusher::MAX_PATH_POINTS + 1]),
        Err(PushError::Ceiling { .. })
    ));
    let tight = PushSimulator::new(
        Part::disk(0.03, 10.0).unwrap(),
        exact(&Part::disk(0.03, 10.0).unwrap()),
        PushSettings {
            max_steps: 3,
            ..PushSettings::default()
        },
    )
    .unwrap();
    assert!(matches!(
        tight.simulate(Pose2::IDENTITY, &p),
        Err(PushError::StepBudget { max_steps: 3 })
    ));
    // Budgets above their ceilings are refused, at the ceiling accepted.
    let at = PushSettings {
        max_steps: PushSettings::MAX_STEPS,
        max_newton_iterations: PushSettings::MAX_NEWTON_ITERATIONS,
        ..PushSettings::default()
    };
    assert_eq!(at.validate().unwrap(), at);
    for (over, what) in [
        (
            PushSettings {
                max_steps: PushSettings::MAX_STEPS + 1,
                ..at
            },
            "max_steps",
        ),
        (
            PushSettings {
                max_newton_iterations: PushSettings::MAX_NEWTON_ITERATIONS + 1,
                ..at
            },
            "max_newton_iterations",
        ),
    ] {
        match over.validate() {
            Err(PushError::Ceiling { what: w, got, max }) => {
                assert_eq!((w, got), (what, max + 1));
            }
            other => panic!("{what}: expected Ceiling, got {other:?}"),
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(64)))]

    /// Arbitrary numbers thrown at the public constructors give typed errors, never panics.
    #[test]
    fn constructors_refuse_bad_input(
        radius in prop_oneof![Just(f64::NAN), Just(f64::INFINITY), Just(-1.0), -1.0f64..1.0],
        friction in prop_oneof![Just(f64::NAN), Just(-0.5), -1.0f64..2.0],
        px in prop_oneof![Just(f64::NAN), Just(f64::NEG_INFINITY), -1.0f64..1.0],
        step in prop_oneof![Just(f64::NAN), Just(0.0), Just(-1e-3), 1e-4f64..1e-2],
        resolution in 0usize..700,
    ) {
        match Finger::new(radius, friction) {
            Ok(f) => {
                prop_assert!(radius >= 0.0 && friction >= 0.0);
                let path = vec![Vector2::new(px, 0.0), Vector2::new(0.1, 0.1)];
                match Pusher::single(f, path) {
                    Ok(_) => prop_assert!(px.is_finite()),
                    Err(e) => prop_assert!(matches!(e, PushError::InvalidSetting { .. }), "{e}"),
                }
            }
            Err(e) => prop_assert!(matches!(e, PushError::InvalidSetting { .. }), "{e}"),
        }
        let part = Part::disk(0.03, 10.0).unwrap();
        let settings = PushSettings { max_step: step, ..PushSettings::default() };
        match PushSimulator::new(part.clone(), exact(&part), settings) {
            Ok(_) => prop_assert!(step > 0.0),
            Err(e) => prop_assert!(matches!(e, PushError::InvalidSetting { .. }), "{e}"),
        }
        let ok = (TabulatedLimitSurface::MIN_RESOLUTION..=24).contains(&resolution);
        if resolution <= 24 {
            prop_assert_eq!(TabulatedLimitSurface::new(&exact(&part), resolution).is_ok(), ok);
        } else if resolution > TabulatedLimitSurface::MAX_RESOLUTION {
            prop_assert!(TabulatedLimitSurface::new(&exact(&part), resolution).is_err());
        }
    }

    /// A non-finite start pose is refused.
    #[test]
    fn non_finite_start_is_refused(x in prop_oneof![Just(f64::NAN), Just(f64::INFINITY)]) {
        let s = sim(Part::disk(0.03, 10.0).unwrap());
        let p = straight(Finger::new(0.0, 0.0).unwrap(), [0.0, -0.1], [0.0, 0.0]);
        prop_assert!(
            matches!(
                s.simulate(Pose2::new(x, 0.0, 0.0), &p),
                Err(PushError::NonFinitePose { .. })
            ),
            "not refused"
        );
    }
}
