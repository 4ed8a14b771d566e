//! Property tests over random convex polygons (convex hulls of random points) and arbitrary
//! input. Case counts follow `PROPTEST_CASES` (`cargo xtask proptest` raises them).

use graspless_core_types::strategies::{any_f64, pose, twist};
use graspless_core_types::{Pose2, Twist2};
use graspless_geometry::contact::{contact_at, equilibria};
use graspless_geometry::strategies::convex_polygon;
use graspless_geometry::{FingerSpacing, GeometryError, Part, SupportModel};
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
    #![proptest_config(cases(128))]

    /// The hard parts (slivers, near-collinear vertices, ellipses, arcs; 1 mm to 1 m; step
    /// and slope densities): the centre of mass is inside, a pure translation meets μmg
    /// against it with no torque about the centre of mass, friction never does work and
    /// never exceeds μmg.
    #[test]
    fn support_load_bounds_on_hard_parts(part in graspless_geometry::strategies::part(), tw in twist(1.0, 30.0)) {
        prop_assert!(part.contains(Vector2::zeros()));
        let (mu, g) = (0.4, 9.8);
        let support = graspless_geometry::SupportModel::new(mu, g).unwrap();
        let f = mu * part.mass() * g;
        let w = support.load(&part, &Twist2::new(0.3, -0.4, 0.0));
        prop_assert!((w.fx + 0.6 * f).abs() <= 1e-9 * f && (w.fy - 0.8 * f).abs() <= 1e-9 * f, "{:?}", w);
        prop_assert!(w.torque.abs() <= 1e-9 * f * part.radius(), "{:?}", w);
        let w = support.load(&part, &tw);
        prop_assert!(w.force().norm() <= f * (1.0 + 1e-9));
        prop_assert!(support.power(&part, &tw) >= -1e-12 * f * (tw.vx.hypot(tw.vy) + part.radius() * tw.omega.abs()));
    }

    /// Each reported equilibrium is a local minimum of the depth function over complete
    /// pushes: nearby contact parameters on either side give no smaller depth. A part has
    /// some equilibrium at some finger spacing (fractions 0.2–1.8 of its radius are tried):
    /// a part with none at all fails.
    #[test]
    fn equilibria_are_local_minima(v in convex_polygon(0.1)) {
        let part = Part::polygon(&v, 1.0).unwrap();
        let mut found = 0;
        for frac in [0.2, 0.5, 0.8, 1.1, 1.4, 1.8] {
            let sp = FingerSpacing::new(frac * part.radius(), 0.0).unwrap();
            for e in equilibria(&part, &sp) {
                found += 1;
                prop_assert!(e.contact.complete);
                for dt in [1e-5, 1e-4, -1e-5, -1e-4] {
                    if let Some(c) = contact_at(part.boundary(), e.contact.t_p + dt, &sp) {
                        if c.complete {
                            prop_assert!(c.depth >= e.contact.depth - 1e-12 * part.radius(),
                                "depth {} at dt {} below minimum {}", c.depth, dt, e.contact.depth);
                        }
                    }
                }
            }
        }
        prop_assert!(found > 0, "no equilibrium at any spacing for {:?}", v);
    }
}

