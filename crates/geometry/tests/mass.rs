//! Mass properties against closed forms (appendix A), to 1e-12 relative.

use graspless_geometry::{Part, PartSpec, ScalarField, Shape};

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

#[test]
fn rectangle_closed_form() {
    let (w, h, rho) = (0.3, 0.12, 7.5);
    let p = Part::polygon(
        &[
            [1.0, 2.0],
            [1.0 + w, 2.0],
            [1.0 + w, 2.0 + h],
            [1.0, 2.0 + h],
        ],
        rho,
    )
    .unwrap();
    let m = rho * w * h;
    assert!(rel(p.mass(), m) < 1e-12);
    assert!(rel(p.inertia(), m * (w * w + h * h) / 12.0) < 1e-12);
    assert!((p.com().x - (1.0 + w / 2.0)).abs() < 1e-12);
    assert!((p.com().y - (2.0 + h / 2.0)).abs() < 1e-12);
}

#[test]
fn disk_closed_form() {
    let (r, rho) = (0.07, 2700.0 * 0.003);
    let p = Part::disk(r, rho).unwrap();
    let m = rho * std::f64::consts::PI * r * r;
    assert!(rel(p.mass(), m) < 1e-12, "{} vs {m}", p.mass());
    assert!(rel(p.inertia(), m * r * r / 2.0) < 1e-12);
    assert!(p.com().norm() < 1e-14);
}

#[test]
fn ellipse_closed_form() {
    let spec: PartSpec = serde_json::from_str(
        r#"{"ellipse": {"a": 0.2, "b": 0.05, "center": [0.3, -0.1], "rotation": 0.7}, "areal_density": 3.0}"#,
    )
    .unwrap();
    let p = Part::from_spec(&spec).unwrap();
    let m = 3.0 * std::f64::consts::PI * 0.2 * 0.05;
    assert!(rel(p.mass(), m) < 1e-12);
    assert!(rel(p.inertia(), m * (0.04 + 0.0025) / 4.0) < 1e-12);
    assert!((p.com().x - 0.3).abs() < 1e-12 && (p.com().y + 0.1).abs() < 1e-12);
}

#[test]
fn triangle_closed_form() {
    let v = [[0.1, -0.2], [0.5, 0.1], [-0.05, 0.3]];
    let p = Part::polygon(&v, 4.0).unwrap();
    let d = |i: usize, j: usize| (v[i][0] - v[j][0]).powi(2) + (v[i][1] - v[j][1]).powi(2);
    let area = 0.5
        * ((v[1][0] - v[0][0]) * (v[2][1] - v[0][1]) - (v[2][0] - v[0][0]) * (v[1][1] - v[0][1]))
            .abs();
    let m = 4.0 * area;
    assert!(rel(p.mass(), m) < 1e-12);
    assert!(rel(p.inertia(), m * (d(0, 1) + d(1, 2) + d(2, 0)) / 36.0) < 1e-12);
}

/// The chapter 5 triangle: a = 0.2 m, b = 0.17 m, ∠A = π/6, ρ = 200 kg/m².
#[test]
fn chapter5_triangle() {
    let a = std::f64::consts::FRAC_PI_6;
    let p = Part::polygon(
        &[[0.0, 0.0], [0.17, 0.0], [0.2 * a.cos(), 0.2 * a.sin()]],
        200.0,
    )
    .unwrap();
    assert!(rel(p.mass(), 1.7) < 1e-12);
    assert!((p.inertia() - 0.00373).abs() < 5e-6, "{}", p.inertia());
}

/// A step part is two rectangles; a slope part has a closed form too.
#[test]
fn step_and_slope_thickness() {
    let step = Part::from_json_str(
        r#"{"polygon": [[0,0],[0.1,0],[0.1,0.04],[0,0.04]], "volumetric_density": 2700,
            "thickness": {"step": {"normal": [1, 0], "offset": 0.06, "below": 0.002, "above": 0.005}}}"#,
    )
    .unwrap();
    let (m1, m2) = (2700.0 * 0.002 * 0.06 * 0.04, 2700.0 * 0.005 * 0.04 * 0.04);
    assert!(rel(step.mass(), m1 + m2) < 1e-12);
    let cx = (m1 * 0.03 + m2 * 0.08) / (m1 + m2);
    assert!((step.com().x - cx).abs() < 1e-13);
    let i1 = m1 * (0.06f64.powi(2) + 0.04f64.powi(2)) / 12.0 + m1 * (0.03 - cx).powi(2);
    let i2 = m2 * (0.04f64.powi(2) + 0.04f64.powi(2)) / 12.0 + m2 * (0.08 - cx).powi(2);
    assert!(rel(step.inertia(), i1 + i2) < 1e-12);

    // Thickness t0 + k x over [0, L] × [0, H]: m = ρ H (t0 L + k L²/2).
    let slope = Part::from_json_str(
        r#"{"polygon": [[0,0],[0.1,0],[0.1,0.04],[0,0.04]], "volumetric_density": 2700,
            "thickness": {"linear": {"at_origin": 0.001, "gradient": [0.05, 0]}}}"#,
    )
    .unwrap();
    let (l, h, t0, k) = (0.1f64, 0.04f64, 0.001, 0.05);
    let m = 2700.0 * h * (t0 * l + k * l * l / 2.0);
    assert!(rel(slope.mass(), m) < 1e-12);
    let mx = 2700.0 * h * (t0 * l * l / 2.0 + k * l.powi(3) / 3.0);
    assert!((slope.com().x - mx / m).abs() < 1e-13);
}

