//! `graspless run TASK.json` end to end through the library entry point: the example task
//! tracked by the pushers, released and slid (the whole transfer of Fig. 1.2), and bad tasks
//! refused with one line on stderr and exit 2.

use graspless_cli::{run, Outcome};
use std::path::PathBuf;

fn tasks_dir() -> PathBuf {
    graspless_thesis_data::data_dir().join("tasks")
}

fn graspless_run(task: &str) -> Outcome {
    run(["graspless", "run", task])
}

/// A task file in a temporary directory whose part path points at the docs' rectangle.
fn temp_task(name: &str, edit: impl FnOnce(&mut serde_json::Value)) -> String {
    let example = tasks_dir().join("rectangle_transfer.json");
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(example).unwrap()).unwrap();
    let part = tasks_dir().join("../parts/rectangle.json");
    v["part"] = serde_json::Value::String(part.to_string_lossy().into_owned());
    edit(&mut v);
    let p = std::env::temp_dir().join(format!("graspless-run-{}-{name}", std::process::id()));
    std::fs::write(&p, serde_json::to_string(&v).unwrap()).unwrap();
    p.to_string_lossy().into_owned()
}

fn num(v: &serde_json::Value, key: &str) -> f64 {
    v[key]
        .as_f64()
        .unwrap_or_else(|| panic!("`{key}` is not a number: {}", v[key]))
}

#[test]
fn example_task_is_tracked_released_and_reaches_the_goal() {
    let task = tasks_dir().join("rectangle_transfer.json");
    let out = graspless_run(task.to_str().unwrap());
    assert_eq!(out.code, 0, "{}", out.stderr);
    assert!(out.stderr.is_empty());
    let v: serde_json::Value = serde_json::from_str(&out.stdout).unwrap();
    assert_eq!(v["status"], "reached");
    assert_eq!(v["acceleration_stage"], "tracking");
    assert!(num(&v, "position_error") <= 1e-3);
    assert!(num(&v, "orientation_error") <= 1e-2);
    // The final pose is where the part stopped, the errors are its distance to the goal.
    let (f, g) = (&v["final_pose"], &v["goal"]);
    let d = (num(f, "x") - num(g, "x")).hypot(num(f, "y") - num(g, "y"));
    assert!((d - num(&v, "position_error")).abs() < 1e-12);
    // The tracked peak force is a real one: positive, within the limit, the largest pusher's.
    let peak = num(&v, "peak_force");
    assert!(
        peak > 0.0 && peak <= num(&v, "max_force") * (1.0 + 1e-9),
        "{peak}"
    );
    let per: Vec<f64> = v["pusher_peak_forces"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert_eq!(per.len(), 2);
    assert_eq!(per.iter().copied().fold(0.0, f64::max), peak);
    // Tracking is not ideal: the delivered state differs from the planned release a little.
    let (dp, rp) = (&v["delivered_pose"], &v["release_pose"]);
    let miss = (num(dp, "x") - num(rp, "x")).hypot(num(dp, "y") - num(rp, "y"));
    assert!(miss > 0.0 && miss < 5e-3, "{miss}");
    let mc = &v["monte_carlo"];
    assert_eq!(mc["runs"], 100);
    for key in ["position_error", "orientation_error"] {
        let s = &mc[key];
        let (m, p, x) = (num(s, "median"), num(s, "p95"), num(s, "max"));
        assert!(0.0 <= m && m <= p && p <= x, "{key}: {s}");
    }
    assert!(v["thesis_monte_carlo"]["position_error"]["p95"].is_number());
    let share = num(mc, "share_within");
    assert!((0.0..=1.0).contains(&share));
    assert_eq!(
        (&v["feedback"], &mc["feedback"]),
        (&"none".into(), &"none".into())
    );
    assert!(v["mu"].is_null() && v["correction"].is_null() && v["sensed_run"].is_null());
}

/// `"feedback": "identify"`: the nominal run (noise-free sensors) still reaches the goal; the
/// sensed run on the nominal support identifies μ with the stated noise and corrects the
/// release with a warm-started re-plan.
#[test]
fn identify_reports_mu_and_the_correction() {
    let f = temp_task("identify.json", |v| {
        v["feedback"] = "identify".into();
        v["runs"] = 0.into();
    });
    let out = graspless_run(&f);
    assert_eq!(out.code, 0, "{}", out.stderr);
    let v: serde_json::Value = serde_json::from_str(&out.stdout).unwrap();
    assert_eq!(v["feedback"], "identify");
    let (mu, sigma) = (num(&v["mu"], "estimate"), num(&v["mu"], "sigma"));
    assert!(
        (mu - 0.11).abs() <= 3.0 * sigma && sigma < 0.01,
        "{mu} ± {sigma}"
    );
    assert!(num(&v["mu"], "frames") > 30.0);
    let history = v["mu"]["history"].as_array().unwrap();
    assert_eq!(history.len() as f64, num(&v["mu"], "frames") + 1.0);
    let last = history.last().unwrap();
    assert_eq!((num(last, "mu"), num(last, "sigma")), (mu, sigma));
    // The push narrows the prior (≈ 5.8 % of μ) by about a third.
    assert!(num(&history[0], "sigma") > 1.3 * sigma);
    let c = &v["correction"];
    assert_eq!(c["status"], "converged");
    assert!(num(c, "simulations") <= 2.0);
    assert!(num(&v, "position_error") <= 1e-3, "{}", v["position_error"]);
    assert!(num(&v["sensed_run"], "position_error").is_finite());
}

/// The example task with a second platform and `"feedback": "identify+tilt"`: the stages
/// (accelerate, release, slide, tilt) chain their end poses to the final pose, μ₂ is
/// identified on the way, and the Monte Carlo reports its share within 1 mm and 0.01 rad.
#[test]
fn identify_and_tilt_reports_the_stages_and_both_mus() {
    let example = tasks_dir().join("rectangle_two_platforms.json");
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(example).unwrap()).unwrap();
    v["part"] = tasks_dir()
        .join("../parts/rectangle.json")
        .to_string_lossy()
        .into_owned()
        .into();
    v["runs"] = 2.into();
    let p = std::env::temp_dir().join(format!("graspless-run-{}-tilt.json", std::process::id()));
    std::fs::write(&p, serde_json::to_string(&v).unwrap()).unwrap();
    let out = graspless_run(&p.to_string_lossy());
    assert_eq!(out.code, 0, "{}", out.stderr);
    let v: serde_json::Value = serde_json::from_str(&out.stdout).unwrap();
    assert_eq!(v["feedback"], "identify+tilt");
    let stages = v["stages"].as_array().unwrap();
    let names: Vec<&str> = stages.iter().map(|s| s["name"].as_str().unwrap()).collect();
    assert_eq!(names, ["accelerate", "release", "slide", "tilt"]);
    assert!(stages.iter().all(|s| num(s, "duration") >= 0.0));
    assert_eq!(stages[3]["end_pose"], v["final_pose"]);
    assert_eq!(stages[0]["end_pose"], v["delivered_pose"]);
    // The slide ends where the footprint reaches the line x = 0.38 (half a diagonal of the
    // 5.85 × 5.15 cm rectangle at most from its centre).
    let x = num(&stages[2]["end_pose"], "x");
    assert!(x < 0.38 && x > 0.38 - 0.04, "{x}");
    let mu2 = &v["mu"]["platform2"];
    let (mu, sigma) = (num(mu2, "estimate"), num(mu2, "sigma"));
    assert!(
        (mu - 0.13).abs() <= 3.0 * sigma && sigma < 0.005,
        "{mu} ± {sigma}"
    );
    assert_eq!(v["stage3"]["status"], "reached");
    assert!(num(&v["stage3"], "peak_tilt") <= 0.0873);
    assert!(num(&v["stage3"], "peak_tilt_rate") <= 0.2);
    let share = num(&v["monte_carlo"], "share_within");
    assert!((0.0..=1.0).contains(&share));
    assert!(num(&v, "position_error") <= 1e-3, "{}", v["position_error"]);
}

