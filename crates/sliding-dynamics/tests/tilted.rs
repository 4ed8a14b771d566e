//! The part on two platforms, the second tilted (Fig. 1.2 stage 3, issue 17), against closed
//! forms: a translation down a tilted plane decelerates by `μ g cos − g sin`; a part at rest
//! on a slope below the friction angle stays, above it slides off; a translation across the
//! boundary line does the friction work of each platform's share of its weight; the free
//! slider and the plant agree across the line.

use graspless_core_types::{Pose2, Twist2, Wrench2};
use graspless_geometry::support::Tilt;
use graspless_geometry::{Part, SupportModel};
use graspless_sliding_dynamics::plant::{PlantState, PushedPlant};
use graspless_sliding_dynamics::{SimulationSettings, SlideSimulator};

const G: f64 = 9.8;

/// A 6 cm × 4 cm plate.
fn plate() -> Part {
    Part::polygon(
        &[[-0.03, -0.02], [0.03, -0.02], [0.03, 0.02], [-0.03, 0.02]],
        36.45,
    )
    .unwrap()
}

/// μ₁ = 0.1 for x < 0.2, μ₂ beyond (the line from (0.2, 1) to (0.2, −1): left is +x).
fn two(mu2: f64) -> SupportModel {
    SupportModel::new(0.1, G)
        .unwrap()
        .with_second_platform([[0.2, 1.0], [0.2, -1.0]], mu2)
        .unwrap()
}

fn plant(support: SupportModel) -> PushedPlant {
    PushedPlant::new(plate(), support, SimulationSettings::default()).unwrap()
}

/// Runs the plant free of agents for up to `t` seconds under a fixed tilt.
fn coast(p: &PushedPlant, from: PlantState, t: f64, tilt: Tilt) -> PlantState {
    p.advance_tilted(&from, 0.0, t, |_| tilt, |_, _| Wrench2::ZERO)
        .unwrap()
}

#[test]
fn translation_on_a_tilted_platform() {
    let mu2 = 0.15;
    let p = plant(two(mu2));
    // β pulls along +x; the part slides along +x on platform 2.
    let tilt = Tilt::new(0.0, 0.04).unwrap();
    let v0 = 0.5;
    let from = PlantState {
        pose: Pose2::new(0.5, 0.0, 0.0),
        twist: Twist2::new(v0, 0.0, 0.0),
    };
    let decel = mu2 * G * tilt.normal_factor() - tilt.in_plane_gravity(G).x;
    let end = coast(&p, from, 2.0, tilt);
    let d = v0 * v0 / (2.0 * decel);
    assert!(
        (end.pose.x - 0.5 - d).abs() < 1e-9,
        "{} vs {d}",
        end.pose.x - 0.5
    );
    assert!(end.pose.y.abs() < 1e-12 && end.pose.theta.abs() < 1e-12);
    assert_eq!(end.twist, Twist2::ZERO);
    // Mid-way at a known time: x = v₀ t − ½ a t².
    let t = 0.2;
    let mid = coast(&p, from, t, tilt);
    assert!((mid.pose.x - 0.5 - (v0 * t - 0.5 * decel * t * t)).abs() < 1e-9);
    // A sideways pull bends the path towards −y (α > 0) while it slides.
    let side = coast(&p, from, 2.0, Tilt::new(0.03, 0.0).unwrap());
    assert!(side.pose.y < -1e-3, "{side:?}");
}

#[test]
fn rest_on_a_slope_below_and_above_the_friction_angle() {
    // tan⁻¹(0.1) ≈ 5.7°: a 5° tilt holds the part, on μ₂ = 0.05 it slides off.
    let held = plant(two(0.1));
    let rest = PlantState::at_rest(Pose2::new(0.5, 0.0, 0.4));
    let tilt = Tilt::new(0.0, 5f64.to_radians()).unwrap();
    assert_eq!(coast(&held, rest, 0.5, tilt), rest);
    let slips = plant(two(0.05));
    let end = coast(&slips, rest, 0.5, tilt);
    let a = tilt.in_plane_gravity(G).x - 0.05 * G * tilt.normal_factor();
    assert!((end.pose.x - 0.5 - 0.5 * a * 0.25).abs() < 1e-6, "{end:?}");
    assert!((end.twist.vx - a * 0.5).abs() < 1e-6);
}

