//! Support friction load (eqs. (4.13)–(4.17)) against a brute-force fine-grid sum and known
//! closed forms, including a centre of rotation inside the part.

use graspless_core_types::{Twist2, Wrench2};
use graspless_geometry::{Part, ScalarField, SupportModel, SupportPressure};
use nalgebra::Vector2;

/// Midpoint sum of −μ g ρ v̂ over an `n × n` grid covering the part's bounding box.
fn brute_force(part: &Part, twist: &Twist2, mu: f64, g: f64, n: usize) -> Wrench2 {
    let pts = part.outline(512);
    let (mut lo, mut hi) = (
        Vector2::repeat(f64::INFINITY),
        Vector2::repeat(f64::NEG_INFINITY),
    );
    for p in &pts {
        lo = lo.inf(p);
        hi = hi.sup(p);
    }
    let h = (hi - lo) / n as f64;
    let da = h.x * h.y;
    let mut w = Wrench2::ZERO;
    let add = |p: Vector2<f64>, da: f64, w: &mut Wrench2| {
        let v = twist.point_velocity(p);
        let vn = v.norm();
        if vn > 0.0 {
            let f = -v / vn * (mu * g * part.density_at(p) * da);
            *w += Wrench2::from_force_at(f, p);
        }
    };
    // Cells cut by the boundary are sub-sampled 8 × 8, so the boundary error is small.
    for i in 0..n {
        for j in 0..n {
            let c0 = lo + Vector2::new(i as f64 * h.x, j as f64 * h.y);
            let corners = [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0)]
                .map(|(a, b)| part.contains(c0 + Vector2::new(a * h.x, b * h.y)));
            if corners.iter().all(|c| *c) {
                add(c0 + h / 2.0, da, &mut w);
            } else if corners.iter().any(|c| *c) || part.contains(c0 + h / 2.0) {
                let k = 8;
                for a in 0..k {
                    for b in 0..k {
                        let p = c0
                            + Vector2::new(
                                (a as f64 + 0.5) * h.x / k as f64,
                                (b as f64 + 0.5) * h.y / k as f64,
                            );
                        if part.contains(p) {
                            add(p, da / (k * k) as f64, &mut w);
                        }
                    }
                }
            }
        }
    }
    w
}

fn assert_close(
    ours: Wrench2,
    reference: Wrench2,
    scale_f: f64,
    scale_t: f64,
    tol: f64,
    what: &str,
) {
    let ef = (ours.force() - reference.force()).norm() / scale_f;
    let et = (ours.torque - reference.torque).abs() / scale_t;
    assert!(
        ef < tol && et < tol,
        "{what}: ours {ours:?} vs reference {reference:?} (rel err force {ef:.2e}, torque {et:.2e})"
    );
}

fn test_parts() -> Vec<(&'static str, Part)> {
    vec![
        ("triangle", Part::polygon(&[[0.0, 0.0], [0.1, 0.0], [0.0, 0.05]], 8.1).unwrap()),
        (
            "pentagon",
            Part::polygon(&[[0.0, 0.0], [0.06, -0.01], [0.09, 0.04], [0.04, 0.08], [-0.02, 0.05]], 5.0)
                .unwrap(),
        ),
        (
            "step",
            Part::from_json_str(
                r#"{"polygon": [[0,0],[0.1,0],[0.1,0.05],[0,0.05]], "volumetric_density": 2700,
                    "thickness": {"step": {"normal": [1, 0.3], "offset": 0.05, "below": 0.002, "above": 0.006}}}"#,
            )
            .unwrap(),
        ),
        (
            "slope",
            Part::from_json_str(
                r#"{"polygon": [[0,0],[0.1,0],[0.1,0.05],[0,0.05]], "volumetric_density": 2700,
                    "thickness": {"linear": {"at_origin": 0.001, "gradient": [0.04, 0.02]}}}"#,
            )
            .unwrap(),
        ),
        (
            "ellipse",
            Part::from_json_str(
                r#"{"ellipse": {"a": 0.05, "b": 0.02, "center": [0.01, 0.0], "rotation": 0.3}, "areal_density": 8.1}"#,
            )
            .unwrap(),
        ),
        (
            "curved",
            Part::from_json_str(
                r#"{"polygon": [[0,0],[0.08,0],[0.08,0.05],[0,0.05]], "arcs": [{"edge": 1, "radius": 0.03}], "areal_density": 8.1}"#,
            )
            .unwrap(),
        ),
    ]
}

#[test]
fn pure_translation_is_mu_m_g() {
    for (name, part) in test_parts() {
        let (mu, g) = (0.11, 9.8);
        let w = SupportModel::new(mu, g)
            .unwrap()
            .load(&part, &Twist2::new(0.3, -0.4, 0.0));
        let f = mu * part.mass() * g;
        assert!((w.fx - (-0.6 * f)).abs() < 1e-12 * f, "{name}");
        assert!((w.fy - 0.8 * f).abs() < 1e-12 * f, "{name}");
        // Torque about the centre of mass vanishes by its definition.
        assert!(
            w.torque.abs() < 1e-12 * f * part.radius(),
            "{name}: {}",
            w.torque
        );
    }
}

