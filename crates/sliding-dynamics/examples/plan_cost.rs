//! What a cold release plan costs in slides (issue 17 §2): runs `N` plain slides, `N`
//! sensitivity slides or `N` plans of one thesis part (or of all six), so that instruction
//! counts give "plan ÷ one plain slide".
//!
//! `cargo run -p graspless-sliding-dynamics --example plan_cost -- [PART|all] [slide|sensitivity|plan|random|errors|guess] [N] [TOL]`
//! (defaults `all plan 1`, `TOL` the simulator's default 1e-10) prints each plan's slides by
//! kind; `random` plans `N` goals reached by random release velocities around the Table 4.1
//! one (the robustness benchmark's draw, fixed seed: what a rule change costs off the Table
//! 4.1 goal); `errors` prints how far the slide's pose at rest lies from a converged reference (the
//! slide at 1e-14, itself checked against 1e-12 and 1e-13) at each step-control tolerance
//! from 1e-5 to 1e-10, for the Table 4.1 velocity and `N` random releases (default 20, the
//! draw of `random`; the noise floor under which a trial at a looser tolerance than the
//! last shot's cannot steer it); `platform-errors` the same on two platforms (a second one
//! beyond x = 0.6 of the goal's, its μ 1.2 times the first's); `guess` computes the default
//! guess for the Table 4.1 goal `N` times (its cost, under callgrind) and prints its
//! residual, the pose at rest of one slide at 1e-12 from it minus the goal (x, y in m, θ in
//! rad, and the position along and across the straight line to the goal), and with `N` > 1
//! the median and largest residual over `N` goals of the `random` draw. The plain slide is the Table 4.1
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
    PlanRequest, PlanWork, PlannerSettings, ReleasePlanner, SimulationSettings, SlideSimulator,
    SupportModel,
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
    PlatformErrors,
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
            Kind::Errors | Kind::PlatformErrors => {}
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
        "platform-errors" => Kind::PlatformErrors,
        "guess" => Kind::Guess,
        other => {
            const KINDS: &str = "slide|sensitivity|plan|random|errors|platform-errors|guess";
            return Err(format!("unknown kind {other:?} ({KINDS})").into());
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
            errors(name, &part, &support, &velocity, n)?;
            continue;
        }
        if kind == Kind::PlatformErrors {
            // A second platform beyond x = 0.6 of the goal's, its μ 1.2 times the first's.
            let line = [[0.6 * goal.x, 1.0], [0.6 * goal.x, -1.0]];
            let two = support.with_second_platform(line, 1.2 * thesis::MU)?;
            errors(name, &part, &two, &velocity, n)?;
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

/// `n` goals reached by release velocities drawn by [`random_velocities`].
fn random_goals(
    planner: &ReleasePlanner<'_, graspless_geometry::Part>,
    velocity: &Twist2,
    n: usize,
) -> Result<Vec<Pose2>, Box<dyn std::error::Error>> {
    random_velocities(velocity, n)
        .iter()
        .map(|v| Ok(planner.simulator().final_pose(&Pose2::IDENTITY, v)?.0))
        .collect()
}

/// `n` release velocities drawn uniformly from [½, 3⁄2] × the Table 4.1 velocity per
/// component (a fixed-seed generator: the same draw on every run), as the robustness
/// benchmark `cargo xtask sliding-bench` draws them.
fn random_velocities(velocity: &Twist2, n: usize) -> Vec<Twist2> {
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
            Twist2::new(
                velocity.vx * (0.5 + uniform()),
                velocity.vy * (0.5 + uniform()),
                velocity.omega * (0.5 + uniform()),
            )
        })
        .collect()
}

/// The `errors` mode: how far the pose at rest lies from a converged reference, at each
/// step-control tolerance τ, for the Table 4.1 velocity and `n` random releases (the draw
/// of [`random_velocities`]; `n` = 1 means the default 20). Prints the reference's own
/// convergence (1e-12 against 1e-13 and 1e-14 steps, the reference being the 1e-14 slide),
/// then one line per τ: the Table 4.1 slide's position (m) and orientation (rad) errors
/// and the worst of the random releases', each also in units of τ, the steps taken (with
/// the rejected ones), the worst relative travel-time error of all the releases in units
/// of τ, and whether the sensitivity slide's pose is the plain slide's to the bit.
fn errors(
    name: &str,
    part: &graspless_geometry::Part,
    support: &SupportModel,
    table: &Twist2,
    n: usize,
) -> Result<(), Box<dyn std::error::Error>> {
    let n = if n <= 1 { 20 } else { n };
    let at = |tolerance: f64| {
        SlideSimulator::new(part, support.clone())?.with_settings(SimulationSettings {
            tolerance,
            max_steps: SimulationSettings::MAX_STEPS,
            ..SimulationSettings::default()
        })
    };
    let mut velocities = vec![*table];
    velocities.extend(random_velocities(table, n));
    let reference = at(1e-14)?;
    let refs = velocities
        .iter()
        .map(|v| reference.final_pose(&Pose2::IDENTITY, v))
        .collect::<Result<Vec<_>, _>>()?;
    let dist = |p: &Pose2, q: &Pose2| ((p.position() - q.position()).norm(), p.theta - q.theta);
    for t in [1e-12, 1e-13] {
        let sim = at(t)?;
        let (mut pos, mut ang) = (0.0f64, 0.0f64);
        for (v, r) in velocities.iter().zip(&refs) {
            let (d, a) = dist(&sim.final_pose(&Pose2::IDENTITY, v)?.0, &r.0);
            pos = pos.max(d);
            ang = ang.max(a.abs());
        }
        println!("{name} reference check: at {t:e} the worst of {} releases lies {pos:.1e} m, {ang:.1e} rad from the 1e-14 slide", velocities.len());
    }
    println!(
        "{name}:    tol | Table 4.1: pos m (/tol)   theta rad (/tol)  steps | {n} random: worst pos /tol, worst theta /tol | all: worst time /tol | sens = plain"
    );
    for t in [1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 3e-10, 1e-10] {
        let sim = at(t)?;
        let mut rows = Vec::with_capacity(velocities.len());
        let mut same = true;
        let mut worst_time = 0.0f64;
        for (v, r) in velocities.iter().zip(&refs) {
            let slide = sim.simulate(&Pose2::IDENTITY, v)?;
            let sens = sim.final_pose_sensitivity(&Pose2::IDENTITY, v, 1e-6)?;
            same &= sens.final_pose == slide.final_pose;
            let (d, a) = dist(&slide.final_pose, &r.0);
            worst_time = worst_time.max((slide.travel_time / r.1 - 1.0).abs());
            rows.push((d, a, slide.stats.steps + slide.stats.rejected_steps));
        }
        let (d0, a0, steps) = rows[0];
        let worst_pos = rows[1..].iter().map(|r| r.0).fold(0.0, f64::max);
        let worst_ang = rows[1..].iter().map(|r| r.1.abs()).fold(0.0, f64::max);
        println!(
            "{name}: {t:6.0e} | {d0:8.2e} ({:5.2}) {a0:+9.2e} ({:6.2}) {steps:5} | {:6.2} {:6.2} | {:8.2} | {same}",
            d0 / t,
            a0 / t,
            worst_pos / t,
            worst_ang / t,
            worst_time / t
        );
    }
    Ok(())
}
