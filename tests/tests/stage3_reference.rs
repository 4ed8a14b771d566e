//! The stage-3 closed loop (issue 17, `graspless_transfer::stage3`) judged by the independent
//! tilted reference slider (`graspless_tests::reference_tilt`), not by the plant the
//! controller runs on: each run's release state and the tilt the controller actually applied
//! (its ticks' tilts, linear over each tick as the loop holds them) are replayed open loop in
//! the reference, which must end within 10 µm and 10 µrad of the crate's final pose (1.4 µm
//! and 1.1 µrad seen at worst) and
//! within the transfer's 1 mm and 0.01 rad of the goal. Runs: nominal, a goal off the
//! release line, and seeded runs with each platform's μ drawn ±10 % off the model's.
//!
//! The neglected terms (geometry's `support::platform`: the platform's angular velocity and
//! acceleration — Coriolis, centrifugal, Euler) are added to the reference as its option and
//! their effect on the final pose is bounded, with the tilt axes crossing at the goal and,
//! the worst lever, on the boundary line.

use graspless_cooperative_control::PlantState;
use graspless_core_types::noise::GaussianNoise;
use graspless_core_types::{angle::wrap_pi, Pose2, Twist2};
use graspless_geometry::support::Tilt;
use graspless_geometry::{Part, SupportModel};
use graspless_hw_agents::backend::Backend;
use graspless_hw_agents::tilt_platform::{
    TiltLimits as PlatformLimits, TiltPlatformAgent, TiltPlatformSimulator,
};
use graspless_tests::reference_tilt::{SampledTilt, TiltedReference, TwoPlatforms};
use graspless_transfer::sensors::SensorSettings;
use graspless_transfer::stage3::{
    TiltController, TiltRequest, TiltRun, TiltSettings, TiltStatus, MAX_TILT_ACCEL,
};

const LINE: [[f64; 2]; 2] = [[0.2, 1.0], [0.2, -1.0]]; // platform 2 is x ≥ 0.2
const MU1: f64 = 0.1;
const MU2: f64 = 0.12;

/// A 6 cm × 4 cm plate of 36.45 kg/m².
fn plate() -> Part {
    Part::polygon(
        &[[-0.03, -0.02], [0.03, -0.02], [0.03, 0.02], [-0.03, 0.02]],
        36.45,
    )
    .unwrap()
}

fn model() -> SupportModel {
    SupportModel::with_friction(MU1)
        .unwrap()
        .with_second_platform(LINE, MU2)
        .unwrap()
}

/// The release speed along x whose level slide stops near `x` (μ₁ up to the line, the mean
/// over the 6 cm straddle, μ₂ after).
fn nominal_speed(x: f64, g: f64) -> f64 {
    let (a, b) = (0.2 - 0.03, 0.2 + 0.03);
    (2.0 * g * (MU1 * a + 0.5 * (MU1 + MU2) * (b - a) + MU2 * (x - b))).sqrt()
}

struct Case {
    name: String,
    truth: SupportModel,
    goal: Pose2,
    release: PlantState,
    seed: u64,
}

fn cases() -> Vec<Case> {
    let m = model();
    let g = m.gravity();
    let straight = |vy: f64| PlantState {
        pose: Pose2::IDENTITY,
        twist: Twist2::new(nominal_speed(0.4, g), vy, 0.0),
    };
    let mut out = vec![
        Case {
            name: "nominal".into(),
            truth: m.clone(),
            goal: Pose2::new(0.4, 0.0, 0.0),
            release: straight(0.0),
            seed: 1,
        },
        Case {
            name: "goal 2 cm off the line".into(),
            truth: m.clone(),
            goal: Pose2::new(0.4, 0.02, 0.0),
            release: straight(0.0),
            seed: 2,
        },
    ];
    let mut draw = GaussianNoise::new(17);
    for seed in 0..4 {
        let (f1, f2) = (draw.uniform(0.9, 1.1), draw.uniform(0.9, 1.1));
        out.push(Case {
            name: format!("μ ×({f1:.3}, {f2:.3})"),
            truth: m
                .with_mu(MU1 * f1)
                .unwrap()
                .with_second_mu(MU2 * f2)
                .unwrap(),
            goal: Pose2::new(0.4, 0.01 * (seed as f64 - 1.5), 0.0),
            release: straight(0.01 * (seed as f64 - 1.5) * 0.3),
            seed: 100 + seed,
        });
    }
    out
}

