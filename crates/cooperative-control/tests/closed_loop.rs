//! The closed loop's refusals and its observer hook. The loop's runs are judged tick by
//! tick — at rest (the stick rule), moving, and with the disturbance of the run whose
//! tracking is asserted — by the independent pushed-motion reference in
//! `tests/tests/closed_loop_reference.rs` (`graspless_tests::pushed_reference`), which
//! shares no code with this crate or the pushed plant.

use graspless_cooperative_control::{
    ClosedLoopRun, ControlError, Controller, Scenario, Trajectory,
};

#[test]
fn too_low_a_rate_is_refused() {
    let mut s = Scenario::thesis("ch6-three-agent", Some(0.05)).unwrap();
    s.settings.rate = Some(1000.0);
    match s.build() {
        Err(ControlError::RateTooLow {
            lowest_stable_rate, ..
        }) => {
            assert!(
                lowest_stable_rate > 1000.0 && lowest_stable_rate < 5000.0,
                "{lowest_stable_rate}"
            );
        }
        other => panic!("expected RateTooLow, got {other:?}"),
    }
}

/// Work beyond the documented ceiling (`duration × rate` ticks) is refused before any is
/// done; the thesis's heaviest run sits at the ceiling.
#[test]
fn ticks_beyond_the_ceiling_are_refused() {
    use graspless_cooperative_control::{TickRule, MAX_TICKS};
    for rate in [1e9, 1e5, 10_000.0 * (1.0 + 1e-9)] {
        match TickRule::new(10.0, rate) {
            Err(ControlError::TooMuchWork { asked, limit, .. }) => {
                assert_eq!(limit, MAX_TICKS);
                assert!(asked > MAX_TICKS as f64, "{asked}");
            }
            other => panic!("rate {rate}: expected TooMuchWork, got {other:?}"),
        }
    }
    assert_eq!(TickRule::new(10.0, 10_000.0).unwrap().ticks, MAX_TICKS);
    let mut s = Scenario::thesis("ch5-two-agent", None).unwrap();
    s.settings.rate = Some(1e9);
    assert!(matches!(s.build(), Err(ControlError::TooMuchWork { .. })));
    let s = Scenario::thesis("ch6-two-agent", None).unwrap();
    let ticks = s.build().unwrap().closed_loop.tick_rule().ticks;
    assert_eq!(ticks, MAX_TICKS);
}

/// A scenario file's errors name the file and its kind.
#[test]
fn scenario_file_errors_name_the_file() {
    let missing = std::env::temp_dir().join("graspless-no-such-scenario.json");
    match Scenario::from_file(&missing) {
        Err(ControlError::Scenario(m)) => assert!(
            m.starts_with(&format!(
                "cannot read scenario file {}: ",
                missing.display()
            )),
            "{m}"
        ),
        other => panic!("{other:?}"),
    }
    let typo = std::env::temp_dir().join(format!(
        "graspless-scenario-typo-{}.json",
        std::process::id()
    ));
    std::fs::write(&typo, r#"{"nme": "x"}"#).unwrap();
    let e = Scenario::from_file(&typo);
    std::fs::remove_file(&typo).unwrap();
    match e {
        Err(ControlError::Scenario(m)) => {
            assert!(
                m.starts_with(&format!("scenario file {}: ", typo.display())),
                "{m}"
            );
            assert!(m.contains("unknown field `nme`"), "{m}");
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn unknown_scenario_and_bad_gains_are_typed() {
    assert!(matches!(
        Scenario::thesis("ch7", None),
        Err(ControlError::Scenario(_))
    ));
    let mut s = Scenario::thesis("ch5-two-agent", None).unwrap();
    s.controller = Controller::Backstepping {
        lambda1: -1.0,
        lambda2: 1.0,
    };
    assert!(matches!(
        s.build(),
        Err(ControlError::InvalidSetting { .. })
    ));
    s.controller = Controller::Backstepping {
        lambda1: 1.0,
        lambda2: f64::NAN,
    };
    assert!(matches!(
        s.build(),
        Err(ControlError::InvalidSetting { .. })
    ));
    let mut s = Scenario::thesis("ch5-two-agent", None).unwrap();
    s.contacts[0].point = nalgebra::Vector2::new(1.0, 1.0);
    assert!(matches!(s.build(), Err(ControlError::Geometry(_))));
}

/// The observer hook (issue 17) sees every tick once, in order, with the state the law
/// measured (the recorded one), the forces held and their net body wrench; observing does not
/// change the run.
#[test]
fn the_observer_sees_every_tick() {
    let mut s = Scenario::thesis("ch5-two-agent", None).unwrap();
    s.settings.duration = 0.5;
    s.settings.rate = Some(200.0);
    let built = s.build().unwrap();
    let cl = &built.closed_loop;
    let plain = built.run().unwrap();
    let mut seen = Vec::new();
    let observed = cl
        .run_observed(cl.model(), &built.trajectory, built.initial, &mut |o| {
            let net = o.contacts.iter().enumerate().fold(
                graspless_core_types::Wrench2::ZERO,
                |acc, (i, c)| {
                    let (f_n, f_t) = o.forces.agent(i);
                    acc + c.wrench(f_n, f_t)
                },
            );
            assert!((net - o.body_wrench).force().norm() < 1e-15);
            assert_eq!(o.desired, &built.trajectory.desired(o.t));
            seen.push((o.k, o.t, o.h, *o.state));
            None
        })
        .unwrap();
    assert_eq!(observed, plain);
    assert_eq!(seen.len(), plain.ticks);
    for (i, (k, t, h, state)) in seen.iter().enumerate() {
        assert_eq!(*k, i);
        assert!((t - i as f64 / 200.0).abs() < 1e-12 && *h > 0.0);
        assert_eq!(state.pose, plain.samples[i].pose);
        assert_eq!(state.twist, plain.samples[i].velocity);
    }
}

/// The observer may hand the law a support for its model plant (issue 17's certainty
/// equivalence): handing back the model's own support changes nothing; on a truth 20 % off,
/// handing the true support from the first tick on makes the feed-forward cancel the true
/// friction, so the part tracks the trajectory closer than with the nominal model.
#[test]
fn the_observer_can_replace_the_laws_support() {
    use graspless_cooperative_control::PushedPlant;
    let mut s = Scenario::thesis("ch5-three-agent", None).unwrap();
    s.settings.duration = 2.0;
    s.settings.rate = Some(1000.0);
    let built = s.build().unwrap();
    let cl = &built.closed_loop;
    let model = cl.model();
    let same = cl
        .run_observed(model, &built.trajectory, built.initial, &mut |_| {
            Some(model.support().clone())
        })
        .unwrap();
    assert_eq!(same, built.run().unwrap());
    let off = model.support().with_mu(1.2 * model.support().mu()).unwrap();
    let truth = PushedPlant::new(model.part().clone(), off.clone(), *model.settings()).unwrap();
    let lag = |run: &ClosedLoopRun| {
        run.samples
            .iter()
            .map(|x| x.pose.distance(&built.trajectory.desired(x.t).pose))
            .sum::<f64>()
            / run.samples.len() as f64
    };
    let nominal = cl.run_on(&truth, &built.trajectory, built.initial).unwrap();
    let mut calls = 0;
    let informed = cl
        .run_observed(&truth, &built.trajectory, built.initial, &mut |_| {
            calls += 1;
            (calls == 1).then(|| off.clone())
        })
        .unwrap();
    assert!(
        lag(&informed) < 0.8 * lag(&nominal),
        "{} {}",
        lag(&informed),
        lag(&nominal)
    );
}
