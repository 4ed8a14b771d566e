//! Issue 17, parts 1–2: identifying μ while pushing (seeded force sensors and camera) and
//! correcting the release with it. Every final pose comes from forward simulation: the
//! tracked closed loop on the true plant, then the ch. 4 simulator on the true support.

use graspless_core_types::noise::ReadingNoise;
use graspless_core_types::Pose2;
use graspless_geometry::SupportModel;
use graspless_sliding_dynamics::{PlanStatus, SlideSimulator};
use graspless_thesis_data::data_path;
use graspless_transfer::correction::{Replan, SensedDelivery, Sensing, CORRECT_AT};
use graspless_transfer::identify::MU_PRIOR;
use graspless_transfer::sensors::SensorSettings;
use graspless_transfer::tracking::PreparedTracking;
use graspless_transfer::{
    friction_of_run, monte_carlo_with, Delivered, Feedback, FeedbackRequest, LoadedTask,
    PreparedStage, ReleaseOrientation, RunMode, TrackedRelease, TransferCandidate, TransferError,
    TransferPlanner, TransferTask,
};

struct Setup {
    loaded: LoadedTask,
    candidate: TransferCandidate,
    prepared: PreparedTracking,
}

/// The example task's release at 0.3 m, start orientation (the thesis's choice).
fn setup() -> Setup {
    let loaded = TransferTask::load(data_path("tasks/rectangle_transfer.json")).unwrap();
    let r = &loaded.request;
    let planner = TransferPlanner::new(loaded.settings.clone()).unwrap();
    let candidate = planner
        .candidate(r, 0.3, ReleaseOrientation::Start)
        .unwrap()
        .unwrap();
    let stage = TrackedRelease::new(
        r.controller,
        r.pushers,
        r.support.clone(),
        loaded.settings.tracking,
    )
    .unwrap();
    let prepared = stage
        .prepare_tracking(&r.part, &candidate)
        .unwrap()
        .unwrap();
    Setup {
        loaded,
        candidate,
        prepared,
    }
}

impl Setup {
    fn track(
        &self,
        truth: &SupportModel,
        sensors: SensorSettings,
        seed: u64,
        correct: bool,
    ) -> SensedDelivery {
        self.track_with_prior(truth, sensors, seed, correct, MU_PRIOR)
    }

    fn track_with_prior(
        &self,
        truth: &SupportModel,
        sensors: SensorSettings,
        seed: u64,
        correct: bool,
        mu_prior: f64,
    ) -> SensedDelivery {
        let r = &self.loaded.request;
        let c = &self.candidate;
        let sensing = Sensing {
            sensors,
            seed,
            mu_prior,
            correction: correct.then(|| Replan {
                part: &r.part,
                nominal: &r.support,
                release: c.release_pose,
                goal: r.goal,
                planned: c.release_velocity(),
                planner: self.loaded.settings.planner,
                at: CORRECT_AT,
                warm: None,
            }),
        };
        self.prepared.track_sensed(truth, &sensing).unwrap()
    }

    /// Where the part stops on the truth after the delivered release (m from the goal).
    fn miss(&self, truth: &SupportModel, d: &Delivered) -> f64 {
        let r = &self.loaded.request;
        let (end, _) = SlideSimulator::new(&r.part, truth.clone())
            .unwrap()
            .final_pose(&d.pose, &d.velocity)
            .unwrap();
        end.distance(&r.goal)
    }
}

