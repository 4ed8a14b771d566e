//! The fence thrower's swing (§4.3.2) judged by the independent pivoted-swing reference
//! (`graspless_tests::pivoted_reference`: its own cell cloud, friction sum about the pivot,
//! exact integrator and release rule; no code shared with sliding-dynamics' `PivotedPart`).
//!
//! The reference is checked against the closed forms of a disk pivoted at its centre. Then
//! every Table 4.1 throw is replayed: the torques the back end's PD loop commanded (held over
//! each servo period, as the drive holds them) drive the reference from the stream's set-up —
//! the seat it works out from the placed pose, the rotor's inertia and damping — open loop
//! from rest to release. It must follow the recorded swing, release where the run released
//! (its own rule: the fence's push along the motion turning negative after the stop) and
//! hand over the run's release pose and twist, within the tolerances stated below. A
//! reference with 10 % more friction, or without the part's parallel-axis inertia, fails.

use graspless_core_types::{angle::wrap_pi, Pose2, Twist2};
use graspless_geometry::{Part, SupportModel};
use graspless_hw_agents::backend::Backend;
use graspless_hw_agents::thrower::{
    FenceThrower, FenceThrowerAgent, PdLoop, ThrowRun, ThrowStatus, ThrowerCommand,
    ThrowerSimulator,
};
use graspless_tests::pivoted_reference::{PivotedReference, Swing};
use graspless_thesis_data::ch4 as thesis;
use std::f64::consts::FRAC_PI_2;

// The tolerances are what an error of 1e-5 in the support's friction torque (the bar the
// disk test holds the cloud's quadrature to; it reaches 5.6e-7) makes of a throw: 10 % more
// friction moves the release by up to 2e-3 m, 1.1e-2 rad, 1.1e-2 m/s and the swing by
// 4.4e-2 rad/s, so 1e-5 of it by a ten-thousandth of that. Reached on the six parts:
// 7.7e-10 m, 4.2e-9 rad, 4.1e-9 m/s at release; 4.2e-9 rad, 1.7e-8 rad/s over the swing.

/// Release-state agreement in position (m).
const RELEASE_POSITION: f64 = 2e-7;
/// ... in orientation (rad).
const RELEASE_ANGLE: f64 = 1e-6;
/// ... in the centre of mass's velocity (m/s) and spin (rad/s, counted as R Δω).
const RELEASE_SPEED: f64 = 1e-6;
/// The swing, tick by tick: rotor angle (rad).
const SWING_ANGLE: f64 = 1e-6;
/// ... and speed (rad/s).
const SWING_SPEED: f64 = 5e-6;

#[test]
fn a_disk_pivoted_at_its_centre_follows_the_closed_forms() {
    let (r, rho, mu, g) = (0.03, 10.0, 0.3, 9.8);
    let disk = Part::disk(r, rho).unwrap();
    let j = 1e-3;
    let reference = PivotedReference::new(&disk, &Pose2::IDENTITY, j, 0.0, mu, g);
    let (m, offset) = reference.mass_and_offset();
    let mass = rho * std::f64::consts::PI * r * r;
    assert!((m / mass - 1.0).abs() < 1e-8, "{m} vs {mass}");
    assert!(offset.norm() < 1e-9 * r);
    // (2/3) μ m g R and J + ½ m R².
    let tf = 2.0 / 3.0 * mu * m * g * r;
    let inertia = j + 0.5 * m * r * r;
    eprintln!(
        "disk: T_f {:.3e} relative, I {:.3e} relative, {} cells",
        reference.friction_torque() / tf - 1.0,
        reference.inertia() / inertia - 1.0,
        reference.cells()
    );
    assert!((reference.friction_torque() / tf - 1.0).abs() < 1e-5);
    assert!((reference.inertia() / inertia - 1.0).abs() < 1e-8);
    // Spin-down from 3 rad/s without torque: stops after ω I / T_f, having turned
    // ω² I / (2 T_f) (the reference's own T_f and I: this checks the integrator).
    let (tf, inertia) = (reference.friction_torque(), reference.inertia());
    let w0 = 3.0;
    let mut s = Swing {
        angle: 0.0,
        speed: w0,
    };
    let t_stop = w0 * inertia / tf;
    let h = 1e-3;
    let mut t = 0.0;
    while t < t_stop + 0.1 {
        s = reference.advance(&s, 0.0, h);
        t += h;
    }
    assert_eq!(s.speed, 0.0);
    assert!((s.angle / (w0 * w0 * inertia / (2.0 * tf)) - 1.0).abs() < 1e-12);
    // Spin-up under 3 T_f from rest: θ = ½ (2 T_f / I) t².
    let mut s = Swing {
        angle: 0.0,
        speed: 0.0,
    };
    for _ in 0..100 {
        s = reference.advance(&s, 3.0 * tf, h);
    }
    let a = 2.0 * tf / inertia;
    assert!((s.angle / (0.5 * a * 0.01) - 1.0).abs() < 1e-12);
    assert!((s.speed / (a * 0.1) - 1.0).abs() < 1e-12);
    // Below T_f it sticks; reversed, it spins the other way.
    let rest = Swing {
        angle: 0.0,
        speed: 0.0,
    };
    assert_eq!(reference.advance(&rest, 0.99 * tf, 1.0), rest);
    assert!(reference.advance(&rest, -1.01 * tf, 1.0).speed < 0.0);
    // With damping the stop comes sooner: I θ̈ = −T_f − b θ̇ stops at (I/b) ln(1 + b ω₀/T_f).
    let b = 0.01;
    let damped = PivotedReference::new(&disk, &Pose2::IDENTITY, j, b, mu, g);
    let t_stop = inertia / b * (1.0 + b * w0 / tf).ln();
    let at = |t: f64| {
        damped.advance(
            &Swing {
                angle: 0.0,
                speed: w0,
            },
            0.0,
            t,
        )
    };
    assert!(at(t_stop * (1.0 - 1e-9)).speed > 0.0);
    assert_eq!(at(t_stop * (1.0 + 1e-9)).speed, 0.0);
}

