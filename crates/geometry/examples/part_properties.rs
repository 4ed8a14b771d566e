//! A part file, its mass properties, support friction and two-finger equilibria:
//! `cargo run -p graspless-geometry --example part_properties`.

use graspless_core_types::Twist2;
use graspless_geometry::contact::equilibria;
use graspless_geometry::{FingerSpacing, Part};

fn main() -> Result<(), graspless_geometry::GeometryError> {
    // The thesis's chapter 3 triangle: AB = 0.1 m, BC = 0.05 m, right angle at B, as a part
    // file (the same JSON the CLI reads).
    let part = Part::from_json_str(
        r#"{"name": "ch3 triangle", "polygon": [[0, 0], [0.05, 0], [0, 0.1]],
            "areal_density": 8.1, "support": {"mu": 0.3}}"#,
    )?;
    let com = part.com();
    println!("part: ch3 triangle (AB = 0.1 m, BC = 0.05 m)");
    println!("  mass           {:.6} kg", part.mass());
    println!(
        "  centre of mass ({:.5}, {:.5}) m in the file's frame",
        com.x, com.y
    );
    println!(
        "  inertia        {:.4e} kg·m² about the centre of mass",
        part.inertia()
    );
    println!("  radius         {:.5} m", part.radius());

    // Support friction (eqs. 4.13–4.17) for a slide with spin, μ = 0.3, g = 9.8.
    let twist = Twist2::new(0.1, 0.0, 2.0);
    let support = graspless_geometry::SupportModel::new(0.3, 9.8).expect("a valid support");
    let w = support.load(&part, &twist);
    println!(
        "support load at body twist {twist:?}: F = ({:.4}, {:.4}) N, T = {:.5} N·m",
        w.fx, w.fy, w.torque
    );

    // Two fingers 6 cm apart pushing along +y: the stable orientations (Fig. 3.14).
    let spacing = FingerSpacing::new(0.06, 0.0)?;
    for e in equilibria(&part, &spacing) {
        println!(
            "equilibrium: θ = {:.2}°, width {:.4} m, depth {:.4} m",
            e.contact.pose.theta.to_degrees(),
            e.contact.width,
            e.contact.depth
        );
    }

    // A non-convex outline is refused with a typed error.
    let bad = Part::polygon(&[[0.0, 0.0], [1.0, 0.0], [0.2, 0.2], [0.0, 1.0]], 1.0);
    println!("a reflex quadrilateral: {}", bad.unwrap_err());
    Ok(())
}
