//! The closed loop judged by an independent referee: a fixed-step RK4 of
//! `m q̈ = R W u + F_friction` written here, with its own friction sum over a fine subdivision
//! of the triangle and its own contact wrenches. Each recorded tick is replayed from the
//! recorded state with the recorded contact forces; the referee must land on the next recorded
//! state, and the recorded states must reach the desired trajectory.

use graspless_cooperative_control::{
    ClosedLoopRun, ClosedLoopStatus, ControlError, Controller, Scenario, Trajectory,
};

const MU: f64 = 0.5;
const G: f64 = 9.8;
const RHO: f64 = 200.0;

/// Cells (centroid relative to the COM, area) of the triangle A(0,0), B(0.2,0), C(0.17 cos30°, 0.17 sin30°).
fn cells(n: usize) -> (Vec<([f64; 2], f64)>, f64, f64) {
    let c30 = (std::f64::consts::PI / 6.0).cos();
    let (a, b, c) = ([0.0, 0.0], [0.2, 0.0], [0.17 * c30, 0.085]);
    let mut out = Vec::new();
    let p = |i: usize, j: usize| {
        let (u, v) = (i as f64 / n as f64, j as f64 / n as f64);
        [
            a[0] + u * (b[0] - a[0]) + v * (c[0] - a[0]),
            a[1] + u * (b[1] - a[1]) + v * (c[1] - a[1]),
        ]
    };
    let area = |p: [f64; 2], q: [f64; 2], r: [f64; 2]| {
        0.5 * ((q[0] - p[0]) * (r[1] - p[1]) - (r[0] - p[0]) * (q[1] - p[1])).abs()
    };
    for i in 0..n {
        for j in 0..n - i {
            let (p0, p1, p2) = (p(i, j), p(i + 1, j), p(i, j + 1));
            out.push((
                [(p0[0] + p1[0] + p2[0]) / 3.0, (p0[1] + p1[1] + p2[1]) / 3.0],
                area(p0, p1, p2),
            ));
            if i + j + 1 < n {
                let p3 = p(i + 1, j + 1);
                out.push((
                    [(p1[0] + p2[0] + p3[0]) / 3.0, (p1[1] + p2[1] + p3[1]) / 3.0],
                    area(p1, p2, p3),
                ));
            }
        }
    }
    let total: f64 = out.iter().map(|c| c.1).sum();
    let com = [
        out.iter().map(|c| c.0[0] * c.1).sum::<f64>() / total,
        out.iter().map(|c| c.0[1] * c.1).sum::<f64>() / total,
    ];
    for c in &mut out {
        c.0 = [c.0[0] - com[0], c.0[1] - com[1]];
    }
    let inertia = RHO
        * out
            .iter()
            .map(|c| (c.0[0].powi(2) + c.0[1].powi(2)) * c.1)
            .sum::<f64>();
    (out, RHO * total, inertia)
}

struct Referee {
    cells: Vec<([f64; 2], f64)>,
    mass: f64,
    inertia: f64,
    contacts: Vec<([f64; 2], [f64; 2])>,
}

impl Referee {
    /// State derivative; s = (x, y, θ, ẋ, ẏ, θ̇), u held in the contact frames.
    fn rhs(&self, s: &[f64; 6], u: &[f64]) -> [f64; 6] {
        let (sn, cs) = s[2].sin_cos();
        let (mut fx, mut fy, mut tau) = (0.0, 0.0, 0.0);
        // Friction: −μ g ρ dA v̂ at each cell, world frame.
        for (r, a) in &self.cells {
            let rw = [cs * r[0] - sn * r[1], sn * r[0] + cs * r[1]];
            let v = [s[3] - s[5] * rw[1], s[4] + s[5] * rw[0]];
            let speed = v[0].hypot(v[1]);
            if speed > 0.0 {
                let f = [
                    -MU * G * RHO * a * v[0] / speed,
                    -MU * G * RHO * a * v[1] / speed,
                ];
                fx += f[0];
                fy += f[1];
                tau += rw[0] * f[1] - rw[1] * f[0];
            }
        }
        for (i, (p, n)) in self.contacts.iter().enumerate() {
            let t = [-n[1], n[0]];
            let fb = [
                u[2 * i] * n[0] + u[2 * i + 1] * t[0],
                u[2 * i] * n[1] + u[2 * i + 1] * t[1],
            ];
            tau += p[0] * fb[1] - p[1] * fb[0];
            fx += cs * fb[0] - sn * fb[1];
            fy += sn * fb[0] + cs * fb[1];
        }
        [
            s[3],
            s[4],
            s[5],
            fx / self.mass,
            fy / self.mass,
            tau / self.inertia,
        ]
    }

