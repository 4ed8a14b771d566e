//! The simulator against known physics (ERRATA 13–14): closed-form stops, the Farkas ratio,
//! energy, symmetry, event-based stopping, convergence in step size, and bad input.

use graspless_core_types::{GoalError, Pose2, Twist2, Wrench2};
use graspless_geometry::{MassProperties, Part};
use graspless_sliding_dynamics::{
    FinalMotionKind, SimulationSettings, SlideSimulator, SlidingBody, SlidingError, SupportModel,
};
use graspless_thesis_data::ch4 as thesis;
use nalgebra::Vector2;

const MU: f64 = 0.2;
const G: f64 = 9.8;

fn disk(radius: f64) -> Part {
    Part::from_json_str(&format!(
        r#"{{"disk": {{"radius": {radius}, "center": [0.3, -0.2]}}, "areal_density": 12.0}}"#
    ))
    .unwrap()
}

fn support() -> SupportModel {
    SupportModel::new(MU, G).unwrap()
}

fn six_parts() -> Vec<(&'static str, Part)> {
    thesis::PART_NAMES
        .iter()
        .map(|n| (*n, thesis::part(n).unwrap().unwrap()))
        .collect()
}

/// ERRATA 14: pure translation stops after v²/(2μg) in v/(μg), in a straight line without
/// turning, for any part, direction and start pose.
#[test]
fn pure_translation_stops_after_v2_over_2mug() {
    let mut parts = six_parts();
    parts.push(("disk", disk(0.04)));
    for (name, part) in &parts {
        let sim = SlideSimulator::new(part, support()).unwrap();
        for (k, speed) in [0.05, 0.6, 3.0].iter().enumerate() {
            let dir = 0.4 + 1.7 * k as f64;
            let start = Pose2::new(0.1 * k as f64, -0.3, 0.9 * k as f64 - 0.5);
            let v = Twist2::new(speed * dir.cos(), speed * dir.sin(), 0.0);
            let s = sim.simulate(&start, &v).unwrap();
            let d = speed * speed / (2.0 * MU * G);
            let t = speed / (MU * G);
            let p = s.final_pose;
            assert!(
                (p.x - start.x - d * dir.cos()).abs() < 1e-9 * d,
                "{name}: {p:?}"
            );
            assert!(
                (p.y - start.y - d * dir.sin()).abs() < 1e-9 * d,
                "{name}: {p:?}"
            );
            assert!(
                (p.theta - start.theta).abs() < 1e-9,
                "{name}: turned {}",
                p.theta - start.theta
            );
            assert!(
                (s.travel_time - t).abs() < 1e-9 * t,
                "{name}: {} vs {t}",
                s.travel_time
            );
            assert_eq!(s.final_motion.kind, FinalMotionKind::Translation, "{name}");
        }
    }
}

/// ERRATA 14: a uniform disk spun in place at ω turns 3ω²R/(8μg) and stops at 3Rω/(4μg),
/// without moving its centre.
#[test]
fn disk_spun_in_place_turns_3w2r_over_8mug() {
    for r in [0.02, 0.05, 0.2] {
        let part = disk(r);
        let sim = SlideSimulator::new(&part, support()).unwrap();
        for w in [-30.0, 2.0, 11.0] {
            let s = sim
                .simulate(&Pose2::new(1.0, 2.0, 0.3), &Twist2::new(0.0, 0.0, w))
                .unwrap();
            let turn = 3.0 * w * w.abs() * r / (8.0 * MU * G);
            let time = 3.0 * r * w.abs() / (4.0 * MU * G);
            assert!(
                (s.final_pose.theta - 0.3 - turn).abs() < 1e-9 * turn.abs(),
                "r={r} w={w}"
            );
            assert!((s.travel_time - time).abs() < 1e-9 * time);
            assert!((s.final_pose.x - 1.0).abs() < 1e-12 && (s.final_pose.y - 2.0).abs() < 1e-12);
            let c = s.final_motion.centre_of_rotation.unwrap();
            assert!(c[0].hypot(c[1]) < 1e-9 * r, "spins about its centre: {c:?}");
        }
    }
}

