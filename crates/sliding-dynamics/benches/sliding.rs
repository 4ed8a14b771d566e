//! Criterion benchmarks of the speed targets: for each of the thesis's six parts one slide
//! at its Table 4.1 velocity (the rectangle's target: median under 1 ms), one plan to its
//! Table 4.1 goal from the default guess (issue 17: plan median ÷ slide median ≤ 3), a warm
//! re-plan on a support 7 % rougher from the plan's velocity scaled by √1.07 (≤ 2 slides),
//! and one Jacobian by forward sensitivities; for the rectangle also Algorithm 2.

use criterion::{criterion_group, criterion_main, Criterion};
use graspless_core_types::{Pose2, Twist2};
use graspless_sliding_dynamics::{
    Method, PlanRequest, PlannerSettings, ReleasePlanner, SlideSimulator, SupportModel,
};
use graspless_thesis_data::ch4 as thesis;
use std::hint::black_box;

fn benches(c: &mut Criterion) {
    let support = SupportModel::new(thesis::MU, thesis::G).unwrap();
    let rougher = support.with_mu(1.07 * thesis::MU).unwrap();
    let settings = PlannerSettings {
        record_history: false,
        ..PlannerSettings::default()
    };
    for name in thesis::PART_NAMES {
        let part = thesis::part(name).unwrap().unwrap();
        let row = thesis::table_4_1_row(name).unwrap();
        let sim = SlideSimulator::new(&part, support.clone()).unwrap();
        let v = Twist2::new(row.planned[0], row.planned[1], row.planned[2]);
        c.bench_function(&format!("slide {name} (Table 4.1 velocity)"), |b| {
            b.iter(|| {
                sim.simulate(black_box(&Pose2::IDENTITY), black_box(&v))
                    .unwrap()
            })
        });
        c.bench_function(&format!("sensitivity {name} (Table 4.1 velocity)"), |b| {
            b.iter(|| {
                sim.final_pose_sensitivity(black_box(&Pose2::IDENTITY), black_box(&v), 1e-7)
                    .unwrap()
            })
        });
        let goal = Pose2::from(row.goal);
        let planner = ReleasePlanner::new(&part, support.clone(), settings).unwrap();
        c.bench_function(
            &format!("plan {name} (Table 4.1 goal, trust-region)"),
            |b| {
                b.iter(|| {
                    planner
                        .plan(black_box(&PlanRequest::from_origin(goal)))
                        .unwrap()
                })
            },
        );
        let plan = planner.plan(&PlanRequest::from_origin(goal)).unwrap();
        let k = 1.07f64.sqrt();
        let p = plan.release_velocity;
        let warm =
            PlanRequest::from_origin(goal).with_guess(Twist2::new(k * p.vx, k * p.vy, k * p.omega));
        let replanner = ReleasePlanner::new(&part, rougher.clone(), settings).unwrap();
        c.bench_function(&format!("warm re-plan {name} (mu + 7 %)"), |b| {
            b.iter(|| replanner.plan(black_box(&warm)).unwrap())
        });
        if name == "rectangle" {
            let planner = ReleasePlanner::new(
                &part,
                support.clone(),
                PlannerSettings {
                    record_history: false,
                    ..PlannerSettings::with_method(Method::Broyden)
                },
            )
            .unwrap();
            c.bench_function("plan rectangle (Table 4.1 goal, broyden)", |b| {
                b.iter(|| {
                    planner
                        .plan(black_box(&PlanRequest::from_origin(goal)))
                        .unwrap()
                })
            });
        }
    }
}

criterion_group! {
    name = sliding;
    config = Criterion::default().sample_size(30);
    targets = benches
}
criterion_main!(sliding);
