//! Two-point contact, depth function and equilibria (eqs. (3.7)–(3.11)), and the boundary
//! parametrisation (eqs. (3.1)–(3.6)).

use graspless_geometry::contact::{contact_at, equilibria};
use graspless_geometry::{FingerSpacing, Part};
use nalgebra::Vector2;

fn ch3_triangle() -> Part {
    graspless_thesis_data::part_file("ch3_triangle").unwrap()
}

/// Independent check of the §3.6 equilibrium: the fingers span the right angle at B with a
/// chord of length 0.06 m; the equilibrium is the chord direction that minimises the
/// distance from the centre of mass to the chord line. Brute force over the chord angle.
#[test]
fn ch3_triangle_equilibrium_matches_direct_minimisation() {
    let part = ch3_triangle();
    let com = part.com(); // file frame: B at origin, C on +x, A on +y
    let l = 0.06;
    let mut best = (f64::INFINITY, 0.0);
    let n = 200_000;
    for k in 1..n {
        let phi = k as f64 / n as f64 * std::f64::consts::FRAC_PI_2;
        // Q on BC at distance l cos φ, P on BA at distance l sin φ (P left of Q seen from
        // the fingers, which are below B).
        let q = Vector2::new(l * phi.cos(), 0.0);
        let p = Vector2::new(0.0, l * phi.sin());
        let e = (q - p) / l;
        let depth = (com - p).x * (-e.y) + (com - p).y * e.x; // signed distance above PQ
        if depth < best.0 {
            best = (depth, phi);
        }
    }
    let eq = equilibria(&part, &FingerSpacing::new(0.06, 0.0).unwrap());
    let ours = eq
        .iter()
        .find(|e| e.contact.pose.theta > 0.0)
        .expect("the AB-BC equilibrium");
    assert!(
        (ours.contact.depth - best.0).abs() < 1e-9,
        "{} vs {}",
        ours.contact.depth,
        best.0
    );
    // θ_o = α − β with β the angle of PQ in the part frame (3.9).
    let theta_direct = best.1; // β = −φ, α = 0
    assert!((ours.contact.pose.theta - theta_direct).abs() < 1e-4);
    // What the thesis prints: 53° (text), x_e = 0.021 m, y_e = 0.003 m.
    assert!((ours.contact.pose.theta.to_degrees() - 53.0).abs() < 0.5);
    assert!((ours.contact.width - 0.021).abs() < 1e-3);
}

#[test]
fn contact_geometry_is_consistent() {
    let part = ch3_triangle();
    let sp = FingerSpacing::new(0.06, 0.01).unwrap();
    for k in 0..200 {
        let t = k as f64 / 200.0;
        let Some(c) = contact_at(part.boundary(), t, &sp) else {
            continue;
        };
        // |PQ| = |A1A2| (3.8).
        assert!(((c.q - c.p).norm() - sp.distance()).abs() < 1e-9);
        // P maps to A1 = origin and Q to A2 under the pose (3.9)-(3.10).
        let a1 = c.pose.transform_point(c.p);
        let a2 = c.pose.transform_point(c.q);
        assert!(a1.norm() < 1e-12);
        assert!((a2 - Vector2::new(0.06, 0.01)).norm() < 1e-9);
        assert!((c.width - c.pose.x).abs() < 1e-15 && (c.depth - c.pose.y).abs() < 1e-15);
    }
}

#[test]
fn spacing_too_wide_has_no_contact_and_bad_spacing_is_refused() {
    let part = ch3_triangle();
    let sp = FingerSpacing::new(1.0, 0.0).unwrap();
    assert!(contact_at(part.boundary(), 0.3, &sp).is_none());
    assert!(equilibria(&part, &sp).is_empty());
    assert!(FingerSpacing::new(0.0, 0.0).is_err());
    assert!(FingerSpacing::new(-0.1, 0.0).is_err());
    assert!(FingerSpacing::new(f64::NAN, 0.0).is_err());
}

#[test]
fn a_square_settles_with_a_corner_between_the_fingers() {
    // A unit square pushed by fingers 0.5 apart. Pushing on one edge is "a push on a single
    // edge", excluded by (3.11b); the equilibria are the four corners centred between the
    // fingers at 45°, the COM √2/2 above the corner and the chord 0.25 above the corner.
    let part = Part::polygon(&[[0., 0.], [1., 0.], [1., 1.], [0., 1.]], 1.0).unwrap();
    let eq = equilibria(&part, &FingerSpacing::new(0.5, 0.0).unwrap());
    for e in &eq {
        assert!(e.contact.complete);
        let th = e.contact.pose.theta.rem_euclid(std::f64::consts::FRAC_PI_2);
        assert!((th - std::f64::consts::FRAC_PI_4).abs() < 1e-6, "{th}");
        let expected = std::f64::consts::SQRT_2 / 2.0 - 0.25;
        assert!(
            (e.contact.depth - expected).abs() < 1e-9,
            "{}",
            e.contact.depth
        );
    }
    assert_eq!(eq.len(), 4);
}