/// ERRATA 14 (Farkas, Bartels, Unger, Wolf, PRL 2003): a uniform disk that slides and spins
/// stops both motions at the same instant, with v/(Rω) → 0.653, whatever it starts with.
#[test]
fn sliding_spinning_disk_ends_with_the_farkas_ratio() {
    let r = 0.05;
    let part = disk(r);
    let sim = SlideSimulator::new(&part, support()).unwrap();
    let k = r / 2f64.sqrt();
    for ratio in [0.05, 0.3, 1.0, 3.0, 20.0] {
        let w = 10.0;
        let v = ratio * r * w;
        let s = sim
            .simulate(&Pose2::IDENTITY, &Twist2::new(v * 0.6, v * 0.8, w))
            .unwrap();
        let fm = s.final_motion;
        assert_eq!(fm.kind, FinalMotionKind::Rotation);
        let final_ratio = fm.speed_ratio.unwrap() * k / r;
        assert!(
            (final_ratio - 0.653).abs() < 1.5e-3,
            "start {ratio}: ends at {final_ratio}"
        );
        // Both die at the same instant: the last samples have comparable v and Rω.
        let n = s.trajectory.len();
        let last = s.trajectory[n - 2];
        let rv = last.velocity.vx.hypot(last.velocity.vy) / (r * last.velocity.omega.abs());
        assert!((rv - 0.653).abs() < 0.01, "{rv}");
        // The disk's friction force is always against v: it slides straight.
        let heading = s.final_pose.y.atan2(s.final_pose.x);
        assert!((heading - 0.8f64.atan2(0.6)).abs() < 1e-9, "{heading}");
    }
}

/// Energy never increases along a slide, and the slide ends at rest with zero energy.
#[test]
fn energy_never_increases() {
    for (name, part) in six_parts() {
        let sim = SlideSimulator::new(&part, support()).unwrap();
        for v in [
            Twist2::new(0.6, 0.3, 4.0),
            Twist2::new(-0.1, 0.05, -25.0),
            Twist2::new(0.0, 0.7, 0.5),
        ] {
            let s = sim.simulate(&Pose2::new(0.0, 0.0, 1.0), &v).unwrap();
            assert!((s.trajectory[0].kinetic_energy - sim.kinetic_energy(&v)).abs() < 1e-15);
            for w in s.trajectory.windows(2) {
                assert!(w[1].time > w[0].time, "{name}: time goes forward");
                assert!(
                    w[1].kinetic_energy <= w[0].kinetic_energy * (1.0 + 1e-12),
                    "{name}: energy rose from {} to {}",
                    w[0].kinetic_energy,
                    w[1].kinetic_energy
                );
            }
            assert_eq!(s.trajectory.last().unwrap().kinetic_energy, 0.0);
        }
    }
}

/// A part symmetric about an axis, released along it without spin, slides straight.
#[test]
fn symmetric_part_released_along_its_axis_slides_straight() {
    // The rectangle is symmetric about both body axes; the triangle about its body y axis.
    let rect = thesis::part("rectangle").unwrap().unwrap();
    let tri = thesis::part("triangle").unwrap().unwrap();
    for (part, along) in [
        (&rect, 0.0),
        (&rect, std::f64::consts::FRAC_PI_2),
        (&tri, std::f64::consts::FRAC_PI_2),
    ] {
        let sim = SlideSimulator::new(part, support()).unwrap();
        let start = Pose2::new(0.2, 0.1, 0.7);
        let dir = start.theta + along;
        let v = Twist2::new(0.8 * dir.cos(), 0.8 * dir.sin(), 0.0);
        let s = sim.simulate(&start, &v).unwrap();
        for smp in &s.trajectory {
            let off = -(smp.pose.x - start.x) * dir.sin() + (smp.pose.y - start.y) * dir.cos();
            assert!(off.abs() < 1e-12, "left the axis by {off}");
            assert!((smp.pose.theta - start.theta).abs() < 1e-12);
        }
    }
}

