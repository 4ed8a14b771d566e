//! Virtual-fence plans executed push by push in the referee (§3.6 triangle and other parts).

use graspless_core_types::{angle::wrap_pi, Pose2};
use graspless_geometry::{FingerSpacing, Part};
use graspless_quasistatic_push::virtual_fence::{
    FencePlan, FencePlanner, FenceRequest, FenceSettings, FenceStatus, SequenceKind, SupportModel,
};

fn triangle() -> Part {
    Part::polygon(&[[0.0, 0.0], [0.05, 0.0], [0.0, 0.1]], 1.0).unwrap()
}

fn planner(part: Part, spacing: Option<FingerSpacing>) -> FencePlanner {
    let settings = FenceSettings {
        spacing,
        ..FenceSettings::default()
    };
    FencePlanner::new(part, SupportModel::new(0.3, 9.8).unwrap(), settings).unwrap()
}

/// Executes the plan in the referee; returns (position error, orientation error).
fn verify(p: &FencePlanner, plan: &FencePlan) -> (f64, f64) {
    assert_eq!(plan.status, FenceStatus::Planned);
    let run = p
        .referee()
        .execute(plan.start, &plan.spacing, &plan.pushes)
        .unwrap();
    for (k, r) in run.pushes.iter().enumerate() {
        assert!(r.complete, "push {k} is not complete: {:?}", r.events);
    }
    let f = run.final_pose;
    let g = plan.goal;
    let pe = (f.position() - g.position()).norm();
    let oe = wrap_pi(f.theta - g.theta).abs();
    let planned = plan.planned_final_pose;
    assert!((planned.position() - g.position()).norm() < 1e-9);
    assert!(wrap_pi(planned.theta - g.theta).abs() < 1e-9);
    (pe, oe)
}

#[test]
fn thesis_triangle_goals_are_reached_in_the_referee() {
    let p = planner(triangle(), Some(FingerSpacing::new(0.06, 0.0).unwrap()));
    let e = p.edge();
    eprintln!(
        "theta_o {:.3} x_e {:.4} y_e {:.4} th+ {:.2} th- {:.2} usable {:?}",
        e.theta_o().to_degrees(),
        e.pose.x,
        e.pose.y,
        e.theta_plus.to_degrees(),
        e.theta_minus.to_degrees(),
        e.usable()
    );
    eprintln!(
        "Mn(th+) {:.4} Mn(th-) {:.4}",
        e.min_push(e.usable().1),
        e.min_push(e.usable().0)
    );
    let th = 171f64.to_radians();
    for goal in [Pose2::new(-0.2, 0.25, th), Pose2::new(-0.15, 0.0, th)] {
        for (name, plan) in [
            (
                "search",
                p.plan(&FenceRequest::new(Pose2::IDENTITY, goal)).unwrap(),
            ),
            (
                "thesis",
                p.thesis_plan(&FenceRequest::new(Pose2::IDENTITY, goal))
                    .unwrap(),
            ),
        ] {
            let (pe, oe) = verify(&p, &plan);
            eprintln!(
                "{name} {:?} n_ne {} eq {:?} cost {:.4} total {:.4} pe {pe:.2e} oe {oe:.2e}",
                plan.sequence,
                plan.non_equilibrium_count(),
                plan.equilibrium_distances(),
                plan.cost,
                plan.total_push_distance
            );
            assert!(pe < 1e-3 && oe < 1e-2);
        }
    }
    let _ = SequenceKind::Ccw;
}
