//! Are R and P stable pushes? The check of `stable_push::stability` (thesis §2.1's
//! assumption, Lynch and Mason's stable pushing) on parts from `geometry`:
//!
//! - a wide pusher edge with high friction keeps the part stuck for large radii (and for P);
//!   a point contact never does, and a nearly point-like one not for any radius checked;
//! - on a part symmetric about its x axis the required contact force is normal to the edge,
//!   so stability must agree with the closed-form condition "the line of action crosses the
//!   edge": |τ / F_y| < w / 2 (an independent check of the wrench-cone code);
//! - a push at β to a slanted edge's normal is stable iff μ_c > tan β;
//! - the stable set grows with the pusher friction and with the contact width (nested
//!   cones), and does not depend on the support's friction coefficient or gravity.

use graspless_core_types::strategies::cases;
use graspless_geometry::{Part, ScalarField, SupportModel, SupportPressure};
use graspless_quasistatic_push::stable_push::{PushPrimitives, PusherEdge, StabilityCheck};
use nalgebra::Vector2;
use proptest::prelude::*;

static WEIGHT: std::sync::LazyLock<SupportModel> =
    std::sync::LazyLock::new(|| SupportModel::new(0.3, 9.8).unwrap());

fn square() -> Part {
    Part::polygon(&[[-0.5, -0.5], [0.5, -0.5], [0.5, 0.5], [-0.5, 0.5]], 1.0).unwrap()
}

/// The bottom edge of the unit square, centred, of width `w`.
fn bottom(part: &Part, w: f64, mu: f64) -> PusherEdge {
    PusherEdge::new(
        part,
        Vector2::new(-w / 2.0, -0.5),
        Vector2::new(w / 2.0, -0.5),
        mu,
    )
    .unwrap()
}

fn ch3_triangle() -> Part {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../docs/data/parts/ch3_triangle.json"
    );
    Part::from_file(path).expect("triangle data file")
}

/// The triangle's bottom edge BC (file y = 0), in the body frame.
fn triangle_edge(part: &Part, mu: f64) -> PusherEdge {
    let com = part.com();
    PusherEdge::new(
        part,
        Vector2::new(0.0, 0.0) - com,
        Vector2::new(0.05, 0.0) - com,
        mu,
    )
    .unwrap()
}

#[test]
fn wide_high_friction_pusher_is_stable_for_large_radii() {
    let part = square();
    let check = StabilityCheck::new(&part, bottom(&part, 1.0, 1.0), &WEIGHT).unwrap();
    let radii = check.stable_radii(0.01, 100.0, 60).unwrap();
    assert_eq!(radii.intervals.len(), 1, "{:?}", radii.intervals);
    let iv = radii.intervals[0];
    assert!(iv.open_above && iv.to == 100.0);
    assert!(iv.from > 0.1 && iv.from < 0.5, "{iv:?}");
    assert!(radii.push.stable);
    for r in [1.0, 3.0, 10.0, 100.0] {
        assert!(check.rotation(r).stable, "r = {r}");
    }
    // Turning about a point inside the part cannot be pushed from one side.
    assert!(!check.rotation(0.05).stable);
    assert!(check
        .primitives(&PushPrimitives::new(2.0, 1.0, 1.0).unwrap())
        .both_stable());
}

#[test]
fn point_like_contact_is_not_stable() {
    let part = square();
    let point = PusherEdge::point(&part, Vector2::new(0.0, -0.5), 1.0).unwrap();
    let check = StabilityCheck::new(&part, point, &WEIGHT).unwrap();
    let radii = check.stable_radii(0.01, 100.0, 60).unwrap();
    assert!(radii.intervals.is_empty(), "{:?}", radii.intervals);
    assert!(!radii.push.stable, "a point contact cannot hold the push");
    // A contact 0.1 mm wide on a 1 m part needs radii far beyond the scan.
    let narrow = StabilityCheck::new(&part, bottom(&part, 1e-4, 1.0), &WEIGHT).unwrap();
    assert!(narrow
        .stable_radii(0.01, 100.0, 60)
        .unwrap()
        .intervals
        .is_empty());
}

#[test]
fn stable_radius_shrinks_as_the_contact_widens() {
    let part = square();
    let mut last = f64::INFINITY;
    for w in [0.05, 0.2, 0.5, 1.0] {
        let check = StabilityCheck::new(&part, bottom(&part, w, 1.0), &WEIGHT).unwrap();
        let r = check
            .stable_radii(0.01, 1000.0, 80)
            .unwrap()
            .min_stable_radius()
            .expect("stable for some radius");
        assert!(r < last, "w = {w}: {r} !< {last}");
        last = r;
    }
}

/// The chapter 3 triangle pushed on its short leg BC with a grippy pusher (sandpaper,
/// μ_c = 0.8): R is stable above a small radius, so the robot's r = 0.15 m is stable; the
/// part is not symmetric, so the contact must supply tangential force.
#[test]
fn triangle_on_its_short_leg() {
    let part = ch3_triangle();
    let check = StabilityCheck::new(&part, triangle_edge(&part, 0.8), &WEIGHT).unwrap();
    let radii = check.stable_radii(1e-3, 10.0, 80).unwrap();
    let r0 = radii.min_stable_radius().expect("stable for large radii");
    assert!(r0 > 1e-3 && r0 < 0.15, "{r0}");
    assert!(radii.intervals.last().unwrap().open_above && radii.push.stable);
    assert!(radii.contains(0.15));
    let rep = check.rotation(0.15);
    assert!(rep.stable);
    assert!(rep.required_wrench.fx.abs() > 1e-3 * rep.required_wrench.fy.abs());
}

