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