/// The end of motion is an event: no chattering, no creeping, no step-size collapse, also
/// when the translation or the spin is (nearly) dead at release.
#[test]
fn the_stop_is_an_event_whatever_dies_first() {
    for (name, part) in six_parts() {
        let sim = SlideSimulator::new(&part, support()).unwrap();
        for v in [
            Twist2::new(0.8, 0.0, 1e-9),  // spin nearly dead
            Twist2::new(1e-9, 0.0, 30.0), // translation nearly dead
            Twist2::new(0.0, 0.0, 30.0),  // pure spin of an asymmetric part drifts
            Twist2::new(0.5, -0.4, 6.0),
        ] {
            let s = sim.simulate(&Pose2::IDENTITY, &v).unwrap();
            assert!(
                s.stats.steps < 300 && s.stats.rejected_steps < 30,
                "{name}: {:?}",
                s.stats
            );
            assert!(s.travel_time.is_finite() && s.travel_time > 0.0);
            if v.vx.abs() > 0.1 && v.omega.abs() > 1.0 {
                // With the pressure equal to the weight the spin outlives the translation:
                // the slide ends turning about a fixed point within the part's reach.
                assert_eq!(s.final_motion.kind, FinalMotionKind::Rotation, "{name}");
                let c = s.final_motion.centre_of_rotation.unwrap();
                assert!(c[0].hypot(c[1]) < part.radius(), "{name}: {c:?}");
            }
            // At rest after the stop: the fixed-time state does not creep.
            for dt in [0.0, 1e-9, 1.0, 100.0] {
                let st = sim
                    .state_at(&Pose2::IDENTITY, &v, s.travel_time + dt)
                    .unwrap();
                assert_eq!(st.pose, s.final_pose, "{name}");
                assert_eq!(st.velocity, Twist2::ZERO);
            }
            // Just before the stop the part still moves, slower and slower.
            let a = sim
                .state_at(&Pose2::IDENTITY, &v, 0.99 * s.travel_time)
                .unwrap();
            let b = sim
                .state_at(&Pose2::IDENTITY, &v, 0.999 * s.travel_time)
                .unwrap();
            assert!(
                !a.stopped && sim.kinetic_energy(&b.velocity) < sim.kinetic_energy(&a.velocity)
            );
        }
    }
}

/// The state at a fixed time agrees with the sampled trajectory, and the thesis's
/// `v_f = ε` time (4.21) lies just before the stop.
#[test]
fn fixed_time_states_and_the_epsilon_time() {
    let part = thesis::part("pentagon").unwrap().unwrap();
    let sim = SlideSimulator::new(&part, support()).unwrap();
    let v = Twist2::new(0.6, 0.25, 4.0);
    let s = sim.simulate(&Pose2::IDENTITY, &v).unwrap();
    for smp in s.trajectory.iter().step_by(7) {
        let st = sim.state_at(&Pose2::IDENTITY, &v, smp.time).unwrap();
        assert!(
            st.pose.distance(&smp.pose) < 1e-9,
            "{:?} vs {:?}",
            st.pose,
            smp.pose
        );
        assert!((st.pose.theta - smp.pose.theta).abs() < 1e-8);
    }
    for eps in [1e-2, 1e-5] {
        let t = sim.time_to_speed(&Pose2::IDENTITY, &v, eps).unwrap();
        assert!(t < s.travel_time);
        let st = sim.state_at(&Pose2::IDENTITY, &v, t).unwrap();
        let w = st.velocity;
        let vf = (w.vx * w.vx + w.vy * w.vy + w.omega * w.omega).sqrt();
        assert!((vf - eps).abs() < 1e-6 * eps, "{vf} vs {eps}");
    }
    // Uniform sampling in time.
    let sampled = sim
        .clone()
        .with_settings(SimulationSettings {
            sample_interval: Some(0.01),
            ..Default::default()
        })
        .unwrap()
        .simulate(&Pose2::IDENTITY, &v)
        .unwrap();
    for w in sampled
        .trajectory
        .windows(2)
        .take(sampled.trajectory.len() - 2)
    {
        assert!((w[1].time - w[0].time - 0.01).abs() < 1e-9);
    }
    assert_eq!(sampled.final_pose, s.final_pose);
}

