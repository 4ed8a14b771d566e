//! Two platforms and a tilt (Fig. 1.2, stage 3): the load of a part wholly on one platform,
//! a straddling part cut along the boundary line (each side with its own μ and normal load),
//! the in-plane pull of gravity with its torque while straddling, and typed refusals.

use graspless_core_types::{Pose2, Twist2, Wrench2};
use graspless_geometry::support::{Footprint, Tilt};
use graspless_geometry::{Part, SupportModel};
use nalgebra::Vector2;

fn square() -> Part {
    Part::polygon(
        &[[-0.03, -0.03], [0.03, -0.03], [0.03, 0.03], [-0.03, 0.03]],
        36.45,
    )
    .unwrap()
}

/// Level, μ₁ = 0.1 left of x = 0.5, μ₂ = 0.2 beyond (the line runs from (0.5, 1) to
/// (0.5, −1): the second platform is on its left, x > 0.5).
fn two() -> SupportModel {
    SupportModel::new(0.1, 9.8)
        .unwrap()
        .with_second_platform([[0.5, 1.0], [0.5, -1.0]], 0.2)
        .unwrap()
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

#[test]
fn wholly_on_one_platform() {
    let part = square();
    let s = two();
    let xi = Twist2::new(0.3, 0.1, 2.0);
    let first = s.load_at(&part, &Pose2::new(0.0, 0.0, 0.3), &xi, &Tilt::LEVEL);
    assert_eq!(first, s.load(&part, &xi));
    assert_eq!(
        s.footprint(&part, &Pose2::new(0.0, 0.0, 0.3)),
        Footprint::First
    );
    let tilt = Tilt::new(0.05, -0.03).unwrap();
    let beyond = s.load_at(&part, &Pose2::new(1.0, 0.0, 0.3), &xi, &tilt);
    let expect = SupportModel::new(0.2, 9.8).unwrap().load(&part, &xi) * tilt.normal_factor();
    assert!((beyond - expect).force().norm() < 1e-14 && close(beyond.torque, expect.torque, 1e-16));
    assert!(s.mu_at(Vector2::new(0.6, 0.0)) == 0.2 && s.mu_at(Vector2::new(0.4, 0.0)) == 0.1);
    // The pull beyond the line acts at the centre of mass.
    let g = s.gravity_at(&part, &Pose2::new(1.0, 0.0, 0.3), &tilt);
    let gt = tilt.in_plane_gravity(9.8);
    assert!(close(g.fx, part.mass() * gt.x, 1e-15) && close(g.fy, part.mass() * gt.y, 1e-15));
    assert_eq!(g.torque, 0.0);
    assert_eq!(
        s.gravity_at(&part, &Pose2::new(0.0, 0.0, 0.3), &tilt).fx,
        0.0
    );
}

#[test]
fn straddling_cells_take_their_own_platform() {
    let part = square();
    let xi = Twist2::new(0.3, 0.1, 2.0);
    // Equal μ and level: the cut is a partition of the same integral.
    let same = SupportModel::new(0.1, 9.8)
        .unwrap()
        .with_second_platform([[0.5, 1.0], [0.5, -1.0]], 0.1)
        .unwrap();
    let pose = Pose2::new(0.49, 0.01, 0.4);
    assert!(matches!(
        same.footprint(&part, &pose),
        Footprint::Straddling { .. }
    ));
    let a = same.load_at(&part, &pose, &xi, &Tilt::LEVEL);
    let b = same.load(&part, &xi);
    assert!(
        (a - b).force().norm() < 1e-12 && close(a.torque, b.torque, 1e-14),
        "{a:?} {b:?}"
    );
    // A translation straddling with the COM on the line and the square's axes along it:
    // half the part on each side, force (μ₁ + μ₂)/2 m g, torque from the μ jump.
    let s = two();
    let t = Twist2::new(0.0, 0.2, 0.0);
    let w = s.load_at(&part, &Pose2::new(0.5, 0.0, 0.0), &t, &Tilt::LEVEL);
    let m = part.mass();
    assert!(close(w.fy, -0.15 * m * 9.8, 1e-12), "{w:?}");
    assert!(close(w.fx, 0.0, 1e-14));
    // Each half's friction −μ_i m/2 g ŷ acts at x = ∓ 0.015: T = Σ x_i f_y,i.
    let expect = (-0.015) * (-0.1 * 0.5 * m * 9.8) + 0.015 * (-0.2 * 0.5 * m * 9.8);
    assert!(close(w.torque, expect, 1e-13), "{} {expect}", w.torque);
    // The pull of a tilt acts on the half beyond the line only, at its centroid.
    let tilt = Tilt::new(0.0, 0.05).unwrap();
    let g = s.gravity_at(&part, &Pose2::new(0.5, 0.0, 0.0), &tilt);
    let gt = tilt.in_plane_gravity(9.8);
    assert!(close(g.fx, 0.5 * m * gt.x, 1e-14) && g.fy.abs() < 1e-15);
    let tilt = Tilt::new(0.05, 0.0).unwrap();
    let g = s.gravity_at(&part, &Pose2::new(0.5, 0.0, 0.0), &tilt);
    let gt = tilt.in_plane_gravity(9.8);
    assert!(close(g.torque, 0.015 * 0.5 * m * gt.y, 1e-14), "{g:?}");
    // Normal load: the cells beyond the line carry cos α cos β of their weight.
    let w2 = s.load_at(&part, &Pose2::new(0.5, 0.0, 0.0), &t, &tilt);
    let expect_fy = -(0.1 + 0.2 * tilt.normal_factor()) * 0.5 * m * 9.8;
    assert!(close(w2.fy, expect_fy, 1e-12));
}

#[test]
fn the_load_splits_by_platform_and_is_linear_in_each_mu() {
    let part = square();
    let xi = Twist2::new(0.3, 0.1, 2.0);
    let s = two();
    let tilt = Tilt::new(0.02, -0.03).unwrap();
    for pose in [
        Pose2::new(0.0, 0.0, 0.3),
        Pose2::new(0.49, 0.01, 0.4),
        Pose2::new(1.0, 0.0, -0.2),
    ] {
        let [a, b] = s.platform_loads(&part, &pose, &xi, &tilt);
        let sum = s.load_at(&part, &pose, &xi, &tilt);
        assert!(
            (a + b - sum).force().norm() < 1e-15 && close(a.torque + b.torque, sum.torque, 1e-16)
        );
        // Each platform's share scales with its own μ only.
        let [a2, b2] = s
            .with_mu(0.2)
            .unwrap()
            .platform_loads(&part, &pose, &xi, &tilt);
        assert!((a * 2.0 - a2).force().norm() < 1e-14 && (b - b2).force().norm() < 1e-15);
        let [a3, b3] = s
            .with_second_mu(0.1)
            .unwrap()
            .platform_loads(&part, &pose, &xi, &tilt);
        assert!((a - a3).force().norm() < 1e-15 && (b * 0.5 - b3).force().norm() < 1e-14);
    }
    // Wholly on one platform the other's share is zero; one platform: the plain load.
    let [_, b] = s.platform_loads(&part, &Pose2::new(0.0, 0.0, 0.3), &xi, &tilt);
    assert_eq!(b, Wrench2::ZERO);
    let [a, _] = s.platform_loads(&part, &Pose2::new(1.0, 0.0, 0.3), &xi, &tilt);
    assert_eq!(a, Wrench2::ZERO);
    let one = SupportModel::new(0.1, 9.8).unwrap();
    let [a, b] = one.platform_loads(&part, &Pose2::new(1.0, 0.0, 0.3), &xi, &tilt);
    assert_eq!((a, b), (one.load(&part, &xi), Wrench2::ZERO));
}

#[test]
fn tilts_and_platforms_are_validated() {
    assert!(Tilt::new(f64::NAN, 0.0).is_err());
    assert!(Tilt::new(0.0, 2.0).is_err());
    let s = SupportModel::new(0.1, 9.8).unwrap();
    assert!(s
        .with_second_platform([[0.0, 0.0], [0.0, 0.0]], 0.1)
        .is_err());
    assert!(s
        .with_second_platform([[0.0, 0.0], [1.0, 0.0]], -0.1)
        .is_err());
    assert!(s.with_second_mu(0.2).is_err());
    let two = two();
    assert_eq!(
        two.with_second_mu(0.3)
            .unwrap()
            .second_platform()
            .unwrap()
            .mu(),
        0.3
    );
    // The serde form round-trips and validates the platform.
    let json = serde_json::to_string(&two).unwrap();
    assert!(json.contains("platform2"), "{json}");
    let back: SupportModel = serde_json::from_str(&json).unwrap();
    assert_eq!(back, two);
    let bad = r#"{"mu": 0.1, "platform2": {"boundary": [[0,0],[0,0]], "mu": 0.1}}"#;
    assert!(serde_json::from_str::<SupportModel>(bad).is_err());
    // The pull that a tilt produces is inverted by `for_pull`.
    let t = Tilt::new(0.04, -0.07).unwrap();
    let back = Tilt::for_pull(t.in_plane_gravity(9.8), 9.8).unwrap();
    assert!(close(back.alpha, t.alpha, 1e-15) && close(back.beta, t.beta, 1e-15));
    assert!(Tilt::for_pull(Vector2::new(0.0, 20.0), 9.8).is_none());
}