/// Across the line along x the plate's share beyond it grows linearly over its 6 cm width,
/// without a torque (the cut is symmetric about the motion): the work
/// `μ₁ g (x_l − w/2 − x₀) + (μ₁ + μ₂)/2 g w + μ₂ g (x_f − x_l − w/2) = v₀²/2`.
#[test]
fn translation_across_the_boundary_line() {
    let (mu1, mu2, w, xl, x0, v0) = (0.1, 0.16, 0.06, 0.2, 0.0, 1.0);
    let xf = xl
        + w / 2.0
        + (v0 * v0 / (2.0 * G) - mu1 * (xl - w / 2.0 - x0) - 0.5 * (mu1 + mu2) * w) / mu2;
    let from = PlantState {
        pose: Pose2::new(x0, 0.0, 0.0),
        twist: Twist2::new(v0, 0.0, 0.0),
    };
    let end = coast(&plant(two(mu2)), from, 3.0, Tilt::LEVEL);
    assert!((end.pose.x - xf).abs() < 1e-6, "{} vs {xf}", end.pose.x);
    assert!(end.pose.y.abs() < 1e-12 && end.pose.theta.abs() < 1e-12);
    // The free slider agrees (the same support model, its own integrator).
    let part = plate();
    let sim = SlideSimulator::new(&part, two(mu2)).unwrap();
    let (p, _) = sim.final_pose(&from.pose, &from.twist).unwrap();
    assert!((p.x - xf).abs() < 1e-6, "{} vs {xf}", p.x);
    // A spinning slide across the line: the two integrators agree too.
    let spin = PlantState {
        pose: Pose2::new(0.02, 0.01, 0.3),
        twist: Twist2::new(0.8, 0.2, 4.0),
    };
    let a = coast(&plant(two(mu2)), spin, 3.0, Tilt::LEVEL);
    let (b, _) = sim.final_pose(&spin.pose, &spin.twist).unwrap();
    assert!(a.pose.x > xl, "{a:?}");
    assert!(
        a.pose.distance(&b) < 1e-6 && (a.pose.theta - b.theta).abs() < 1e-5,
        "{a:?} {b:?}"
    );
}

/// A platform tilting slowly (β̇ = 0.02 rad/s, held still at each instant) through the
/// friction angle atan μ₂: the part rests until β reaches it, then slides off with
/// `ẍ = g (sin β − μ cos β)`, whose integrals from the break-away time `t_f` are
/// `v = (g/β̇)(cos β_f − cos β − μ (sin β − sin β_f))` and
/// `x − x₀ = (g/β̇)((cos β_f + μ sin β_f)(t − t_f) − (sin β − sin β_f)/β̇ + μ (cos β − cos β_f)/β̇)`.
#[test]
fn a_platform_tilting_through_the_friction_angle() {
    let mu2 = 0.1;
    let p = plant(two(mu2));
    let (bf, rate, tf, x0) = (mu2.atan(), 0.02, 0.5, 0.5);
    let beta = |t: f64| bf + rate * (t - tf);
    let tilt = |t: f64| Tilt::new(0.0, beta(t)).unwrap();
    let rest = PlantState::at_rest(Pose2::new(x0, 0.0, 0.0));
    let free = |_: f64, _: &PlantState| Wrench2::ZERO;
    // Below the friction angle (to 1e-6 of it): at rest, exactly.
    let before = p.advance_tilted(&rest, 0.0, tf - 1e-6 / rate, tilt, free);
    assert_eq!(before.unwrap(), rest);
    let k = G / rate;
    for t in [0.8, 1.2, 2.0] {
        let s = p.advance_tilted(&rest, 0.0, t, tilt, free).unwrap();
        let b = beta(t);
        let v = k * (bf.cos() - b.cos() - mu2 * (b.sin() - bf.sin()));
        let x = k
            * ((bf.cos() + mu2 * bf.sin()) * (t - tf) - (b.sin() - bf.sin()) / rate
                + mu2 * (b.cos() - bf.cos()) / rate);
        assert!(x > 1e-4, "{x}");
        assert!(
            (s.pose.x - x0 - x).abs() < 1e-3 * x,
            "t {t}: {} vs {x}",
            s.pose.x - x0
        );
        assert!(
            (s.twist.vx - v).abs() < 1e-3 * v,
            "t {t}: {} vs {v}",
            s.twist.vx
        );
        assert!(s.pose.y.abs() < 1e-9 && s.pose.theta.abs() < 1e-9, "{s:?}");
    }
}

