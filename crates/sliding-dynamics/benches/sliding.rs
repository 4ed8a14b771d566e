//! Criterion benchmarks of the speed targets: for each of the thesis's six parts one slide
//! at its Table 4.1 velocity (the rectangle's target: median under 1 ms), one plan to its
//! Table 4.1 goal from the default guess (issue 17: plan median ÷ slide median ≤ 3), a warm
//! re-plan ([`ReleasePlanner::replan`]) on a support 7 % rougher (≤ 2 slides), the same on
//! two platforms with only the first one 7 % rougher (where the scaled velocity is not the
//! answer; from [`ReleasePlanner::warm_start`], made outside the timed loop: its release
//! tabulated over the platforms' μ ratio; ≤ 2 slides, divided by the slide of the re-planned
//! velocity on that support, also benched), and one slide with its Jacobian by forward
//! sensitivities (sensitivity median ÷ slide median: what a sensitivity slide costs in plain
//! slides); for the rectangle also Algorithm 2.
//!
//! The "slides" of the ratio are slide-equivalents of work (a loose early slide costs
//! a fraction of one, a sensitivity slide more than one); the plan's own count by kind is
//! [`graspless_sliding_dynamics::PlanWork`], which the tests assert.

use criterion::{criterion_group, criterion_main, Criterion};
use graspless_core_types::{Pose2, Twist2};
use graspless_sliding_dynamics::{
    Method, PlanRequest, PlannerSettings, ReleasePlanner, SlideSimulator, SupportModel, WarmStart,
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
        let warm = WarmStart::new(&plan, &support);
        let request = PlanRequest::from_origin(goal);
        let replanner = ReleasePlanner::new(&part, rougher.clone(), settings).unwrap();
        c.bench_function(&format!("warm re-plan {name} (mu + 7 %)"), |b| {
            b.iter(|| replanner.replan(black_box(&request), &warm).unwrap())
        });
        // Two platforms, the boundary at 60 % of the way (the slide crosses it), the first
        // platform 7 % rougher.
        let xb = 0.6 * goal.x;
        let two = support
            .with_second_platform([[xb, 1.0], [xb, -1.0]], thesis::MU)
            .unwrap();
        let plan2 = ReleasePlanner::new(&part, two.clone(), settings)
            .unwrap()
            .plan(&request)
            .unwrap();
        let (warm2, _) = ReleasePlanner::new(&part, two.clone(), settings)
            .unwrap()
            .warm_start(&Pose2::IDENTITY, &plan2)
            .unwrap();
        let rougher2 = two.with_mu(1.07 * thesis::MU).unwrap();
        let replanner2 = ReleasePlanner::new(&part, rougher2.clone(), settings).unwrap();
        let v2 = replanner2
            .replan(&request, &warm2)
            .unwrap()
            .release_velocity;
        c.bench_function(
            &format!("warm re-plan {name} (two platforms, first mu + 7 %)"),
            |b| b.iter(|| replanner2.replan(black_box(&request), &warm2).unwrap()),
        );
        // The re-plan's own slide-equivalent: the slide of its velocity on that support (the
        // straddle of two platforms of different μ makes it dearer than the one-platform
        // slide).
        let sim2 = SlideSimulator::new(&part, rougher2).unwrap();
        c.bench_function(
            &format!("slide {name} (two platforms, first mu + 7 %)"),
            |b| {
                b.iter(|| {
                    sim2.final_pose(black_box(&Pose2::IDENTITY), black_box(&v2))
                        .unwrap()
                })
            },
        );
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
