//! The closed loop of chapters 5–6 judged tick by tick by the pushed-motion reference of
//! `graspless_tests::pushed_reference` (its own cell cloud, friction sum, contact wrenches,
//! stick rule and RK4; no code shared with cooperative-control's loop or the pushed plant):
//! every recorded tick — at rest or moving, with the run's own disturbance — is replayed from
//! the recorded state under the recorded contact forces and must land on the next recorded
//! state.
//!
//! The tolerance is 1 % of what the support friction does in one tick, `μ g h` in velocity
//! and `½ μ g h²` in position: a model missing the friction, half of it, or the stick rule
//! fails (`a_mutated_friction_model_fails_the_check`). Measured (1 kHz ch. 5 run): 5e-5 of
//! `μ g h`, 2.5e-4 of `½ μ g h²`; the 5 kHz disturbed ch. 6 run 5.5e-4 and 8.4e-4.

use graspless_cooperative_control::{ClosedLoopRun, ClosedLoopStatus, Scenario, Trajectory};
use graspless_core_types::{Pose2, Twist2};
use graspless_geometry::{Part, PointContact};
use graspless_tests::pushed_reference::{recorded_ticks, Agreement, PushedReferee};
use nalgebra::{Vector2, Vector3};

/// The pass/fail fraction of the friction's effect on one tick (see the module docs): 12×
/// above the worst measured agreement, 50× below what half the friction makes.
const FRACTION: f64 = 0.01;

struct Judged {
    scenario: Scenario,
    run: ClosedLoopRun,
    referee: PushedReferee,
    /// The part's radius (weighs angles in the mismatches).
    radius: f64,
    mu_g: f64,
}

/// A thesis scenario run over `duration` s (at `rate` Hz, or the design's default), with the
/// referee for its part, support and contacts.
fn scenario(name: &str, gamma: Option<f64>, duration: f64, rate: Option<f64>) -> Judged {
    let mut s = Scenario::thesis(name, gamma).unwrap();
    s.settings.duration = duration;
    s.settings.rate = rate;
    let built = s.build().unwrap();
    let model = built.closed_loop.model();
    // The referee reads the part's shape and density, μ, g and the contacts' points and
    // normals: data, no physics. The support is the part's own weight.
    assert!(model.support().pressure().is_none());
    let referee = PushedReferee::new(
        model.part(),
        model.support().mu(),
        model.support().gravity(),
        built.closed_loop.contacts(),
    );
    let mu_g = model.support().mu() * model.support().gravity();
    Judged {
        radius: Part::from_spec(&s.part).unwrap().radius(),
        run: built.run().unwrap(),
        scenario: s,
        referee,
        mu_g,
    }
}

impl Judged {
    /// The tolerances `(position, velocity)` of a tick of length `h`.
    fn tolerance(&self, h: f64) -> (f64, f64) {
        (FRACTION * 0.5 * self.mu_g * h * h, FRACTION * self.mu_g * h)
    }

    fn judge(&self, referee: &PushedReferee) -> Agreement {
        referee.agreement(recorded_ticks(&self.run), self.radius)
    }

    fn within(&self, a: &Agreement) -> bool {
        let (tp, tv) = self.tolerance(1.0 / self.run.rate);
        a.position <= tp && a.velocity <= tv
    }
}

fn at_rest(v: &Twist2) -> bool {
    v.vx == 0.0 && v.vy == 0.0 && v.omega == 0.0
}

/// Ticks that began and ended at rest in the recording.
fn recorded_rest(run: &ClosedLoopRun) -> usize {
    recorded_ticks(run)
        .iter()
        .filter(|t| at_rest(&t.velocity) && at_rest(&t.end_velocity))
        .count()
}

