//! Known-answer tests of the referee.

use super::*;
use crate::virtual_fence::SupportModel;
use std::f64::consts::PI;

fn triangle() -> Part {
    Part::polygon(&[[0.0, 0.0], [0.05, 0.0], [0.0, 0.1]], 1.0).unwrap()
}

fn referee(part: Part, settings: RefereeSettings) -> FenceReferee {
    FenceReferee::new(part, SupportModel::new(0.3, 9.8).unwrap(), settings).unwrap()
}

#[test]
fn triangle_turns_into_its_equilibrium() {
    let r = referee(triangle(), RefereeSettings::default());
    let sp = FingerSpacing::new(0.06, 0.0).unwrap();
    // Part in the agent frame at orientation 20°, above the fingers.
    let start = Pose2::new(0.03, 0.08, 20f64.to_radians());
    let run = r.push(start, &Pose2::IDENTITY, &sp, 0.4).unwrap();
    // A₂ touches first, the part turns CCW until A₁ touches, then settles.
    assert_eq!(run.events.len(), 2);
    assert_eq!(run.events[0].finger, Finger::A2);
    assert!(run.complete);
    let eq = graspless_geometry::contact::equilibria(&triangle(), &sp);
    let e = eq.iter().find(|e| e.contact.pose.theta > 0.5).unwrap();
    assert!((run.final_pose.theta - e.contact.pose.theta).abs() < 1e-5);
    assert!((run.final_pose.x - e.contact.width).abs() < 1e-6);
    assert!((run.final_pose.y - 0.4 - e.contact.depth).abs() < 1e-6);
    let _ = PI;
}
