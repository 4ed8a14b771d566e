//! The reference slider's own accuracy, against closed forms: pure translation stops after
//! v²/(2μg) whatever the part, a disk spun about its centre turns 3ω²R/(8μg), and a disk
//! released sliding and spinning ends with v/(Rω) → 0.653 (Farkas et al.).

use graspless_core_types::{Pose2, Twist2};
use graspless_geometry::Part;
use graspless_tests::reference::ReferenceSlider;

const MU: f64 = 0.11;
const G: f64 = 9.8;

fn asymmetric_parts() -> Vec<(&'static str, Part)> {
    vec![
        (
            "triangle",
            Part::polygon(&[[0.0, 0.0], [0.1, 0.0], [0.02, 0.05]], 8.1).unwrap(),
        ),
        (
            "step",
            Part::from_json_str(
                r#"{"polygon": [[0,0],[0.1,0],[0.1,0.05],[0,0.05]], "areal_density":
                    {"step": {"normal": [1, 0.3], "offset": 0.05, "below": 5, "above": 16}}}"#,
            )
            .unwrap(),
        ),
        (
            "ellipse",
            Part::from_json_str(
                r#"{"ellipse": {"a": 0.05, "b": 0.02, "center": [0.01, 0.0], "rotation": 0.3}, "areal_density": 8.1}"#,
            )
            .unwrap(),
        ),
    ]
}

/// Pure translation: no torque about the cloud's own centre of mass, constant deceleration
/// μg, exact under RK4; the part stops after v²/(2μg) without turning.
#[test]
fn pure_translation_stops_after_v2_over_2mug() {
    for (name, part) in asymmetric_parts() {
        let r = ReferenceSlider::new(&part, MU, G);
        let start = Pose2::new(0.2, -0.1, 0.7);
        let v = Twist2::new(0.9, -0.5, 0.0);
        let s = r.simulate(&start, &v);
        let speed = v.vx.hypot(v.vy);
        let d = speed * speed / (2.0 * MU * G);
        let moved = s.final_pose.position() - start.position();
        assert!(
            (moved.norm() - d).abs() < 1e-9 * d,
            "{name}: {} vs {d}",
            moved.norm()
        );
        assert!(
            (moved.x * v.vy - moved.y * v.vx).abs() < 1e-9 * d * speed,
            "{name}: off line"
        );
        assert!(
            (s.final_pose.theta - start.theta).abs() < 1e-9,
            "{name}: turned"
        );
        assert!(
            (s.travel_time - speed / (MU * G)).abs() < 1e-9,
            "{name}: time"
        );
    }
}

/// A uniform disk spun about its centre: torque (2/3)μmgR, so it turns 3ω²R/(8μg) in the
/// time 3ωR/(4μg); the cloud's quadrature is the only error (≈ 1e-4 relative).
#[test]
fn spinning_disk_turns_3w2r_over_8mug() {
    let radius = 0.05;
    let disk = Part::disk(radius, 10.0).unwrap();
    let r = ReferenceSlider::new(&disk, MU, G);
    for w in [10.0, -25.0] {
        let s = r.simulate(&Pose2::IDENTITY, &Twist2::new(0.0, 0.0, w));
        let turn = 3.0 * w * w * radius / (8.0 * MU * G) * w.signum();
        let rel = (s.final_pose.theta - turn).abs() / turn.abs();
        eprintln!(
            "disk ω {w}: turn {} vs {turn} (rel {rel:.1e})",
            s.final_pose.theta
        );
        assert!(rel < 5e-4, "turn {} vs {turn}", s.final_pose.theta);
        let time = 3.0 * w.abs() * radius / (4.0 * MU * G);
        assert!((s.travel_time - time).abs() < 5e-4 * time);
        assert!(
            s.final_pose.position().norm() < 1e-9,
            "drifted {:?}",
            s.final_pose
        );
    }
    // The cloud's mass and inertia against πR²ρ and mR²/2.
    let c = r.cloud();
    let m = std::f64::consts::PI * radius * radius * 10.0;
    assert!((c.mass - m).abs() < 2e-4 * m, "{}", c.mass / m - 1.0);
    assert!((c.inertia - m * radius * radius / 2.0).abs() < 5e-4 * c.inertia);
}

/// Farkas et al.: a uniform disk sliding and spinning stops with both at once, the ratio
/// v/(Rω) tending to 0.653 from either side.
#[test]
fn disk_ends_with_the_farkas_ratio() {
    let radius = 0.05;
    let disk = Part::disk(radius, 10.0).unwrap();
    // The ratio depends on the disk's shape, not its fine detail: a coarser cloud will do.
    let r = ReferenceSlider::with_resolution(&disk, MU, G, 64, 4, 1e-3);
    for (v, w) in [(0.5, 4.0), (0.2, 20.0)] {
        // Five slides, each released with the last one's late twist scaled back up: the
        // same path of twist directions down to 1e-10 of the starting speed.
        let mut tw = Twist2::new(v, 0.0, w);
        for _ in 0..5 {
            let late = r.simulate(&Pose2::IDENTITY, &tw).late_velocity.unwrap();
            tw = Twist2::new(late.vx * 1e2, late.vy * 1e2, late.omega * 1e2);
        }
        let ratio = tw.vx.hypot(tw.vy) / (tw.omega.abs() * radius);
        eprintln!("Farkas: start {} → {ratio}", v / (w * radius));
        assert!((ratio - 0.653).abs() < 0.005, "{ratio}");
    }
}

