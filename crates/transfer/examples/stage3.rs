//! Issue 17, stage 3 measured: the example task with a second platform
//! (`docs/data/tasks/rectangle_two_platforms.json`) under ±10 % friction error on each
//! platform independently, sensor noise on: open loop, identify + correct, identify + tilt,
//! each on the release its own screening chooses; then identify + tilt on the best release
//! at the start's orientation (the slide does the turn), whose orientation the tilt cannot
//! fix (see `graspless_transfer::stage3`).
//!
//! `cargo run --release -p graspless-transfer --example stage3 -- [RUNS] [--max-tilt-accel A]
//! [--only-tilt] [--trace] [--change-weight W] [--first-mu-sigma S] [--worst N] [--hedge-sigmas K] [--recourse-time T]` (default 10 runs, the table used 1000; `--max-tilt-accel` the
//! actuators' acceleration limit in rad/s² instead of the task's; `--only-tilt`, or the
//! environment variable `STAGE3_ONLY_TILT`, only the identify + tilt rows). The tilt rows
//! also say what happened after the stop: the runs whose part restarted while the platform
//! levelled, and how far it moved. `--trace` instead runs the identify + tilt runs in detail
//! and measures the controller (issue 17 §3): the largest change of the commanded tilt per
//! tick in the last 0.1 s before the stop and before that, and the μ₂ estimate's error
//! while the part straddles the line (relative to the true μ₂, and in its own standard
//! deviations); then prints the commands of run 0 over its last 0.15 s before the stop.
//! `--change-weight` and `--first-mu-sigma` set the stage-3 controller's settings of those
//! names (0 and 0: the controller before issue 17 §3's fixes); `--hedge-sigmas K` and
//! `--recourse-time T` the guidance's hedge (K 0: the certainty-equivalent law before it),
//! `--model-noise` and `--pull-share` those settings. `--worst N` after the tilt
//! row re-runs its N worst runs (by position error) in detail and prints each one's
//! timeline: the true frictions and the identified μ₁, when the footprint reaches the
//! second platform and is wholly on it, the speed, the command and the tilt, whether the
//! command is at the pull's cap and the actuators at their rate limit, the guidance's
//! predicted stop's miss over time, the tilt at the stop and what the leveling did.

use graspless_geometry::support::Footprint;
use graspless_transfer::{execute_with, sensor_seed, support_of_run, PreparedStage, TiltRun};
use graspless_transfer::{
    monte_carlo_with, Feedback, MonteCarlo, MonteCarloRequest, ReleaseOrientation, RunMode,
    TrackedRelease, TransferCandidate, TransferPlanner, TransferTask,
};
use rayon::prelude::*;
use std::time::Instant;

/// The release corrections' slides (the re-plan on the identified μ), if any were made.
fn correction_slides(m: &MonteCarlo) {
    let mut slides: Vec<usize> = m
        .samples
        .iter()
        .filter_map(|s| s.correction.map(|c| c.simulations))
        .collect();
    if slides.is_empty() {
        return;
    }
    slides.sort_unstable();
    let mean = slides.iter().sum::<usize>() as f64 / slides.len() as f64;
    println!(
        "{:16} corrections: {} re-plans, slides mean {mean:.2}, median {}, max {}",
        "",
        slides.len(),
        slides[slides.len() / 2],
        slides[slides.len() - 1],
    );
}

/// Median, p95 and max of `v` (sorted here), formatted with `scale`.
fn spread(v: &mut [f64], scale: f64) -> String {
    v.sort_by(f64::total_cmp);
    let at = |q: f64| v[((q * v.len() as f64).ceil() as usize).clamp(1, v.len()) - 1] * scale;
    format!("{:.3} / {:.3} / {:.3}", at(0.5), at(0.95), at(1.0))
}

/// What `--trace` measures of one detailed stage-3 run.
struct Trace {
    /// The largest |Δ command| (either angle, rad) per tick in the last 0.1 s before the stop.
    jump_end: f64,
    /// The same before the last 0.1 s.
    jump_before: f64,
    /// The largest |command| in the last 0.1 s before the stop (rad).
    command_end: f64,
    /// The largest |μ̂₂ − μ₂| / μ₂ while the footprint straddles the line.
    mu_straddle: f64,
    /// The largest |μ̂₂ − μ₂| / σ̂ there.
    z_straddle: f64,
    /// |μ̂₂ − μ₂| / μ₂ at the stop.
    mu_stop: f64,
    /// The largest overshoot while straddling: how far (relative to μ₂) the estimate went
    /// past the truth from the prior's side.
    overshoot: f64,
    /// |μ̂₂ − μ₂| / μ₂ when the footprint is first wholly on the second platform.
    mu_entered: f64,
}

