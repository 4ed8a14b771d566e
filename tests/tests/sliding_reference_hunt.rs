//! Issue 15's hunt for the fresh-seed failure of
//! `sliding_reference::random_parts_slide_like_the_reference`: a seeded search over
//! triangles and quadrilaterals with slope and step densities at low friction and fast
//! spin (ignored: `cargo test --test integration sliding_reference_hunt -- --ignored
//! --nocapture`), its worst cases replayed in CI, and the convergence study that found
//! which side was wrong (the reference's cloud; see `graspless_tests::reference`).

use super::sliding_reference::{assert_within, reference_error, tolerance};
use graspless_core_types::{Pose2, Twist2};
use graspless_geometry::Part;
use graspless_sliding_dynamics::{SimulationSettings, SlideSimulator, SupportModel as Support};
use graspless_tests::cell_cloud::CellCloud;
use graspless_tests::outline::Outline;
use graspless_tests::reference::ReferenceSlider;
use proptest::prelude::*;

/// One hunt case of issue 15: a triangle or quadrilateral on an ellipse (convex position),
/// a slope or step density, μ in [0.05, 0.1], |v| ≈ 1 m/s, |ω| 15–30 rad/s.
#[derive(Debug, Clone)]
struct HuntCase {
    part: Part,
    mu: f64,
    v: Twist2,
    start: Pose2,
}

fn hunt_case() -> impl Strategy<Value = HuntCase> {
    let part = (-2.0f64..=(0.3f64).log10()).prop_flat_map(|e| {
        let extent = 10f64.powf(e);
        (
            proptest::collection::vec(0.0f64..std::f64::consts::TAU, 3..=4),
            -1.5f64..0.0,
            0.0f64..std::f64::consts::TAU,
            graspless_geometry::strategies::density(extent).prop_filter("not uniform", |d| {
                !matches!(d, graspless_geometry::ScalarField::Uniform(_))
            }),
        )
            .prop_filter_map(
                "a part Part::new accepts",
                move |(mut a, aspect, turn, d)| {
                    a.sort_by(f64::total_cmp);
                    let (b, (s, c)) = (extent * 10f64.powf(aspect), turn.sin_cos());
                    let vertices = a
                        .iter()
                        .map(|t| {
                            let (x, y) = (extent * t.cos(), b * t.sin());
                            [c * x - s * y, s * x + c * y]
                        })
                        .collect();
                    Part::new(
                        graspless_geometry::Shape::Polygon {
                            vertices,
                            arcs: vec![],
                        },
                        d,
                    )
                    .ok()
                },
            )
    });
    (
        part,
        0.05f64..=0.1,
        0.8f64..1.2,
        0.0f64..std::f64::consts::TAU,
        15.0f64..30.0,
        any::<bool>(),
        graspless_core_types::strategies::pose(1.0),
    )
        .prop_map(|(part, mu, speed, dir, w, ccw, start)| HuntCase {
            part,
            mu,
            v: Twist2::new(
                speed * dir.cos(),
                speed * dir.sin(),
                if ccw { w } else { -w },
            ),
            start,
        })
}