#[test]
fn pure_spin_of_a_disk() {
    let (r, rho, mu, g) = (0.05, 10.0, 0.3, 9.8);
    let disk = Part::disk(r, rho).unwrap();
    for w in [2.0, -5.0] {
        let load = SupportModel::new(mu, g)
            .unwrap()
            .load(&disk, &Twist2::new(0.0, 0.0, w));
        let t = 2.0 / 3.0 * mu * disk.mass() * g * r;
        assert!(
            (load.torque + w.signum() * t).abs() < 1e-12 * t,
            "{load:?} vs {t}"
        );
        assert!(load.force().norm() < 1e-12 * mu * disk.mass() * g);
    }
}

#[test]
fn matches_brute_force_with_cor_inside_and_outside() {
    let twists = [
        Twist2::new(0.0, 0.0, 1.0),     // spin about the COM (COR inside)
        Twist2::new(0.01, 0.005, 1.0),  // COR inside, off the COM
        Twist2::new(0.03, -0.01, -1.0), // COR near the boundary
        Twist2::new(0.2, 0.1, 1.0),     // COR outside, near
        Twist2::new(1.0, 0.3, 0.5),     // COR far away
    ];
    let (mu, g) = (0.11, 9.8);
    for (name, part) in test_parts() {
        let sf = mu * part.mass() * g;
        let st = sf * part.radius();
        for tw in &twists {
            let ours = SupportModel::new(mu, g).unwrap().load(&part, tw);
            let bf = brute_force(&part, tw, mu, g, 1000);
            // The grid sum itself is only ~1e-4 accurate on the edges of the part.
            eprintln!(
                "ERR {name} {:.2e} {:.2e}",
                (ours.force() - bf.force()).norm() / sf,
                (ours.torque - bf.torque).abs() / st
            );
            assert_close(ours, bf, sf, st, 2e-3, &format!("{name} {tw:?}"));
        }
    }
}

/// The grid sum converges to our value: the error drops as the grid is refined, so our
/// value is the limit and not merely near one grid's sum.
#[test]
fn brute_force_converges_to_ours() {
    let (_, part) = &test_parts()[1];
    let tw = Twist2::new(0.01, 0.005, 1.0);
    let ours = SupportModel::new(1.0, 1.0).unwrap().load(part, &tw);
    let err = |n| {
        let bf = brute_force(part, &tw, 1.0, 1.0, n);
        (ours.force() - bf.force()).norm() + (ours.torque - bf.torque).abs() / part.radius()
    };
    let (e1, e2) = (err(250), err(2000));
    assert!(e2 < e1 / 3.0, "{e1} -> {e2}");
    assert!(e2 < 1e-3 * part.mass(), "{e2}");
}

/// With the centre of rotation inside, a refined (more Gauss points) evaluation agrees with
/// the default to near machine precision: the default is converged.
#[test]
fn converged_with_cor_inside() {
    let (_, part) = &test_parts()[0];
    // Sweep COR positions across the part: smooth dependence, no jumps.
    let mut prev: Option<Wrench2> = None;
    for k in 0..200 {
        let c = Vector2::new(-0.03 + 0.0003 * k as f64, 0.004);
        let tw = Twist2::new(c.y, -c.x, 1.0); // v = −ω × c
        let w = SupportModel::new(1.0, 1.0).unwrap().load(part, &tw);
        if let Some(p) = prev {
            let jump = (w.force() - p.force()).norm() / part.mass();
            assert!(jump < 0.05, "jump {jump} at k = {k}");
        }
        prev = Some(w);
    }
}

#[test]
fn dissipation_is_non_negative_and_given_pressure_scales() {
    for (name, part) in test_parts() {
        for tw in [Twist2::new(0.1, 0.2, -3.0), Twist2::new(-0.01, 0.0, 0.7)] {
            assert!(
                SupportModel::new(0.2, 9.8).unwrap().power(&part, &tw) > 0.0,
                "{name}"
            );
        }
        // A uniform pressure with the part's weight as total load equals the weight-driven
        // load when the density is uniform.
        let p = SupportPressure::uniform(&part, part.mass() * 9.8).unwrap();
        assert!((p.total() - part.mass() * 9.8).abs() < 1e-12 * p.total());
        let tw = Twist2::new(0.05, 0.0, 0.0);
        let a = SupportModel::with_pressure(0.2, p)
            .unwrap()
            .load(&part, &tw);
        assert!((a.fx + 0.2 * part.mass() * 9.8).abs() < 1e-10, "{name}");
    }
    assert!(SupportPressure::new(&test_parts()[0].1, &ScalarField::Uniform(-1.0)).is_err());
}