fn trace_of(
    run: &TiltRun,
    truth: &graspless_geometry::SupportModel,
    part: &graspless_geometry::Part,
) -> Option<Trace> {
    let stop = run.stop?.t;
    let mu2 = truth.second_platform()?.mu();
    let steer: Vec<_> = run.samples.iter().filter(|s| s.t < stop - 1e-9).collect();
    let mut t = Trace {
        jump_end: 0.0,
        jump_before: 0.0,
        command_end: 0.0,
        mu_straddle: 0.0,
        z_straddle: 0.0,
        mu_stop: 0.0,
        overshoot: 0.0,
        mu_entered: f64::NAN,
    };
    let side = (steer.first()?.mu - mu2).signum();
    for w in steer.windows(2) {
        let (a, b) = (w[0].command, w[1].command);
        let d = (b.alpha - a.alpha).abs().max((b.beta - a.beta).abs());
        if w[1].t >= stop - 0.1 {
            t.jump_end = t.jump_end.max(d);
        } else {
            t.jump_before = t.jump_before.max(d);
        }
    }
    for s in &steer {
        if s.t >= stop - 0.1 {
            t.command_end = t
                .command_end
                .max(s.command.alpha.abs().max(s.command.beta.abs()));
        }
        match truth.footprint(part, &s.pose) {
            Footprint::Straddling { .. } => {
                let e = (s.mu - mu2).abs();
                t.mu_straddle = t.mu_straddle.max(e / mu2);
                t.z_straddle = t.z_straddle.max(e / s.sigma.max(1e-12));
                t.overshoot = t.overshoot.max(-side * (s.mu - mu2) / mu2);
            }
            Footprint::Second if t.mu_entered.is_nan() => {
                t.mu_entered = (s.mu - mu2).abs() / mu2;
            }
            _ => {}
        }
    }
    t.mu_stop = steer.last().map_or(0.0, |s| (s.mu - mu2).abs() / mu2);
    Some(t)
}