/// Issue 15's hunt (ignored: about a second a case; `GRASPLESS_HUNT_CASES`, default 100,
/// `GRASPLESS_HUNT_SEED`, default 15): long slides at low μ and fast spin, where the
/// integrator and the reference's discretisation err most. Prints every case's error ÷ bar
/// and the worst ten.
#[test]
#[ignore]
fn hunt_low_friction_fast_spins() {
    use proptest::strategy::ValueTree;
    use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
    let env = |k: &str, d: u64| {
        std::env::var(k)
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(d)
    };
    let (seed, cases) = (
        env("GRASPLESS_HUNT_SEED", 15),
        env("GRASPLESS_HUNT_CASES", 100),
    );
    let mut bytes = [0u8; 32];
    bytes[..8].copy_from_slice(&seed.to_le_bytes());
    let mut runner = TestRunner::new_with_rng(
        Config::default(),
        TestRng::from_seed(RngAlgorithm::ChaCha, &bytes),
    );
    let strategy = hunt_case();
    let mut worst: Vec<(f64, String)> = Vec::new();
    for k in 0..cases {
        let case = strategy.new_tree(&mut runner).unwrap().current();
        let support = Support::new(case.mu, 9.8).unwrap();
        let ours = SlideSimulator::new(&case.part, support)
            .unwrap()
            .simulate(&case.start, &case.v)
            .unwrap()
            .final_pose;
        let reference = ReferenceSlider::new(&case.part, case.mu, 9.8);
        if !reference.cloud().converged {
            eprintln!("{k}: not resolved");
            continue;
        }
        let err = reference_error(&reference, &case.start, &case.v, &ours);
        let (tp, ta) = tolerance(case.part.radius(), &case.start, &ours);
        let ratio = (err.0 / tp).max(err.1 / ta);
        let line = format!(
            "{k}: ratio {ratio:.3} ({:.2e} m / {tp:.1e}, {:.2e} rad / {ta:.1e}) R {:.3} turn {:.1} \
             mu {:.4} v {:?} start {:?} shape {:?} density {:?}",
            err.0,
            err.1,
            case.part.radius(),
            (ours.theta - case.start.theta).abs(),
            case.mu,
            case.v,
            case.start,
            case.part.shape(),
            case.part.density()
        );
        eprintln!("{line}");
        worst.push((ratio, line));
    }
    worst.sort_by(|a, b| b.0.total_cmp(&a.0));
    eprintln!("worst:");
    for (_, line) in worst.iter().take(10) {
        eprintln!("{line}");
    }
}

/// Issue 15's failures, found by [`hunt_low_friction_fast_spins`] (seed 15, cases 27, 141
/// and 32): slivers at low μ and 16–55 rad of turn, where the reference's former cloud (cells
/// of its radius's square kept by their centres) erred by up to 4.0 times the bar (2.3e-3 m,
/// 2.0e-2 rad on case 141). The convergence study ([`hunt_convergence`]) found the
/// simulator right: it moves by < 1e-7 with its tolerance at 1e-13, while the reference's
/// clipped cloud converges onto it at second order in the cell side.
#[test]
fn hunt_failures_slide_like_the_reference() {
    for (name, case) in hunt_worst() {
        let support = Support::new(case.mu, 9.8).unwrap();
        let sim = SlideSimulator::new(&case.part, support).unwrap();
        let ours = sim.simulate(&case.start, &case.v).unwrap().final_pose;
        let reference = ReferenceSlider::new(&case.part, case.mu, 9.8);
        let err = reference_error(&reference, &case.start, &case.v, &ours);
        assert_within(&case.part, &case.start, &ours, err, name);
    }
}

/// The hunt's worst cases (seed 15), for the convergence study.
fn hunt_worst() -> Vec<(&'static str, HuntCase)> {
    use graspless_geometry::{ScalarField, Shape};
    let polygon = |v: &[[f64; 2]], d: ScalarField| {
        Part::new(
            Shape::Polygon {
                vertices: v.to_vec(),
                arcs: vec![],
            },
            d,
        )
        .unwrap()
    };
    vec![
        (
            "hunt 27: step triangle",
            HuntCase {
                part: polygon(
                    &[
                        [-0.007818767914272539, -0.018403105766183557],
                        [0.009275594002069495, -0.0025780278779797402],
                        [0.021655143458665607, 0.012168495749508644],
                    ],
                    ScalarField::Step {
                        normal: [-0.9754882821438348, 0.22005138354500364],
                        offset: 0.00817728510226095,
                        below: 25.70001858650156,
                        above: 90.76559782593995,
                    },
                ),
                mu: 0.0947,
                v: Twist2::new(-0.0872571093279215, 0.8444498649877014, 25.932899194054873),
                start: Pose2::new(0.4571814083581737, 0.2051992764115283, 1.9386559163052601),
            },
        ),
        (
            "hunt 141: step triangle",
            HuntCase {
                part: polygon(
                    &[
                        [0.011713903480321418, -0.06120065563111102],
                        [0.08086288175971744, 0.0023562164911167423],
                        [0.06369348845166276, 0.04637937470713019],
                    ],
                    ScalarField::Step {
                        normal: [-0.9019898191910963, -0.4317572999679488],
                        offset: 0.012657618343227029,
                        below: 2.068843404567037,
                        above: 10.79585650189168,
                    },
                ),
                mu: 0.0608,
                v: Twist2::new(0.15167190004867048, 1.0576806755738313, 18.67928383783599),
                start: Pose2::new(
                    -0.32958836076090686,
                    -0.2771325891642696,
                    2.8364963199159954,
                ),
            },
        ),
        (
            "hunt 32: slope quadrilateral",
            HuntCase {
                part: polygon(
                    &[
                        [-0.24371407882840238, 0.007950581742381321],
                        [-0.24556874089289873, -0.03549117695080112],
                        [-0.21864509153242404, -0.054698276118717894],
                        [0.1952209670006418, -0.04028472966880178],
                    ],
                    ScalarField::Linear {
                        at_origin: 62.226018038379365,
                        gradient: [-43.29150523225387, -21.298828409335368],
                    },
                ),
                mu: 0.0994,
                v: Twist2::new(
                    0.41087652613783326,
                    -0.9201862474712269,
                    -28.934639071640504,
                ),
                start: Pose2::new(0.2586627504604767, 0.9901190062220573, 2.068674576482166),
            },
        ),
    ]
}