/// Seeded runs with the stated noise (force sensors 2 % + 0.05 N, camera 0.3 mm, 0.003 rad
/// at 100 Hz) and a vague prior (30 %), so that the data alone decide: the estimate ends
/// within three of its standard deviations of the true μ, the standard deviation shrinks to
/// under 6 % of μ, and the history holds one estimate per camera frame in time order. With
/// the default prior (≈ 5.8 %, a uniform ±10 %) the posterior is tighter than either and still
/// holds the truth within three of its standard deviations. Without noise the estimate is the
/// true μ.
#[test]
fn seeded_runs_identify_mu_within_the_stated_bound() {
    let s = setup();
    let nominal = &s.loaded.request.support;
    for k in 0..6 {
        let mu = friction_of_run(nominal.mu(), 0.1, 11, k);
        let truth = nominal.with_mu(mu).unwrap();
        let d = s.track_with_prior(&truth, SensorSettings::default(), k as u64, false, 0.3);
        assert!(d.correction.is_none());
        let id = d.identification.unwrap();
        assert!(
            (id.mu - mu).abs() <= 3.0 * id.sigma,
            "run {k}: μ {mu}, estimate {} ± {}",
            id.mu,
            id.sigma
        );
        assert!(id.sigma < 0.06 * nominal.mu(), "run {k}: σ {}", id.sigma);
        assert!(id.frames >= 40 && id.history.len() == id.frames + 1);
        assert!(id.history.windows(2).all(|w| w[1].t > w[0].t));
        let first = id.history[0];
        assert!((first.sigma - 0.3 * nominal.mu()).abs() < 1e-12 && first.mu == nominal.mu());
        assert_eq!(id.history.last().unwrap().mu, id.mu);
        let vague = id.sigma;
        // The default prior: tighter than the data alone and than the prior.
        let d = s.track(&truth, SensorSettings::default(), k as u64, false);
        let id = d.identification.unwrap();
        assert!(id.sigma < vague && id.sigma < MU_PRIOR * nominal.mu());
        assert!(
            (id.mu - mu).abs() <= 3.0 * id.sigma,
            "run {k}: {} ± {}",
            id.mu,
            id.sigma
        );
        // Noise-free sensors: the estimate is the truth.
        let ideal = s.track(&truth, SensorSettings::ideal(), k as u64, false);
        let id = ideal.identification.unwrap();
        assert!((id.mu - mu).abs() < 5e-4 * mu, "run {k}: {} vs {mu}", id.mu);
    }
    // The same seed gives the same estimate; another seed another one.
    let truth = nominal.with_mu(0.1).unwrap();
    let a = s.track(&truth, SensorSettings::default(), 3, false);
    let b = s.track(&truth, SensorSettings::default(), 3, false);
    let c = s.track(&truth, SensorSettings::default(), 4, false);
    assert_eq!(a, b);
    assert_ne!(a.identification, c.identification);
}

/// With μ 9 % off the open-loop transfer misses by over 10 mm; identifying μ (noise-free
/// sensors, so that the test judges the correction, not the noise) and re-planning the
/// release at 75 % of the push lands within 2 mm. The warm-started re-plan takes at most two
/// slides, also with the stated noise.
#[test]
fn the_corrected_release_lands_where_the_open_loop_misses() {
    let s = setup();
    let nominal = &s.loaded.request.support;
    for f in [0.91, 1.09] {
        let truth = nominal.with_mu(f * nominal.mu()).unwrap();
        let open = s.prepared.deliver(&truth).unwrap();
        let corrected = s.track(&truth, SensorSettings::ideal(), 1, true);
        let c = corrected.correction.unwrap();
        assert_eq!(c.status, PlanStatus::Converged);
        assert!(c.simulations <= 2, "{}", c.simulations);
        assert!((c.mu - truth.mu()).abs() < 1e-3 * truth.mu());
        assert!(
            (c.at - CORRECT_AT * s.candidate.trajectory.duration).abs() < 0.01,
            "{}",
            c.at
        );
        let (m_open, m_corr) = (s.miss(&truth, &open), s.miss(&truth, &corrected.delivered));
        assert!(m_open > 0.01, "{f}: open loop {m_open}");
        assert!(m_corr < 0.002, "{f}: corrected {m_corr}");
        // With the stated noise the re-plan still takes at most two slides.
        for k in 0..3 {
            let noisy = s.track(&truth, SensorSettings::default(), k, true);
            assert!(noisy.correction.unwrap().simulations <= 2);
        }
    }
}