/// `--trace`: `runs` detailed identify + tilt runs (seed 7, as the Monte Carlo's).
fn trace(
    part: &graspless_geometry::Part,
    c: &TransferCandidate,
    prepared: &dyn PreparedStage,
    mode: &RunMode<'_>,
    runs: usize,
) -> Result<(), Box<dyn std::error::Error>> {
    let out: Vec<(Trace, TiltRun, f64, f64)> = (0..runs)
        .into_par_iter()
        .map(|k| {
            let truth = support_of_run(mode.nominal, 0.1, 7, k).unwrap();
            let r = execute_with(part, c, prepared, mode, &truth, sensor_seed(7, k), true).unwrap();
            let (e1, s1) = r.identification.as_ref().map_or((f64::NAN, f64::NAN), |i| {
                ((i.mu - truth.mu()) / truth.mu(), i.sigma / i.mu)
            });
            let run = r.stage3.expect("a tilt run");
            (
                trace_of(&run, &truth, part).expect("it stopped"),
                run,
                e1,
                s1,
            )
        })
        .collect();
    let mut e1: Vec<f64> = out.iter().map(|o| o.2.abs()).collect();
    let mut s1: Vec<f64> = out.iter().map(|o| o.3).collect();
    println!(
        "  μ₁ identified while pushing: |error| / μ₁ {} %, σ / μ₁ {} %",
        spread(&mut e1, 1e2),
        spread(&mut s1, 1e2)
    );
    let pick = |f: fn(&Trace) -> f64| out.iter().map(|o| f(&o.0)).collect::<Vec<_>>();
    println!("{runs} detailed runs (median / p95 / max over the runs):");
    println!(
        "  peak |Δ command| per tick, last 0.1 s before the stop: {} mrad",
        spread(&mut pick(|t| t.jump_end), 1e3)
    );
    println!(
        "  peak |Δ command| per tick, before the last 0.1 s:      {} mrad",
        spread(&mut pick(|t| t.jump_before), 1e3)
    );
    println!(
        "  peak |command|, last 0.1 s before the stop:            {} mrad",
        spread(&mut pick(|t| t.command_end), 1e3)
    );
    println!(
        "  peak |μ̂₂ − μ₂| / μ₂ while straddling:                  {} %",
        spread(&mut pick(|t| t.mu_straddle), 1e2)
    );
    println!(
        "  peak |μ̂₂ − μ₂| / σ̂ while straddling:                   {}",
        spread(&mut pick(|t| t.z_straddle), 1.0)
    );
    println!(
        "  overshoot past μ₂ while straddling (/ μ₂):             {} %",
        spread(&mut pick(|t| t.overshoot), 1e2)
    );
    println!(
        "  |μ̂₂ − μ₂| / μ₂ when wholly on platform 2:             {} %",
        spread(&mut pick(|t| t.mu_entered), 1e2)
    );
    println!(
        "  |μ̂₂ − μ₂| / μ₂ at the stop:                            {} %",
        spread(&mut pick(|t| t.mu_stop), 1e2)
    );
    let within = out
        .iter()
        .filter(|o| o.1.status == graspless_transfer::TiltStatus::Reached)
        .count();
    println!("  reached {within} of {runs}");
    let run = &out[0].1;
    let stop = run.stop.map_or(f64::INFINITY, |s| s.t);
    println!("run 0: stop at {stop:.3} s; t, command (α, β), tilt (α, β) mrad, speed of the estimate n/a");
    for s in run
        .samples
        .iter()
        .filter(|s| s.t >= stop - 0.15 && s.t < stop + 0.02)
    {
        println!(
            "  {:.3}  cmd ({:8.3}, {:8.3})  tilt ({:8.3}, {:8.3})  μ̂₂ {:.5}",
            s.t,
            1e3 * s.command.alpha,
            1e3 * s.command.beta,
            1e3 * s.tilt.alpha,
            1e3 * s.tilt.beta,
            s.mu
        );
    }
    Ok(())
}