/// Issue 15's convergence study (ignored: minutes): each side refined on its own — the
/// reference's grid and step, the simulator's tolerance and closing — on the hunt's worst
/// cases; prints the final poses.
#[test]
#[ignore]
fn hunt_convergence() {
    for (name, case) in hunt_worst() {
        let support = Support::new(case.mu, 9.8).unwrap();
        eprintln!("{name}: R {}", case.part.radius());
        for (tol, closing) in [(1e-10, 1e-9), (1e-12, 1e-9), (1e-13, 1e-12)] {
            let sim = SlideSimulator::new(&case.part, support.clone())
                .unwrap()
                .with_settings(SimulationSettings {
                    tolerance: tol,
                    closing_speed_ratio: closing,
                    max_steps: 1_000_000,
                    ..Default::default()
                })
                .unwrap();
            let p = sim.simulate(&case.start, &case.v).unwrap().final_pose;
            eprintln!(
                "  crate tol {tol:e} closing {closing:e}: {:.7} {:.7} {:.6}",
                p.x, p.y, p.theta
            );
        }
        let r = ReferenceSlider::new(&case.part, case.mu, 9.8);
        let p = r.simulate(&case.start, &case.v).final_pose;
        eprintln!(
            "  reference default ({} points): {:.7} {:.7} {:.6}",
            r.cloud().points.len(),
            p.x,
            p.y,
            p.theta
        );
        let outline = Outline::new(&case.part, 0.0).unwrap();
        for (n, dt) in [
            (50, 2e-3),
            (100, 2e-3),
            (200, 2e-3),
            (400, 2e-3),
            (200, 5e-4),
        ] {
            let cloud = CellCloud::clipped(&case.part, &outline, n, 5);
            let r = ReferenceSlider::with_cloud(cloud, case.mu, 9.8, dt);
            let t = std::time::Instant::now();
            let p = r.simulate(&case.start, &case.v).final_pose;
            eprintln!(
                "  clipped n {n} dt {dt:e} ({} points, {:.1} s): {:.7} {:.7} {:.6}",
                r.cloud().points.len(),
                t.elapsed().as_secs_f64(),
                p.x,
                p.y,
                p.theta
            );
        }
        for (n, dt) in [(100, 2e-3), (200, 2e-3), (400, 2e-3), (800, 2e-3)] {
            let r = ReferenceSlider::with_resolution(&case.part, case.mu, 9.8, n, 5, dt);
            let t = std::time::Instant::now();
            let p = r.simulate(&case.start, &case.v).final_pose;
            eprintln!(
                "  reference n {n} dt {dt:e} ({} points, {:.1} s): {:.7} {:.7} {:.6}",
                r.cloud().points.len(),
                t.elapsed().as_secs_f64(),
                p.x,
                p.y,
                p.theta
            );
        }
    }
}
