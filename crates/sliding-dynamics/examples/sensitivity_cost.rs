//! The cost of a sensitivity slide against a plain slide, for instruction counts (issue 17):
//! one of the thesis's six parts released at its Table 4.1 velocity, on one platform or on
//! two (the boundary at 60 % of the Table 4.1 goal's x, both μ = `thesis::MU` but the first
//! ×1.07, as in `benches/sliding.rs`), `N` slides of one kind after one warm-up slide:
//!
//! ```text
//! cargo run --release -p graspless-sliding-dynamics --example sensitivity_cost -- \
//!     [part] [platforms: 1|2] [kind: plain|sensitivity] [N]
//! ```
//!
//! (defaults: `rectangle 1 sensitivity 1`). One slide's instructions are the difference of two
//! counts, e.g. for the rectangle on two platforms:
//!
//! ```text
//! cargo build --release -p graspless-sliding-dynamics --example sensitivity_cost
//! for n in 0 20; do for kind in plain sensitivity; do
//!   valgrind --tool=callgrind --callgrind-out-file=/dev/null \
//!     target/release/examples/sensitivity_cost rectangle 2 $kind $n 2>&1 | grep refs
//! done; done
//! ```
//!
//! `(refs(sensitivity, 20) − refs(sensitivity, 0)) / (refs(plain, 20) − refs(plain, 0))` is what
//! a sensitivity slide costs in plain slides. The plain slide is `final_pose` (what the
//! release planner takes), the sensitivity slide `final_pose_sensitivity`.

use graspless_core_types::{Pose2, Twist2};
use graspless_sliding_dynamics::{SlideSimulator, SupportModel};
use graspless_thesis_data::ch4 as thesis;
use std::hint::black_box;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let arg = |i: usize, default: &str| args.get(i).cloned().unwrap_or_else(|| default.into());
    let name = arg(0, "rectangle");
    let platforms: u32 = arg(1, "1").parse()?;
    let kind = arg(2, "sensitivity");
    let n: usize = arg(3, "1").parse()?;
    let part = thesis::part(&name).ok_or_else(|| format!("no thesis part {name:?}"))??;
    let row = thesis::table_4_1_row(&name).ok_or("no Table 4.1 row")?;
    let one = SupportModel::new(thesis::MU, thesis::G)?;
    let support = match platforms {
        1 => one,
        2 => {
            let xb = 0.6 * row.goal[0];
            one.with_second_platform([[xb, 1.0], [xb, -1.0]], thesis::MU)?
                .with_mu(1.07 * thesis::MU)?
        }
        _ => return Err(format!("platforms must be 1 or 2, got {platforms}").into()),
    };
    let sim = SlideSimulator::new(&part, support)?;
    let v = Twist2::new(row.planned[0], row.planned[1], row.planned[2]);
    let start = Pose2::IDENTITY;
    let slide = |sim: &SlideSimulator<_>| -> Result<Pose2, Box<dyn std::error::Error>> {
        Ok(match kind.as_str() {
            "plain" => sim.final_pose(black_box(&start), black_box(&v))?.0,
            "sensitivity" => {
                sim.final_pose_sensitivity(black_box(&start), black_box(&v), 1e-7)?
                    .final_pose
            }
            _ => return Err(format!("kind must be plain or sensitivity, got {kind:?}").into()),
        })
    };
    // The warm-up slide (the part's regions keep their quadrature nodes from it on).
    let rest = slide(&sim)?;
    for _ in 0..n {
        black_box(slide(&sim)?);
    }
    // Every digit (the shortest representation that reads back to the same bits): a
    // change that must keep the slide bit-identical is checked on this line.
    println!(
        "{name} on {platforms} platform(s), {kind} x {n}: rests at ({:?}, {:?}, {:?})",
        rest.x, rest.y, rest.theta
    );
    Ok(())
}