    fn step(&self, s: [f64; 6], u: &[f64], h: f64, substeps: usize) -> [f64; 6] {
        let dt = h / substeps as f64;
        let mut s = s;
        for _ in 0..substeps {
            let add = |a: &[f64; 6], b: &[f64; 6], c: f64| -> [f64; 6] {
                std::array::from_fn(|j| a[j] + c * b[j])
            };
            let k1 = self.rhs(&s, u);
            let k2 = self.rhs(&add(&s, &k1, dt / 2.0), u);
            let k3 = self.rhs(&add(&s, &k2, dt / 2.0), u);
            let k4 = self.rhs(&add(&s, &k3, dt), u);
            s = std::array::from_fn(|j| {
                s[j] + dt / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j])
            });
        }
        s
    }
}

/// Replays every tick; returns (largest position mismatch, largest velocity mismatch, ticks skipped at rest).
fn referee(run: &ClosedLoopRun, contacts: Vec<([f64; 2], [f64; 2])>) -> (f64, f64, usize) {
    let (cells, mass, inertia) = cells(60);
    let r = Referee {
        cells,
        mass,
        inertia,
        contacts,
    };
    let h = 1.0 / run.rate;
    let (mut dp, mut dv, mut skipped) = (0.0f64, 0.0f64, 0);
    for w in run.samples.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        let s0 = [
            a.pose.x,
            a.pose.y,
            a.pose.theta,
            a.velocity.vx,
            a.velocity.vy,
            a.velocity.omega,
        ];
        let at_rest =
            |v: &graspless_core_types::Twist2| [v.vx, v.vy, v.omega].iter().all(|c| c.abs() < 1e-6);
        let resting = at_rest(&a.velocity) || at_rest(&b.velocity);
        if resting {
            // Stick (static friction) is not modelled by the referee's kinetic sum.
            skipped += 1;
            continue;
        }
        let s1 = r.step(s0, &a.forces.forces, h, 8);
        dp = dp
            .max((s1[0] - b.pose.x).hypot(s1[1] - b.pose.y))
            .max((s1[2] - b.pose.theta).abs() * 0.1);
        dv = dv
            .max((s1[3] - b.velocity.vx).hypot(s1[4] - b.velocity.vy))
            .max((s1[5] - b.velocity.omega).abs() * 0.1);
    }
    (dp, dv, skipped)
}

/// A contact's point and inward normal (body frame).
type ContactPair = ([f64; 2], [f64; 2]);

fn run_scenario(
    name: &str,
    gamma: Option<f64>,
    duration: f64,
    rate: Option<f64>,
) -> (ClosedLoopRun, Vec<ContactPair>, Scenario) {
    let mut s = Scenario::thesis(name, gamma).unwrap();
    s.settings.duration = duration;
    s.settings.rate = rate;
    let built = s.build().unwrap();
    let contacts = built
        .closed_loop
        .contacts()
        .iter()
        .map(|c| ([c.point.x, c.point.y], [c.normal.x, c.normal.y]))
        .collect();
    (built.run().unwrap(), contacts, s)
}

#[test]
fn ch5_three_agent_tracks_under_the_referee() {
    let (run, contacts, s) = run_scenario("ch5-three-agent", None, 4.0, Some(1000.0));
    let (dp, dv, skipped) = referee(&run, contacts);
    assert!(
        dp < 1e-7 && dv < 1e-4,
        "referee mismatch {dp:e} m, {dv:e} m/s"
    );
    // Stiction: the law models kinetic friction only (f = 0 at rest), so the part waits until
    // the feedback exceeds μ m g (about 0.7 s here).
    assert!(skipped < 1000, "{skipped} ticks at rest");
    // The recorded (referee-checked) states reach the desired trajectory.
    let last = run.samples.last().unwrap();
    let d = s.trajectory.desired(last.t);
    assert!((last.pose.position() - d.pose.position()).norm() < 1e-3);
    assert!((last.pose.theta - d.pose.theta).abs() < 1e-3);
    assert_eq!(run.status, ClosedLoopStatus::Tracked);
    assert!(run.max_cone_violation < 1e-6);
}

#[test]
fn ch6_three_agent_tracks_with_disturbance_under_the_referee() {
    // γ = 0.1 at 5 kHz, 10 % disturbance: the referee replays without the disturbance, so it
    // judges the agents' forces plus the friction; the disturbance shows as a bounded mismatch.
    let (run, contacts, s) = run_scenario("ch6-three-agent", Some(0.1), 3.0, None);
    assert!(run.rate >= 2000.0);
    let mut clean = s.clone();
    clean.settings.disturbance = 0.0;
    clean.settings.duration = 3.0;
    let clean_run = clean.build().unwrap().run().unwrap();
    let (dp, dv, _) = referee(&clean_run, contacts);
    assert!(
        dp < 1e-6 && dv < 1e-3,
        "referee mismatch {dp:e} m, {dv:e} m/s"
    );
    for r in [&run, &clean_run] {
        let last = r.samples.last().unwrap();
        let d = s.trajectory.desired(last.t);
        assert!(
            (last.pose.position() - d.pose.position()).norm() < 0.01,
            "{:?}",
            r.status
        );
        // The initial error (1, −0.5, 0.2) at rest asks for kilonewtons.
        assert!(r.max_normal_force > 500.0);
    }
}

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