proptest! {
    #![proptest_config(cases(256))]

    /// Arbitrary numbers (NaN and infinities included) reach validation through every
    /// constructor: a non-finite input is a `Quantity` error, a non-positive size or density
    /// a `Quantity` error too, never a panic or a part with a non-finite mass.
    #[test]
    fn constructors_never_panic(
        xs in proptest::collection::vec((any_f64(), any_f64()), 0..8),
        rho in any_f64(), r in any_f64(), a in any_f64(), b in any_f64(),
    ) {
        use graspless_core_types::QuantityError;
        use graspless_geometry::{GeometryError, ScalarField, Shape};
        let v: Vec<[f64; 2]> = xs.iter().map(|(x, y)| [*x, *y]).collect();
        let bad_number = |e: &GeometryError| matches!(e, GeometryError::Quantity(_));
        match Part::polygon(&v, rho) {
            Ok(p) => prop_assert!(p.mass() > 0.0 && p.mass().is_finite() && p.inertia().is_finite()),
            Err(e) => {
                let huge = v.iter().flatten().any(|c| c.abs() > graspless_core_types::MAX_LENGTH);
                if v.iter().flatten().any(|c| !c.is_finite()) || !(rho > 0.0 && rho.is_finite()) || huge {
                    prop_assert!(bad_number(&e), "{:?}", e);
                } else {
                    prop_assert!(!bad_number(&e) || v.len() >= 3, "{:?}", e);
                }
            }
        }
        match Part::disk(r, rho) {
            Ok(p) => prop_assert!(p.mass().is_finite() && p.mass() > 0.0),
            // A radius beyond MAX_LENGTH is a Quantity(TooLarge) error.
            Err(e) => prop_assert!(
                bad_number(&e) || matches!(e, GeometryError::Degenerate),
                "{:?}", e
            ),
        }
        if !(r.is_finite() && r > 0.0 && rho.is_finite() && rho > 0.0) {
            prop_assert!(matches!(Part::disk(r, rho), Err(GeometryError::Quantity(_))));
        }
        let max = graspless_core_types::MAX_LENGTH;
        match FingerSpacing::new(a, b) {
            Ok(s) => prop_assert!(a > 0.0 && a <= max && b.abs() <= max && s.distance().is_finite()),
            Err(GeometryError::Quantity(QuantityError::NonFinite { .. })) => prop_assert!(!a.is_finite() || !b.is_finite()),
            Err(GeometryError::Quantity(QuantityError::TooLarge { .. })) => prop_assert!(a.abs() > max || b.abs() > max),
            Err(GeometryError::InvalidSpacing(_)) => prop_assert!(a <= 0.0),
            Err(e) => prop_assert!(false, "unexpected {:?}", e),
        }
        // Ellipses and densities through the part-file form and the constructors.
        let json = format!(
            r#"{{"ellipse": {{"a": {a:?}, "b": {b:?}}}, "areal_density": {rho:?}}}"#
        );
        let _ = Part::from_json_str(&json);
        let ellipse = Part::new(
            Shape::Ellipse { a, b, center: [r, 0.0], rotation: 0.0 },
            ScalarField::Uniform(1.0),
        );
        if ellipse.is_err() && [a, b, r].iter().any(|x| !x.is_finite()) {
            prop_assert!(matches!(ellipse, Err(GeometryError::Quantity(_))), "{:?}", ellipse);
        }
        let square = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        for field in [
            ScalarField::Uniform(rho),
            ScalarField::Linear { at_origin: rho, gradient: [a, b] },
            ScalarField::Step { normal: [a, b], offset: r, below: 1.0, above: rho },
        ] {
            let res = Part::new(Shape::Polygon { vertices: square.to_vec(), arcs: vec![] }, field);
            match res {
                Ok(p) => prop_assert!(p.mass().is_finite() && p.mass() > 0.0),
                Err(e) => prop_assert!(matches!(
                    e,
                    GeometryError::Quantity(_) | GeometryError::NonPositiveDensity { .. } | GeometryError::Degenerate
                ), "{:?}", e),
            }
        }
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
        let (x, y) = (a.abs().min(1.0), b.min(1.0));
        match FingerSpacing::new(x, y) {
            Ok(sp) => {
                let _ = contact_at(part.boundary(), c, &sp);
            }
            // Refused only for what the constructor documents: x_a2 not positive, or a
            // non-finite / beyond-MAX_LENGTH coordinate (a quantity error).
            Err(GeometryError::InvalidSpacing(_)) => prop_assert!(x <= 0.0, "x_a2 {x}"),
            Err(GeometryError::Quantity(_)) => prop_assert!(
                !(x.is_finite() && y.is_finite() && y.abs() <= graspless_core_types::MAX_LENGTH),
                "({x}, {y})"
            ),
            Err(e) => prop_assert!(false, "({x}, {y}): {e:?}"),
        }
    }

    #[test]
    fn arbitrary_text_is_a_typed_error(s in ".{0,64}") {
        let _ = Part::from_json_str(&s);
    }
}

/// Found by `constructors_never_panic`: a disk of radius `f64::MAX` (any density) was
/// refused as `Format("boundary pieces 0 and 0 do not join (gap inf)")`, a malformed-file
/// error, where the radius is the bad number (its area overflows). Lengths beyond
/// `MAX_LENGTH` are now a `Quantity(TooLarge)` error in every constructor.
#[test]
fn huge_lengths_are_quantity_errors() {
    use graspless_core_types::QuantityError::TooLarge;
    use graspless_geometry::GeometryError::Quantity;
    let e = Part::disk(f64::MAX, 1.0).unwrap_err();
    assert!(matches!(e, Quantity(TooLarge { .. })), "{e:?}");
    let e = Part::polygon(&[[0.0, 0.0], [1e300, 0.0], [0.0, 1.0]], 1.0).unwrap_err();
    assert!(matches!(e, Quantity(TooLarge { .. })), "{e:?}");
    let e = graspless_geometry::FingerSpacing::new(1.7e308, 1.7e308).unwrap_err();
    assert!(matches!(e, Quantity(TooLarge { .. })), "{e:?}");
    // A 1 km part is fine.
    assert!(Part::disk(1e3, 1.0).is_ok());
}
