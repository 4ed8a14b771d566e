//! The reference quasi-static pusher's own accuracy (`graspless_tests::quasi_static`),
//! against closed forms: a symmetric part pushed through its centre translates, a disk
//! under one finger through its centre moves straight, a frictionless finger off a disk's
//! centre drives it along the contact normal (`tan(φ/2) = tan(φ₀/2) e^{s/ρ}`, force μmg),
//! the §3.6 triangle settles in the fence at the chord minimum (53.04°, x_e 0.0217 m, y_e
//! 0.0045 m); and its resolution: the pressure-dependent travel of a push converges to
//! 2e-7 m at the default cloud and steps.

use graspless_core_types::Pose2;
use graspless_geometry::Part;
use graspless_tests::outline::Outline;
use graspless_tests::quasi_static::{
    Fingers, Pressure, PusherSettings, QuasiStaticError, ReferencePusher,
};
use nalgebra::Vector2;

const MU: f64 = 0.3;
const G: f64 = 9.8;

fn pusher(part: &Part, fingers: Fingers) -> ReferencePusher {
    ReferencePusher::new(
        part,
        MU,
        G,
        fingers,
        Pressure::Weight,
        PusherSettings::default(),
    )
    .unwrap()
}

fn rectangle(w: f64, h: f64) -> Part {
    let (a, b) = (w / 2.0, h / 2.0);
    Part::polygon(&[[-a, -b], [a, -b], [a, b], [-a, b]], 1.0).unwrap()
}

fn finger_kinds() -> [Fingers; 4] {
    [(0.0, 0.0), (0.3, 0.0), (0.0, 0.005), (0.3, 0.005)]
        .map(|(friction, radius)| Fingers { radius, friction })
}

/// The outline follows the part file: every vertex lies on the part's boundary (inside at
/// 1e-7 of its distance from the centre of mass, outside at 1e-7 beyond) — polygons given
/// clockwise, arc edges, ellipses, disks, sampled curves.
#[test]
fn the_outline_lies_on_the_boundary() {
    let parts = [
        r#"{"polygon": [[0,0],[0,0.1],[0.05,0]], "areal_density": 1}"#,
        r#"{"polygon": [[0,0],[0.09,0.01],[0.07,0.05],[0.0,0.03]], "arcs": [{"edge": 1, "radius": 0.05}, {"edge": 3, "radius": 0.2}], "areal_density": 1}"#,
        r#"{"polygon": [[0.0,0.03],[0.07,0.05],[0.09,0.01],[0,0]], "arcs": [{"edge": 0, "radius": 0.04}], "areal_density": 1}"#,
        r#"{"ellipse": {"a": 0.06, "b": 0.015, "center": [0.01, 0.02], "rotation": 0.4}, "areal_density": 1}"#,
        r#"{"disk": {"radius": 0.03, "center": [0.1, -0.2]}, "areal_density": 1}"#,
        r#"{"samples": [[0,0],[0.05,-0.01],[0.08,0.02],[0.06,0.05],[0.01,0.04]], "areal_density": 1}"#,
    ];
    for json in parts {
        let part = Part::from_json_str(json).unwrap();
        let outline = Outline::new(&part, 0.0).unwrap();
        for k in 0..outline.len() {
            let v = outline.vertex(k);
            assert!(
                part.contains(v * (1.0 - 1e-7)),
                "{json}: vertex {k} {v:?} outside"
            );
            assert!(
                !part.contains(v * (1.0 + 1e-7)),
                "{json}: vertex {k} {v:?} inside"
            );
        }
        // The area and centroid of the outline polygon are the part's.
        let n = outline.len();
        let (mut a2, mut c) = (0.0, Vector2::zeros());
        for k in 0..n {
            let (p, q) = (outline.vertex(k), outline.vertex(k + 1));
            let w = p.x * q.y - q.x * p.y;
            a2 += w;
            c += (p + q) * w;
        }
        let area = part.mass(); // density 1
        assert!(
            (a2 / 2.0 - area).abs() < 1e-6 * area,
            "{json}: area {} vs {area}",
            a2 / 2.0
        );
        assert!(
            (c / (3.0 * a2)).norm() < 1e-7 * part.radius(),
            "{json}: centroid off"
        );
    }
}