// ---- The tilted reference (issue 17 stage 3) against closed forms ----

mod tilted {
    use super::*;
    use graspless_tests::reference_tilt::{TiltState, TiltedReference, TwoPlatforms};
    use nalgebra::Vector2;

    /// The second platform everywhere near the origin: left of the line heading −y at
    /// x = −5, i.e. x ≥ −5.
    fn everywhere_second(mu2: f64) -> TwoPlatforms {
        TwoPlatforms {
            boundary: [[-5.0, 1.0], [-5.0, -1.0]],
            mu1: 0.3,
            mu2,
            g: G,
        }
    }

    fn parts() -> Vec<(&'static str, Part)> {
        vec![
            ("disk", Part::disk(0.04, 10.0).unwrap()),
            (
                "square",
                Part::polygon(
                    &[[-0.03, -0.03], [0.03, -0.03], [0.03, 0.03], [-0.03, 0.03]],
                    10.0,
                )
                .unwrap(),
            ),
        ]
    }

    /// The in-plane pull and normal share the reference builds from 3-vectors, against the
    /// closed form of `R_x(α) R_y(β)`: `(g sin β cos α, −g sin α)` and `cos α cos β`.
    #[test]
    fn pull_and_normal_of_the_tilted_plane() {
        for (a, b) in [(0.03f64, -0.05f64), (-0.08, 0.02), (0.0, 0.087)] {
            let (gt, c) = TiltedReference::pull_and_normal(a, b, G);
            assert!((gt.x - G * b.sin() * a.cos()).abs() < 1e-14);
            assert!((gt.y + G * a.sin()).abs() < 1e-14);
            assert!((c - a.cos() * b.cos()).abs() < 1e-15);
        }
    }

    /// A disk or a square translating on a uniform tilt along the pull (or against it)
    /// decelerates by `g μ cos α cos β ∓ |g_t|`, in a straight line, and then stays (the
    /// tilt is below the friction angle): distance `v²/(2a)` to rounding.
    #[test]
    fn translation_on_a_uniform_tilt_decelerates_by_the_closed_form() {
        let mu2 = 0.2;
        let (alpha, beta): (f64, f64) = (0.03, 0.05);
        let gt = Vector2::new(G * beta.sin() * alpha.cos(), -G * alpha.sin());
        let c = alpha.cos() * beta.cos();
        let tilt = move |_t: f64| TiltState::fixed(alpha, beta);
        for (name, part) in parts() {
            let r = TiltedReference::new(&part, everywhere_second(mu2));
            for sign in [1.0, -1.0] {
                let u = gt.normalize() * sign;
                let v0 = 0.6;
                let decel = G * mu2 * c - sign * gt.norm();
                let start = Pose2::new(0.1, -0.2, 0.3);
                let run = r.simulate(&start, &Twist2::new(v0 * u.x, v0 * u.y, 0.0), 1.2, &tilt);
                let moved = run.final_pose.position() - start.position();
                let d = v0 * v0 / (2.0 * decel);
                assert!(run.at_rest && run.restarts == 0, "{name}: {run:?}");
                assert!(
                    (moved.norm() - d).abs() < 1e-9 * d,
                    "{name} {sign}: {} vs {d}",
                    moved.norm()
                );
                assert!(
                    (moved.x * u.y - moved.y * u.x).abs() < 1e-9 * d,
                    "{name}: off line"
                );
                assert!(
                    (run.final_pose.theta - start.theta).abs() < 1e-9,
                    "{name}: turned"
                );
            }
        }
    }

    /// At rest on a tilt below the friction angle (tan 5° = 0.0875 < μ = 0.1) the part
    /// stays; on μ = 0.05 it slides from rest at `g (sin β − μ cos β)`: ½ a t² after t.
    #[test]
    fn rest_below_and_slide_above_the_friction_angle() {
        let beta = 5f64.to_radians();
        let tilt = move |_t: f64| TiltState::fixed(0.0, beta);
        for (name, part) in parts() {
            let start = Pose2::new(0.0, 0.0, 0.4);
            let held = TiltedReference::new(&part, everywhere_second(0.1));
            let run = held.simulate(&start, &Twist2::ZERO, 0.5, &tilt);
            assert!(run.at_rest && run.restarts == 0, "{name}: {run:?}");
            assert_eq!(run.final_pose, start, "{name}");
            let mu = 0.05;
            let slips = TiltedReference::new(&part, everywhere_second(mu));
            let t = 0.5;
            let run = slips.simulate(&start, &Twist2::ZERO, t, &tilt);
            let a = G * (beta.sin() - mu * beta.cos());
            let x = 0.5 * a * t * t;
            assert_eq!(run.restarts, 1, "{name}");
            assert!(
                (run.final_pose.x - x).abs() < 1e-6 * x,
                "{name}: {} vs {x}",
                run.final_pose.x
            );
            assert!(run.final_pose.y.abs() < 1e-6 * x && (run.final_pose.theta - 0.4).abs() < 1e-6);
            assert!((run.final_twist.vx - a * t).abs() < 1e-6 * a * t);
        }
    }
}

