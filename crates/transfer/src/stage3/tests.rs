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
        first_mu_sigma: None,
    }
}

fn controller() -> TiltController {
    TiltController::new(TiltSettings::default()).unwrap()
}

/// The release speed whose level slide stops at `x` (μ₁ up to 0.2 + the footprint, μ₂ after;
/// the straddle taken as linear in the share).
/// The four corners (f₁, f₂, support) of μ₁ = 0.1 f₁, μ₂ = 0.12 f₂ (f ∈ {0.9, 1.1}) on
/// `m`'s two platforms.
fn corners(m: &SupportModel) -> Vec<(f64, f64, SupportModel)> {
    [(1.1, 1.1), (0.9, 0.9), (1.1, 0.9), (0.9, 1.1)]
        .into_iter()
        .map(|(f1, f2)| {
            let s = m
                .with_mu(0.1 * f1)
                .unwrap()
                .with_second_mu(0.12 * f2)
                .unwrap();
            (f1, f2, s)
        })
        .collect()
}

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
    for (k, (f1, f2, truth)) in corners(&m).into_iter().enumerate() {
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
    // A negative or non-finite σ of μ₁.
    for sigma in [-0.01, f64::NAN, f64::INFINITY] {
        let q = TiltRequest {
            first_mu_sigma: Some(sigma),
            ..request(&part, &m, &m, rel, Pose2::new(0.4, 0.0, 0.0), 0)
        };
        assert!(matches!(
            controller().run(&q, false),
            Err(TransferError::Setting {
                name: "first_mu_sigma",
                ..
            })
        ));
    }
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

/// Closed form of the restart: a part at rest wholly on the second platform tilted by β
/// (pull along +x) with `tan β > μ₂` breaks away and accelerates at `g (sin β − μ₂ cos β)`
/// (x = a t²/2 after the plant's opening from rest); with `tan β < μ₂` it stays put. The
/// stick test is the pushed-body plant's, the one the stage-3 truth runs after the stop.
#[test]
fn a_part_at_rest_restarts_past_the_friction_angle_and_stays_below() {
    use graspless_sliding_dynamics::SimulationSettings;
    let part = plate();
    let mu2 = 0.05;
    let support = model().with_second_mu(mu2).unwrap();
    let plant = graspless_cooperative_control::PushedPlant::new(
        part,
        support.clone(),
        SimulationSettings::default(),
    )
    .unwrap();
    let g = support.gravity();
    let rest = PlantState {
        pose: Pose2::new(0.5, 0.1, 0.3),
        twist: Twist2::ZERO,
    };
    let t = 0.5;
    let slide = |beta: f64| {
        plant
            .advance_tilted(
                &rest,
                0.0,
                t,
                |_| Tilt { alpha: 0.0, beta },
                |_, _| graspless_core_types::Wrench2::ZERO,
            )
            .unwrap()
    };
    let angle = mu2.atan();
    // Past the friction angle: the closed form (to 0.1 %; the plant opens the motion from
    // rest with a tiny speed along the break-away direction).
    let beta = angle + 0.02;
    let a = g * (beta.sin() - mu2 * beta.cos());
    let end = slide(beta);
    let dx = end.pose.x - rest.pose.x;
    assert!(
        (dx - 0.5 * a * t * t).abs() < 1e-3 * dx,
        "{dx} vs {}",
        0.5 * a * t * t
    );
    assert!(
        (end.twist.vx - a * t).abs() < 1e-3 * a * t,
        "{:?}",
        end.twist
    );
    assert!((end.pose.y - rest.pose.y).abs() < 1e-9 && (end.pose.theta - 0.3).abs() < 1e-9);
    // Below it: at rest.
    assert_eq!(slide(angle - 0.005), rest);
}

/// A tick loop that only levels the platform from `from` (at rest) at `limits`, the part at
/// rest at `at` on it: the truth's final state.
fn level_from(
    support: &SupportModel,
    at: Pose2,
    from: Tilt,
    limits: TiltLimits,
) -> graspless_cooperative_control::SampledEnd {
    use graspless_cooperative_control::{
        run_sampled, ControlError, HeldInput, PushedPlant, SampledController, TickRule,
    };
    struct Leveler {
        actuators: TiltActuators,
        limits: TiltLimits,
    }
    impl SampledController for Leveler {
        fn command(
            &mut self,
            _k: usize,
            _t: f64,
            h: f64,
            _state: &PlantState,
        ) -> Result<HeldInput, ControlError> {
            let (from, before) = (self.actuators.tilt(), self.actuators.rates());
            let to = self.actuators.step(&Tilt::LEVEL, &self.limits, h);
            let after = self.actuators.rates();
            let accel = [(after[0] - before[0]) / h, (after[1] - before[1]) / h];
            Ok(HeldInput::tilt_moving(from, to, accel))
        }
        fn after(&mut self, _k: usize, _t: f64, _h: f64, state: &PlantState) -> bool {
            let level = self.actuators.tilt().is_level() && self.actuators.rates() == [0.0; 2];
            !(level && state.twist == Twist2::ZERO)
        }
    }
    let truth = PushedPlant::new(
        plate(),
        support.clone(),
        graspless_sliding_dynamics::SimulationSettings::default(),
    )
    .unwrap();
    let rule = TickRule::new(5.0, 100.0).unwrap();
    let mut leveler = Leveler {
        actuators: TiltActuators::at_rest(from),
        limits,
    };
    run_sampled(&truth, &rule, PlantState::at_rest(at), &mut leveler).unwrap()
}

/// The leveling after the stop, bounded by the stick condition: a part at rest under a pull
/// of 0.76 μ₂ g, 0.39 m from the pivot on the side where the leveling's first acceleration
/// lightens it, breaks away when the platform is levelled at the actuators' 10 rad/s² (the
/// Euler term takes over half the weight off it; 0.15 mm seen) and stays put at the acceleration
/// `leveling_accel` allows (1.9 rad/s² here).
#[test]
fn leveling_at_the_stick_bound_keeps_the_part_where_the_full_acceleration_moves_it() {
    let support = model().with_platform_pivot([0.8, 0.5]).unwrap();
    let mu2 = support.second_platform().unwrap().mu();
    let at = Pose2::new(0.5, 0.25, 0.0);
    let tilt = Tilt {
        alpha: -0.06,
        beta: 0.068,
    };
    let part = plate();
    let pull = support.gravity_at(&part, &at, &tilt);
    let pull = (pull.fx.hypot(pull.fy)) / part.mass();
    assert!(pull < 0.8 * mu2 * support.gravity(), "{pull}");
    let full = TiltLimits::default();
    let rho = at.position() - support.second_platform().unwrap().pivot();
    let bounded = super::run::leveling_accel(
        &full,
        TiltSettings::default().level_share,
        support.gravity(),
        &tilt,
        pull,
        rho,
        mu2,
    );
    assert!(bounded > 1.0 && bounded < 3.0, "{bounded}");
    let fast = level_from(&support, at, tilt, full);
    let moved = (fast.state.pose.position() - at.position()).norm();
    eprintln!("levelled at 10 rad/s²: moved {moved:.3e} m; the bound {bounded:.3} rad/s²");
    assert!(fast.stopped && moved > 5e-5, "{moved}");
    let slow = level_from(
        &support,
        at,
        tilt,
        TiltLimits {
            max_tilt_accel: bounded,
            ..full
        },
    );
    assert!(slow.stopped);
    assert_eq!(slow.state.pose, at);
}

/// After the stop the run goes on until the platform is level and still: the nominal run
/// ends on a level platform with the part where it stopped (no restart), and its samples
/// end with the leveling.
#[test]
fn the_run_ends_with_the_platform_level_and_the_part_at_rest() {
    let (part, m) = (plate(), model());
    let goal = Pose2::new(0.4, 0.02, 0.0);
    let rel = release(nominal_speed(0.4, 0.1, 0.12), 0.0);
    let truth = m.with_mu(0.11).unwrap().with_second_mu(0.108).unwrap();
    let run = controller()
        .run(&request(&part, &m, &truth, rel, goal, 4), true)
        .unwrap();
    assert_eq!(run.status, TiltStatus::Reached, "{:?}", run.final_pose);
    let stop = run.stop.expect("it stopped");
    assert!(stop.t < run.duration, "{} {}", stop.t, run.duration);
    assert_eq!(run.restarts, 0);
    assert_eq!(run.creep, 0.0);
    assert_eq!(stop.pose, run.final_pose);
    // The platform was tilted at the stop and levelled after it.
    let at_stop = run
        .samples
        .iter()
        .find(|s| s.t >= stop.t - 1e-9)
        .expect("ticks after the stop");
    eprintln!(
        "stop at {:.3} s, tilt {:?}, levelled at {:.3} rad/s², end at {:.3} s",
        stop.t, at_stop.tilt, run.level_accel, run.duration
    );
    assert!(at_stop.tilt.magnitude() > 1e-3, "{:?}", at_stop.tilt);
    // Levelled within the actuators' limit. The stick bound acted here (8.7 rad/s²) while
    // the command jumped towards the pull's cap before the stop; with the jump gone the
    // platform stops at 41 mrad and the bound allows the actuators' 10 rad/s² (the bound
    // itself: `leveling_at_the_stick_bound_keeps_the_part_where_the_full_acceleration_moves_it`).
    assert!(run.level_accel > 0.0 && run.level_accel <= MAX_TILT_ACCEL);
    let last = run.samples.last().unwrap();
    assert!(last.tilt.magnitude() < at_stop.tilt.magnitude());
}

/// The largest change of the command (either angle, rad) from one tick to the next in the
/// last 0.1 s before the stop.
fn command_jump_before_stop(run: &TiltRun) -> f64 {
    let stop = run.stop.expect("it stopped").t;
    let steer: Vec<_> = run.samples.iter().filter(|s| s.t < stop - 1e-9).collect();
    steer
        .windows(2)
        .filter(|w| w[1].t >= stop - 0.1)
        .map(|w| {
            let (a, b) = (w[0].command, w[1].command);
            (b.alpha - a.alpha).abs().max((b.beta - a.beta).abs())
        })
        .fold(0.0, f64::max)
}

/// Issue 17 §3, the command jump before the stop: as the part stops the predicted stop's
/// sensitivity to the tilt vanishes, and the plain Gauss–Newton choice (change weight 0)
/// jumped to the pull's cap in the last ticks (a jump of tens of mrad a tick, seen here);
/// with the penalty on the change of tilt the command changes by at most a few mrad a tick
/// there (the actuators' rate limit is 2 mrad a tick), and the runs still land.
#[test]
fn the_command_does_not_jump_before_the_stop() {
    let (part, m) = (plate(), model());
    let goal = Pose2::new(0.4, 0.02, 0.0);
    let rel = release(nominal_speed(0.4, 0.1, 0.12), 0.0);
    let plain = TiltController::new(TiltSettings {
        change_weight: 0.0,
        ..TiltSettings::default()
    })
    .unwrap();
    let (mut worst, mut worst_plain) = (0.0f64, 0.0f64);
    for (k, (f1, f2, truth)) in corners(&m).into_iter().enumerate() {
        let q = request(&part, &m, &truth, rel, goal, 20 + k as u64);
        let run = controller().run(&q, true).unwrap();
        assert_eq!(run.status, TiltStatus::Reached, "{f1} {f2}");
        let jump = command_jump_before_stop(&run);
        let jump_plain = command_jump_before_stop(&plain.run(&q, true).unwrap());
        eprintln!("{f1} {f2}: largest command change in the last 0.1 s {jump:.2e} rad (plain Gauss–Newton {jump_plain:.2e})");
        worst = worst.max(jump);
        worst_plain = worst_plain.max(jump_plain);
    }
    assert!(worst < 5e-3, "{worst}");
    assert!(worst_plain > 4.0 * worst, "{worst_plain} {worst}");
}

/// The largest |μ̂₂ − μ₂| / μ₂ of `run` while the footprint straddles the line on `truth`.
fn mu2_error_straddling(run: &TiltRun, part: &Part, truth: &SupportModel) -> f64 {
    let mu2 = truth.second_platform().unwrap().mu();
    run.samples
        .iter()
        .filter(|s| {
            matches!(
                truth.footprint(part, &s.pose),
                graspless_geometry::support::Footprint::Straddling { .. }
            )
        })
        .map(|s| (s.mu - mu2).abs() / mu2)
        .fold(0.0, f64::max)
}

/// Issue 17 §3, μ₂ while the part straddles the line: with μ₁ taken as known, the friction
/// error of the cells still on the first platform is read as μ₂'s, about δ₁ (1 − f)/f for
/// the share f beyond the line. Here μ₂'s prior is right and μ₁ is 8 % above the model's
/// (the push's identification errs by that at about its p90): with μ₁ known
/// (`first_mu_sigma` 0) the estimate of μ₂ leaves the truth by several per cent while the
/// part straddles; estimated jointly (the default) by far less.
#[test]
fn the_first_platforms_friction_error_is_not_read_as_the_seconds() {
    let (part, m) = (plate(), model());
    let goal = Pose2::new(0.4, 0.0, 0.0);
    let truth = m.with_mu(0.108).unwrap();
    let rel = release(nominal_speed(0.4, 0.108, 0.12), 0.0);
    let known = TiltController::new(TiltSettings {
        first_mu_sigma: 0.0,
        ..TiltSettings::default()
    })
    .unwrap();
    let (mut joint, mut fixed) = (0.0f64, 0.0f64);
    for seed in 30..33 {
        let q = request(&part, &m, &truth, rel, goal, seed);
        let a = controller().run(&q, true).unwrap();
        let b = known.run(&q, true).unwrap();
        // The request's own σ of μ₁ (as the transfer passes its identification's) takes the
        // place of the setting's: 0 in the request is the setting 0, to the bit.
        let c = controller()
            .run(
                &TiltRequest {
                    first_mu_sigma: Some(0.0),
                    ..q
                },
                true,
            )
            .unwrap();
        assert_eq!(c.final_pose, b.final_pose);
        assert_eq!(a.status, TiltStatus::Reached);
        let (ea, eb) = (
            mu2_error_straddling(&a, &part, &truth),
            mu2_error_straddling(&b, &part, &truth),
        );
        eprintln!(
            "seed {seed}: μ₂'s largest error straddling {ea:.4} joint, {eb:.4} with μ₁ known"
        );
        joint = joint.max(ea);
        fixed = fixed.max(eb);
    }
    assert!(fixed > 0.03, "{fixed}");
    assert!(joint < 0.5 * fixed, "{joint} {fixed}");
}

/// Issue 17 §4, slow actuators (2 rad/s², a fifth of the default): the μ₂ estimate is
/// learnt on the second platform over the slide's last half second, and with the
/// certainty-equivalent law (`hedge_sigmas` 0, the law before the hedge) each early swing
/// of the estimate commands a tilt the actuators then cannot undo in time (here one of
/// the twelve runs, the four friction corners × three camera seeds, stops 1.15 mm away:
/// the corner μ₁ − 10 %, μ₂ + 10 %, seed 0; the worst of the others 0.45 mm). The hedged
/// law keeps both μ̂₂ ± 3σ̂ reachable: all land within 0.5 mm (the worst 0.39 mm; that
/// corner 0.31 mm).
#[test]
fn slow_actuators_land_with_the_hedge() {
    let (part, m) = (plate(), model());
    let slow = TiltSettings {
        limits: TiltLimits {
            max_tilt_accel: 2.0,
            ..TiltLimits::default()
        },
        ..TiltSettings::default()
    };
    let hedged = TiltController::new(slow).unwrap();
    let plain = TiltController::new(TiltSettings {
        hedge_sigmas: 0.0,
        ..slow
    })
    .unwrap();
    // A 0.35 m slide: 0.5 s on the second platform.
    let goal = Pose2::new(0.35, 0.01, 0.0);
    let rel = release(nominal_speed(0.35, 0.1, 0.12), 0.0);
    let (mut worst, mut worst_plain) = (0.0f64, 0.0f64);
    for (k, (f1, f2, truth)) in corners(&m).into_iter().enumerate() {
        for seed in 0..3u64 {
            let q = request(&part, &m, &truth, rel, goal, 40 + 4 * seed + k as u64);
            let a = hedged.run(&q, false).unwrap();
            let b = plain.run(&q, false).unwrap();
            eprintln!(
                "{f1} {f2} seed {seed}: hedged {:.3} mm, certainty-equivalent {:.3} mm",
                1e3 * a.position_error,
                1e3 * b.position_error
            );
            assert_eq!(a.status, TiltStatus::Reached, "{f1} {f2} seed {seed}");
            worst = worst.max(a.position_error);
            worst_plain = worst_plain.max(b.position_error);
        }
    }
    assert!(worst < 0.5e-3, "{worst}");
    assert!(worst_plain > 1e-3, "{worst_plain}");
}