/// Chapter 5's three agents from rest: the law models kinetic friction only (zero at rest),
/// so the part sticks until the feedback exceeds the friction limit (about 0.7 s); those
/// ticks are refereed by the reference's own stick rule, the break-away and the tracking
/// after it by its integration.
#[test]
fn ch5_every_tick_at_rest_or_moving_agrees_with_the_reference() {
    let j = scenario("ch5-three-agent", None, 4.0, Some(1000.0));
    let a = j.judge(&j.referee);
    let (tp, tv) = j.tolerance(1e-3);
    eprintln!("ch5: {a:?}; tolerance {tp:e} m, {tv:e} m/s");
    assert_eq!(a.ticks, j.run.ticks);
    assert!(j.within(&a), "{a:?}");
    // Hundreds of ticks at rest, each one held by the reference's stick rule where the
    // recording held it, and one break-away, where the recording broke away.
    let rest = recorded_rest(&j.run);
    assert!(rest > 500, "{rest} ticks at rest");
    assert_eq!(a.stuck, rest);
    assert_eq!(a.broke_away, 1);
    assert_eq!(a.began_at_rest, rest + 1);
    // The refereed states reach the desired trajectory.
    let last = j.run.samples.last().unwrap();
    let d = j.scenario.trajectory.desired(last.t);
    assert!((last.pose.position() - d.pose.position()).norm() < 1e-3);
    assert!((last.pose.theta - d.pose.theta).abs() < 1e-3);
    assert_eq!(j.run.status, ClosedLoopStatus::Tracked);
    assert!(j.run.max_cone_violation < 1e-6);
}

/// Chapter 6's H∞ loop at 5 kHz with its 10 % friction disturbance: the run whose tracking
/// is asserted is the one refereed, with the disturbance factors it recorded.
#[test]
fn ch6_disturbed_run_agrees_with_the_reference() {
    let j = scenario("ch6-three-agent", Some(0.1), 3.0, None);
    assert!(j.run.rate >= 2000.0);
    assert_eq!(j.scenario.settings.disturbance, 0.1);
    let disturbed = j
        .run
        .samples
        .iter()
        .filter(|s| s.disturbance.norm() > 0.0)
        .count();
    assert_eq!(disturbed, j.run.ticks);
    let a = j.judge(&j.referee);
    let (tp, tv) = j.tolerance(1.0 / j.run.rate);
    eprintln!("ch6: {a:?}; tolerance {tp:e} m, {tv:e} m/s");
    assert!(j.within(&a), "{a:?}");
    // Starting at rest, kilonewtons break it away at once.
    assert_eq!((a.began_at_rest, a.broke_away), (1, 1));
    // Without the disturbance the reference misses: it is part of what is judged.
    let mut clean = j.run.clone();
    clean.samples.iter_mut().for_each(|s| s.disturbance *= 0.0);
    let c = j.referee.agreement(recorded_ticks(&clean), j.radius);
    assert!(!j.within(&c), "{c:?}");
    // Nor does a referee with half the support friction.
    let half = j.judge(&j.referee.clone().with_friction_scaled(0.5));
    assert!(!j.within(&half), "{half:?}");
    let last = j.run.samples.last().unwrap();
    let d = j.scenario.trajectory.desired(last.t);
    assert!(
        (last.pose.position() - d.pose.position()).norm() < 0.01,
        "{:?}",
        j.run.status
    );
    // The initial error (1, −0.5, 0.2) at rest asks for kilonewtons.
    assert!(j.run.max_normal_force > 500.0);
}

/// The check can fail: referees built on a mutated model — the support friction halved or
/// zeroed, or the stick rule dropped — disagree with the recording beyond the tolerance
/// (the stick rule on the ticks at rest alone).
#[test]
fn a_mutated_friction_model_fails_the_check() {
    let j = scenario("ch5-three-agent", None, 1.0, Some(1000.0));
    let good = j.judge(&j.referee);
    assert!(j.within(&good), "{good:?}");
    let (tp, tv) = j.tolerance(1e-3);
    for factor in [0.5, 0.0] {
        let m = j.judge(&j.referee.clone().with_friction_scaled(factor));
        eprintln!("friction × {factor}: {m:?}");
        assert!(!j.within(&m), "{m:?}");
        assert!(
            m.velocity > 10.0 * tv && m.rest_velocity > 10.0 * tv,
            "{m:?}"
        );
        // Half the friction limit no longer holds the part where the recording stuck.
        assert!(m.stuck < good.stuck, "{m:?}");
    }
    let m = j.judge(&j.referee.clone().without_stick());
    eprintln!("no stick rule: {m:?}");
    assert!(m.rest_velocity > tv && m.rest_position > tp, "{m:?}");
}

