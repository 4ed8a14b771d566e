//! The stage-3 loop on small cases: judged here by the plant it runs on (the truth), not by
//! the controller's model; the independent reference slider judges it in `tests/`.

use super::*;
use graspless_core_types::noise::PoseNoise;

/// A 6 cm × 4 cm plate of 36.45 kg/m² (a 1.35 cm aluminium plate).
fn plate() -> Part {
    Part::polygon(
        &[[-0.03, -0.02], [0.03, -0.02], [0.03, 0.02], [-0.03, 0.02]],
        36.45,
    )
    .unwrap()
}

/// μ₁ = 0.1 for x < 0.2, μ₂ = 0.12 beyond.
fn model() -> SupportModel {
    SupportModel::with_friction(0.1)
        .unwrap()
        .with_second_platform([[0.2, 1.0], [0.2, -1.0]], 0.12)
        .unwrap()
}

/// The release at the origin with the speed `v` along x, slightly off in y.
fn release(v: f64, vy: f64) -> PlantState {
    PlantState {
        pose: Pose2::IDENTITY,
        twist: Twist2::new(v, vy, 0.0),
    }
}

fn request<'a>(
    part: &'a Part,
    model: &'a SupportModel,
    truth: &'a SupportModel,
    rel: PlantState,
    goal: Pose2,
    seed: u64,
) -> TiltRequest<'a> {
    TiltRequest {
        part,
        model,
        truth,
        goal,
        release: rel,
        believed_velocity: rel.twist,
        sensors: SensorSettings::default(),
        seed,
    }
}

fn controller() -> TiltController {
    TiltController::new(TiltSettings::default()).unwrap()
}

/// The release speed whose level slide stops at `x` (μ₁ up to 0.2 + the footprint, μ₂ after;
/// the straddle taken as linear in the share).
fn nominal_speed(x: f64, mu1: f64, mu2: f64) -> f64 {
    let g = graspless_geometry::support::DEFAULT_GRAVITY;
    // Work per unit mass: μ₁ g up to the line, the mean over the 6 cm straddle, μ₂ g after.
    let (a, b) = (0.2 - 0.03, 0.2 + 0.03);
    let w = g * (mu1 * a + 0.5 * (mu1 + mu2) * (b - a) + mu2 * (x - b));
    (2.0 * w).sqrt()
}

#[test]
fn a_nominal_run_lands() {
    let (part, m) = (plate(), model());
    let goal = Pose2::new(0.4, 0.0, 0.0);
    let rel = release(nominal_speed(0.4, 0.1, 0.12), 0.0);
    let run = controller()
        .run(&request(&part, &m, &m, rel, goal, 1), true)
        .unwrap();
    assert_eq!(run.status, TiltStatus::Reached, "{:?}", run.final_pose);
    // 1 mm is the transfer's tolerance; the law steers the noise of the camera only here.
    assert!(run.position_error < 0.5e-3, "{}", run.position_error);
    assert!(run.entry.is_some());
}

#[test]
fn a_run_with_the_friction_off_lands() {
    let (part, m) = (plate(), model());
    let goal = Pose2::new(0.4, 0.02, 0.0);
    // The release is planned on the nominal μ's, 2 cm to the side; the truth is 10 % off on
    // each platform, both ways: open loop these stop 1–3 cm away. Default actuators
    // (10 rad/s²); at 2 rad/s² the corner (μ₁ + 10 %, μ₂ − 10 %) stops 9.6 mm past the goal
    // (the braking tilt arrives too late on this 0.9 s slide).
    assert_eq!(TiltLimits::default().max_tilt_accel, MAX_TILT_ACCEL);
    let fast = TiltController::new(TiltSettings::default()).unwrap();
    let rel = release(nominal_speed(0.4, 0.1, 0.12), 0.0);
    for (k, (f1, f2)) in [(1.1, 1.1), (0.9, 0.9), (1.1, 0.9), (0.9, 1.1)]
        .into_iter()
        .enumerate()
    {
        let truth = m
            .with_mu(0.1 * f1)
            .unwrap()
            .with_second_mu(0.12 * f2)
            .unwrap();
        let run = fast
            .run(&request(&part, &m, &truth, rel, goal, 10 + k as u64), true)
            .unwrap();
        assert_eq!(
            run.status,
            TiltStatus::Reached,
            "{f1} {f2}: {:?}",
            run.final_pose
        );
        // The estimate of μ₂ moved towards the truth.
        let mu = run.identification.mu;
        assert!((mu - 0.12 * f2).abs() < (0.12 - 0.12 * f2).abs() + 3.0 * run.identification.sigma);
    }
}

