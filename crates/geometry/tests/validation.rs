//! Input hardening: boundaries, shapes and support pressures are refused with a typed error
//! when they are not convex, counter-clockwise, single-wound, or have arcs out of range.

use graspless_geometry::boundary::{Boundary, Piece};
use graspless_geometry::{ArcEdge, GeometryError, Part, ScalarField, Shape, SupportPressure};
use nalgebra::Vector2;
use std::f64::consts::TAU;

fn square(ccw: bool) -> Vec<Piece> {
    let mut v = [
        Vector2::new(0.0, 0.0),
        Vector2::new(1.0, 0.0),
        Vector2::new(1.0, 1.0),
        Vector2::new(0.0, 1.0),
    ];
    if !ccw {
        v.reverse();
    }
    (0..4)
        .map(|i| Piece::Segment {
            a: v[i],
            b: v[(i + 1) % 4],
        })
        .collect()
}

fn arc(u0: f64, u1: f64) -> Piece {
    Piece::Arc {
        centre: Vector2::zeros(),
        semi_a: 1.0,
        semi_b: 0.5,
        rotation: 0.0,
        u0,
        u1,
    }
}

#[test]
fn boundaries_must_be_convex_counter_clockwise_and_wound_once() {
    assert!(Boundary::new(square(true)).is_ok());
    assert!(matches!(
        Boundary::new(square(false)),
        Err(GeometryError::Clockwise { .. })
    ));
    // A reflex vertex: the square with its corner (1, 1) pushed in to (0.4, 0.4).
    let v = [
        Vector2::new(0.0, 0.0),
        Vector2::new(1.0, 0.0),
        Vector2::new(0.4, 0.4),
        Vector2::new(0.0, 1.0),
    ];
    let dart: Vec<Piece> = (0..4)
        .map(|i| Piece::Segment {
            a: v[i],
            b: v[(i + 1) % 4],
        })
        .collect();
    assert!(matches!(
        Boundary::new(dart),
        Err(GeometryError::NonConvex { vertex: 2 })
    ));
    // The square traversed twice.
    let twice: Vec<Piece> = square(true).into_iter().chain(square(true)).collect();
    assert!(matches!(
        Boundary::new(twice),
        Err(GeometryError::SelfIntersecting { turns: 2 })
    ));
    // A full ellipse is fine; an ellipse arc back to its start is too.
    assert!(Boundary::new(vec![arc(0.0, TAU)]).is_ok());
    assert!(Boundary::new(vec![arc(1.0, 1.0 + TAU)]).is_ok());
    // Half an ellipse closed by its chord.
    let half = vec![
        arc(0.0, TAU / 2.0),
        Piece::Segment {
            a: Vector2::new(-1.0, 0.0),
            b: Vector2::new(1.0, 0.0),
        },
    ];
    assert!(Boundary::new(half).is_ok());
}

/// An arc with a huge parameter range is refused at once (it used to make every quadrature
/// loop over its range); so are reversed, empty and non-finite ranges and bad semi-axes.
#[test]
fn arcs_out_of_range_are_typed_errors() {
    for (u0, u1) in [(0.0, 1e12), (0.0, 2.0 * TAU), (1.0, 1.0), (2.0, 1.0)] {
        assert!(
            matches!(
                Boundary::new(vec![arc(u0, u1)]),
                Err(GeometryError::ArcRange { piece: 0, .. })
            ),
            "{u0}..{u1}"
        );
    }
    assert!(matches!(
        Boundary::new(vec![arc(0.0, f64::INFINITY)]),
        Err(GeometryError::Quantity(_))
    ));
    let mut bad = arc(0.0, TAU);
    if let Piece::Arc { semi_b, .. } = &mut bad {
        *semi_b = -0.5;
    }
    assert!(matches!(
        Boundary::new(vec![bad]),
        Err(GeometryError::Quantity(_))
    ));
    // The same through deserialisation.
    let text = serde_json::to_string(&vec![arc(0.0, 1e12)]).unwrap();
    assert!(serde_json::from_str::<Boundary>(&text).is_err());
    let text = serde_json::to_string(&square(false)).unwrap();
    assert!(serde_json::from_str::<Boundary>(&text).is_err());
    let ok = serde_json::to_string(&Boundary::new(square(true)).unwrap()).unwrap();
    assert!(serde_json::from_str::<Boundary>(&ok).is_ok());
}