/// `--worst N`: the `n` worst runs of `m` (by position error) again in detail, each one's
/// timeline (see the module docs).
#[allow(clippy::too_many_arguments)]
fn worst(
    part: &graspless_geometry::Part,
    c: &TransferCandidate,
    prepared: &dyn PreparedStage,
    mode: &RunMode<'_>,
    m: &MonteCarlo,
    goal: graspless_core_types::Pose2,
    limits: &graspless_transfer::stage3::TiltLimits,
    pull_share: f64,
    n: usize,
) -> Result<(), Box<dyn std::error::Error>> {
    let mut order: Vec<usize> = (0..m.samples.len()).collect();
    order.sort_by(|&a, &b| {
        m.samples[b]
            .position_error
            .total_cmp(&m.samples[a].position_error)
    });
    let g = mode.nominal.gravity();
    // The runs beyond 1 mm by the true μ₂'s offset from the nominal and the sign of the
    // push's μ₁ error: where the misses come from.
    let nominal2 = mode.nominal.second_platform().map_or(f64::NAN, |s| s.mu());
    let mut bins = [[(0usize, 0usize); 2]; 4];
    for s in &m.samples {
        let d = s.friction2.map_or(0.0, |f| f / nominal2 - 1.0);
        let b = (((d + 0.1) / 0.05).floor() as usize).min(3);
        let e1 = s.identification.as_ref().map_or(0.0, |i| i.mu - s.friction);
        let cell = &mut bins[b][usize::from(e1 > 0.0)];
        cell.1 += 1;
        if s.position_error > 1e-3 {
            cell.0 += 1;
        }
    }
    println!("  beyond 1 mm / runs by μ₂ − nominal (rows) and the identified μ₁ low | high:");
    for (b, row) in bins.iter().enumerate() {
        println!(
            "    μ₂ {:+3} … {:+3} %: {:3} / {:3} | {:3} / {:3}",
            -10 + 5 * b as i32,
            -5 + 5 * b as i32,
            row[0].0,
            row[0].1,
            row[1].0,
            row[1].1
        );
    }
    for &k in order.iter().take(n) {
        let truth = support_of_run(mode.nominal, 0.1, 7, k)?;
        let r = execute_with(part, c, prepared, mode, &truth, sensor_seed(7, k), true)?;
        let Some(run) = r.stage3.as_ref() else {
            continue;
        };
        let mu2 = truth.second_platform().map_or(f64::NAN, |s| s.mu());
        let mu1_id = r.identification.as_ref().map_or(f64::NAN, |i| i.mu);
        println!(
            "run {k}: error {:.3} mm ({:.3} mm in the Monte Carlo), {:.2} mrad; μ₁ {:.4} (identified {:.4}, {:+.1} %), μ₂ {mu2:.4}; restarts {}, creep {:.4} mm",
            1e3 * r.position_error,
            1e3 * m.samples[k].position_error,
            1e3 * r.orientation_error,
            truth.mu(),
            mu1_id,
            1e2 * (mu1_id - truth.mu()) / truth.mu(),
            run.restarts,
            1e3 * run.creep,
        );
        let wholly = run
            .samples
            .iter()
            .find(|s| truth.footprint(part, &s.pose) == Footprint::Second)
            .map(|s| s.t);
        let stop = run.stop.map_or(f64::INFINITY, |s| s.t);
        let at_stop = run.samples.iter().rev().find(|s| s.t < stop - 1e-9);
        println!(
            "  entry {:?} s, wholly on platform 2 {:?} s, stop {stop:.3} s at ({:.4}, {:.4}) m, tilt at the stop {}, end {:.3} s; final miss ({:+.3}, {:+.3}) mm",
            run.entry.map(|e| (e.t * 1e3).round() / 1e3),
            wholly.map(|t| (t * 1e3).round() / 1e3),
            run.stop.map_or(f64::NAN, |s| s.pose.x),
            run.stop.map_or(f64::NAN, |s| s.pose.y),
            at_stop.map_or("n/a".into(), |s| format!(
                "({:.2}, {:.2}) mrad",
                1e3 * s.tilt.alpha,
                1e3 * s.tilt.beta
            )),
            run.duration,
            1e3 * (r.final_pose.x - goal.x),
            1e3 * (r.final_pose.y - goal.y),
        );
        println!("  t s | pos x, y mm from goal | speed mm/s | μ̂₂ | command α, β mrad | tilt α, β mrad | rate α, β rad/s | sat | predicted stop's miss x, y mm");
        let h = 1.0 / mode.feedback.sensors.camera_rate;
        for (i, s) in run.samples.iter().enumerate() {
            let last = i + 1 == run.samples.len();
            let near_stop = (s.t - stop).abs() < 0.1 + 1e-9;
            // Every tick from the entry to 0.2 s after the footprint is wholly on platform
            // 2 (where μ₂ is learnt and the command settles) and around the stop.
            let learning = run.entry.is_some_and(|e| s.t >= e.t - 1e-9)
                && wholly.is_none_or(|w| s.t <= w + 0.2 + 1e-9);
            if !(i % 10 == 0 || near_stop || learning || last) {
                continue;
            }
            let next = run.samples.get(i + 1);
            let speed = next.map_or(0.0, |q| (q.pose.position() - s.pose.position()).norm() / h);
            let rate = next.map_or([0.0, 0.0], |q| {
                [
                    (q.tilt.alpha - s.tilt.alpha) / h,
                    (q.tilt.beta - s.tilt.beta) / h,
                ]
            });
            let pull = s.command.in_plane_gravity(g).norm();
            let cap = pull_share * s.mu * g;
            let mut sat = String::new();
            if pull >= cap * (1.0 - 1e-6) {
                sat.push('P');
            }
            if s.command.alpha.abs().max(s.command.beta.abs()) >= limits.max_tilt * (1.0 - 1e-9) {
                sat.push('T');
            }
            if rate[0].abs().max(rate[1].abs()) >= limits.max_tilt_rate * (1.0 - 1e-6) {
                sat.push('R');
            }
            let miss = s.predicted_stop.map_or("-".into(), |p| {
                format!(
                    "({:+8.3}, {:+8.3})",
                    1e3 * (p[0] - goal.x),
                    1e3 * (p[1] - goal.y)
                )
            });
            println!(
                "  {:.2} | ({:+8.2}, {:+8.2}) | {:7.2} | {:.4} | ({:6.2}, {:6.2}) | ({:6.2}, {:6.2}) | ({:+.3}, {:+.3}) | {sat:3} | {miss}",
                s.t,
                1e3 * (s.pose.x - goal.x),
                1e3 * (s.pose.y - goal.y),
                1e3 * speed,
                s.mu,
                1e3 * s.command.alpha,
                1e3 * s.command.beta,
                1e3 * s.tilt.alpha,
                1e3 * s.tilt.beta,
                rate[0],
                rate[1],
            );
        }
    }
    Ok(())
}

