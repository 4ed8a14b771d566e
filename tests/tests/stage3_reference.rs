//! The stage-3 closed loop (issue 17, `graspless_transfer::stage3`) judged by the independent
//! tilted reference slider (`graspless_tests::reference_tilt`), not by the plant the
//! controller runs on: each run's release state and the tilt the controller actually applied
//! (its ticks' tilts, linear over each tick as the loop holds them) are replayed open loop in
//! the reference **with its platform-motion terms on** (Coriolis, centrifugal, Euler about
//! the truth's tilt axes, the rate change of each tick spread over the tick as the loop's
//! truth takes it), which must end within 10 µm and 10 µrad of the crate's final pose and
//! within the transfer's 1 mm and 0.01 rad of the goal. Runs: nominal, a goal off the
//! release line, and seeded runs with each platform's μ drawn ±10 % off the model's.
//!
//! What the plant still neglects of the platform's motion — how an actuator's rate change is
//! spread in time (the loop's truth: over the tick that follows it) — is bounded against the
//! reference with other spreads: centred on the tick, and the hw-agents platform's own 1 ms
//! ticks; the tilt axes crossing on the boundary line (the support's default pivot) and at
//! the goal.

use graspless_cooperative_control::{PlantState, PushedPlant};
use graspless_core_types::noise::GaussianNoise;
use graspless_core_types::{angle::wrap_pi, Pose2, Twist2};
use graspless_geometry::support::Tilt;
use graspless_geometry::{Part, SupportModel};
use graspless_hw_agents::backend::Backend;
use graspless_hw_agents::tilt_platform::{
    TiltLimits as PlatformLimits, TiltPlatformAgent, TiltPlatformSimulator,
};
use graspless_sliding_dynamics::SimulationSettings;
use graspless_tests::reference_tilt::{RateChange, SampledTilt, TiltedReference, TwoPlatforms};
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
        first_mu_sigma: None,
    };
    TiltController::new(settings())
        .unwrap()
        .run(&request, true)
        .unwrap()
}

/// The tilt the controller applied: its ticks' tilts (each held linear over its tick), the
/// rate change at each tick spread over it (as the loop's truth takes it).
fn applied(run: &TiltRun) -> SampledTilt {
    SampledTilt::new(
        run.samples
            .iter()
            .map(|s| (s.t, s.tilt.alpha, s.tilt.beta))
            .collect(),
    )
    .with_rate_change(RateChange::OverTheNextInterval)
}

/// Where the truth's tilt axes cross.
fn pivot(truth: &SupportModel) -> [f64; 2] {
    let p = truth.second_platform().unwrap().pivot();
    [p.x, p.y]
}

/// The independent reference of `truth`, with the platform's motion about its pivot.
fn reference(part: &Part, truth: &SupportModel) -> TiltedReference {
    still_reference(part, truth).with_platform_motion(pivot(truth))
}

/// The reference without the platform's motion (the terms the plant neglected before).
fn still_reference(part: &Part, truth: &SupportModel) -> TiltedReference {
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

fn apart(a: &Pose2, b: &Pose2) -> (f64, f64) {
    (
        (a.position() - b.position()).norm(),
        wrap_pi(a.theta - b.theta).abs(),
    )
}

/// Every run replayed in the reference with the motion terms lands where the crate's truth
/// did (10 µm, 10 µrad; 2.5 µm and 3.0 µrad seen at worst) and within 1 mm and 0.01 rad of
/// the goal. The reference without the terms ends up to 0.58 mm and 1.5 mrad from the
/// crate (asserted > 0.05 mm in some run): a plant that dropped them fails the agreement.
#[test]
fn stage3_runs_replayed_in_the_reference_land() {
    let (part, m) = (plate(), model());
    let (mut worst_dp, mut worst_dth) = (0.0f64, 0.0f64);
    let (mut neglect_dp, mut neglect_dth) = (0.0f64, 0.0f64);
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
        let end = reference(&part, &c.truth).simulate(
            &c.release.pose,
            &c.release.twist,
            r.duration,
            &tilt,
        );
        let (dp, dth) = apart(&end.final_pose, &r.final_pose);
        let (gp, gth) = apart(&end.final_pose, &c.goal);
        let still = still_reference(&part, &c.truth).simulate(
            &c.release.pose,
            &c.release.twist,
            r.duration,
            &tilt,
        );
        let (sp, sth) = apart(&still.final_pose, &r.final_pose);
        eprintln!(
            "{}: crate {:?}, reference {:?}: {dp:.2e} m {dth:.2e} rad from the crate, \
             {gp:.2e} m {gth:.2e} rad from the goal (peak tilt {:.4}, {:.2} s, normal ≥ {:.3} g; \
             without the motion terms {sp:.2e} m {sth:.2e} rad from the crate)",
            c.name, r.final_pose, end.final_pose, r.peak_tilt, r.duration, end.min_normal_share
        );
        assert!(dp < 1e-5 && dth < 1e-5, "{}: {dp} m, {dth} rad", c.name);
        assert!(end.at_rest, "{}: the reference part still moves", c.name);
        assert!(gp < 1e-3 && gth < 1e-2, "{}: {gp} m, {gth} rad", c.name);
        worst_dp = worst_dp.max(dp);
        worst_dth = worst_dth.max(dth);
        neglect_dp = neglect_dp.max(sp);
        neglect_dth = neglect_dth.max(sth);
    }
    eprintln!(
        "worst: {worst_dp:.2e} m, {worst_dth:.2e} rad; without the motion terms {neglect_dp:.2e} m, \
         {neglect_dth:.2e} rad"
    );
    assert!(
        neglect_dp > 5e-5,
        "the motion terms do not act: {neglect_dp}"
    );
}