#[test]
fn ideal_release_stays_an_option() {
    let f = temp_task("ideal.json", |v| {
        v["acceleration_stage"] = "ideal-release".into();
        v["runs"] = 0.into();
    });
    let out = graspless_run(&f);
    assert_eq!(out.code, 0, "{}", out.stderr);
    let v: serde_json::Value = serde_json::from_str(&out.stdout).unwrap();
    assert_eq!(v["acceleration_stage"], "ideal-release");
    assert!(v["peak_force"].is_null());
    assert!(v.get("monte_carlo").is_none());
}

fn assert_refused(out: &Outcome, what: &str) {
    assert_eq!(out.code, 2, "{what}: {}", out.stdout);
    assert!(out.stdout.is_empty(), "{what}: {}", out.stdout);
    assert_eq!(out.stderr.lines().count(), 1, "{what}: {}", out.stderr);
    assert!(out.stderr.starts_with("graspless: "), "{}", out.stderr);
}

#[test]
fn bad_tasks_exit_2_with_one_line() {
    // Forces beyond max_force: the pushers cannot produce the acceleration.
    let weak = temp_task("weak.json", |v| {
        v["pushers"]["max_force"] = 0.02.into();
        v["runs"] = 0.into();
    });
    let out = graspless_run(&weak);
    assert_refused(&out, "weak pushers");
    assert!(out.stderr.contains("transfer"), "{}", out.stderr);
    // A goal no release within reach can slide to.
    let far = temp_task("far.json", |v| {
        v["goal"] = serde_json::json!([40.0, 0.0, 0.0]);
        v["runs"] = 0.into();
    });
    let out = graspless_run(&far);
    assert_refused(&out, "far goal");
    assert!(out.stderr.contains("transfer"), "{}", out.stderr);
    // One pusher cannot track (the stage drives 2 or 3).
    let one = temp_task("one.json", |v| {
        v["pushers"]["count"] = 1.into();
        v["runs"] = 0.into();
    });
    assert_refused(&graspless_run(&one), "one pusher");
    // An unknown controller, a missing file.
    let bad = temp_task("bad.json", |v| v["controller"] = "pid".into());
    assert_refused(&graspless_run(&bad), "unknown controller");
    assert_refused(&graspless_run("/nonexistent/task.json"), "missing file");
}
