//! Support friction load and mass properties: the inner loop of every simulator.

use criterion::{criterion_group, criterion_main, Criterion};
use graspless_core_types::Twist2;
use graspless_geometry::{Part, SupportModel};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let rect = Part::polygon(&[[0.0, 0.0], [0.1, 0.0], [0.1, 0.05], [0.0, 0.05]], 8.1).unwrap();
    let curved = Part::from_json_str(
        r#"{"polygon": [[0,0],[0.08,0],[0.08,0.05],[0,0.05]], "arcs": [{"edge": 1, "radius": 0.03}], "areal_density": 8.1}"#,
    )
    .unwrap();
    let ellipse =
        Part::from_json_str(r#"{"ellipse": {"a": 0.05, "b": 0.02}, "areal_density": 8.1}"#)
            .unwrap();
    let support = SupportModel::new(0.11, 9.8).unwrap();
    for (name, part) in [
        ("rectangle", &rect),
        ("curved", &curved),
        ("ellipse", &ellipse),
    ] {
        c.bench_function(&format!("support_load/{name}/cor_inside"), |b| {
            b.iter(|| support.load(part, black_box(&Twist2::new(0.01, 0.005, 1.0))))
        });
        c.bench_function(&format!("support_load/{name}/cor_far"), |b| {
            b.iter(|| support.load(part, black_box(&Twist2::new(0.5, 0.2, 0.3))))
        });
    }
    let tri = Part::polygon(&[[0.0, 0.0], [0.05, 0.0], [0.0, 0.1]], 1.0).unwrap();
    let spacing = graspless_geometry::FingerSpacing::new(0.06, 0.0).unwrap();
    c.bench_function("contact/equilibria/ch3_triangle", |b| {
        b.iter(|| graspless_geometry::contact::equilibria(black_box(&tri), &spacing))
    });
    c.bench_function("part/new/rectangle", |b| {
        b.iter(|| {
            Part::polygon(
                black_box(&[[0.0, 0.0], [0.1, 0.0], [0.1, 0.05], [0.0, 0.05]]),
                8.1,
            )
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