/// After the stop (stage 3): how many runs restarted, how often, and how far the part moved.
fn after_stop(m: &MonteCarlo) {
    let runs: Vec<_> = m.samples.iter().filter_map(|s| s.stage3.as_ref()).collect();
    if runs.is_empty() {
        return;
    }
    let restarted = runs.iter().filter(|r| r.restarts > 0).count();
    let restarts: usize = runs.iter().map(|r| r.restarts).sum();
    let creep = runs.iter().map(|r| r.creep).fold(0.0f64, f64::max);
    let mut accel: Vec<f64> = runs.iter().map(|r| r.level_accel).collect();
    accel.sort_by(f64::total_cmp);
    println!(
        "{:16} after the stop: {restarted} of {} runs restarted ({restarts} restarts), largest move {:.4} mm; leveling acceleration median {:.2} rad/s² (min {:.2})",
        "",
        runs.len(),
        1e3 * creep,
        accel[accel.len() / 2],
        accel[0],
    );
}

fn row(name: &str, c: &TransferCandidate, m: &MonteCarlo, seconds: f64) {
    println!(
        "{name:16} release {:.3} m {:5} | position median {:6.3} p95 {:6.3} max {:6.3} mm | orientation median {:.4} p95 {:.4} max {:.4} rad | within 1 mm and 0.01 rad {:5.1} % | {seconds:.1} s wall",
        c.distance,
        format!("{:?}", c.orientation),
        1e3 * m.position_error.median,
        1e3 * m.position_error.p95,
        1e3 * m.position_error.max,
        m.orientation_error.median,
        m.orientation_error.p95,
        m.orientation_error.max,
        100.0 * m.share_within,
    );
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut runs = 10usize;
    let mut accel: Option<f64> = None;
    let mut only_tilt = std::env::var_os("STAGE3_ONLY_TILT").is_some();
    let mut traced = false;
    let mut worst_n = 0usize;
    let (mut change_weight, mut first_mu_sigma) = (None::<f64>, None::<f64>);
    let (mut model_noise, mut pull_share) = (None::<f64>, None::<f64>);
    let (mut hedge_sigmas, mut recourse_time) = (None::<f64>, None::<f64>);
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--max-tilt-accel" => {
                accel = Some(
                    args.next()
                        .ok_or("--max-tilt-accel needs a value")?
                        .parse()?,
                )
            }
            "--only-tilt" => only_tilt = true,
            "--change-weight" => {
                change_weight = Some(
                    args.next()
                        .ok_or("--change-weight needs a value")?
                        .parse()?,
                )
            }
            "--first-mu-sigma" => {
                first_mu_sigma = Some(
                    args.next()
                        .ok_or("--first-mu-sigma needs a value")?
                        .parse()?,
                )
            }
            "--model-noise" => {
                model_noise = Some(args.next().ok_or("--model-noise needs a value")?.parse()?)
            }
            "--pull-share" => {
                pull_share = Some(args.next().ok_or("--pull-share needs a value")?.parse()?)
            }
            "--hedge-sigmas" => {
                hedge_sigmas = Some(args.next().ok_or("--hedge-sigmas needs a value")?.parse()?)
            }
            "--recourse-time" => {
                recourse_time = Some(
                    args.next()
                        .ok_or("--recourse-time needs a value")?
                        .parse()?,
                )
            }
            "--worst" => worst_n = args.next().ok_or("--worst needs a value")?.parse()?,
            "--trace" => {
                traced = true;
                only_tilt = true;
            }
            n => runs = n.parse()?,
        }
    }
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../docs/data/tasks/rectangle_two_platforms.json"
    );
    let loaded = TransferTask::load(path)?;
    let planner = TransferPlanner::new(loaded.settings.clone())?;
    let mut base = loaded.request.clone();
    if let Some(a) = accel {
        base.feedback.tilt.limits.max_tilt_accel = a;
        base.feedback.tilt.limits.validate()?;
    }
    if let Some(w) = change_weight {
        base.feedback.tilt.change_weight = w;
    }
    if let Some(s) = first_mu_sigma {
        base.feedback.tilt.first_mu_sigma = s;
    }
    if let Some(n) = model_noise {
        base.feedback.tilt.model_noise = n;
    }
    if let Some(p) = pull_share {
        base.feedback.tilt.pull_share = p;
    }
    if let Some(k) = hedge_sigmas {
        base.feedback.tilt.hedge_sigmas = k;
    }
    if let Some(t) = recourse_time {
        base.feedback.tilt.recourse_time = t;
    }
    base.feedback.tilt.validate()?;
    let base = &base;
    let stage = TrackedRelease::new(
        base.controller,
        base.pushers,
        base.support.clone(),
        loaded.settings.tracking,
    )?;
    println!(
        "{runs} runs, seed 7, μ₁ = {} and μ₂ = {} each uniform in ±10 %, actuators {:.1} rad/s², change weight {} m/rad, μ₁ prior {}, hedge ±{} σ after {} s",
        base.support.mu(),
        base.support.second_platform().map_or(f64::NAN, |s| s.mu()),
        base.feedback.tilt.limits.max_tilt_accel,
        base.feedback.tilt.change_weight,
        base.feedback.tilt.first_mu_sigma,
        base.feedback.tilt.hedge_sigmas,
        base.feedback.tilt.recourse_time,
    );
    for feedback in [Feedback::None, Feedback::Identify, Feedback::IdentifyTilt] {
        if only_tilt && feedback != Feedback::IdentifyTilt {
            continue;
        }
        let mut r = base.clone();
        r.feedback.mode = feedback;
        // The screening (corners of the friction box) chooses the release; one run of
        // Monte Carlo in the plan, the table's below.
        r.monte_carlo = Some(MonteCarloRequest {
            friction_error: 0.1,
            runs: 1,
            seed: 7,
        });
        let out = planner.plan(&r)?;
        let mode = RunMode {
            feedback: r.feedback,
            planner: loaded.settings.planner,
            correct_at: loaded.settings.correct_at,
            mu_prior: loaded.settings.mu_prior,
            nominal: &r.support,
            correct_before_tilt: false,
        };
        let show = |name: &str,
                    c: &TransferCandidate,
                    mode: &RunMode<'_>|
         -> Result<(), Box<dyn std::error::Error>> {
            let prepared = stage
                .prepare_tracking(&r.part, c)?
                .map_err(|e| format!("refused: {e}"))?;
            if traced {
                return trace(&r.part, c, &prepared, mode, runs);
            }
            let t = Instant::now();
            let m = monte_carlo_with(&r.part, c, &prepared, mode, 0.1, runs, 7)?;
            row(name, c, &m, t.elapsed().as_secs_f64());
            after_stop(&m);
            correction_slides(&m);
            if worst_n > 0 && mode.feedback.mode == Feedback::IdentifyTilt {
                let tilt = &mode.feedback.tilt;
                worst(
                    &r.part,
                    c,
                    &prepared,
                    mode,
                    &m,
                    r.goal,
                    &tilt.limits,
                    tilt.pull_share,
                    worst_n,
                )?;
            }
            Ok(())
        };
        show(feedback.name(), &out.chosen, &mode)?;
        if feedback == Feedback::IdentifyTilt && !traced {
            // The release corrected too before stage 3.
            let corrected = RunMode {
                correct_before_tilt: true,
                ..mode
            };
            show("+correct+tilt", &out.chosen, &corrected)?;
        }
        if feedback == Feedback::IdentifyTilt && !only_tilt {
            // The best release at the start's orientation by the same screening.
            let best_start = out
                .candidates
                .iter()
                .filter(|c| c.orientation == ReleaseOrientation::Start)
                .filter_map(|c| c.worst_case.map(|w| (c.distance, w)))
                .min_by(|a, b| {
                    let s = |w: &graspless_transfer::planner::WorstCase| {
                        (w.position_error / 1e-3).max(w.orientation_error / 1e-2)
                    };
                    s(&a.1).total_cmp(&s(&b.1))
                });
            if let Some((d, _)) = best_start {
                if let Ok(c) = planner.candidate(&r, d, ReleaseOrientation::Start)? {
                    show("tilt, start ori.", &c, &mode)?;
                }
            }
        }
    }
    Ok(())
}