/// The tilted reference against the crate's tilted plant (`PushedPlant::advance_tilted`)
/// on parts crossing the line, spinning, under a constant and a time-varying tilt, and one
/// stopping astride the line: the final poses agree within 30 µm and 0.5 mrad (measured:
/// 7.3 µm and 0.19 mrad at worst).
mod tilted_against_the_plant {
    use super::*;
    use graspless_core_types::Wrench2;
    use graspless_geometry::support::Tilt;
    use graspless_geometry::SupportModel;
    use graspless_sliding_dynamics::plant::{PlantState, PushedPlant};
    use graspless_sliding_dynamics::SimulationSettings;
    use graspless_tests::reference_tilt::{TiltState, TiltedReference, TwoPlatforms};

    const LINE: [[f64; 2]; 2] = [[0.2, 1.0], [0.2, -1.0]]; // platform 2 is x ≥ 0.2

    fn case(
        name: &str,
        part: &Part,
        (mu1, mu2): (f64, f64),
        start: PlantState,
        duration: f64,
        tilt: impl Fn(f64) -> TiltState,
    ) -> (f64, f64) {
        let support = SupportModel::new(mu1, G)
            .unwrap()
            .with_second_platform(LINE, mu2)
            .unwrap();
        let plant = PushedPlant::new(part.clone(), support, SimulationSettings::default()).unwrap();
        let clock = std::time::Instant::now();
        let crate_end = plant
            .advance_tilted(
                &start,
                0.0,
                duration,
                |t| {
                    let s = tilt(t);
                    Tilt::new(s.alpha, s.beta).unwrap()
                },
                |_, _| Wrench2::ZERO,
            )
            .unwrap();
        let platforms = TwoPlatforms {
            boundary: LINE,
            mu1,
            mu2,
            g: G,
        };
        let t_crate = clock.elapsed();
        let r = TiltedReference::new(part, platforms);
        let run = r.simulate(&start.pose, &start.twist, duration, &tilt);
        eprintln!(
            "{name}: crate {t_crate:?}, reference {:?} (test profile, loaded machine), {} restarts",
            clock.elapsed() - t_crate,
            run.restarts
        );
        let dp = (run.final_pose.position() - crate_end.pose.position()).norm();
        let dth = (run.final_pose.theta - crate_end.pose.theta).abs();
        eprintln!(
            "{name}: crate {:?} reference {:?}: {dp:.2e} m, {dth:.2e} rad (rest {} / {})",
            crate_end.pose,
            run.final_pose,
            crate_end.twist == Twist2::ZERO,
            run.at_rest
        );
        (dp, dth)
    }

    #[test]
    fn agree_across_the_line_and_under_a_moving_tilt() {
        let plate = Part::polygon(
            &[[-0.03, -0.02], [0.03, -0.02], [0.03, 0.02], [-0.03, 0.02]],
            36.45,
        )
        .unwrap();
        let tri = Part::polygon(&[[0.0, 0.0], [0.08, 0.0], [0.02, 0.05]], 8.1).unwrap();
        let beta: f64 = 0.06;
        let results = [
            case(
                "plate crossing onto β = 0.06",
                &plate,
                (0.1, 0.2),
                PlantState {
                    pose: Pose2::new(0.1, 0.0, 0.3),
                    twist: Twist2::new(0.8, 0.05, 2.0),
                },
                1.0,
                move |_| TiltState::fixed(0.02, beta),
            ),
            case(
                "triangle under a swinging tilt",
                &tri,
                (0.1, 0.15),
                PlantState {
                    pose: Pose2::new(0.3, 0.0, -0.2),
                    twist: Twist2::new(0.3, -0.2, 4.0),
                },
                1.5,
                |t: f64| {
                    let w = 2.0;
                    let a = 0.05;
                    TiltState {
                        alpha: a * (w * t).sin(),
                        beta: -0.5 * a * (w * t).cos(),
                        rate: [a * w * (w * t).cos(), 0.5 * a * w * (w * t).sin()],
                        acceleration: [-a * w * w * (w * t).sin(), 0.5 * a * w * w * (w * t).cos()],
                    }
                },
            ),
            case(
                "plate stopping astride the line",
                &plate,
                (0.3, 0.2),
                PlantState {
                    pose: Pose2::new(0.12, 0.0, 0.0),
                    twist: Twist2::new(0.75, 0.0, 1.0),
                },
                0.8,
                |_| TiltState::fixed(0.0, 0.04),
            ),
        ];
        for (dp, dth) in results {
            assert!(dp < 3e-5 && dth < 5e-4, "{dp} {dth}");
        }
    }
}
