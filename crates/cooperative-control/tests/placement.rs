//! The where-to-push search (§6.4): it never loses to contacts it is offered, its continuous
//! refinement only improves on the discrete search, an impossible task is a status, and bad
//! settings are typed errors.

use graspless_cooperative_control::placement::{
    choose_contacts, feedforward_wrenches, peak_normal_force, PlacementSettings, PlacementStatus,
    SubsetPeak,
};
use graspless_cooperative_control::thesis::{self, Edge};
use graspless_cooperative_control::{ControlError, PointContact, PushedPlant};
use graspless_sliding_dynamics::SimulationSettings;
use nalgebra::Vector2;

fn model() -> PushedPlant {
    PushedPlant::new(
        thesis::triangle().unwrap(),
        thesis::support().unwrap(),
        SimulationSettings::default(),
    )
    .unwrap()
}

fn samples(k: usize) -> Vec<PointContact> {
    let part = thesis::triangle().unwrap();
    (0..k)
        .map(|i| {
            PointContact::at_parameter(&part, (i as f64 + 0.5) / k as f64, thesis::CONTACT_MU)
                .unwrap()
        })
        .collect()
}

#[test]
fn never_loses_to_the_contacts_it_is_offered_and_refines_only_downhill() {
    let model = model();
    let part = model.part().clone();
    for (traj, edges) in [
        (thesis::trajectory_translation(), vec![Edge::Ac, Edge::Bc]),
        (
            thesis::trajectory_circle(),
            vec![Edge::Ac, Edge::Bc, Edge::Ab],
        ),
    ] {
        let settings = PlacementSettings {
            agents: edges.len(),
            ..PlacementSettings::default()
        };
        let given = thesis::edge_contacts(&part, &edges).unwrap();
        let wrenches = feedforward_wrenches(&model, &traj, &settings).unwrap();
        let SubsetPeak::Feasible { peak: given_peak } =
            peak_normal_force(&given, &wrenches, part.radius(), None).unwrap()
        else {
            panic!("the thesis's contacts are feasible");
        };
        let offered: Vec<PointContact> = samples(15).into_iter().chain(given).collect();
        let p = choose_contacts(&model, &offered, &traj, &settings).unwrap();
        assert_eq!(p.status, PlacementStatus::Found);
        assert!(p.discrete_peak_normal_force <= given_peak * (1.0 + 1e-12));
        assert!(p.peak_normal_force <= p.discrete_peak_normal_force);
        assert!(p.refine_evaluations > 0);
        // The reported peak is the chosen contacts' own.
        let chosen: Vec<PointContact> = p
            .points
            .iter()
            .zip(&p.normals)
            .map(|(pt, n)| PointContact::new(*pt, *n, thesis::CONTACT_MU).unwrap())
            .collect();
        for c in &chosen {
            let (t, d) = part.boundary().nearest(c.point);
            assert!(
                d < 1e-9,
                "a chosen point is {d} m off the boundary (t = {t})"
            );
        }
        match peak_normal_force(&chosen, &wrenches, part.radius(), None).unwrap() {
            SubsetPeak::Feasible { peak } => {
                assert!(
                    (peak - p.peak_normal_force).abs() <= 1e-6 * peak,
                    "{peak} vs {p:?}"
                )
            }
            other => panic!("the chosen contacts are {other:?}"),
        }
        // Without refinement the search is the discrete one.
        let plain = choose_contacts(
            &model,
            &offered,
            &traj,
            &PlacementSettings {
                refine_subsets: 0,
                ..settings
            },
        )
        .unwrap();
        assert_eq!(plain.peak_normal_force, p.discrete_peak_normal_force);
        assert_eq!(plain.refine_evaluations, 0);
    }
}

#[test]
fn an_impossible_task_is_a_status_and_bad_settings_are_typed() {
    let model = model();
    let part = model.part().clone();
    // Three contacts on AB only (inward normal +y): they cannot pull the part up the page
    // nor push it sideways along AB beyond friction, so the circle (6.38) is out of reach.
    let ab: Vec<PointContact> = [-0.06, 0.0, 0.06]
        .iter()
        .map(|x| {
            let p = Vector2::new(*x, -part.com().y);
            let (t, _) = part.boundary().nearest(p);
            PointContact::at_parameter(&part, t, 0.1).unwrap()
        })
        .collect();
    let settings = PlacementSettings::default();
    let p = choose_contacts(&model, &ab, &thesis::trajectory_circle(), &settings).unwrap();
    assert_eq!(p.status, PlacementStatus::NoFeasibleSubset);
    assert!(p.points.is_empty() && p.peak_normal_force.is_infinite());
    for bad in [
        PlacementSettings {
            agents: 4,
            ..settings
        },
        PlacementSettings {
            samples: 0,
            ..settings
        },
        PlacementSettings {
            duration: f64::NAN,
            ..settings
        },
    ] {
        assert!(matches!(
            choose_contacts(&model, &samples(6), &thesis::trajectory_circle(), &bad),
            Err(ControlError::InvalidSetting { .. })
        ));
    }
    // Above a ceiling: too much work, not a setting error.
    for over in [
        PlacementSettings {
            refine_subsets: 1000,
            ..settings
        },
        PlacementSettings {
            refine_evaluations: usize::MAX,
            ..settings
        },
    ] {
        assert!(matches!(
            choose_contacts(&model, &samples(6), &thesis::trajectory_circle(), &over),
            Err(ControlError::TooMuchWork { .. })
        ));
    }
    assert!(matches!(
        choose_contacts(&model, &samples(2), &thesis::trajectory_circle(), &settings),
        Err(ControlError::InvalidSetting { .. })
    ));
}