/// Convergence in step size: with fixed steps h in the dissipation time, the final-pose error
/// falls like h⁵ (Dormand–Prince), and the adaptive error follows its tolerance.
#[test]
fn converges_in_step_size() {
    for (part, v) in [
        (disk(0.05), Twist2::new(0.3, 0.1, 20.0)),
        (
            thesis::part("rectangle").unwrap().unwrap(),
            Twist2::new(0.65, 0.37, 3.9),
        ),
    ] {
        let reference = SlideSimulator::new(&part, support())
            .unwrap()
            .with_settings(SimulationSettings {
                tolerance: 1e-13,
                ..Default::default()
            })
            .unwrap()
            .simulate(&Pose2::IDENTITY, &v)
            .unwrap();
        let err = |settings: SimulationSettings| {
            let s = SlideSimulator::new(&part, support())
                .unwrap()
                .with_settings(settings)
                .unwrap()
                .simulate(&Pose2::IDENTITY, &v)
                .unwrap();
            let e = GoalError::modulo_turn(&s.final_pose, &reference.final_pose);
            e.position.max(0.02 * e.orientation)
        };
        let fixed: Vec<f64> = [0.8, 0.4, 0.2, 0.1]
            .iter()
            .map(|h| {
                err(SimulationSettings {
                    fixed_step: Some(*h),
                    ..Default::default()
                })
            })
            .collect();
        for w in fixed.windows(2) {
            assert!(
                w[0] / w[1] > 20.0,
                "halving h should divide the error by ~32: {fixed:?}"
            );
        }
        let adaptive: Vec<f64> = [1e-6, 1e-8, 1e-10]
            .iter()
            .map(|t| {
                err(SimulationSettings {
                    tolerance: *t,
                    ..Default::default()
                })
            })
            .collect();
        for (e, t) in adaptive.iter().zip([1e-6, 1e-8, 1e-10]) {
            assert!(*e < 10.0 * t, "tolerance {t}: error {e}");
        }
    }
}

/// Issue 17: the pose at rest is as accurate in radians as in metres, in proportion to the
/// step-control tolerance τ. On each thesis part's Table 4.1 velocity, on one platform and on
/// two (a second one beyond x = 0.6 of the goal's, its μ 1.2 times the first's), the slide at
/// τ = 1e-6, 1e-8 and 1e-10 stops within τ m and 3 τ rad of the slide at 1e-13 (itself within
/// 1e-11 rad of the one at 1e-14), and so do three releases around it within 10 τ rad; the
/// sensitivity slide's pose is the plain slide's to the bit. Before the crossing events and
/// the direction's k/L weight the one-platform curved slide was 16, 29 and 133 τ rad off, the
/// pentagon's 6, 1.4 and 35 τ; on two platforms the worst Table 4.1 slide was 142 τ off at
/// 1e-10 (`plan_cost errors`, `platform-errors`).
#[test]
fn final_pose_error_is_proportional_to_the_tolerance() {
    let one = SupportModel::new(thesis::MU, thesis::G).unwrap();
    for (name, part) in six_parts() {
        let row = thesis::table_4_1_row(name).unwrap();
        let [vx, vy, omega] = row.planned;
        let line = [[0.6 * row.goal[0], 1.0], [0.6 * row.goal[0], -1.0]];
        let two = one.with_second_platform(line, 1.2 * thesis::MU).unwrap();
        for (platforms, support) in [(1, &one), (2, &two)] {
            let at = |tolerance| {
                SlideSimulator::new(&part, support.clone())
                    .unwrap()
                    .with_settings(SimulationSettings {
                        tolerance,
                        max_steps: SimulationSettings::MAX_STEPS,
                        ..Default::default()
                    })
                    .unwrap()
            };
            let releases = [
                (1.0, 1.0, 1.0),
                (0.6, 1.3, 1.2),
                (1.4, 0.8, 0.7),
                (0.9, 0.6, 1.4),
            ];
            for (j, (a, b, c)) in releases.into_iter().enumerate() {
                let v = Twist2::new(a * vx, b * vy, c * omega);
                let (reference, _) = at(1e-13).final_pose(&Pose2::IDENTITY, &v).unwrap();
                let bound = if j == 0 { 3.0 } else { 10.0 };
                for tol in [1e-6, 1e-8, 1e-10] {
                    let sim = at(tol);
                    let (p, _) = sim.final_pose(&Pose2::IDENTITY, &v).unwrap();
                    let position = (p.position() - reference.position()).norm();
                    let theta = (p.theta - reference.theta).abs();
                    assert!(
                        position <= tol && theta <= bound * tol,
                        "{name} on {platforms} platform(s), release {j}, tolerance {tol:e}: \
                         {position:.2e} m, {theta:.2e} rad"
                    );
                    let s = sim
                        .final_pose_sensitivity(&Pose2::IDENTITY, &v, 1e-6)
                        .unwrap();
                    assert_eq!(s.final_pose, p, "{name} on {platforms}, release {j}");
                }
            }
        }
    }
}