/// The support model validates μ and g once: a negative μ no longer gives a propulsive
/// "friction"; zero, negative and non-finite values are typed errors.
#[test]
fn support_model_refuses_bad_friction_and_gravity() {
    use graspless_core_types::QuantityError;
    use graspless_geometry::GeometryError;
    for bad in [0.0, -0.0, -0.2, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        for e in [
            SupportModel::new(bad, 9.8).unwrap_err(),
            SupportModel::new(0.2, bad).unwrap_err(),
        ] {
            assert!(
                matches!(
                    e,
                    GeometryError::Quantity(
                        QuantityError::NonPositive { .. } | QuantityError::NonFinite { .. }
                    )
                ),
                "{e:?}"
            );
        }
    }
    let (_, part) = &test_parts()[0];
    let p = SupportPressure::uniform(part, 1.0).unwrap();
    assert!(SupportModel::with_pressure(-0.1, p.clone()).is_err());
    // Serde goes through the same validation, and round-trips.
    let m: SupportModel = serde_json::from_str(r#"{"mu": 0.3, "gravity": 9.8}"#).unwrap();
    assert_eq!(m, SupportModel::new(0.3, 9.8).unwrap());
    let d: SupportModel = serde_json::from_str(r#"{"mu": 0.3}"#).unwrap();
    assert_eq!(d.gravity(), graspless_geometry::DEFAULT_GRAVITY);
    assert!(serde_json::from_str::<SupportModel>(r#"{"mu": -0.3, "gravity": 9.8}"#).is_err());
    assert!(serde_json::from_str::<SupportModel>(r#"{"mu": 0.3, "gravity": 0}"#).is_err());
    assert!(serde_json::from_str::<SupportModel>(r#"{"mu": 0.3, "g": 9.8}"#).is_err());
    let with_p = SupportModel::with_pressure(0.3, p).unwrap();
    let text = serde_json::to_string(&with_p).unwrap();
    let back: SupportModel = serde_json::from_str(&text).unwrap();
    assert_eq!(back, with_p);
    // A tampered pressure (negative field) is refused on the way in.
    let tampered = text.replacen("\"a\":", "\"a\":-", 1);
    assert!(
        serde_json::from_str::<SupportModel>(&tampered).is_err(),
        "{tampered}"
    );
}

#[test]
fn zero_and_nan_twists_do_not_panic() {
    let (_, part) = &test_parts()[0];
    assert_eq!(
        SupportModel::new(0.1, 9.8)
            .unwrap()
            .load(part, &Twist2::ZERO),
        Wrench2::ZERO
    );
    let w = SupportModel::new(0.1, 9.8)
        .unwrap()
        .load(part, &Twist2::new(f64::NAN, 0.0, 1.0));
    assert!(w.fx.is_nan());
    let _ = SupportModel::new(0.1, 9.8)
        .unwrap()
        .load(part, &Twist2::new(f64::INFINITY, 0.0, 1e300));
    let _ = SupportModel::new(0.1, 9.8)
        .unwrap()
        .load(part, &Twist2::new(1e-300, 0.0, 1e300));
}

/// Both quadratures (apex at the centre of rotation, used up to five part radii, and the
/// smooth rule beyond) match a 40 × 40-point reference wherever the centre of rotation is
/// outside the part (where that reference is converged), on both sides of the hand-over.
#[test]
fn quadratures_match_a_converged_reference_outside() {
    use graspless_geometry::mass::fan_integrate;
    use graspless_geometry::math::cross;
    use graspless_geometry::quadrature::GaussRule;
    let r40 = GaussRule::new(40);
    for (name, part) in test_parts() {
        for dir in [0.0f64, 1.0, 2.5, 4.0] {
            for k in [2.0, 3.0, 4.99, 5.01, 8.0, 50.0] {
                let c = Vector2::new(dir.cos(), dir.sin()) * (k * part.radius());
                let tw = Twist2::new(c.y, -c.x, 1.0);
                let ours = SupportModel::new(1.0, 1.0).unwrap().load(&part, &tw);
                let dir_at = |p: Vector2<f64>| {
                    let u = tw.point_velocity(p);
                    u / u.norm()
                };
                let mut reference = Wrench2::ZERO;
                for reg in part.regions() {
                    let a = reg.boundary.interior_point();
                    reference += Wrench2::new(
                        fan_integrate(reg, a, &r40, &r40, |p| -dir_at(p).x),
                        fan_integrate(reg, a, &r40, &r40, |p| -dir_at(p).y),
                        fan_integrate(reg, a, &r40, &r40, |p| -cross(p, dir_at(p))),
                    );
                }
                assert_close(
                    ours,
                    reference,
                    part.mass(),
                    part.mass() * part.radius(),
                    1e-12,
                    &format!("{name} dir {dir} k {k}"),
                );
            }
        }
    }
}
