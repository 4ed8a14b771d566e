//! Criterion benchmark: one simulated throw (the transfer's benchmarks are in
//! `graspless-transfer`).

use criterion::{criterion_group, criterion_main, Criterion};
use graspless_core_types::Pose2;
use graspless_geometry::SupportModel;
use graspless_hw_agents::backend::Backend;
use graspless_hw_agents::thrower::{FenceThrower, FenceThrowerAgent, PdLoop, ThrowerSimulator};
use graspless_thesis_data::ch4 as thesis;
use std::hint::black_box;

fn benches(c: &mut Criterion) {
    let support = SupportModel::new(thesis::MU, thesis::G).unwrap();
    let tri = thesis::part("triangle").unwrap().unwrap();
    let agent = FenceThrowerAgent::new(
        FenceThrower::default(),
        PdLoop::default(),
        tri.clone(),
        support.clone(),
    )
    .unwrap();
    let g = Pose2::from(thesis::table_4_1_row("triangle").unwrap().goal);
    let plan = agent
        .plan(&Pose2::IDENTITY, &g, std::f64::consts::FRAC_PI_2)
        .unwrap();
    let mut sim =
        ThrowerSimulator::new(FenceThrower::default(), PdLoop::default(), tri, support).unwrap();
    c.bench_function("thrower: swing, release and slide", |b| {
        b.iter(|| black_box(sim.execute(&plan.stream).unwrap()))
    });
}

criterion_group!(agents, benches);
criterion_main!(agents);