/// The Monte Carlo in the identify mode runs every run through the sensed, corrected stage:
/// with noise-free sensors it spreads far less than open loop on the same friction draws.
#[test]
fn the_monte_carlo_with_identification_beats_open_loop_without_noise() {
    let s = setup();
    let r = &s.loaded.request;
    let mut mode = RunMode::open_loop(&r.support);
    let open = monte_carlo_with(&r.part, &s.candidate, &s.prepared, &mode, 0.1, 8, 5).unwrap();
    mode.feedback = FeedbackRequest {
        mode: Feedback::Identify,
        sensors: SensorSettings::ideal(),
        ..Default::default()
    };
    let id = monte_carlo_with(&r.part, &s.candidate, &s.prepared, &mode, 0.1, 8, 5).unwrap();
    assert_eq!(
        (open.feedback, id.feedback),
        (Feedback::None, Feedback::Identify)
    );
    for (a, b) in open.samples.iter().zip(&id.samples) {
        assert_eq!(a.friction, b.friction);
        assert!(a.identification.is_none() && b.identification.is_some());
        assert!(b.correction.is_some());
    }
    assert!(
        id.position_error.median < 0.2 * open.position_error.median,
        "{:?} {:?}",
        id.position_error,
        open.position_error
    );
    assert!((0.0..=1.0).contains(&id.share_within));
    let within = id.samples.iter().filter(|x| x.within()).count();
    assert_eq!(id.share_within, within as f64 / 8.0);
}

/// The task keys `feedback` and `sensors`: defaults, the names, and typed refusals.
#[test]
fn feedback_and_sensor_keys() {
    let loaded = TransferTask::load(data_path("tasks/rectangle_transfer.json")).unwrap();
    assert_eq!(loaded.request.feedback, FeedbackRequest::default());
    assert_eq!(loaded.request.feedback.sensors, SensorSettings::default());
    let parse = |extra: &str| -> Result<TransferTask, serde_json::Error> {
        let text = format!(
            r#"{{"part": {{"polygon": [[0,0],[0.06,0],[0.06,0.05],[0,0.05]], "areal_density": 36.45}},
                "goal": [0.5, 0.1, 0.6], "reach": 0.3, "support": {{"mu": 0.2}},
                "pushers": {{"count": 2, "friction": 0.3, "max_force": 2.0}},
                "controller": "backstepping"{extra}}}"#
        );
        serde_json::from_str(&text)
    };
    let task = |extra: &str| parse(extra).unwrap().resolve(std::path::Path::new("."));
    let l = task(
        r#", "feedback": "identify", "sensors": {"force_noise": {"relative": 0.01, "absolute": 0.0}, "camera_rate": 50}"#,
    )
    .unwrap();
    let f = l.request.feedback;
    assert_eq!(f.mode, Feedback::Identify);
    assert_eq!(f.mode.name(), "identify");
    assert_eq!(
        f.sensors.force_noise,
        ReadingNoise {
            relative: 0.01,
            absolute: 0.0
        }
    );
    assert_eq!(f.sensors.camera_rate, 50.0);
    assert_eq!(f.sensors.pose_noise, SensorSettings::default().pose_noise);
    assert!(parse(r#", "feedback": "tilt""#).is_err());
    assert!(parse(r#", "sensors": {"camera": 1}"#).is_err());
    assert!(matches!(
        task(r#", "sensors": {"camera_rate": 0}"#),
        Err(TransferError::Setting {
            name: "sensors.camera_rate",
            ..
        })
    ));
    assert!(matches!(
        task(r#", "sensors": {"camera_rate": 1e9}"#),
        Err(TransferError::TooMuchWork {
            what: "sensors.camera_rate",
            ..
        })
    ));
    assert!(matches!(
        task(r#", "sensors": {"pose_noise": {"position": -1, "orientation": 0}}"#),
        Err(TransferError::Quantity(_))
    ));
    // The start pose is the identification's reference: a moved camera frame starts it.
    assert_eq!(l.request.start, Pose2::IDENTITY);
}