/// Held at the friction angle (tan β = μ₂ (1 ∓ 1e-6)): the part rests below it and slides
/// off just above it (tan β = μ₂ (1 + 1e-3)) at `g (sin β − μ cos β)`, to 0.1 %.
#[test]
fn held_at_the_friction_angle() {
    let mu2 = 0.1;
    let p = plant(two(mu2));
    let rest = PlantState::at_rest(Pose2::new(0.5, 0.0, 0.3));
    let below = Tilt::new(0.0, (mu2 * (1.0 - 1e-6)).atan()).unwrap();
    assert_eq!(coast(&p, rest, 5.0, below), rest);
    let b = (mu2 * (1.0 + 1e-3)).atan();
    let a = G * (b.sin() - mu2 * b.cos());
    let t = 3.0;
    let s = coast(&p, rest, t, Tilt::new(0.0, b).unwrap());
    let x = 0.5 * a * t * t;
    assert!(
        (s.pose.x - 0.5 - x).abs() < 1e-3 * x,
        "{} vs {x}",
        s.pose.x - 0.5
    );
    assert!((s.twist.vx - a * t).abs() < 1e-3 * a * t, "{s:?}");
}

/// Rest at the friction limit on a moving platform: held 1e-4 rad below the friction angle
/// while it rocks about its tilt axis (β ± 2.5 mrad at 20 rad/s, its angular acceleration
/// changing the normal load), so the part breaks away and nearly stops again and again.
/// Near the limit the direction equation's stiffness held the steps to a fraction of the
/// speed and the 5 s run was refused (`DidNotStop` at the default 20 000 steps); on the slow
/// manifold it runs in a few thousand. Downhill only: x never falls, and the part neither
/// turns nor leaves its line.
#[test]
fn rest_at_the_friction_limit_on_a_rocking_platform() {
    use graspless_geometry::support::PlatformMotion;
    let mu2 = 0.1;
    let p = plant(two(mu2));
    let bf = mu2.atan() - 1e-4;
    let motion = |t: f64| PlatformMotion {
        tilt: Tilt::new(0.0, bf + (20.0 * t).sin() / 400.0).unwrap(),
        rate: [0.0, (20.0 * t).cos() / 20.0],
        acceleration: [0.0, -(20.0 * t).sin()],
    };
    let rest = PlantState::at_rest(Pose2::new(0.5, 0.0, 0.0));
    let mut calls = 0;
    let end = p.advance_moving(&rest, 0.0, 5.0, motion, |_, _| {
        calls += 1;
        Wrench2::ZERO
    });
    let end = end.unwrap();
    assert!(calls < 60_000, "{calls} wrench evaluations");
    assert!(end.pose.x > 0.5, "{end:?}");
    // The same in ticks of 50 ms (a controller's), downhill only.
    let mut s = rest;
    for k in 0..100 {
        let next = p
            .advance_moving(&s, 0.05 * k as f64, 0.05, motion, |_, _| Wrench2::ZERO)
            .unwrap();
        assert!(
            next.pose.x >= s.pose.x,
            "uphill at tick {k}: {s:?} → {next:?}"
        );
        assert!(next.twist.vx >= 0.0, "{next:?}");
        s = next;
    }
    assert!(s.pose.y.abs() < 1e-9 && s.pose.theta.abs() < 1e-9, "{s:?}");
    assert!((s.pose.x - end.pose.x).abs() < 1e-6, "{s:?} vs {end:?}");
}
