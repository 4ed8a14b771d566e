//! Virtual-fence speed: per-part precomputation (equilibria, basins, M_n by the referee),
//! one plan for a random goal, one referee push. Targets: < 100 ms, < 1 ms, < 10 ms.

use criterion::{criterion_group, criterion_main, Criterion};
use graspless_core_types::Pose2;
use graspless_geometry::{FingerSpacing, Part, SupportModel};
use graspless_quasistatic_push::virtual_fence::{FencePlanner, FenceRequest, FenceSettings};
use std::hint::black_box;

fn parts() -> Vec<(&'static str, Part)> {
    let dodecagon: Vec<[f64; 2]> = (0..12)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / 12.0;
            [0.05 * a.cos(), 0.03 * a.sin()]
        })
        .collect();
    vec![
        (
            "ch3_triangle",
            Part::polygon(&[[0.0, 0.0], [0.05, 0.0], [0.0, 0.1]], 1.0).unwrap(),
        ),
        ("dodecagon", Part::polygon(&dodecagon, 1.0).unwrap()),
    ]
}

fn bench(c: &mut Criterion) {
    let support = SupportModel::new(0.3, 9.8).unwrap();
    for (name, part) in parts() {
        let settings = FenceSettings {
            spacing: Some(FingerSpacing::new(0.06, 0.0).unwrap()),
            ..FenceSettings::default()
        };
        c.bench_function(&format!("virtual_fence/precompute/{name}"), |b| {
            b.iter(|| {
                FencePlanner::new(black_box(part.clone()), support.clone(), settings).unwrap()
            })
        });
        let p = FencePlanner::new(part.clone(), support.clone(), settings).unwrap();
        let goals = [
            Pose2::new(-0.2, 0.25, 2.9845),
            Pose2::new(0.3, -0.1, -1.0),
            Pose2::new(-0.15, 0.0, 2.9845),
        ];
        let mut k = 0;
        c.bench_function(&format!("virtual_fence/plan/{name}"), |b| {
            b.iter(|| {
                k = (k + 1) % goals.len();
                p.plan(&FenceRequest::new(Pose2::IDENTITY, black_box(goals[k])))
                    .unwrap()
            })
        });
        let plan = p
            .plan(&FenceRequest::new(Pose2::IDENTITY, goals[0]))
            .unwrap();
        let push = plan
            .pushes
            .iter()
            .find(|q| q.reorientation != 0.0)
            .copied()
            .unwrap();
        c.bench_function(&format!("virtual_fence/referee_push/{name}"), |b| {
            b.iter(|| {
                p.referee()
                    .push(
                        Pose2::IDENTITY,
                        black_box(&push.agent_pose),
                        &plan.spacing,
                        push.distance,
                    )
                    .unwrap()
            })
        });
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = bench
}
criterion_main!(benches);
