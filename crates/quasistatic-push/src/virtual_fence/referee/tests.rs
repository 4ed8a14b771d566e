//! Known-answer tests of the referee. (The tests use geometry's depth function to set up and
//! to compare; the referee itself never calls it.)

use super::*;
use graspless_geometry::contact::equilibria;

fn triangle() -> Part {
    Part::polygon(&[[0.0, 0.0], [0.05, 0.0], [0.0, 0.1]], 1.0).unwrap()
}

fn rectangle(w: f64, h: f64) -> Part {
    let (a, b) = (w / 2.0, h / 2.0);
    Part::polygon(&[[-a, -b], [a, -b], [a, b], [-a, b]], 1.0).unwrap()
}

fn referee(part: Part, settings: RefereeSettings) -> FenceReferee {
    FenceReferee::new(part, SupportModel::new(0.3, 9.8).unwrap(), settings).unwrap()
}

fn with(mu_f: f64, radius: f64) -> RefereeSettings {
    RefereeSettings {
        finger_friction: mu_f,
        finger_radius: radius,
        ..RefereeSettings::default()
    }
}

/// Runs the triangle from 20° and checks the monotone turn to the depth-function minimum.
#[test]
fn triangle_turns_monotonically_into_its_equilibrium() {
    let r = referee(triangle(), RefereeSettings::default());
    let sp = FingerSpacing::new(0.06, 0.0).unwrap();
    let start = Pose2::new(0.03, 0.08, 20f64.to_radians());
    let run = r.push(start, &Pose2::IDENTITY, &sp, 0.4).unwrap();
    // A₂ touches first, the part turns CCW until A₁ touches, then settles.
    assert_eq!(run.events.len(), 2);
    assert_eq!(run.events[0].finger, Finger::A2);
    assert!(run.events.iter().all(|e| e.made));
    assert!(run.complete);
    for w in run.samples.windows(2) {
        assert!(w[1].pose.theta >= w[0].pose.theta - 1e-12, "not monotone");
    }
    let eq = equilibria(&triangle(), &sp);
    let e = eq.iter().find(|e| e.contact.pose.theta > 0.5).unwrap();
    assert!((run.final_pose.theta - e.contact.pose.theta).abs() < 1e-5);
    assert!((run.final_pose.x - e.contact.width).abs() < 1e-6);
    assert!((run.final_pose.y - 0.4 - e.contact.depth).abs() < 1e-6);
    assert!(run.max_residual < 1e-9);
}

/// A symmetric part pushed through its centre translates without turning.
#[test]
fn symmetric_part_pushed_through_its_centre_translates() {
    for (mu_f, radius) in [(0.0, 0.0), (0.3, 0.0), (0.0, 0.005)] {
        let r = referee(rectangle(0.08, 0.04), with(mu_f, radius));
        let sp = FingerSpacing::new(0.04, 0.0).unwrap();
        let start = Pose2::new(0.02, 0.05, 0.0);
        let run = r.push(start, &Pose2::IDENTITY, &sp, 0.2).unwrap();
        let gap = 0.05 - 0.02 - radius.max(RefereeSettings::POINT_RADIUS);
        assert!(run.complete);
        assert!(run.final_pose.theta.abs() < 1e-12);
        assert!((run.final_pose.x - 0.02).abs() < 1e-12);
        assert!((run.final_pose.y - (0.05 + 0.2 - gap)).abs() < 1e-8);
    }
}

/// A part placed at its equilibrium stays there: pure translation with the fingers.
#[test]
fn part_at_equilibrium_stays() {
    let part = triangle();
    let sp = FingerSpacing::new(0.06, 0.0).unwrap();
    let e = equilibria(&part, &sp)[0];
    let r = referee(part, RefereeSettings::default());
    let p = e.contact.pose;
    let start = Pose2::new(p.x, p.y + 0.001, p.theta);
    let run = r.push(start, &Pose2::IDENTITY, &sp, 0.15).unwrap();
    assert!(run.complete);
    assert!((run.final_pose.theta - p.theta).abs() < 1e-6);
    assert!((run.final_pose.x - p.x).abs() < 1e-6);
    assert!((run.final_pose.y - (p.y + 0.15)).abs() < 1e-6);
}