/// A rectangle pushed through its centre by one finger, or by two symmetric ones, and a
/// part whose density varies along the push: pure translation, whatever the fingers'
/// friction and radius.
#[test]
fn symmetric_part_pushed_through_its_centre_translates() {
    let sloped = Part::from_json_str(
        r#"{"polygon": [[-0.04,-0.02],[0.04,-0.02],[0.04,0.02],[-0.04,0.02]],
            "areal_density": {"linear": {"at_origin": 10, "gradient": [0, 200]}}}"#,
    )
    .unwrap();
    for part in [rectangle(0.08, 0.04), sloped] {
        for fingers in finger_kinds() {
            let p = pusher(&part, fingers);
            let start = Pose2::new(0.0, 0.05, 0.0);
            // The bottom edge is at 0.05 − 0.02 − (the centre of mass's offset).
            let bottom = start.y - 0.02 - part.com().y;
            let gap = bottom - fingers.radius;
            for set in [
                vec![Vector2::zeros()],
                vec![Vector2::new(-0.02, 0.0), Vector2::new(0.02, 0.0)],
            ] {
                let run = p.push(start, &set, Vector2::y(), 0.2).unwrap();
                let f = run.final_pose;
                assert!(run.complete, "{fingers:?}: {:?}", run.changes);
                assert!(
                    f.theta.abs() < 1e-12 && f.x.abs() < 1e-12,
                    "{fingers:?}: {f:?}"
                );
                assert!(
                    (f.y - (start.y + 0.2 - gap)).abs() < 1e-9,
                    "{fingers:?}: {f:?}"
                );
            }
        }
    }
}

/// One finger through a disk's centre pushes it straight, with or without friction and
/// radius; the force is μ m g along the push.
#[test]
fn single_finger_pushes_a_disk_straight() {
    let disk = Part::disk(0.03, 1.0).unwrap();
    for fingers in finger_kinds() {
        let p = pusher(&disk, fingers);
        let start = Pose2::new(0.0, 0.05, 0.0);
        let run = p
            .push(start, &[Vector2::zeros()], Vector2::y(), 0.1)
            .unwrap();
        let gap = 0.05 - 0.03 - fingers.radius;
        assert_eq!(run.changes.len(), 1);
        assert!(
            (run.changes[0].travel - gap).abs() < 1e-9,
            "{:?}",
            run.changes
        );
        let f = run.final_pose;
        assert!(
            f.x.abs() < 1e-12 && f.theta.abs() < 1e-12,
            "{fingers:?}: {f:?}"
        );
        assert!((f.y - (0.05 + 0.1 - gap)).abs() < 1e-9);
        let weight = MU * G * disk.mass();
        for s in run.samples.iter().filter(|s| s.forces[0].norm() > 0.0) {
            let force = s.forces[0];
            assert!(
                (force - Vector2::new(0.0, weight)).norm() < 1e-6 * weight,
                "{force:?}"
            );
        }
    }
}

/// A frictionless finger off a uniform disk's centre: the force is along the normal and
/// through the centre, so the disk translates along the normal at the finger's normal
/// speed, the normal turning as `dφ/ds = sin φ / ρ` (φ from the push direction, ρ the disk
/// radius plus the finger's): `tan(φ/2) = tan(φ₀/2) e^{s/ρ}`, the force μ m g — until
/// φ reaches 90° at `s* = ρ ln(1 / tan(φ₀/2))`, where the finger leaves the disk's side.
///
/// The reference's disk is a 25 136-gon: a finger sliding over it meets facet normals that
/// miss the centre by up to RΔα/2, which RK4 samples at four stages per step. That noise is
/// the reference's accuracy on curved outlines: ≤ 5e-7 m and 1e-4 rad here (seen: 1e-7 m,
/// 1e-5 rad over 5–10 cm of sliding). Where the finger leaves, it leaves on the facet that
/// is tangent to the push, which spans RΔα = 7.5e-6 m: the departure is resolved to that.
#[test]
fn frictionless_finger_drives_a_disk_along_the_normal() {
    let radius = 0.03;
    let disk = Part::disk(radius, 1.0).unwrap();
    for finger in [0.0, 0.01] {
        let p = pusher(
            &disk,
            Fingers {
                radius: finger,
                friction: 0.0,
            },
        );
        let rho = radius + finger;
        for (offset, distance) in [(0.01, 0.1), (-0.005, 0.15), (0.02, 0.08)] {
            let start = Pose2::new(offset, 0.08, 0.0);
            let run = p
                .push(start, &[Vector2::zeros()], Vector2::y(), distance)
                .unwrap();
            let s0 = start.y - (rho * rho - offset * offset).sqrt();
            let phi0 = (offset / rho).asin();
            let leave = s0 + rho * (1.0 / (phi0 / 2.0).tan().abs()).ln();
            let s_end = distance.min(leave);
            let phi = 2.0 * ((phi0 / 2.0).tan() * ((s_end - s0) / rho).exp()).atan();
            let expected = Vector2::new(0.0, s_end) + Vector2::new(phi.sin(), phi.cos()) * rho;
            assert_eq!(
                run.changes.len(),
                if leave < distance { 2 } else { 1 },
                "{:?}",
                run.changes
            );
            let f = run.final_pose;
            let err = (f.position() - expected).norm();
            eprintln!(
                "disk offset {offset} finger {finger}: {err:.2e} m, {:.1e} rad from the closed form{}",
                f.theta,
                if leave < distance { " (the finger leaves)" } else { "" }
            );
            let facet = rho * Outline::ANGLE_STEP;
            assert!(
                err < if leave < distance { facet } else { 5e-7 },
                "{f:?} vs {expected:?}"
            );
            assert!(f.theta.abs() < 1e-4, "turned {}", f.theta);
            let weight = MU * G * disk.mass();
            for s in run.samples.iter().filter(|s| s.forces[0].norm() > 0.0) {
                let n = (s.pose.position() - Vector2::new(0.0, s.travel)).normalize();
                let force = s.forces[0];
                assert!(
                    (force.norm() - weight).abs() < 1e-6 * weight,
                    "{}",
                    force.norm()
                );
                assert!(
                    (force.normalize() - n).norm() < 5e-4,
                    "{force:?} vs normal {n:?}"
                );
            }
        }
    }
}