#[test]
fn boundary_parametrisation() {
    let part = ch3_triangle();
    let b = part.boundary();
    let l = 0.05 + 0.1 + (0.05f64.powi(2) + 0.1f64.powi(2)).sqrt();
    assert!((b.perimeter() - l).abs() < 1e-15);
    // Constant speed: equal steps in t are equal steps in arc length along an edge (3.6).
    let (p0, p1, p2) = (b.point(0.01), b.point(0.02), b.point(0.03));
    assert!(((p1 - p0).norm() - (p2 - p1).norm()).abs() < 1e-15);
    for k in 0..100 {
        let t = k as f64 / 100.0 + 0.003;
        let at = b.at(t);
        assert!((b.param_of(at.point).unwrap() - t).abs() < 1e-12);
        assert!(!part.contains(at.point + at.normal * 1e-6));
        assert!(part.contains(at.point - at.normal * 1e-6));
        assert!((at.tangent.norm() - 1.0).abs() < 1e-15);
    }
    assert!(b.param_of(Vector2::new(1.0, 1.0)).is_err());
}

#[test]
fn curved_boundaries_round_trip() {
    for text in [
        r#"{"disk": {"radius": 0.05, "center": [0.2, 0.1]}, "areal_density": 1}"#,
        r#"{"ellipse": {"a": 0.08, "b": 0.03, "rotation": 0.4}, "areal_density": 1}"#,
        r#"{"polygon": [[0,0],[0.08,0],[0.08,0.05],[0,0.05]], "arcs": [{"edge": 1, "radius": 0.03}], "areal_density": 1}"#,
    ] {
        let part = Part::from_json_str(text).unwrap();
        let b = part.boundary();
        for k in 0..97 {
            let t = k as f64 / 97.0;
            let at = b.at(t);
            let back = b.param_of(at.point).unwrap();
            let d = (back - t).abs().min(1.0 - (back - t).abs());
            assert!(d < 1e-9, "{text}: t = {t}, back = {back}");
            assert!(!part.contains(at.point + at.normal * 1e-6), "{text} {t}");
            assert!(part.contains(at.point - at.normal * 1e-6), "{text} {t}");
        }
    }
}

/// The contact by orientation agrees with eq. (3.8)'s contact by `t_p` wherever the latter
/// is a lower-envelope contact, and fills the orientations the first-crossing rule skips.
#[test]
fn contact_by_orientation_agrees_and_fills_the_jump() {
    use graspless_geometry::contact::contact_at_orientation;
    // docs/data/parts/grazing_hexagon.json: its first circle crossing jumps near t_p = 0.1535.
    let part = graspless_thesis_data::part_file("grazing_hexagon").unwrap();
    let sp = FingerSpacing::new(0.05699155036988064, 0.0).unwrap();
    for t in [0.1, 0.15, 0.1535, 0.2, 0.25, 0.3] {
        let c = contact_at(part.boundary(), t, &sp).unwrap();
        let o = contact_at_orientation(&part, &sp, c.pose.theta).unwrap();
        assert!(
            (o.position() - c.pose.position()).norm() < 1e-9,
            "{o:?} vs {c:?}"
        );
    }
    // Just before and after the jump, the t_p family gives θ ≈ 2.5032 and 2.4150; between
    // them the orientation construction still finds contacts where both fingers touch.
    let before = contact_at(part.boundary(), 0.15350746, &sp)
        .unwrap()
        .pose
        .theta;
    let after = contact_at(part.boundary(), 0.15351254, &sp)
        .unwrap()
        .pose
        .theta;
    assert!(before - after > 0.08, "{before} {after}");
    let mid = contact_at_orientation(&part, &sp, 2.44).unwrap();
    // Both fingers touch: A₁ at the agent origin, A₂ at (x_a2, 0).
    let pose = graspless_core_types::Pose2::new(mid.x, mid.y, mid.theta);
    for a in [
        nalgebra::Vector2::zeros(),
        nalgebra::Vector2::new(sp.x_a2, 0.0),
    ] {
        let (_, d) = part.boundary().nearest(pose.inverse_transform_point(a));
        assert!(d < 1e-7, "gap {d}");
    }
    // Far past the basin, A₂ reaches the part's right end first: no two-point contact.
    assert!(contact_at_orientation(&part, &sp, 2.48).is_none());
    assert!(contact_at_orientation(&part, &sp, f64::NAN).is_none());
}
