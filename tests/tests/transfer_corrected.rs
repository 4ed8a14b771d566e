//! The identify + correct transfer (issue 17 §2) judged by the independent references: the
//! run whose release was re-planned on the identified μ and whose corrected tail was
//! tracked on a support whose true μ differs from the nominal.
//!
//! - **The tracked stage, tick by tick, correction included.** Every tick of the sensed run
//!   (`PreparedTracking::track_sensed_recorded`: the forces the pushers applied to the
//!   truth, before and after the re-plan switched the law's model and the commanded tail) is
//!   replayed in the pushed-motion reference (`graspless_tests::pushed_reference`) on the
//!   true μ and must land within 1 % of the support friction's effect on one tick
//!   (`μ g h`, `½ μ g h²`; the bar of `closed_loop_reference.rs`), the ticks after the
//!   correction as well as those before.
//! - **The slide.** The reference slider (`graspless_tests::reference`) slides the delivered
//!   state on the true μ: its stop agrees with the run's final pose to the reference's
//!   accuracy (`transfer_tracked::reference_tolerance`) and lies within [`GOAL_POSITION`] /
//!   [`GOAL_ANGLE`] of the goal with noise-free sensors (the crate's own claim for the
//!   correction, `crates/transfer/tests/identify.rs`), where the open loop misses by more
//!   than [`OPEN_MISS`].
//! - **Mutations fail.** A tick referee on the nominal μ (the friction the law believed
//!   before the correction), a slide on the nominal μ, and a delivery with the correction
//!   undone.

use graspless_core_types::{angle::wrap_pi, Pose2, Twist2};
use graspless_geometry::SupportModel;
use graspless_sliding_dynamics::PlanStatus;
use graspless_tests::pushed_reference::{recorded_ticks, PushedReferee};
use graspless_tests::reference::ReferenceSlider;
use graspless_thesis_data::data_path;
use graspless_transfer::correction::{Replan, SensedDelivery, Sensing, CORRECT_AT};
use graspless_transfer::identify::MU_PRIOR;
use graspless_transfer::sensors::SensorSettings;
use graspless_transfer::tracking::PreparedTracking;
use graspless_transfer::{
    execute_with, Delivered, Feedback, FeedbackRequest, LoadedTask, PreparedStage,
    ReleaseOrientation, RunMode, TrackedRelease, TransferCandidate, TransferPlanner, TransferRun,
    TransferTask,
};

/// The corrected release's bar (m): the crate's claim for noise-free sensors.
const GOAL_POSITION: f64 = 2e-3;
/// ... in orientation (rad): the transfer's 0.01 rad.
const GOAL_ANGLE: f64 = 1e-2;
/// What the open loop misses by on these supports (m; the crate's claim too).
const OPEN_MISS: f64 = 1e-2;
/// The fraction of the friction's per-tick effect a tick may miss by.
const FRACTION: f64 = 0.01;

struct Setup {
    loaded: LoadedTask,
    candidate: TransferCandidate,
    prepared: PreparedTracking,
}

/// The example task's release at 0.3 m, start orientation (the thesis's choice).
fn setup() -> Setup {
    let loaded = TransferTask::load(data_path("tasks/rectangle_transfer.json")).unwrap();
    let r = &loaded.request;
    let candidate = TransferPlanner::new(loaded.settings.clone())
        .unwrap()
        .candidate(r, 0.3, ReleaseOrientation::Start)
        .unwrap()
        .unwrap();
    let prepared = TrackedRelease::new(
        r.controller,
        r.pushers,
        r.support.clone(),
        loaded.settings.tracking,
    )
    .unwrap()
    .prepare_tracking(&r.part, &candidate)
    .unwrap()
    .unwrap();
    Setup {
        loaded,
        candidate,
        prepared,
    }
}

/// The reference slider's stop from `d` on `mu`.
fn slide(s: &Setup, mu: f64, d: &Delivered) -> Pose2 {
    let r = &s.loaded.request;
    let reference = ReferenceSlider::new(&r.part, mu, r.support.gravity());
    assert!(reference.cloud().converged);
    reference.simulate(&d.pose, &d.velocity).final_pose
}

fn miss(a: &Pose2, b: &Pose2) -> (f64, f64) {
    (
        (a.position() - b.position()).norm(),
        wrap_pi(a.theta - b.theta).abs(),
    )
}

