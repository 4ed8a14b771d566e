//! parry2d's GJK/EPA/shape-cast queries on the part's support map against the exact
//! boundary (`Boundary::support`, `Boundary::nearest`) and a bisection on it.

use graspless_core_types::Pose2;
use graspless_geometry::query::{cast_finger, finger_distance, PartShape};
use graspless_geometry::Part;
use nalgebra::Vector2;
use parry2d_f64::shape::SupportMap;

fn parts() -> Vec<(&'static str, Part)> {
    [
        ("triangle", r#"{"polygon": [[0,0],[0.2,0],[0.147,0.085]], "areal_density": 200}"#),
        (
            "curved",
            r#"{"polygon": [[0,0],[0.08,0],[0.08,0.05],[0,0.05]], "arcs": [{"edge": 1, "radius": 0.03}], "areal_density": 8.1}"#,
        ),
        ("ellipse", r#"{"ellipse": {"a": 0.05, "b": 0.02, "rotation": 0.4}, "areal_density": 8.1}"#),
        ("disk", r#"{"disk": {"radius": 0.04}, "areal_density": 1}"#),
    ]
    .into_iter()
    .map(|(n, t)| (n, Part::from_json_str(t).unwrap()))
    .collect()
}

/// The support map is the exact support point, and no boundary sample lies farther out.
#[test]
fn support_map_is_the_exact_support_point() {
    for (name, part) in parts() {
        let shape = PartShape::from(&part);
        let samples = part.boundary().outline(4_000);
        for k in 0..360 {
            let a = k as f64 * std::f64::consts::TAU / 360.0;
            let d = Vector2::new(a.cos(), a.sin());
            let p = shape.local_support_point(parry2d_f64::math::Vector::new(d.x, d.y));
            let p = Vector2::new(p.x, p.y);
            let exact = part.boundary().support(d).1;
            assert!((p - exact).norm() < 1e-15, "{name}");
            let best = samples.iter().map(|q| q.dot(&d)).fold(f64::MIN, f64::max);
            assert!(p.dot(&d) >= best - 1e-15, "{name}: {k}");
            assert!(p.dot(&d) - best < 1e-5 * part.radius(), "{name}: {k}");
        }
    }
}

/// Finger distance: the exact distance to the boundary minus the radius outside, minus
/// (depth + radius) inside.
#[test]
fn finger_distance_matches_the_exact_nearest_point() {
    let pose = Pose2::new(0.3, -0.2, 1.1);
    let mut worst: f64 = 0.0;
    for (name, part) in parts() {
        let r0 = part.radius();
        for k in 0..400 {
            let a = k as f64 * 2.399963; // golden angle
            let rho = r0 * (0.05 + 2.0 * ((k * 37 % 101) as f64 / 100.0));
            let p_body = Vector2::new(a.cos(), a.sin()) * rho;
            let finger = pose.transform_point(p_body);
            for radius in [0.0, 0.004] {
                let ours = finger_distance(&part, &pose, finger, radius);
                let (_, d) = part.boundary().nearest(p_body);
                let exact = if part.contains(p_body) { -d } else { d } - radius;
                let err = (ours - exact).abs();
                worst = worst.max(err / r0);
                assert!(
                    err < 1e-6 * r0,
                    "{name} at {p_body:?}, r = {radius}: {ours} vs {exact}"
                );
            }
        }
    }
    eprintln!("worst relative finger-distance error: {worst:e}");
    let part = &parts()[0].1;
    assert!(finger_distance(part, &pose, Vector2::new(f64::NAN, 0.0), 0.0).is_nan());
    assert!(finger_distance(part, &pose, Vector2::zeros(), -1.0).is_nan());
}

/// The first contact along a ray: the smallest t with the exact distance from the finger's
/// centre to the part equal to its radius (bisection on the exact nearest point); the
/// contact point on the boundary and the inward normal there.
#[test]
fn cast_finger_matches_a_bisection_on_the_exact_boundary() {
    let pose = Pose2::new(-0.1, 0.4, -0.7);
    for (name, part) in parts() {
        let r0 = part.radius();
        for k in 0..48 {
            let a = k as f64 * std::f64::consts::TAU / 48.0;
            let start_b = Vector2::new(a.cos(), a.sin()) * (3.0 * r0);
            // Aim at a point near the COM, off by up to a tenth of the radius.
            let aim = Vector2::new((0.7 * a).sin(), (1.3 * a).cos()) * (0.1 * r0);
            let dir_b = (aim - start_b).normalize();
            for radius in [0.0, 0.005] {
                let gap = |t: f64| {
                    let c = start_b + dir_b * t;
                    let (_, d) = part.boundary().nearest(c);
                    if part.contains(c) {
                        -d - radius
                    } else {
                        d - radius
                    }
                };
                let (mut lo, mut hi) = (0.0, (aim - start_b).norm());
                assert!(gap(lo) > 0.0 && gap(hi) < 0.0);
                for _ in 0..60 {
                    let m = 0.5 * (lo + hi);
                    if gap(m) > 0.0 {
                        lo = m;
                    } else {
                        hi = m;
                    }
                }
                let start = pose.transform_point(start_b);
                let dir = pose.rotate(dir_b);
                let hit = cast_finger(&part, &pose, start, dir, radius, 10.0).unwrap();
                assert!(
                    (hit.distance - lo).abs() < 1e-6 * r0,
                    "{name} {k}: {} vs {lo}",
                    hit.distance
                );
                let p_body = pose.inverse_transform_point(hit.point);
                let (t, d) = part.boundary().nearest(p_body);
                assert!(d < 1e-6 * r0, "{name} {k}: contact {d} m off the boundary");
                // The contact is at the radius from the finger's centre, along the normal.
                let centre = start + dir * hit.distance;
                assert!(((hit.point - centre).norm() - radius).abs() < 1e-6 * r0);
                assert!((hit.normal.norm() - 1.0).abs() < 1e-12);
                // Inward normal: minus the boundary's outward normal away from corners.
                let outward = pose.rotate(part.boundary().at(t).normal);
                let smooth = part
                    .boundary()
                    .at(t - 1e-4)
                    .normal
                    .dot(&part.boundary().at(t + 1e-4).normal)
                    > 1.0 - 1e-6;
                if smooth {
                    assert!(
                        (hit.normal + outward).norm() < 1e-4,
                        "{name} {k}: {:?} vs {outward:?}",
                        hit.normal
                    );
                }
                // Too short a cast, or away from the part: no hit.
                assert!(cast_finger(&part, &pose, start, dir, radius, 0.9 * lo).is_none());
                assert!(cast_finger(&part, &pose, start, -dir, radius, 10.0).is_none());
            }
        }
    }
    let part = &parts()[1].1;
    let pose = Pose2::IDENTITY;
    assert!(cast_finger(
        part,
        &pose,
        Vector2::new(1.0, 0.0),
        Vector2::zeros(),
        0.0,
        1.0
    )
    .is_none());
    assert!(cast_finger(
        part,
        &pose,
        Vector2::new(f64::NAN, 0.0),
        -Vector2::x(),
        0.0,
        1.0
    )
    .is_none());
    // Starting inside: a hit at distance 0.
    let inside = cast_finger(part, &pose, Vector2::zeros(), Vector2::x(), 0.0, 1.0).unwrap();
    assert_eq!(inside.distance, 0.0);
}

/// Regression: the nearest point on a closed ellipse just before its parameter origin
/// (Newton's bracket must wrap around u₀ ≡ u₁; it was clamped at u₀ and 3.6e-5 m off).
#[test]
fn nearest_point_on_a_closed_ellipse_wraps_around_its_origin() {
    let part = &parts()[2].1;
    let p = Vector2::new(0.09064456593320393, 0.0331030612901745);
    let brute = part
        .boundary()
        .outline(100_000)
        .iter()
        .map(|q| (q - p).norm())
        .fold(f64::MAX, f64::min);
    let (_, d) = part.boundary().nearest(p);
    assert!(d <= brute + 1e-15 && brute - d < 1e-9, "{d} vs {brute}");
}

/// parry's generic (dispatched) queries accept the part's shape: `distance`, `contact` and
/// `cast_shapes` against a ball agree with the finger queries, and point projection is the
/// exact nearest point.
#[test]
fn parry_generic_queries_dispatch_to_the_part_shape() {
    use parry2d_f64::math::{Pose, Vector as PV};
    use parry2d_f64::query::{self, PointQuery, ShapeCastOptions};
    use parry2d_f64::shape::{Ball, Shape};
    for (name, part) in parts() {
        let shape = PartShape::from(&part);
        let r0 = part.radius();
        let pose = Pose2::new(0.2, 0.1, 0.5);
        let pos1 = Pose::new(PV::new(pose.x, pose.y), pose.theta);
        let ball = Ball::new(0.003);
        for k in 0..24 {
            let a = k as f64 * std::f64::consts::TAU / 24.0;
            let finger = pose.position() + Vector2::new(a.cos(), a.sin()) * (1.7 * r0);
            let pos2 = Pose::new(PV::new(finger.x, finger.y), 0.0);
            let d = query::distance(&pos1, &shape, &pos2, &ball)
                .unwrap()
                .distance;
            let ours = finger_distance(&part, &pose, finger, 0.003);
            assert!((d - ours).abs() < 1e-6 * r0, "{name} {k}: {d} vs {ours}");
            let c = query::contact(&pos1, &shape, &pos2, &ball, 1.0)
                .unwrap()
                .unwrap();
            assert!((c.dist - ours).abs() < 1e-6 * r0, "{name} {k}");
            let toward = -Vector2::new(a.cos(), a.sin());
            let hit = query::cast_shapes(
                &pos1,
                PV::ZERO,
                &shape,
                &pos2,
                PV::new(toward.x, toward.y),
                &ball,
                ShapeCastOptions::with_max_time_of_impact(10.0),
            )
            .unwrap()
            .unwrap();
            let ours = cast_finger(&part, &pose, finger, toward, 0.003, 10.0).unwrap();
            assert!(
                (hit.time_of_impact - ours.distance).abs() < 1e-6 * r0,
                "{name} {k}: {} vs {}",
                hit.time_of_impact,
                ours.distance
            );
        }
        // Point projection: the exact nearest point, inside or out.
        for p in [
            Vector2::new(0.3 * r0, 0.0),
            Vector2::new(2.0 * r0, 0.4 * r0),
        ] {
            let proj = shape.project_local_point(PV::new(p.x, p.y), false);
            let (t, _) = part.boundary().nearest(p);
            let q = part.boundary().point(t);
            assert!(
                (Vector2::new(proj.point.x, proj.point.y) - q).norm() < 1e-15,
                "{name}"
            );
            assert_eq!(proj.is_inside, part.contains(p), "{name}");
        }
        let aabb = shape.compute_local_aabb();
        assert!(aabb.maxs.x > 0.0 && aabb.mins.x < 0.0);
        let mp = shape.mass_properties(1.0);
        assert!(
            (mp.mass() - part.integrate_area(|_| 1.0)).abs() < 1e-12,
            "{name}"
        );
        assert!(shape.ccd_thickness() > 0.0 && shape.ccd_thickness() <= r0);
    }
}