/// The square turned by β, pushed straight (+y) on its lowest edge: the required force is
/// μ_s m g along +y through the centre of mass, at β to the edge normal, so P is stable iff
/// μ_c > tan β (closed form, independent of the cone code).
fn tilted_push_is_stable(beta: f64, mu: f64) -> bool {
    let (s, c) = beta.sin_cos();
    let rot = |x: f64, y: f64| [c * x - s * y, s * x + c * y];
    let v = [
        rot(-0.5, -0.5),
        rot(0.5, -0.5),
        rot(0.5, 0.5),
        rot(-0.5, 0.5),
    ];
    let part = Part::polygon(&v, 1.0).unwrap();
    let edge = PusherEdge::new(
        &part,
        Vector2::new(v[0][0], v[0][1]),
        Vector2::new(v[1][0], v[1][1]),
        mu,
    )
    .unwrap();
    StabilityCheck::new(&part, edge, &WEIGHT)
        .unwrap()
        .push()
        .stable
}

/// A non-uniform support pressure changes the answer; μ_s and g do not.
#[test]
fn pressure_matters_but_not_its_scale() {
    let part = square();
    let edge = bottom(&part, 0.6, 1.0);
    let a = StabilityCheck::new(&part, edge, &WEIGHT).unwrap();
    let other = SupportModel::new(0.9, 1.6).unwrap();
    let b = StabilityCheck::new(&part, edge, &other).unwrap();
    for r in [0.3, 0.45, 0.6, 2.0] {
        assert!((a.rotation(r).margin - b.rotation(r).margin).abs() < 1e-9);
    }
    // Pressure concentrated away from the pusher (front-heavy): a linear field in y.
    let field = ScalarField::Linear {
        at_origin: 1.0,
        gradient: [0.0, 1.9],
    };
    let pressure = SupportPressure::new(&part, &field).unwrap();
    let support = SupportModel::with_pressure(0.3, pressure).unwrap();
    let c = StabilityCheck::new(&part, edge, &support).unwrap();
    let uniform = a
        .stable_radii(0.05, 50.0, 60)
        .unwrap()
        .min_stable_radius()
        .unwrap();
    let heavy = c
        .stable_radii(0.05, 50.0, 60)
        .unwrap()
        .min_stable_radius()
        .unwrap();
    assert!(
        (heavy - uniform).abs() > 1e-3 * uniform,
        "{heavy} vs {uniform}"
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(64)))]

    /// Independent closed form on the symmetric square: required force normal to the edge,
    /// so R is stable iff the line of action crosses the edge strictly inside.
    #[test]
    fn square_agrees_with_line_of_action_rule(w in 0.05f64..1.0, r in 0.05f64..20.0, mu in 0.05f64..1.5) {
        let part = square();
        let check = StabilityCheck::new(&part, bottom(&part, w, mu), &WEIGHT).unwrap();
        let rep = check.rotation(r);
        let f = rep.required_wrench;
        prop_assert!(f.fx.abs() < 1e-9 * f.fy.abs());
        // Force (0, F) at (x, −1/2) has torque x F about the COM.
        let x = f.torque / f.fy;
        let slack = (w / 2.0 - x.abs()) / (w / 2.0);
        if slack.abs() > 1e-6 {
            prop_assert_eq!(rep.stable, slack > 0.0, "x = {}, w = {}", x, w);
        }
    }

    /// A slanted edge needs μ_c > tan β for P.
    #[test]
    fn slanted_edge_needs_friction(beta in 0.05f64..0.7, mu in 0.02f64..1.5) {
        if (beta.tan() - mu).abs() > 1e-6 {
            prop_assert_eq!(tilted_push_is_stable(beta, mu), mu > beta.tan());
        }
    }

    /// Nested cones: more friction or a wider contact never loses stability.
    #[test]
    fn stability_is_monotone(w in 0.05f64..0.9, r in 0.05f64..20.0, mu in 0.02f64..1.0) {
        let part = ch3_triangle();
        let com = part.com();
        let edge = |w: f64, mu: f64| {
            let c = 0.025;
            PusherEdge::new(&part, Vector2::new(c - w * 0.025, 0.0) - com, Vector2::new(c + w * 0.025, 0.0) - com, mu).unwrap()
        };
        let base = StabilityCheck::new(&part, edge(w, mu), &WEIGHT).unwrap().rotation(r);
        let grippier = StabilityCheck::new(&part, edge(w, 2.0 * mu), &WEIGHT).unwrap().rotation(r);
        let wider = StabilityCheck::new(&part, edge((w * 1.1).min(1.0), mu), &WEIGHT).unwrap().rotation(r);
        if base.stable {
            prop_assert!(grippier.stable && wider.stable);
        }
        prop_assert!(grippier.margin >= base.margin - 1e-12);
    }
}
