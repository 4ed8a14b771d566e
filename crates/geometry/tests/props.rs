//! Property tests over random convex polygons (convex hulls of random points) and arbitrary
//! input. Case counts follow `PROPTEST_CASES` (`cargo xtask proptest` raises them).

use graspless_core_types::strategies::{any_f64, pose, twist};
use graspless_core_types::{Pose2, Twist2};
use graspless_geometry::contact::{contact_at, equilibria};
use graspless_geometry::strategies::convex_polygon;
use graspless_geometry::{FingerSpacing, Part, SupportModel};
use nalgebra::Vector2;
use proptest::prelude::*;

fn cases(default: u32) -> ProptestConfig {
    ProptestConfig::with_cases(graspless_core_types::strategies::cases(default))
}

proptest! {
    #![proptest_config(cases(64))]

    #[test]
    fn mass_properties_are_invariant_under_rigid_motion(v in convex_polygon(0.2), p in pose(1.0), rho in 0.5f64..50.0) {
        let a = Part::polygon(&v, rho).unwrap();
        let moved: Vec<[f64; 2]> = v
            .iter()
            .map(|q| {
                let w = p.transform_point(Vector2::new(q[0], q[1]));
                [w.x, w.y]
            })
            .collect();
        let b = Part::polygon(&moved, rho).unwrap();
        prop_assert!((a.mass() - b.mass()).abs() <= 1e-10 * a.mass());
        prop_assert!((a.inertia() - b.inertia()).abs() <= 1e-10 * a.inertia());
        let com = p.transform_point(a.com());
        prop_assert!((com - b.com()).norm() <= 1e-10 * a.radius());
    }

    #[test]
    fn centre_of_mass_is_inside(v in convex_polygon(0.2), rho in 0.5f64..50.0) {
        let part = Part::polygon(&v, rho).unwrap();
        prop_assert!(part.contains(Vector2::zeros()));
        // And the support load of a pure translation has no torque about it.
        let w = SupportModel::new(0.5, 9.8).unwrap().load(&part, &Twist2::new(0.3, -0.1, 0.0));
        prop_assert!(w.torque.abs() <= 1e-10 * part.mass() * part.radius());
    }

    #[test]
    fn boundary_parameter_round_trips(v in convex_polygon(0.2), t in 0.0f64..1.0) {
        let part = Part::polygon(&v, 1.0).unwrap();
        let b = part.boundary();
        let back = b.param_of(b.point(t)).unwrap();
        let d = (back - t).abs();
        prop_assert!(d.min(1.0 - d) < 1e-10, "t = {}, back = {}", t, back);
    }

    #[test]
    fn support_power_is_dissipative(v in convex_polygon(0.2), tw in twist(1.0, 20.0)) {
        let part = Part::polygon(&v, 3.0).unwrap();
        let p = SupportModel::new(0.3, 9.8).unwrap().power(&part, &tw);
        prop_assert!(p >= -1e-12);
        // |F| ≤ μ m g.
        let w = SupportModel::new(0.3, 9.8).unwrap().load(&part, &tw);
        prop_assert!(w.force().norm() <= 0.3 * part.mass() * 9.8 * (1.0 + 1e-9));
    }
}

proptest! {
    #![proptest_config(cases(12))]

    /// Each reported equilibrium is a local minimum of the depth function over complete
    /// pushes: nearby contact parameters on either side give no smaller depth.
    #[test]
    fn equilibria_are_local_minima(v in convex_polygon(0.1), frac in 0.4f64..1.0) {
        let part = Part::polygon(&v, 1.0).unwrap();
        // Spacing a fraction of the part's width so that contacts exist.
        let x = frac * part.radius();
        let sp = FingerSpacing::new(x, 0.0).unwrap();
        // Some parts have none at a given spacing (every depth minimum is a push on a single
        // edge, incomplete by (3.11b)); the fixed cases in tests/contact.rs have some.
        for e in equilibria(&part, &sp) {
            prop_assert!(e.contact.complete);
            for dt in [1e-5, 1e-4, -1e-5, -1e-4] {
                if let Some(c) = contact_at(part.boundary(), e.contact.t_p + dt, &sp) {
                    if c.complete {
                        prop_assert!(c.depth >= e.contact.depth - 1e-12,
                            "depth {} at dt {} below minimum {}", c.depth, dt, e.contact.depth);
                    }
                }
            }
        }
    }
}

proptest! {
    #![proptest_config(cases(256))]

    #[test]
    fn constructors_never_panic(
        xs in proptest::collection::vec((any_f64(), any_f64()), 0..8),
        rho in any_f64(), r in any_f64(), a in any_f64(), b in any_f64(),
    ) {
        let v: Vec<[f64; 2]> = xs.iter().map(|(x, y)| [*x, *y]).collect();
        if let Ok(p) = Part::polygon(&v, rho) {
            prop_assert!(p.mass() > 0.0 && p.mass().is_finite());
        }
        let _ = Part::disk(r, rho);
        let _ = FingerSpacing::new(a, b);
        let json = format!(
            r#"{{"ellipse": {{"a": {a:?}, "b": {b:?}}}, "areal_density": {rho:?}}}"#
        );
        let _ = Part::from_json_str(&json);
        let _ = Pose2::try_new(a, b, r);
    }

    #[test]
    fn queries_never_panic(v in convex_polygon(0.2), a in any_f64(), b in any_f64(), c in any_f64()) {
        let part = Part::polygon(&v, 1.0).unwrap();
        let _ = SupportModel::new(0.3, 9.8).unwrap().load(&part, &Twist2::new(a, b, c));
        let _ = part.boundary().point(a);
        let _ = part.boundary().at(b);
        let _ = part.boundary().param_of(Vector2::new(a, b));
        let _ = part.contains(Vector2::new(a, c));
        if let Ok(sp) = FingerSpacing::new(a.abs().min(1.0), b.min(1.0)) {
            let _ = contact_at(part.boundary(), c, &sp);
        }
    }

    #[test]
    fn arbitrary_text_is_a_typed_error(s in ".{0,64}") {
        let _ = Part::from_json_str(&s);
    }
}