#[test]
fn arcs_on_missing_or_repeated_edges_are_typed_errors() {
    let base = r#"{"polygon": [[0,0],[0.08,0],[0.08,0.05],[0,0.05]], "areal_density": 1, "arcs": "#;
    let part = |arcs: &str| Part::from_json_str(&format!("{base}{arcs}}}"));
    assert!(part(r#"[{"edge": 1, "radius": 0.03}]"#).is_ok());
    assert!(matches!(
        part(r#"[{"edge": 4, "radius": 0.03}]"#),
        Err(GeometryError::InvalidArc { edge: 4, .. })
    ));
    assert!(matches!(
        part(r#"[{"edge": 1, "radius": 0.03}, {"edge": 1, "radius": 0.05}]"#),
        Err(GeometryError::DuplicateArc { edge: 1 })
    ));
    assert!(part(r#"[{"edge": 1, "radius": 0.03}, {"edge": 3, "radius": 0.03}]"#).is_ok());
}

/// An arc on an edge whose end vertex the validation removes as collinear would span the
/// merged, longer edge: the file's outline (the arc meeting the next straight edge at a
/// reflex turn, a non-convex part) was silently made a convex one. Here vertex 1 is 1.2e-7
/// off the line of its neighbours (the part a property test of the sliding reference found).
/// Refused, either orientation; an arc on the closing edge of a list that repeats its first
/// vertex at the end (a duplicate, not a collinear vertex) is still fine.
#[test]
fn an_arc_whose_end_vertex_is_collinear_is_refused() {
    let v = [
        [0.016449756285089066, 0.010597431573400894],
        [-8.674764107070824e-8, 8.674764107070824e-8],
        [-0.016449756285089073, -0.010597431573400887],
        [0.010597431573400894, -0.016449756285089066],
    ];
    let part = |vertices: Vec<[f64; 2]>, edge: usize| {
        Part::new(
            Shape::Polygon {
                vertices,
                arcs: vec![ArcEdge {
                    edge,
                    radius: 0.034272567525671344,
                }],
            },
            ScalarField::Uniform(51.0),
        )
    };
    assert!(matches!(
        part(v.to_vec(), 0),
        Err(GeometryError::InvalidArc { edge: 0, .. })
    ));
    // Clockwise: edge 1 of the reversed list runs from the kept vertex 2 to the collinear 1.
    let rev: Vec<[f64; 2]> = v.iter().rev().copied().collect();
    assert!(matches!(
        part(rev, 1),
        Err(GeometryError::InvalidArc { edge: 1, .. })
    ));
    // An arc on the edge that ends at the far vertex is not affected.
    assert!(part(v.to_vec(), 2).is_ok());
    let closed = |edge| {
        Part::from_json_str(&format!(
            r#"{{"polygon": [[0,0],[0.08,0],[0.08,0.05],[0,0.05],[0,0]], "areal_density": 1,
                "arcs": [{{"edge": {edge}, "radius": 0.05}}]}}"#
        ))
    };
    assert!(closed(3).is_ok());
    assert!(closed(1).is_ok());
}

/// A support pressure deserialises only through validation.
#[test]
fn support_pressure_deserialises_through_validation() {
    let part = Part::disk(0.05, 10.0).unwrap();
    let field = ScalarField::Linear {
        at_origin: 2.0,
        gradient: [10.0, 0.0],
    };
    let p = SupportPressure::new(&part, &field).unwrap();
    let text = serde_json::to_string(&p).unwrap();
    let back: SupportPressure = serde_json::from_str(&text).unwrap();
    assert_eq!(back, p);
    let value: serde_json::Value = serde_json::from_str(&text).unwrap();
    // Negative pressure somewhere, a wrong total, or no regions at all.
    let mut neg = value.clone();
    neg["regions"][0]["a"] = serde_json::json!(-5.0);
    assert!(serde_json::from_value::<SupportPressure>(neg).is_err());
    let mut total = value.clone();
    total["total"] = serde_json::json!(1e6);
    assert!(serde_json::from_value::<SupportPressure>(total).is_err());
    let mut empty = value.clone();
    empty["regions"] = serde_json::json!([]);
    assert!(serde_json::from_value::<SupportPressure>(empty).is_err());
    let mut bad_boundary = value;
    bad_boundary["regions"][0]["boundary"][0]["Arc"]["u1"] = serde_json::json!(1e12);
    assert!(serde_json::from_value::<SupportPressure>(bad_boundary).is_err());
}

/// A part file's errors name the file and its kind: an unreadable one, a malformed one and
/// one describing an invalid part.
#[test]
fn part_file_errors_name_the_file() {
    let dir = std::env::temp_dir();
    let path = |name: &str| dir.join(format!("graspless-geometry-{}-{name}", std::process::id()));
    let missing = path("missing.json");
    match Part::from_file(&missing) {
        Err(e @ GeometryError::Io { .. }) => {
            let m = e.to_string();
            assert!(m.starts_with("cannot read part file "), "{m}");
            assert!(m.contains(&missing.display().to_string()), "{m}");
        }
        other => panic!("{other:?}"),
    }
    for (name, text, inner) in [
        (
            "typo.json",
            r#"{"polygon": [[0,0],[1,0],[0,1]], "areal_density": 1, "frction": 1}"#,
            "unknown field `frction`",
        ),
        (
            "nonconvex.json",
            r#"{"polygon": [[0,0],[2,0],[1,0.3],[2,2],[0,2]], "areal_density": 1}"#,
            "",
        ),
    ] {
        let p = path(name);
        std::fs::write(&p, text).unwrap();
        let e = Part::from_file(&p).unwrap_err();
        std::fs::remove_file(&p).unwrap();
        match &e {
            GeometryError::PartFile { path, source } => {
                assert_eq!(path, &p.display().to_string());
                assert!(!matches!(**source, GeometryError::PartFile { .. }));
            }
            other => panic!("{name}: {other:?}"),
        }
        let m = e.to_string();
        assert!(
            m.starts_with(&format!("part file {}: ", p.display())),
            "{m}"
        );
        assert!(m.contains(inner), "{m}");
    }
}