#[test]
fn arc_polygon_is_between_chord_and_disk() {
    // A square with one edge bulging as a half disk: area = s² + π s²/8.
    let s = 0.1;
    let p = Part::from_json_str(&format!(
        r#"{{"polygon": [[0,0],[{s},0],[{s},{s}],[0,{s}]], "arcs": [{{"edge": 1, "radius": {}}}], "areal_density": 1}}"#,
        s / 2.0
    ))
    .unwrap();
    let area = s * s + std::f64::consts::PI * s * s / 8.0;
    assert!(rel(p.mass(), area) < 1e-12, "{} vs {area}", p.mass());
    // Centroid x: (s²·s/2 + (πs²/8)(s + 4(s/2)/(3π))) / area.
    let cx = (s * s * s / 2.0
        + std::f64::consts::PI * s * s / 8.0 * (s + 2.0 * s / (3.0 * std::f64::consts::PI)))
        / area;
    assert!((p.com().x - cx).abs() < 1e-13);
}

#[test]
fn refuses_bad_parts() {
    use graspless_geometry::GeometryError as E;
    assert!(matches!(
        Part::polygon(&[[0., 0.], [1., 0.]], 1.0),
        Err(E::TooFewVertices(_))
    ));
    assert!(matches!(
        Part::polygon(&[[0., 0.], [2., 0.], [1., 0.3], [2., 2.], [0., 2.]], 1.0),
        Err(E::NonConvex { .. })
    ));
    assert!(matches!(
        Part::polygon(&[[0., 0.], [1., 0.], [2., 0.]], 1.0),
        Err(E::Degenerate)
    ));
    assert!(Part::polygon(&[[0., 0.], [1., f64::NAN], [0., 1.]], 1.0).is_err());
    assert!(Part::polygon(&[[0., 0.], [1., 0.], [0., 1.]], 0.0).is_err());
    assert!(Part::polygon(&[[0., 0.], [1., 0.], [0., 1.]], -2.0).is_err());
    // A pentagram winds twice.
    let star: Vec<[f64; 2]> = (0..5)
        .map(|k| {
            let a = k as f64 * 4.0 * std::f64::consts::PI / 5.0;
            [a.cos(), a.sin()]
        })
        .collect();
    assert!(matches!(
        Part::polygon(&star, 1.0),
        Err(E::SelfIntersecting { .. })
    ));
    // Slope thickness negative somewhere.
    assert!(matches!(
        Part::from_json_str(
            r#"{"polygon": [[0,0],[1,0],[1,1],[0,1]], "volumetric_density": 1,
                "thickness": {"linear": {"at_origin": 0.1, "gradient": [-1, 0]}}}"#
        ),
        Err(E::NonPositiveDensity { .. })
    ));
    assert!(Part::from_json_str("{").is_err());
    assert!(Part::from_json_str(r#"{"polygon": [[0,0],[1,0],[0,1]]}"#).is_err());
    assert!(Part::from_json_str(
        r#"{"disk": {"radius": 1}, "polygon": [[0,0],[1,0],[0,1]], "areal_density": 1}"#
    )
    .is_err());
    let _ = Shape::Disk {
        radius: 1.0,
        center: [0.0, 0.0],
    };
    let _ = ScalarField::Uniform(1.0);
}

#[test]
fn clockwise_input_and_duplicates_are_normalised() {
    let cw = Part::polygon(
        &[[0., 0.], [0., 1.], [0., 1.], [1., 1.], [1., 0.5], [1., 0.]],
        1.0,
    )
    .unwrap();
    let ccw = Part::polygon(&[[0., 0.], [1., 0.], [1., 1.], [0., 1.]], 1.0).unwrap();
    assert!(rel(cw.mass(), ccw.mass()) < 1e-12);
    assert_eq!(
        cw.boundary().pieces().len(),
        4,
        "collinear and duplicate vertices removed"
    );
}

/// A part serialises as its file form and deserialises only through validation.
#[test]
fn serde_round_trip_validates() {
    let step = Part::from_json_str(
        r#"{"polygon": [[0,0],[0.1,0],[0.1,0.04],[0,0.04]], "volumetric_density": 2700, "support": {"mu": 0.2},
            "thickness": {"step": {"normal": [1, 0], "offset": 0.06, "below": 0.002, "above": 0.005}}}"#,
    )
    .unwrap();
    let text = serde_json::to_string(&step).unwrap();
    let back: Part = serde_json::from_str(&text).unwrap();
    assert_eq!(back, step);
    let built = Part::new(
        Shape::Disk {
            radius: 0.1,
            center: [0.0, 0.0],
        },
        ScalarField::Linear {
            at_origin: 2.0,
            gradient: [1.0, 0.0],
        },
    )
    .unwrap();
    let back: Part = serde_json::from_str(&serde_json::to_string(&built).unwrap()).unwrap();
    assert!((back.mass() - built.mass()).abs() < 1e-15);
    assert!(serde_json::from_str::<Part>(
        r#"{"polygon": [[0,0],[1,0],[2,0]], "areal_density": 1}"#
    )
    .is_err());
    // A boundary refuses pieces that do not close.
    let bad = r#"[{"Segment": {"a": [0.0, 0.0], "b": [1.0, 0.0]}}]"#;
    assert!(serde_json::from_str::<graspless_geometry::Boundary>(bad).is_err());
    assert!(serde_json::from_str::<graspless_geometry::Boundary>("[]").is_err());
}