/// The distance from the centre of mass G = (0.05/3, 0.1/3) to a chord of length d = 0.06
/// across the right angle, `D(ψ) = G_x sin ψ + G_y cos ψ − d sin ψ cos ψ` for the chord from
/// (d cos ψ, 0) to (0, d sin ψ), is least where `G_x cos ψ − G_y sin ψ = d cos 2ψ`: there the
/// part rests in the fence with θ = ψ, x_e = (G − Q)·e and y_e = D.
fn chord_minimum() -> (f64, f64, f64) {
    let (gx, gy, d) = (0.05 / 3.0, 0.1 / 3.0, 0.06);
    let dd = |p: f64| gx * p.cos() - gy * p.sin() - d * (2.0 * p).cos();
    let (mut lo, mut hi) = (0.8, 1.0);
    assert!(dd(lo) < 0.0 && dd(hi) > 0.0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if dd(mid) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let psi = 0.5 * (lo + hi);
    let (a, b) = (d * psi.cos(), d * psi.sin());
    let e = Vector2::new(a, -b) / d;
    let q = Vector2::new(0.0, b);
    let gq = Vector2::new(gx, gy) - q;
    (psi, gq.dot(&e), gq.dot(&Vector2::new(b, a)) / d)
}

/// The §3.6 triangle between fingers (0, 0) and (0.06, 0) settles at the chord minimum,
/// which is the 53.04°, x_e 0.0217 m, y_e 0.0045 m the docs print (ERRATA 6, 24).
#[test]
fn the_ch3_triangle_settles_at_its_fence_equilibrium() {
    let (theta, xe, ye) = chord_minimum();
    assert!(
        (theta.to_degrees() - 53.04).abs() < 0.005,
        "{}",
        theta.to_degrees()
    );
    assert!(
        (xe - 0.0217).abs() < 5e-5 && (ye - 0.0045).abs() < 5e-5,
        "{xe} {ye}"
    );
    let part = Part::polygon(&[[0.0, 0.0], [0.05, 0.0], [0.0, 0.1]], 1.0).unwrap();
    let p = pusher(&part, Fingers::POINT);
    for start in [
        Pose2::new(0.03, 0.08, 20f64.to_radians()),
        Pose2::new(0.02, 0.06, 80f64.to_radians()),
    ] {
        let run = p
            .fence_push(start, &Pose2::IDENTITY, (0.06, 0.0), 0.4)
            .unwrap();
        assert!(run.complete, "{:?}", run.changes);
        let f = run.final_pose;
        eprintln!(
            "triangle from {:.0}°: θ {:.4}°, x_e {:.6}, y_e {:.6} (chord minimum {:.4}°, {xe:.6}, {ye:.6})",
            start.theta.to_degrees(),
            f.theta.to_degrees(),
            f.x,
            f.y - 0.4,
            theta.to_degrees()
        );
        assert!((f.theta - theta).abs() < 1e-7, "{}", f.theta - theta);
        assert!(
            (f.x - xe).abs() < 1e-8 && (f.y - 0.4 - ye).abs() < 1e-8,
            "{f:?}"
        );
    }
}

/// The stated accuracy: the pressure-dependent part of a push (the travel to the second
/// finger's contact after the triangle turns on the first) moves by less than 1e-6 m from the
/// default resolution (40 cells, 2 % twist change per step, 0.01 rad per step) to twice the
/// cells, one refinement and twenty times smaller steps; and pressure matters (uniform vs
/// weight on a part with a density step).
#[test]
fn resolution_converges() {
    let part = Part::polygon(&[[0.0, 0.0], [0.05, 0.0], [0.0, 0.1]], 1.0).unwrap();
    let start = Pose2::new(0.03, 0.08, 20f64.to_radians());
    let second_contact = |settings: PusherSettings| {
        let p =
            ReferencePusher::new(&part, MU, G, Fingers::POINT, Pressure::Weight, settings).unwrap();
        let run = p
            .fence_push(start, &Pose2::IDENTITY, (0.06, 0.0), 0.2)
            .unwrap();
        assert_eq!(run.changes.len(), 2, "{:?}", run.changes);
        run.changes[1].travel
    };
    let coarse = second_contact(PusherSettings::default());
    let fine = second_contact(PusherSettings {
        cells: 80,
        depth: 1,
        max_change: 1e-3,
        max_turn: 5e-4,
        ..PusherSettings::default()
    });
    eprintln!("second contact at {coarse:.9} (default) vs {fine:.9} (fine)");
    assert!((coarse - fine).abs() < 1e-6);
    // The same triangle with a density step: where its pressure sits changes the turn.
    let stepped = Part::from_json_str(
        r#"{"polygon": [[0,0],[0.05,0],[0,0.1]],
            "areal_density": {"step": {"normal": [0, 1], "offset": 0.05, "below": 1, "above": 8}}}"#,
    )
    .unwrap();
    let ends: Vec<f64> = [Pressure::Weight, Pressure::Uniform]
        .iter()
        .map(|pressure| {
            let p = ReferencePusher::new(
                &stepped,
                MU,
                G,
                Fingers::POINT,
                *pressure,
                PusherSettings::default(),
            )
            .unwrap();
            let run = p
                .fence_push(start, &Pose2::IDENTITY, (0.06, 0.0), 0.2)
                .unwrap();
            run.changes[1].travel
        })
        .collect();
    assert!((ends[0] - ends[1]).abs() > 1e-4, "{ends:?}");
}