fn support() -> SupportModel {
    SupportModel::new(thesis::MU, thesis::G).unwrap()
}

/// The stream's set-up as data: the axis, the swing's start and stop angles and direction,
/// and the seat of the part on the fence (from the placed pose).
struct SetUp {
    base: Pose2,
    stop: f64,
    sigma: f64,
    seat: Pose2,
}

fn set_up(stream: &graspless_hw_agents::backend::CommandStream<ThrowerCommand>) -> SetUp {
    let (mut base, mut swing) = (None, None);
    for c in &stream.commands {
        match c.command {
            ThrowerCommand::Setup { base: b, .. } => base = Some(b),
            ThrowerCommand::Swing {
                start_angle,
                stop_angle,
                speed,
                ..
            } => swing = Some((start_angle, stop_angle, speed)),
        }
    }
    let (b, (start, stop, speed)) = (base.unwrap(), swing.unwrap());
    let fence0 = Pose2::new(b[0], b[1], start);
    SetUp {
        base: Pose2::new(b[0], b[1], 0.0),
        stop,
        sigma: speed.signum(),
        seat: fence0.inverse().compose(&stream.start),
    }
}

/// How a throw compares with the reference.
#[derive(Debug, Clone, Copy, Default)]
struct Judged {
    /// Largest mismatch of the rotor angle (rad) and speed (rad/s) at a servo tick.
    swing_angle: f64,
    swing_speed: f64,
    /// The reference's release time minus the run's (s), and the servo period.
    release_time: f64,
    period: f64,
    /// Release pose mismatch (m, rad) and twist mismatch (m/s, with the spin as R Δω).
    position: f64,
    angle: f64,
    velocity: f64,
    /// Servo ticks over which the recorded speed stopped or reversed. Both sides step
    /// exactly through a stop inside a period (the back end's `PivotedPart::advance` and the
    /// reference's own `advance` locate it in closed form), so such ticks get no allowance.
    reversals: usize,
}

impl Judged {
    fn passes(&self) -> bool {
        self.release_time.abs() <= self.period
            && self.swing_angle <= SWING_ANGLE
            && self.swing_speed <= SWING_SPEED
            && self.position <= RELEASE_POSITION
            && self.angle <= RELEASE_ANGLE
            && self.velocity <= RELEASE_SPEED
    }
}

/// Replays `run`'s torques in `reference` (see the module docs).
fn judge(reference: &PivotedReference, s: &SetUp, run: &ThrowRun, radius: f64) -> Judged {
    let samples = &run.samples;
    let mut j = Judged {
        period: samples[1].t - samples[0].t,
        ..Judged::default()
    };
    let mut state = Swing {
        angle: samples[0].angle,
        speed: 0.0,
    };
    let mut released = None;
    for (k, tick) in samples.iter().enumerate() {
        j.swing_angle = j.swing_angle.max((state.angle - tick.angle).abs());
        j.swing_speed = j.swing_speed.max((state.speed - tick.speed).abs());
        let end = samples.get(k + 1).map_or(run.release_time, |n| n.t);
        let h = end - tick.t;
        let next = reference.advance(&state, tick.torque, h);
        // The reference's own release: after the stop, moving on, the push turns negative
        // (at the tick's start, or within it as the damping changes the speed).
        let leaving =
            |q: &Swing| q.speed * s.sigma > 0.0 && reference.push(q, tick.torque, s.sigma) < 0.0;
        if released.is_none() && tick.reference == s.stop {
            if leaving(&state) {
                released = Some(tick.t);
            } else if leaving(&next) {
                let (mut lo, mut hi) = (0.0, h);
                for _ in 0..60 {
                    let mid = 0.5 * (lo + hi);
                    if leaving(&reference.advance(&state, tick.torque, mid)) {
                        hi = mid;
                    } else {
                        lo = mid;
                    }
                }
                released = Some(tick.t + hi);
            }
        }
        state = next;
    }
    j.release_time = released.map_or(f64::INFINITY, |t| t - run.release_time);
    // The release state at the run's release time.
    let fence = Pose2::new(s.base.x, s.base.y, state.angle);
    let pose = fence.compose(&s.seat);
    let r = pose.position() - s.base.position();
    let w = state.speed;
    let v = Twist2::new(-w * r.y, w * r.x, w);
    j.position = (pose.position() - run.release_pose.position()).norm();
    j.angle = wrap_pi(pose.theta - run.release_pose.theta).abs();
    let rv = run.release_velocity;
    j.velocity = (v.vx - rv.vx)
        .hypot(v.vy - rv.vy)
        .max(radius * (v.omega - rv.omega).abs());
    // Stops and reversals: a recorded speed that was moving and is at rest or turning the
    // other way one tick later.
    j.reversals = samples
        .windows(2)
        .filter(|w| w[0].speed != 0.0 && w[1].speed.signum() * w[0].speed.signum() <= 0.0)
        .count();
    j
}