/// The controller's settings: the default (actuators at 10 rad/s², the acceleration
/// ceiling; at 2 rad/s² some of these runs stop past the 1 mm: the braking tilt arrives
/// late; see `graspless_transfer::stage3::actuators`).
fn settings() -> TiltSettings {
    let s = TiltSettings::default();
    assert_eq!(s.limits.max_tilt_accel, MAX_TILT_ACCEL);
    s
}

fn run(part: &Part, m: &SupportModel, c: &Case) -> TiltRun {
    let request = TiltRequest {
        part,
        model: m,
        truth: &c.truth,
        goal: c.goal,
        release: c.release,
        believed_velocity: c.release.twist,
        sensors: SensorSettings::default(),
        seed: c.seed,
    };
    TiltController::new(settings())
        .unwrap()
        .run(&request, true)
        .unwrap()
}

/// The tilt the controller applied: its ticks' tilts (each held linear over its tick).
fn applied(run: &TiltRun) -> SampledTilt {
    SampledTilt::new(
        run.samples
            .iter()
            .map(|s| (s.t, s.tilt.alpha, s.tilt.beta))
            .collect(),
    )
}

fn reference(part: &Part, truth: &SupportModel) -> TiltedReference {
    TiltedReference::new(
        part,
        TwoPlatforms {
            boundary: LINE,
            mu1: truth.mu(),
            mu2: truth.second_platform().unwrap().mu(),
            g: truth.gravity(),
        },
    )
}

#[test]
fn stage3_runs_replayed_in_the_reference_land() {
    let (part, m) = (plate(), model());
    let (mut worst_dp, mut worst_dth) = (0.0f64, 0.0f64);
    for c in cases() {
        let r = run(&part, &m, &c);
        assert_eq!(
            r.status,
            TiltStatus::Reached,
            "{}: {:?}",
            c.name,
            r.final_pose
        );
        assert!(r.peak_tilt > 1e-3, "{}: the tilt was not used", c.name);
        let tilt = applied(&r);
        let reference = reference(&part, &c.truth);
        let end = reference.simulate(&c.release.pose, &c.release.twist, r.duration, &tilt);
        let dp = (end.final_pose.position() - r.final_pose.position()).norm();
        let dth = wrap_pi(end.final_pose.theta - r.final_pose.theta).abs();
        let gp = (end.final_pose.position() - c.goal.position()).norm();
        let gth = wrap_pi(end.final_pose.theta - c.goal.theta).abs();
        eprintln!(
            "{}: crate {:?}, reference {:?}: {dp:.2e} m {dth:.2e} rad from the crate, \
             {gp:.2e} m {gth:.2e} rad from the goal (peak tilt {:.4}, {:.2} s)",
            c.name, r.final_pose, end.final_pose, r.peak_tilt, r.duration
        );
        assert!(end.at_rest, "{}: the reference part still moves", c.name);
        assert!(dp < 1e-5 && dth < 1e-5, "{}: {dp} m, {dth} rad", c.name);
        assert!(gp < 1e-3 && gth < 1e-2, "{}: {gp} m, {gth} rad", c.name);
        worst_dp = worst_dp.max(dp);
        worst_dth = worst_dth.max(dth);
    }
    eprintln!("worst: {worst_dp:.2e} m, {worst_dth:.2e} rad");
}

/// The controller's tilts (one per 10 ms tick) played as set-points by the hw-agents tilt
/// platform with the controller's angle and rate limits and its acceleration limit (10 rad/s²):
/// the tilt a real platform reaches (its 1 ms ticks).
fn through_the_platform(run: &TiltRun) -> SampledTilt {
    let limits = PlatformLimits {
        actuators: TiltSettings::default().limits,
        ..PlatformLimits::default()
    };
    let setpoints: Vec<(f64, Tilt)> = run.samples.iter().map(|s| (s.t, s.tilt)).collect();
    let plan = TiltPlatformAgent::new(limits)
        .unwrap()
        .stream(&setpoints, Pose2::IDENTITY, run.final_pose)
        .unwrap();
    assert!(plan.clamped.is_empty());
    let platform = TiltPlatformSimulator::new(limits)
        .unwrap()
        .execute(&plan.stream)
        .unwrap();
    assert!(platform.max_acceleration <= limits.actuators.max_tilt_accel * (1.0 + 1e-9));
    SampledTilt::new(
        platform
            .samples
            .iter()
            .map(|s| (s.t, s.tilt.alpha, s.tilt.beta))
            .collect(),
    )
}