/// A vanishing finger friction is the frictionless push; with friction the triangle still
/// ends carried by both fingers.
#[test]
fn finger_friction_is_continuous() {
    let part = Part::polygon(&[[0.0, 0.0], [0.05, 0.0], [0.0, 0.1]], 1.0).unwrap();
    let start = Pose2::new(0.03, 0.08, 20f64.to_radians());
    let push = |friction: f64| {
        pusher(
            &part,
            Fingers {
                radius: 0.0,
                friction,
            },
        )
        .fence_push(start, &Pose2::IDENTITY, (0.06, 0.0), 0.3)
        .unwrap()
    };
    let (a, b) = (push(0.0), push(1e-7));
    assert!((a.final_pose.position() - b.final_pose.position()).norm() < 1e-6);
    assert!((a.final_pose.theta - b.final_pose.theta).abs() < 1e-5);
    for mu_f in [0.1, 0.3, 1.0] {
        let run = push(mu_f);
        eprintln!("μ_f {mu_f}: θ {:.4}°", run.final_pose.theta.to_degrees());
        assert!(
            run.touching_at_end.iter().all(|t| *t),
            "μ_f {mu_f}: {:?}",
            run.changes
        );
    }
}

#[test]
fn bad_input_is_a_typed_error() {
    let part = rectangle(0.04, 0.02);
    let bad_radius = Fingers {
        radius: f64::NAN,
        friction: 0.0,
    };
    assert!(matches!(
        ReferencePusher::new(
            &part,
            MU,
            G,
            bad_radius,
            Pressure::Weight,
            PusherSettings::default()
        ),
        Err(QuasiStaticError::Outline(_))
    ));
    let coarse = PusherSettings {
        max_step: 0.1,
        ..PusherSettings::default()
    };
    assert!(matches!(
        ReferencePusher::new(&part, MU, G, Fingers::POINT, Pressure::Weight, coarse),
        Err(QuasiStaticError::Input(_))
    ));
    let p = pusher(&part, Fingers::POINT);
    for (pose, dir, d) in [
        (Pose2::new(f64::NAN, 0.0, 0.0), Vector2::y(), 0.1),
        (Pose2::IDENTITY, Vector2::new(0.0, 2.0), 0.1),
        (Pose2::IDENTITY, Vector2::y(), -1.0),
    ] {
        assert!(matches!(
            p.push(pose, &[Vector2::new(0.0, -0.1)], dir, d),
            Err(QuasiStaticError::Input(_))
        ));
    }
}