/// One corrected run on `truth` with `sensors` seeded by `seed`, judged.
fn judge_corrected(
    s: &Setup,
    truth: &SupportModel,
    sensors: SensorSettings,
    seed: u64,
    mutations: bool,
) {
    let r = &s.loaded.request;
    let c = &s.candidate;
    let sensing = Sensing {
        sensors,
        seed,
        mu_prior: MU_PRIOR,
        correction: Some(Replan {
            part: &r.part,
            nominal: &r.support,
            release: c.release_pose,
            goal: r.goal,
            planned: c.release_velocity(),
            planner: s.loaded.settings.planner,
            at: CORRECT_AT,
            warm: None,
        }),
    };
    let (sensed, run) = s.prepared.track_sensed_recorded(truth, &sensing).unwrap();
    let correction = sensed.correction.unwrap();
    assert_eq!(correction.status, PlanStatus::Converged);
    // The run the transfer reports (same sensing, same seed) is this run.
    let mode = RunMode {
        feedback: FeedbackRequest {
            mode: Feedback::Identify,
            sensors,
            ..Default::default()
        },
        planner: s.loaded.settings.planner,
        ..RunMode::open_loop(&r.support)
    };
    let reported = execute_with(&r.part, c, &s.prepared, &mode, truth, seed, false).unwrap();
    assert_eq!(reported.delivered, sensed.delivered);
    assert_eq!(reported.correction, Some(correction));
    assert_eq!(
        (run.final_pose, run.final_velocity),
        (sensed.delivered.pose, sensed.delivered.velocity)
    );

    // The tracked stage tick by tick on the true μ, before and after the correction.
    let referee = PushedReferee::new(&r.part, truth.mu(), truth.gravity(), s.prepared.contacts());
    let mu_g = truth.mu() * truth.gravity();
    let h = 1.0 / run.rate;
    let (tp, tv) = (FRACTION * 0.5 * mu_g * h * h, FRACTION * mu_g * h);
    let ticks = recorded_ticks(&run);
    let after: Vec<_> = ticks
        .iter()
        .zip(&run.samples)
        .filter(|(_, x)| x.t >= correction.at)
        .map(|(t, _)| *t)
        .collect();
    let all = referee.agreement(ticks.iter().copied(), r.part.radius());
    let tail = referee.agreement(after.iter().copied(), r.part.radius());
    eprintln!(
        "μ {:.4} (nominal {:.4}, identified {:.4} ± {:.4}), corrected at {:.3} s: \
         all {all:?}; tail {tail:?}; tolerance {tp:.2e} m, {tv:.2e} m/s",
        truth.mu(),
        r.support.mu(),
        correction.mu,
        correction.sigma,
        correction.at
    );
    assert_eq!(all.ticks, run.ticks);
    assert!(tail.ticks > 0 && tail.ticks < all.ticks);
    assert!(all.position <= tp && all.velocity <= tv, "{all:?}");
    if !mutations {
        return judge_slide(s, truth, &sensed, &reported, sensors, false);
    }
    // Mutation: the friction the law believed before the correction.
    let nominal = PushedReferee::new(
        &r.part,
        r.support.mu(),
        truth.gravity(),
        s.prepared.contacts(),
    );
    let bad = nominal.agreement(ticks.iter().copied(), r.part.radius());
    eprintln!("  referee on the nominal μ: {bad:?}");
    assert!(bad.position > tp || bad.velocity > tv, "{bad:?}");

    judge_slide(s, truth, &sensed, &reported, sensors, true);
}

/// The slide of a corrected run `sensed` (reported as `reported`) in the reference slider.
fn judge_slide(
    s: &Setup,
    truth: &SupportModel,
    sensed: &SensedDelivery,
    reported: &TransferRun,
    sensors: SensorSettings,
    mutations: bool,
) {
    let r = &s.loaded.request;
    let c = &s.candidate;
    let correction = sensed.correction.unwrap();
    let d = &sensed.delivered;
    let end = slide(s, truth.mu(), d);
    let (tp, ta) = super::transfer_tracked::reference_tolerance(r.part.radius(), &d.pose, &end);
    let (dp, da) = miss(&end, &reported.final_pose);
    let (gp, ga) = miss(&end, &r.goal);
    eprintln!(
        "  slide: reference vs ours {dp:.2e} m (≤ {tp:.1e}), {da:.2e} rad (≤ {ta:.1e}); \
         reference vs goal {gp:.2e} m, {ga:.2e} rad"
    );
    assert!(dp <= tp && da <= ta, "{dp} m, {da} rad");
    if sensors == SensorSettings::ideal() {
        assert!(gp <= GOAL_POSITION && ga <= GOAL_ANGLE, "{gp} m, {ga} rad");
        // The open loop on the same support misses (judged by the same reference).
        let open = slide(s, truth.mu(), &s.prepared.deliver(truth).unwrap());
        let (op, _) = miss(&open, &r.goal);
        eprintln!("  open loop: reference vs goal {op:.2e} m");
        assert!(op > OPEN_MISS, "{op}");
    }
    if !mutations {
        return;
    }
    // Mutations: the slide on the nominal μ; the correction undone (the delivered velocity
    // moved back by the re-planned change).
    let (np, _) = miss(&slide(s, r.support.mu(), d), &reported.final_pose);
    assert!(np > tp, "{np}");
    let planned = c.release_velocity();
    let v = correction.velocity;
    let undone = Delivered {
        velocity: Twist2::new(
            d.velocity.vx - (v.vx - planned.vx),
            d.velocity.vy - (v.vy - planned.vy),
            d.velocity.omega - (v.omega - planned.omega),
        ),
        ..d.clone()
    };
    let (up, ua) = miss(&slide(s, truth.mu(), &undone), &reported.final_pose);
    eprintln!(
        "  mutated: slide on nominal μ {np:.2e} m; correction undone {up:.2e} m, {ua:.2e} rad"
    );
    assert!(up > tp, "{up}");
}

/// μ 9 % below the nominal with noise-free sensors (the correction judged, not the noise;
/// with the mutations), and 9 % above with the stated sensor noise (seeded);
/// `GRASPLESS_HEAVY=1` adds 9 % above noise-free (measured: as the first).
#[test]
fn the_corrected_run_agrees_with_the_references() {
    let s = setup();
    let nominal = &s.loaded.request.support;
    let truth = |f: f64| nominal.with_mu(f * nominal.mu()).unwrap();
    judge_corrected(&s, &truth(0.91), SensorSettings::ideal(), 1, true);
    judge_corrected(&s, &truth(1.09), SensorSettings::default(), 2, false);
    if std::env::var_os("GRASPLESS_HEAVY").is_some() {
        judge_corrected(&s, &truth(1.09), SensorSettings::ideal(), 1, true);
    }
}
