//! Poses, twists and validated quantities: `cargo run -p graspless-core-types --example poses`.

use graspless_core_types::{angle, Mass, Pose2, Twist2, Wrench2};
use nalgebra::Vector2;
use std::f64::consts::PI;

fn main() {
    // A part at (1, 0) turned a quarter turn, and a goal 2 m ahead of it, turned a half turn.
    let part = Pose2::new(1.0, 0.0, PI / 2.0);
    let goal = Pose2::new(1.0, 2.0, PI);
    let rel = part.inverse().compose(&goal);
    println!("part {part:?}\ngoal {goal:?}");
    println!(
        "goal seen from the part: x = {:.3} m, y = {:.3} m, θ = {:.3} rad",
        rel.x, rel.y, rel.theta
    );

    // A body-frame corner point in the world.
    let corner = part.transform_point(Vector2::new(0.1, 0.0));
    println!(
        "corner (0.1, 0) of the part is at ({:.3}, {:.3}) in the world",
        corner.x, corner.y
    );

    // A twist in the body frame, seen in the world; the velocity of that corner.
    let body = Twist2::new(0.2, 0.0, 1.0);
    let world = body.body_to_world(&part);
    println!("body twist {body:?} is {world:?} in the world");
    println!(
        "the corner moves at {:?} (body frame)",
        body.point_velocity(Vector2::new(0.1, 0.0))
    );

    // A force at a point, as a wrench about the origin, and its power.
    let w = Wrench2::from_force_at(Vector2::new(0.0, 1.0), Vector2::new(0.1, 0.0));
    println!(
        "1 N along y at (0.1, 0): {w:?}, power {:.3} W",
        w.power(&body)
    );

    println!("wrap_pi(3π) = {:.6}", angle::wrap_pi(3.0 * PI));
    // Bad input is a typed error.
    println!("Mass::new(1.7) = {:?}", Mass::new(1.7));
    match Mass::new(f64::NAN) {
        Ok(_) => unreachable!(),
        Err(e) => println!("Mass::new(NaN) is refused: {e}"),
    }
}