/// Table 4.1's throws with θ₁ = π/2 (as in `agents_thrower.rs`), under the default PD loop
/// and encoder: the reference releases in the same servo period as the run (at the same
/// instant on all six parts) and agrees within the tolerances above; the mutated models miss
/// by 1e3–1e6 times them.
#[test]
fn thesis_swings_agree_with_the_reference() {
    let hw = FenceThrower::default();
    for name in thesis::PART_NAMES {
        let part = thesis::part(name).unwrap().unwrap();
        let goal = Pose2::from(thesis::table_4_1_row(name).unwrap().goal);
        let agent = FenceThrowerAgent::new(hw, PdLoop::default(), part.clone(), support()).unwrap();
        let plan = agent.plan(&Pose2::IDENTITY, &goal, FRAC_PI_2).unwrap();
        let run = ThrowerSimulator::new(hw, PdLoop::default(), part.clone(), support())
            .unwrap()
            .execute(&plan.stream)
            .unwrap();
        assert_eq!(run.status, ThrowStatus::Released);
        let s = set_up(&plan.stream);
        let reference = PivotedReference::new(
            &part,
            &s.seat,
            hw.inertia,
            hw.viscous,
            thesis::MU,
            thesis::G,
        );
        let j = judge(&reference, &s, &run, part.radius());
        eprintln!("{name}: {j:?}");
        assert_eq!(j.reversals, 0, "{name}");
        assert!(j.passes(), "{name}: {j:?}");
        // Mutated models fail: 10 % more friction, no parallel-axis inertia.
        for (what, bad) in [
            (
                "friction × 1.1",
                reference.clone().with_friction_scaled(1.1),
            ),
            ("no m |Oo|²", reference.clone().without_parallel_axis()),
        ] {
            let m = judge(&bad, &s, &run, part.radius());
            eprintln!("  {what}: {m:?}");
            assert!(!m.passes(), "{name}, {what}: {m:?}");
        }
    }
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(
        graspless_core_types::strategies::cases(12)
    ))]

    /// Random releases of every thesis part, either turn (as `agents_thrower.rs`'s
    /// property), under the default loop: each throw the thrower accepts is judged by the
    /// reference like the Table 4.1 throws.
    #[test]
    fn random_swings_agree_with_the_reference(
        name in proptest::sample::select(thesis::PART_NAMES.to_vec()),
        vx in 0.2f64..0.8, vy in -0.4f64..0.4,
        w in proptest::prop_oneof![2.0f64..6.0, -6.0f64..-2.0],
        theta in -3.0f64..3.0,
    ) {
        let hw = FenceThrower::default();
        let part = thesis::part(name).unwrap().unwrap();
        let agent =
            FenceThrowerAgent::new(hw, PdLoop::default(), part.clone(), support()).unwrap();
        let release = Pose2::new(0.1, -0.2, theta);
        let Ok(setup) = agent.setup(&release, &Twist2::new(vx, vy, w), FRAC_PI_2) else {
            // Refusals are `agents_thrower.rs`'s business (asserted there by kind).
            return Ok(());
        };
        let stream = agent.commands(&setup, &release).unwrap();
        let run = ThrowerSimulator::new(hw, PdLoop::default(), part.clone(), support())
            .unwrap()
            .execute(&stream)
            .unwrap();
        proptest::prop_assert_eq!(run.status, ThrowStatus::Released);
        let s = set_up(&stream);
        let reference =
            PivotedReference::new(&part, &s.seat, hw.inertia, hw.viscous, thesis::MU, thesis::G);
        let j = judge(&reference, &s, &run, part.radius());
        proptest::prop_assert!(j.passes(), "{}: {:?}", name, j);
    }
}