/// The controller's tilts (one per 10 ms tick) played as set-points by the hw-agents tilt
/// platform with the controller's angle and rate limits and its acceleration limit (10 rad/s²):
/// the tilt a real platform reaches (its 1 ms ticks).
fn through_the_platform(run: &TiltRun) -> graspless_hw_agents::tilt_platform::TiltRun {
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
    platform
}

/// What the plant still neglects of the platform's motion is small at the limits (0.2 rad/s,
/// 10 rad/s²): how the actuators' rate changes are spread in time (the loop's truth spreads
/// each over the 10 ms tick after it).
///
/// 1. Through the platform: the tilt the hw-agents platform reaches from the controller's
///    tilts (its own 1 ms ticks, its lag behind the loop's tilt included) replayed open loop
///    both in the crate's plant (the platform's `motion_at`) and in the reference (rate
///    changes centred on its ticks): within 0.05 mm and 0.05 mrad of each other (8 µm and
///    19 µrad seen), while the motion terms move the reference's end by more than that
///    (0.27 mm seen; asserted > 0.05 mm) and leave at least 70 % of the weight on the
///    platform (73 % seen).
/// 2. At the loop's own 10 ms tick: the controller's applied tilt with each rate change
///    centred on its tick instead of after it, in the reference, ends within 0.1 mm and
///    0.3 mrad of the crate (58 µm and 0.13 mrad seen: the spread's timing is what is
///    left, small against the transfer's 1 mm and 10 mrad).
///
/// Pivots: the truth's default (the boundary segment's midpoint, on the line 20 cm before
/// the goal) and the goal. CI: the first run (two closed loops); with `GRASPLESS_HEAVY=1`
/// all six.
#[test]
fn what_the_plant_neglects_of_the_platform_motion_is_small() {
    let heavy = std::env::var("GRASPLESS_HEAVY").is_ok_and(|v| v == "1");
    let (part, m) = (plate(), model());
    let (mut worst_dp, mut worst_dth, mut least_normal) = (0.0f64, 0.0f64, f64::INFINITY);
    let mut terms_dp = 0.0f64;
    let all = cases();
    let count = if heavy { all.len() } else { 1 };
    let (mut tick_dp, mut tick_dth) = (0.0f64, 0.0f64);
    for c in &all[..count] {
        for at_goal in [false, true] {
            let truth = if at_goal {
                c.truth.with_platform_pivot([c.goal.x, c.goal.y]).unwrap()
            } else {
                c.truth.clone()
            };
            let case = Case {
                name: c.name.clone(),
                truth: truth.clone(),
                goal: c.goal,
                release: c.release,
                seed: c.seed,
            };
            let r = run(&part, &m, &case);
            // (1) The rate changes centred on the ticks.
            let centred = applied(&r).with_rate_change(RateChange::AroundTheSample);
            let end = reference(&part, &truth).simulate(
                &c.release.pose,
                &c.release.twist,
                r.duration,
                &centred,
            );
            let (dp1, dth1) = apart(&end.final_pose, &r.final_pose);
            // (2) Through the platform, open loop in both.
            let platform = through_the_platform(&r);
            let t = r.duration + 0.5; // the platform lags: give the slide time to end
            let plant =
                PushedPlant::new(part.clone(), truth.clone(), SimulationSettings::default())
                    .unwrap();
            let crate_end = plant
                .advance_moving(
                    &c.release,
                    0.0,
                    t,
                    |tau| platform.motion_at(tau),
                    |_, _| graspless_core_types::Wrench2::ZERO,
                )
                .unwrap();
            let samples: Vec<(f64, f64, f64)> = platform
                .samples
                .iter()
                .map(|s| (s.t, s.tilt.alpha, s.tilt.beta))
                .collect();
            let tilt = SampledTilt::new(samples);
            let moving =
                reference(&part, &truth).simulate(&c.release.pose, &c.release.twist, t, &tilt);
            let still = still_reference(&part, &truth).simulate(
                &c.release.pose,
                &c.release.twist,
                t,
                &tilt,
            );
            let (dp2, dth2) = apart(&moving.final_pose, &crate_end.pose);
            let (tp, _) = apart(&moving.final_pose, &still.final_pose);
            eprintln!(
                "{} pivot {:?}: centred rate changes {dp1:.2e} m {dth1:.2e} rad from the crate; \
                 through the platform, plant vs reference {dp2:.2e} m {dth2:.2e} rad (the motion \
                 terms move the reference by {tp:.2e} m; normal ≥ {:.4} g)",
                c.name,
                pivot(&truth),
                moving.min_normal_share
            );
            assert!(
                end.at_rest && moving.at_rest && crate_end.twist == Twist2::ZERO,
                "{}",
                c.name
            );
            tick_dp = tick_dp.max(dp1);
            tick_dth = tick_dth.max(dth1);
            worst_dp = worst_dp.max(dp2);
            worst_dth = worst_dth.max(dth2);
            least_normal = least_normal.min(moving.min_normal_share);
            terms_dp = terms_dp.max(tp);
        }
    }
    eprintln!(
        "worst through the platform: {worst_dp:.2e} m, {worst_dth:.2e} rad, normal ≥ \
         {least_normal:.4} g; the terms move the reference by up to {terms_dp:.2e} m; centred \
         rate changes at the loop's tick: {tick_dp:.2e} m, {tick_dth:.2e} rad"
    );
    assert!(
        worst_dp < 5e-5 && worst_dth < 5e-5,
        "{worst_dp} {worst_dth}"
    );
    assert!(tick_dp < 1e-4 && tick_dth < 3e-4, "{tick_dp} {tick_dth}");
    assert!(least_normal > 0.70, "{least_normal}");
    // Not vacuous: the terms act, more than what is left.
    assert!(terms_dp > 5e-5, "{terms_dp}");
}