#[test]
fn the_limits_hold_at_every_tick() {
    let (part, m) = (plate(), model());
    let settings = TiltSettings {
        limits: TiltLimits {
            max_tilt: 0.03,
            max_tilt_rate: 0.1,
            max_tilt_accel: 1.0,
        },
        ..TiltSettings::default()
    };
    let truth = m.with_mu(0.09).unwrap().with_second_mu(0.132).unwrap();
    let rel = release(nominal_speed(0.4, 0.1, 0.12), 0.01);
    let run = TiltController::new(settings)
        .unwrap()
        .run(
            &request(&part, &m, &truth, rel, Pose2::new(0.4, 0.0, 0.0), 3),
            true,
        )
        .unwrap();
    let h = 1.0 / SensorSettings::default().camera_rate;
    assert!(run.samples.len() > 10);
    let rate = |a: Tilt, b: Tilt| [(b.alpha - a.alpha) / h, (b.beta - a.beta) / h];
    for w in run.samples.windows(2) {
        let (a, b) = (w[0].tilt, w[1].tilt);
        assert!(b.magnitude() <= 0.03, "{b:?}");
        let r = rate(a, b);
        assert!(r[0].abs().max(r[1].abs()) <= 0.1, "{r:?}");
    }
    // The acceleration: the rate's change from one tick to the next (from rest at release).
    let mut tilts: Vec<Tilt> = vec![Tilt::LEVEL];
    tilts.extend(run.samples.iter().map(|s| s.tilt));
    for w in tilts.windows(3) {
        let (r0, r1) = (rate(w[0], w[1]), rate(w[1], w[2]));
        let acc = (r1[0] - r0[0]).abs().max((r1[1] - r0[1]).abs()) / h;
        assert!(acc <= 1.0 * (1.0 + 1e-6), "{acc}");
    }
    assert!(run.peak_tilt <= 0.03 && run.peak_rate <= 0.1 && run.peak_accel <= 1.0);
    assert!(run.peak_accel > 0.5, "{}", run.peak_accel);
    // The limits bind: the actuators are used.
    assert!(run.peak_tilt > 0.005, "{}", run.peak_tilt);
}

#[test]
fn bad_settings_and_requests_are_typed_errors() {
    let bad = [
        TiltSettings {
            limits: TiltLimits {
                max_tilt: 0.5,
                max_tilt_rate: 0.1,
                ..TiltLimits::default()
            },
            ..TiltSettings::default()
        },
        TiltSettings {
            limits: TiltLimits {
                max_tilt: 0.05,
                max_tilt_rate: f64::NAN,
                ..TiltLimits::default()
            },
            ..TiltSettings::default()
        },
        TiltSettings {
            limits: TiltLimits {
                max_tilt_accel: 20.0,
                ..TiltLimits::default()
            },
            ..TiltSettings::default()
        },
        TiltSettings {
            duration: 1e6,
            ..TiltSettings::default()
        },
        TiltSettings {
            pull_share: 1.0,
            ..TiltSettings::default()
        },
        TiltSettings {
            speed_sigma: -1.0,
            ..TiltSettings::default()
        },
    ];
    for s in bad {
        assert!(matches!(
            TiltController::new(s),
            Err(TransferError::Setting { .. })
        ));
    }
    let (part, m) = (plate(), model());
    let rel = release(1.0, 0.0);
    // A goal on the first platform.
    let r = controller().run(
        &request(&part, &m, &m, rel, Pose2::new(0.1, 0.0, 0.0), 0),
        false,
    );
    assert!(matches!(
        r,
        Err(TransferError::Setting {
            name: "platform2",
            ..
        })
    ));
    // No second platform.
    let one = SupportModel::with_friction(0.1).unwrap();
    let r = controller().run(
        &request(&part, &one, &one, rel, Pose2::new(0.4, 0.0, 0.0), 0),
        false,
    );
    assert!(matches!(
        r,
        Err(TransferError::Setting {
            name: "platform2",
            ..
        })
    ));
    // Too many ticks.
    let mut q = request(&part, &m, &m, rel, Pose2::new(0.4, 0.0, 0.0), 0);
    q.sensors.camera_rate = 10_000.0;
    let r = TiltController::new(TiltSettings {
        duration: 60.0,
        ..TiltSettings::default()
    })
    .unwrap()
    .run(&q, false);
    assert!(matches!(
        r,
        Err(TransferError::Setting {
            name: "stage3.duration",
            ..
        })
    ));
    // Noise-free camera runs too.
    q.sensors.camera_rate = 100.0;
    q.sensors.pose_noise = PoseNoise::NONE;
    assert!(controller().run(&q, false).is_ok());
}
