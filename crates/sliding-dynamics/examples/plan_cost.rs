//! What a cold release plan costs in slides (issue 17 §2): runs `N` plain slides, `N`
//! sensitivity slides or `N` plans of one thesis part (or of all six), so that instruction
//! counts give "plan ÷ one plain slide".
//!
//! `cargo run -p graspless-sliding-dynamics --example plan_cost -- [PART|all] [slide|sensitivity|plan|random|errors|guess] [N] [TOL]`
//! (defaults `all plan 1`, `TOL` the simulator's default 1e-10) prints each plan's slides by
//! kind; `random` plans `N` goals reached by random release velocities around the Table 4.1
//! one (the robustness benchmark's draw, fixed seed: what a rule change costs off the Table
//! 4.1 goal); `errors` prints how far the slide's pose at rest moves from the one at 1e-12 at
//! each step-control tolerance from 1e-5 to 1e-10 (the noise floor under which a trial at a
//! looser tolerance than the last shot's cannot steer it); `guess` computes the default guess
//! for the Table 4.1 goal `N` times (its cost, under callgrind) and prints its residual, the
//! pose at rest of one slide at 1e-12 from it minus the goal (x, y in m, θ in rad, and the
//! position along and across the straight line to the goal), and with `N` > 1 the median and
//! largest residual over `N` goals of the `random` draw. The plain slide is the Table 4.1
//! velocity of the part, the sensitivity slide the same velocity with the final pose's
//! Jacobian, the plan the Table 4.1 goal from the default guess; one platform, the thesis's
//! support. For the ratios, build it as the benches are built (`cargo build --release -p
//! graspless-sliding-dynamics --example plan_cost`: the dev profile's codegen makes a
//! sensitivity slide look cheaper, 1.32 plain slides instead of 1.52 on the rectangle) and
//! count only the measured work under callgrind (setup excluded; deterministic):
//!
//! ```text
//! valgrind --tool=callgrind --toggle-collect='*plan_cost::measure*' --callgrind-out-file=/tmp/cg.out \
//!     target/release/examples/plan_cost rectangle plan 1
//! callgrind_annotate /tmp/cg.out | head -n 20    # "PROGRAM TOTALS": instructions
//! ```
//!
//! and divide the plan's count by the slide's (`N` the same). `PART` is one of triangle,
//! rectangle, pentagon, curved, step, slope.

use graspless_core_types::{Pose2, Twist2};
use graspless_sliding_dynamics::{
    PlanRequest, PlanWork, PlannerSettings, ReleasePlanner, SupportModel,
};
use graspless_thesis_data::ch4 as thesis;

/// What each of the `N` repetitions runs.
#[derive(Clone, Copy, PartialEq)]
enum Kind {
    Slide,
    Sensitivity,
    Plan,
    Random,
    Errors,
    Guess,
}

/// The measured work (callgrind collects inside this function only).
#[inline(never)]
fn measure(
    planner: &ReleasePlanner<'_, graspless_geometry::Part>,
    kind: Kind,
    velocity: &Twist2,
    goals: &[Pose2],
) -> Result<Option<PlanWork>, Box<dyn std::error::Error>> {
    let sim = planner.simulator();
    let step = planner.settings().difference_step;
    let mut work = None;
    for goal in goals {
        match kind {
            Kind::Slide => {
                std::hint::black_box(sim.final_pose(&Pose2::IDENTITY, velocity)?);
            }
            Kind::Sensitivity => {
                std::hint::black_box(sim.final_pose_sensitivity(
                    &Pose2::IDENTITY,
                    velocity,
                    step,
                )?);
            }
            Kind::Errors => {}
            Kind::Guess => {
                std::hint::black_box(planner.default_guess(&Pose2::IDENTITY, goal));
            }
            Kind::Plan | Kind::Random => {
                let plan = planner.plan(&PlanRequest::from_origin(*goal))?;
                if !plan.converged() {
                    return Err(format!("plan did not converge: {:?}", plan.status).into());
                }
                let mut sum = work.unwrap_or_default();
                sum += plan.work;
                work = Some(sum);
            }
        }
    }
    Ok(work)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let which = args.first().map_or("all", String::as_str);
    let kind = match args.get(1).map_or("plan", String::as_str) {
        "slide" => Kind::Slide,
        "sensitivity" => Kind::Sensitivity,
        "plan" => Kind::Plan,
        "random" => Kind::Random,
        "errors" => Kind::Errors,
        "guess" => Kind::Guess,
        other => {
            return Err(format!(
                "unknown kind {other:?} (slide|sensitivity|plan|random|errors|guess)"
            )
            .into())
        }
    };
    let n: usize = args.get(2).map_or(Ok(1), |s| s.parse())?;
    let tolerance: Option<f64> = args.get(3).map(|s| s.parse()).transpose()?;
    let names: Vec<&str> = if which == "all" {
        thesis::PART_NAMES.to_vec()
    } else {
        vec![which]
    };
    let support = SupportModel::new(thesis::MU, thesis::G)?;
    for name in names {
        let part = thesis::part(name).ok_or_else(|| format!("unknown part {name:?}"))??;
        let row = thesis::table_4_1_row(name).ok_or("no Table 4.1 row")?;
        let [vx, vy, omega] = row.planned;
        let velocity = Twist2::new(vx, vy, omega);
        let goal = Pose2::from(row.goal);
        let mut settings = PlannerSettings::default();
        if let Some(t) = tolerance {
            settings.simulation.tolerance = t;
        }
        let planner = ReleasePlanner::new(&part, support.clone(), settings)?;
        if kind == Kind::Errors {
            let sim = planner.simulator();
            let (p0, _) = sim
                .with_tolerance(1e-12)?
                .final_pose(&Pose2::IDENTITY, &velocity)?;
            for t in [1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 3e-10, 1e-10] {
                let (p, _) = sim
                    .with_tolerance(t)?
                    .final_pose(&Pose2::IDENTITY, &velocity)?;
                println!(
                    "{name} at tolerance {t:e}: {:.2e} m, {:+.2e} rad from the pose at 1e-12",
                    (p.position() - p0.position()).norm(),
                    p.theta - p0.theta
                );
            }
            continue;
        }
        if kind == Kind::Guess {
            measure(&planner, kind, &velocity, &vec![goal; n])?;
            guess_residuals(&planner, name, &goal, &velocity, n)?;
            continue;
        }
        let goals: Vec<Pose2> = if kind == Kind::Random {
            random_goals(&planner, &velocity, n)?
        } else {
            vec![goal; n]
        };
        match measure(&planner, kind, &velocity, &goals)? {
            Some(w) => println!(
                "{name}: {n} plan(s), {} plain + {} sensitivity slides ({} loose) in all",
                w.slides, w.sensitivity_slides, w.loose
            ),
            None => println!("{name}: {n} repetition(s)"),
        }
    }
    Ok(())
}