/// One finger pushing a disk through its centre moves it straight, with or without finger
/// friction and radius.
#[test]
fn single_finger_pushes_a_disk_straight() {
    for (mu_f, radius) in [(0.0, 0.0), (0.5, 0.0), (0.0, 0.01), (0.3, 0.01)] {
        let r = referee(Part::disk(0.03, 1.0).unwrap(), with(mu_f, radius));
        // A₂ far to the right: it never meets the disk.
        let sp = FingerSpacing::new(1.0, 0.0).unwrap();
        let start = Pose2::new(0.0, 0.05, 0.0);
        let run = r.push(start, &Pose2::IDENTITY, &sp, 0.1).unwrap();
        assert_eq!(run.events.len(), 1);
        assert_eq!(run.events[0].finger, Finger::A1);
        let gap = 0.05 - 0.03 - radius.max(RefereeSettings::POINT_RADIUS);
        assert!((run.events[0].travel - gap).abs() < 1e-8);
        assert!(
            run.final_pose.x.abs() < 1e-9,
            "{mu_f} {radius}: {:?}",
            run.final_pose
        );
        assert!(run.final_pose.theta.abs() < 1e-9);
        assert!((run.final_pose.y - (0.05 + 0.1 - gap)).abs() < 1e-8);
        assert!(!run.complete); // one finger only
    }
}

/// A finger of radius r on a rectangle acts as a point finger on the rectangle grown by r
/// (its contacts at the equilibrium are on flat edges).
#[test]
fn finger_radius_grows_the_part() {
    let r_f = 0.004;
    let sp = FingerSpacing::new(0.06, 0.0).unwrap();
    let r = referee(rectangle(0.08, 0.05), with(0.0, r_f));
    let start = Pose2::new(0.03, 0.07, 0.8);
    let run = r.push(start, &Pose2::IDENTITY, &sp, 0.5).unwrap();
    assert!(run.complete);
    let grown = rectangle(0.08 + 2.0 * r_f, 0.05 + 2.0 * r_f);
    let eq = equilibria(&grown, &sp);

    let e = eq
        .iter()
        .min_by(|a, b| {
            let d = |e: &&graspless_geometry::Equilibrium| {
                graspless_core_types::angle::wrap_pi(e.contact.pose.theta - run.final_pose.theta)
                    .abs()
            };
            d(a).total_cmp(&d(b))
        })
        .unwrap();
    assert!(
        graspless_core_types::angle::wrap_pi(e.contact.pose.theta - run.final_pose.theta).abs()
            < 1e-4
    );
    assert!((e.contact.width - run.final_pose.x).abs() < 1e-5);
    // And not the point-finger equilibrium of the rectangle itself.
    let point = equilibria(&rectangle(0.08, 0.05), &sp);
    assert!(point
        .iter()
        .all(|p| (p.contact.width - run.final_pose.x).abs() > 1e-4
            || (p.contact.depth - (run.final_pose.y - 0.5)).abs() > 1e-4));
}

/// With finger friction the triangle still ends between the fingers; the forces found are in
/// the friction cones (the solver's acceptance test) and the final orientation moves off the
/// frictionless equilibrium by a bounded amount.
#[test]
fn finger_friction_moves_the_triangle_equilibrium() {
    let sp = FingerSpacing::new(0.06, 0.0).unwrap();
    let start = Pose2::new(0.03, 0.08, 20f64.to_radians());
    let mut finals = Vec::new();
    for mu_f in [0.0, 0.1, 0.3] {
        let r = referee(triangle(), with(mu_f, 0.0));
        let run = r.push(start, &Pose2::IDENTITY, &sp, 0.4).unwrap();
        assert!(run.both_touching_at_end, "μ_f = {mu_f}");
        assert!(run.max_residual < 1e-8);
        finals.push(run.final_pose.theta);
    }
    eprintln!(
        "final θ at μ_f = 0, 0.1, 0.3: {:?} deg",
        finals.iter().map(|t| t.to_degrees()).collect::<Vec<_>>()
    );
    assert!((finals[1] - finals[0]).abs() > 1e-4 || (finals[2] - finals[0]).abs() > 1e-4);
    assert!(finals.iter().all(|t| (t - finals[0]).abs() < 0.5));
}

#[test]
fn bad_input_is_refused() {
    let r = referee(triangle(), RefereeSettings::default());
    let sp = FingerSpacing::new(0.06, 0.0).unwrap();
    assert!(matches!(
        r.push(Pose2::new(f64::NAN, 0.0, 0.0), &Pose2::IDENTITY, &sp, 0.1),
        Err(FenceError::NonFinitePose { .. })
    ));
    assert!(r
        .push(Pose2::IDENTITY, &Pose2::IDENTITY, &sp, -1.0)
        .is_err());
    assert!(matches!(
        RefereeSettings {
            finger_friction: -0.1,
            ..RefereeSettings::default()
        }
        .validate(),
        Err(FenceError::InvalidSetting { .. })
    ));
}