/// The frozen-step Jacobian agrees with central differences of converged slides.
#[test]
fn sensitivity_matches_central_differences() {
    let part = thesis::part("slope").unwrap().unwrap();
    let sim = SlideSimulator::new(&part, support())
        .unwrap()
        .with_settings(SimulationSettings {
            tolerance: 1e-12,
            ..Default::default()
        })
        .unwrap();
    let v = Twist2::new(0.5, 0.3, 3.0);
    let s = sim
        .final_pose_sensitivity(&Pose2::IDENTITY, &v, 1e-7)
        .unwrap();
    for j in 0..3 {
        let h = [1e-4, 1e-4, 1e-3][j];
        let mut vp = v;
        let mut vm = v;
        match j {
            0 => (vp.vx, vm.vx) = (v.vx + h, v.vx - h),
            1 => (vp.vy, vm.vy) = (v.vy + h, v.vy - h),
            _ => (vp.omega, vm.omega) = (v.omega + h, v.omega - h),
        }
        let (pp, _) = sim.final_pose(&Pose2::IDENTITY, &vp).unwrap();
        let (pm, _) = sim.final_pose(&Pose2::IDENTITY, &vm).unwrap();
        let cd = [
            (pp.x - pm.x) / (2.0 * h),
            (pp.y - pm.y) / (2.0 * h),
            (pp.theta - pm.theta) / (2.0 * h),
        ];
        for (i, (row, c)) in s.jacobian.iter().zip(cd).enumerate() {
            let scale = row.iter().fold(0.0f64, |a, b| a.max(b.abs()));
            assert!(
                (row[j] - c).abs() < 1e-5 * scale,
                "∂{i}/∂{j}: {} vs {c}",
                row[j]
            );
        }
    }
}

/// A body with no friction at all never stops: a typed error, not a hang or a panic.
struct Frictionless;
/// Unit mass and inertia, COM at the origin.
fn unit_props(mass: f64) -> MassProperties {
    MassProperties {
        mass,
        com: Vector2::zeros(),
        inertia: 1.0,
    }
}

impl SlidingBody for Frictionless {
    fn mass_properties(&self) -> MassProperties {
        unit_props(1.0)
    }
    fn support_load(&self, _: &Pose2, _: &Twist2, _: &SupportModel) -> Wrench2 {
        Wrench2::ZERO
    }
    fn radial_moment(&self) -> f64 {
        1.0
    }
    fn second_moments(&self) -> [f64; 3] {
        [0.5, 0.0, 0.5]
    }
}

/// A body whose load is NaN, and one with zero mass.
struct Broken(f64);
impl SlidingBody for Broken {
    fn mass_properties(&self) -> MassProperties {
        unit_props(self.0)
    }
    fn support_load(&self, _: &Pose2, _: &Twist2, _: &SupportModel) -> Wrench2 {
        Wrench2::new(f64::NAN, 0.0, 0.0)
    }
    fn radial_moment(&self) -> f64 {
        1.0
    }
    fn second_moments(&self) -> [f64; 3] {
        [0.5, 0.0, 0.5]
    }
}