/// The release planner's warm-started correction on two platforms (issue 17 §2: the re-plan
/// on an identified μ₁ from the tabulated warm start, `ReleasePlanner::replan`) judged by the
/// tilted reference on two level platforms, which shares no code with the planner's
/// simulator: the plate released at each re-planned velocity (μ₁ ±10 %, μ₂ held; the goal
/// asks for a turn, so the part spins across the line) stops within 10 µm and 10 µrad of the
/// goal. The reference's cloud is 256 × 256 cells: its error at the crossing (cells taken by
/// their centres) is what is left, and it shrinks with the cells — θ off by 7.8e-5, 2.9e-5,
/// 7.6e-6 and 1.7e-6 rad at 32, 64, 128 and 256 cells a side (μ₁ × 0.9), the position by
/// 1e-7 m or less.
#[test]
fn warm_started_corrections_stop_at_the_goal_in_the_reference() {
    use graspless_sliding_dynamics::{PlanRequest, PlanStatus, PlannerSettings, ReleasePlanner};
    let part = plate();
    let goal = Pose2::new(0.35, 0.03, 0.2);
    let planner = ReleasePlanner::new(&part, model(), PlannerSettings::default()).unwrap();
    let plan = planner.plan(&PlanRequest::from_origin(goal)).unwrap();
    assert_eq!(plan.status, PlanStatus::Converged, "{plan:?}");
    let (warm, _) = planner.warm_start(&Pose2::IDENTITY, &plan).unwrap();
    assert!(!warm.friction_nodes.is_empty());
    for ratio in [0.9, 1.1] {
        let mu1 = MU1 * ratio;
        let support = model().with_mu(mu1).unwrap();
        let re = ReleasePlanner::new(&part, support, PlannerSettings::default())
            .unwrap()
            .replan(&PlanRequest::from_origin(goal), &warm)
            .unwrap();
        assert_eq!(re.status, PlanStatus::Converged, "x{ratio}: {re:?}");
        assert!(re.work.total() <= 2, "x{ratio}: {:?}", re.work);
        let reference = TiltedReference::with_cloud(
            graspless_tests::cell_cloud::CellCloud::new(&part, 256, 3),
            TwoPlatforms {
                boundary: LINE,
                mu1,
                mu2: MU2,
                g: model().gravity(),
            },
            1e-3,
        );
        let run = reference.simulate(
            &Pose2::IDENTITY,
            &re.release_velocity,
            re.travel_time + 0.2,
            &|_| graspless_tests::reference_tilt::TiltState::fixed(0.0, 0.0),
        );
        assert!(run.at_rest, "x{ratio}: {run:?}");
        let (dp, dth) = (
            run.final_pose.distance(&goal),
            wrap_pi(run.final_pose.theta - goal.theta).abs(),
        );
        eprintln!("x{ratio}: reference stop {dp:.2e} m, {dth:.2e} rad from the goal");
        assert!(dp < 1e-5 && dth < 1e-5, "x{ratio}: {run:?}");
    }
}