/// The neglected terms at the rate and acceleration limits: on the tilt the hw-agents
/// platform reaches from the controller's tilts (the default 0.2 rad/s, 10 rad/s², at its
/// 1 ms tick), adding the platform's motion (Coriolis, centrifugal, Euler) to the reference
/// leaves at least 70 % of the weight on the platform (72 % seen: the Euler term `|Ω̇||r|`
/// is 2 m/s² at 10 rad/s² and 0.2 m, briefly, while the rate changes) and moves the
/// open-loop final pose by less than 1.5 mm and 1.5 mrad (0.75 mm and 0.53 mrad seen in
/// CI's two runs and both pivots), whether the tilt axes cross at the goal or on the
/// boundary line 20 cm before it. That is **not** small against the transfer's 1 mm: open
/// loop, a few per cent of the friction over a 20 cm slide is a fraction of a millimetre;
/// the closed loop sees the motion it causes, but its model neglects the terms.
///
/// With `GRASPLESS_HEAVY=1` all six runs, and also the controller's own tilt at its 10 ms
/// tick (printed, not asserted). The platform's lag behind the loop's tilt moves the
/// open-loop end (printed).
/// CI: the first two runs.
#[test]
fn the_neglected_platform_motion_at_the_limits() {
    let heavy = std::env::var("GRASPLESS_HEAVY").is_ok_and(|v| v == "1");
    let (part, m) = (plate(), model());
    let (mut worst_dp, mut worst_dth, mut least_normal) = (0.0f64, 0.0f64, f64::INFINITY);
    let all = cases();
    let count = if heavy { all.len() } else { 2 };
    for c in &all[..count] {
        let r = run(&part, &m, c);
        let mut tilts = vec![(true, through_the_platform(&r))];
        if heavy {
            tilts.push((false, applied(&r)));
        }
        for (limited, tilt) in tilts {
            let reference = reference(&part, &c.truth);
            // The platform lags the controller's tilt: give the slide time to end.
            let t = r.duration + 0.5;
            let still = reference.simulate(&c.release.pose, &c.release.twist, t, &tilt);
            for pivot in [[c.goal.x, c.goal.y], [0.2, 0.0]] {
                let moving = reference.clone().with_platform_motion(pivot).simulate(
                    &c.release.pose,
                    &c.release.twist,
                    t,
                    &tilt,
                );
                let dp = (moving.final_pose.position() - still.final_pose.position()).norm();
                let dth = wrap_pi(moving.final_pose.theta - still.final_pose.theta).abs();
                let lag = (still.final_pose.position() - r.final_pose.position()).norm();
                eprintln!(
                    "{} ({}) pivot {pivot:?}: moved {dp:.2e} m {dth:.2e} rad, normal ≥ \
                     {:.4} g (open loop, the platform's lag alone: {lag:.2e} m)",
                    c.name,
                    if limited { "platform" } else { "as applied" },
                    moving.min_normal_share
                );
                if limited {
                    assert!(still.at_rest && moving.at_rest, "{}", c.name);
                    worst_dp = worst_dp.max(dp);
                    worst_dth = worst_dth.max(dth);
                    least_normal = least_normal.min(moving.min_normal_share);
                }
            }
        }
    }
    eprintln!(
        "worst through the platform: {worst_dp:.2e} m, {worst_dth:.2e} rad, normal ≥ {least_normal:.4} g"
    );
    assert!(
        worst_dp < 1.5e-3 && worst_dth < 1.5e-3,
        "{worst_dp} {worst_dth}"
    );
    assert!(least_normal > 0.70, "{least_normal}");
    // Not vacuous: the terms act.
    assert!(worst_dp > 1e-5, "{worst_dp}");
}