/// A 4 cm disk (ρ = 50 kg/m²) on μ = 0.4, pushed at (−R, 0) along +x and by a tangential
/// couple at (±R, 0): the referee's own closed forms.
fn disk_referee() -> (PushedReferee, f64, f64) {
    let r = 0.04;
    let part = Part::from_json_str(r#"{"disk": {"radius": 0.04}, "areal_density": 50}"#).unwrap();
    let contacts = [
        PointContact::new(Vector2::new(-r, 0.0), Vector2::new(1.0, 0.0), 0.5).unwrap(),
        PointContact::new(Vector2::new(r, 0.0), Vector2::new(-1.0, 0.0), 0.5).unwrap(),
    ];
    let referee = PushedReferee::new(&part, 0.4, 9.8, &contacts);
    (referee, part.mass(), r)
}

/// The referee against closed forms on a disk: a push through the centre of mass sticks
/// below `μ m g` and above it accelerates at `F/m − μ g` with no spin (to 1e-9 relative: the
/// cloud's translation friction is exact); a pure couple sticks below the disk's friction
/// torque `(2/3) μ m g R` and above it spins up without translating; a free slide of pure
/// translation stops after `v²/(2 μ g)`.
#[test]
fn the_pushed_reference_meets_closed_forms() {
    let (referee, m, r) = disk_referee();
    let (m_cloud, _) = referee.mass_properties();
    assert!((m_cloud / m - 1.0).abs() < 1e-6, "{m_cloud} vs {m}");
    let mu_g = 0.4 * 9.8;
    let h = 1e-3;
    let zero = Vector3::zeros();
    let rest = (Pose2::IDENTITY, Twist2::ZERO);
    // Through the centre of mass.
    for (factor, sticks) in [(0.98, true), (1.02, false), (3.0, false)] {
        let f = factor * mu_g * m;
        let t = referee.tick(&rest.0, &rest.1, &[f, 0.0, 0.0, 0.0], &zero, h);
        if sticks {
            assert_eq!((t.pose, t.velocity), rest, "{factor}");
            assert_eq!(t.stuck_substeps, t.substeps);
        } else {
            // The referee's own mass (its cloud's; within 1e-6 of the part's).
            let a = f / m_cloud - mu_g;
            assert_eq!(t.breakaways, 1);
            assert!(
                (t.velocity.vx / (a * h) - 1.0).abs() < 1e-9,
                "{factor}: {t:?}"
            );
            assert!(
                (t.pose.x / (0.5 * a * h * h) - 1.0).abs() < 1e-9,
                "{factor}: {t:?}"
            );
            assert!(t.velocity.vy.abs() + t.velocity.omega.abs() * r < 1e-12 * a * h);
        }
    }
    // A pure couple: f_t on both contacts (tangents (0, −1) at +R and (0, 1) at −R).
    let limit = 2.0 / 3.0 * mu_g * m * r;
    for (factor, sticks) in [(0.98, true), (1.02, false)] {
        let f = factor * limit / (2.0 * r);
        let t = referee.tick(&rest.0, &rest.1, &[0.0, f, 0.0, f], &zero, h);
        if sticks {
            assert_eq!((t.pose, t.velocity), rest, "couple {factor}");
        } else {
            assert_eq!(t.breakaways, 1);
            // Clockwise (the couple's torque is −2 R f), no translation.
            assert!(t.velocity.omega < 0.0, "{t:?}");
            assert!(t.velocity.vx.hypot(t.velocity.vy) < 1e-9 * t.velocity.omega.abs() * r);
        }
    }
    // A free slide of pure translation, tick by tick until it rests.
    let (v0, mut pose, mut v) = (0.3, Pose2::IDENTITY, Twist2::new(0.3, 0.0, 0.0));
    let mut ticks = 0;
    while v != Twist2::ZERO {
        let t = referee.tick(&pose, &v, &[0.0; 4], &zero, h);
        (pose, v) = (t.pose, t.velocity);
        ticks += 1;
        assert!(ticks < 1000);
    }
    let d = v0 * v0 / (2.0 * mu_g);
    assert!(
        (pose.x / d - 1.0).abs() < 1e-9 && pose.y.abs() < 1e-12,
        "{pose:?} vs {d}"
    );
}