#[test]
fn bad_input_is_a_typed_error() {
    let part = disk(0.05);
    let sim = SlideSimulator::new(&part, support()).unwrap();
    let o = Pose2::IDENTITY;
    for bad in [f64::NAN, f64::INFINITY, -f64::INFINITY] {
        assert!(matches!(
            sim.simulate(&o, &Twist2::new(bad, 0.0, 0.0)),
            Err(SlidingError::Quantity(_))
        ));
        assert!(sim
            .simulate(&Pose2::new(0.0, bad, 0.0), &Twist2::new(0.1, 0.0, 0.0))
            .is_err());
        assert!(sim.state_at(&o, &Twist2::new(0.1, 0.0, 0.0), bad).is_err());
        assert!(SupportModel::new(bad, 9.8).is_err() && SupportModel::new(0.1, bad).is_err());
    }
    assert!(sim.simulate(&o, &Twist2::new(1e7, 0.0, 0.0)).is_err());
    assert!(SupportModel::new(0.0, 9.8).is_err() && SupportModel::new(0.2, -9.8).is_err());
    assert!(sim
        .time_to_speed(&o, &Twist2::new(0.1, 0.0, 0.0), 0.0)
        .is_err());
    assert!(sim.final_pose_sensitivity(&o, &Twist2::ZERO, 1e-7).is_err());
    for s in [
        SimulationSettings {
            tolerance: 0.0,
            ..Default::default()
        },
        SimulationSettings {
            tolerance: f64::NAN,
            ..Default::default()
        },
        SimulationSettings {
            fixed_step: Some(-1.0),
            ..Default::default()
        },
        SimulationSettings {
            closing_speed_ratio: 0.5,
            ..Default::default()
        },
        SimulationSettings {
            max_steps: 0,
            ..Default::default()
        },
        SimulationSettings {
            sample_interval: Some(0.0),
            ..Default::default()
        },
    ] {
        assert!(matches!(
            sim.clone().with_settings(s),
            Err(SlidingError::InvalidSetting { .. })
        ));
    }
    // Released at rest: stays put, no time passes.
    let s = sim
        .simulate(&Pose2::new(1.0, 2.0, 3.0), &Twist2::ZERO)
        .unwrap();
    assert_eq!(
        (s.final_pose, s.travel_time),
        (Pose2::new(1.0, 2.0, 3.0), 0.0)
    );
    assert_eq!(s.final_motion.kind, FinalMotionKind::None);
    // More samples than the ceiling (a sample interval far below the slide's time, even
    // below its ulp) are refused, not recorded without end.
    for dt in [1e-9, 1e-300] {
        let fine = sim
            .clone()
            .with_settings(SimulationSettings {
                sample_interval: Some(dt),
                ..Default::default()
            })
            .unwrap();
        match fine.simulate(&o, &Twist2::new(0.1, 0.0, 0.0)) {
            Err(SlidingError::TooMuchWork {
                what,
                value,
                ceiling,
            }) => {
                assert!(what.contains("sample_interval"), "{what}");
                assert_eq!(
                    (value, ceiling),
                    (None, SimulationSettings::MAX_SAMPLES as f64)
                );
            }
            other => panic!("sample interval {dt}: {other:?}"),
        }
    }

    let free = SlideSimulator::new(&Frictionless, support()).unwrap();
    assert!(matches!(
        free.simulate(&o, &Twist2::new(0.1, 0.0, 0.0)),
        Err(SlidingError::DidNotStop { .. })
    ));
    assert!(matches!(
        SlideSimulator::new(&Broken(0.0), support()),
        Err(SlidingError::InvalidBody { .. })
    ));
    assert!(matches!(
        SlideSimulator::new(&Broken(f64::NAN), support()),
        Err(SlidingError::InvalidBody { .. })
    ));
    let nan = SlideSimulator::new(&Broken(1.0), support()).unwrap();
    assert!(matches!(
        nan.simulate(&o, &Twist2::new(0.1, 0.0, 0.0)),
        Err(SlidingError::NonFiniteLoad { .. })
    ));
}