/// The default guess's residual on `goal` (one slide at 1e-12) and, for `n` > 1, the median
/// and largest residual over `n` goals of the `random` draw.
fn guess_residuals(
    planner: &ReleasePlanner<'_, graspless_geometry::Part>,
    name: &str,
    goal: &Pose2,
    velocity: &Twist2,
    n: usize,
) -> Result<(), Box<dyn std::error::Error>> {
    let exact = planner.simulator().with_tolerance(1e-12)?;
    let residual = |goal: &Pose2| -> Result<[f64; 5], Box<dyn std::error::Error>> {
        let guess = planner.default_guess(&Pose2::IDENTITY, goal);
        let (p, _) = exact.final_pose(&Pose2::IDENTITY, &guess)?;
        let (dx, dy) = (p.x - goal.x, p.y - goal.y);
        let d = goal.x.hypot(goal.y).max(f64::MIN_POSITIVE);
        let (ux, uy) = (goal.x / d, goal.y / d);
        Ok([
            dx,
            dy,
            p.theta - goal.theta,
            dx * ux + dy * uy,
            dy * ux - dx * uy,
        ])
    };
    let [x, y, th, along, across] = residual(goal)?;
    println!(
        "{name}: guess residual x {x:+.2e} m, y {y:+.2e} m, θ {th:+.2e} rad \
         (along {along:+.2e} m, across {across:+.2e} m)"
    );
    if n > 1 {
        let goals = random_goals(planner, velocity, n)?;
        let mut pos = Vec::with_capacity(n);
        let mut ang = Vec::with_capacity(n);
        for g in &goals {
            let [x, y, th, ..] = residual(g)?;
            pos.push(x.hypot(y));
            ang.push(th.abs());
        }
        for v in [&mut pos, &mut ang] {
            v.sort_by(f64::total_cmp);
        }
        println!(
            "{name}: over {n} random goals, position median {:.2e} max {:.2e} m, \
             θ median {:.2e} max {:.2e} rad",
            pos[n / 2],
            pos[n - 1],
            ang[n / 2],
            ang[n - 1]
        );
    }
    Ok(())
}

/// `n` goals reached by release velocities drawn uniformly from [½, 3⁄2] × the Table 4.1
/// velocity per component (a fixed-seed generator: the same goals on every run), as the
/// robustness benchmark `cargo xtask sliding-bench` draws them.
fn random_goals(
    planner: &ReleasePlanner<'_, graspless_geometry::Part>,
    velocity: &Twist2,
    n: usize,
) -> Result<Vec<Pose2>, Box<dyn std::error::Error>> {
    let mut state: u64 = 0x9E37_79B9_7F4A_7C15;
    let mut uniform = || {
        // SplitMix64.
        state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        (z ^ (z >> 31)) as f64 / u64::MAX as f64
    };
    (0..n)
        .map(|_| {
            let v = Twist2::new(
                velocity.vx * (0.5 + uniform()),
                velocity.vy * (0.5 + uniform()),
                velocity.omega * (0.5 + uniform()),
            );
            Ok(planner.simulator().final_pose(&Pose2::IDENTITY, &v)?.0)
        })
        .collect()
}
