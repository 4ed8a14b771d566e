//! End-to-end tests of the `graspless` binary: JSON out, one-line errors with exit code 2.

use std::process::Command;

fn graspless(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_graspless"))
        .args(args)
        .current_dir(graspless_thesis_data::data_dir().join("../.."))
        .output()
        .expect("run graspless");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn temp_file(name: &str, text: &str) -> String {
    let p = std::env::temp_dir().join(format!("graspless-cli-{}-{name}", std::process::id()));
    std::fs::write(&p, text).unwrap();
    p.to_string_lossy().into_owned()
}

#[test]
fn part_prints_mass_properties_and_equilibria() {
    let (code, out, err) = graspless(&[
        "part",
        "docs/data/parts/ch3_triangle.json",
        "--spacing",
        "0.06,0",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!((v["mass"].as_f64().unwrap() - 0.0025).abs() < 1e-15);
    assert!((v["com"][0].as_f64().unwrap() - 0.05 / 3.0).abs() < 1e-15);
    assert!(v["inertia"].as_f64().unwrap() > 0.0);
    let eq = v["equilibria"].as_array().unwrap();
    assert!(eq.iter().any(
        |e| (e["contact"]["pose"]["theta"].as_f64().unwrap().to_degrees() - 53.0).abs() < 0.5
    ));
}

#[test]
fn disk_part_file_form() {
    let f = temp_file(
        "disk.json",
        r#"{"disk": {"radius": 0.1}, "areal_density": 2.0, "support": {"mu": 0.3}}"#,
    );
    let (code, out, _) = graspless(&["part", &f]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let m = 2.0 * std::f64::consts::PI * 0.01;
    assert!((v["mass"].as_f64().unwrap() - m).abs() < 1e-12 * m);
    assert!((v["inertia"].as_f64().unwrap() - m * 0.01 / 2.0).abs() < 1e-12 * m);
}

#[test]
fn support_load_with_negative_components() {
    let f = temp_file(
        "disk2.json",
        r#"{"disk": {"radius": 0.1}, "areal_density": 2.0, "support": {"mu": 0.3}}"#,
    );
    // Pure spin, clockwise: torque = +2/3 μ m g R.
    let (code, out, err) = graspless(&["support-load", &f, "--twist", "0,0,-2"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let m = 2.0 * std::f64::consts::PI * 0.01;
    let t = 2.0 / 3.0 * 0.3 * m * 9.8 * 0.1;
    assert!((v["torque"].as_f64().unwrap() - t).abs() < 1e-12);
    // Translation with --mu and --g overrides.
    let (code, out, _) = graspless(&[
        "support-load",
        &f,
        "--twist",
        "-0.5,0,0",
        "--mu",
        "0.5",
        "--g",
        "10",
    ]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!((v["fx"].as_f64().unwrap() - 0.5 * m * 10.0).abs() < 1e-12);
}

#[test]
fn errors_are_one_line_with_exit_code_2() {
    let bad_json = temp_file("bad.json", "{\"polygon\": [[0,0],[1,0]");
    let non_convex = temp_file(
        "nc.json",
        r#"{"polygon": [[0,0],[2,0],[1,0.3],[2,2],[0,2]], "areal_density": 1}"#,
    );
    let no_mu = temp_file(
        "nomu.json",
        r#"{"disk": {"radius": 0.1}, "areal_density": 2.0}"#,
    );
    for args in [
        vec!["part", bad_json.as_str()],
        vec!["part", non_convex.as_str()],
        vec!["part", "/nonexistent/part.json"],
        vec![
            "part",
            "docs/data/parts/ch3_triangle.json",
            "--spacing",
            "-0.06,0",
        ],
        vec![
            "part",
            "docs/data/parts/ch3_triangle.json",
            "--spacing",
            "0.06",
        ],
        vec!["support-load", no_mu.as_str(), "--twist", "1,0,0"],
        vec!["support-load", no_mu.as_str(), "--twist", "1,0,nan"],
        vec![
            "support-load",
            no_mu.as_str(),
            "--twist",
            "1,0,0",
            "--mu",
            "-1",
        ],
        vec!["no-such-command"],
    ] {
        let (code, out, err) = graspless(&args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(out.is_empty(), "{args:?}");
        assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err:?}");
        assert!(err.starts_with("graspless: "), "{err}");
        assert!(!err.contains("panicked"), "{err}");
    }
}

fn json_of(out: &str) -> serde_json::Value {
    serde_json::from_str(out).expect("JSON on stdout")
}

#[test]
fn stable_push_thesis_case_with_negative_goal() {
    let (code, out, err) = graspless(&["stable-push", "--goal", "5,0,4.71238898038469"]);
    assert_eq!(code, 0, "{err}");
    let v = json_of(&out);
    assert_eq!(v["sequence"], "PRP");
    assert!((v["total_time"].as_f64().unwrap() - 11.712).abs() < 1e-3);
    assert_eq!(v["trajectory"]["segments"].as_array().unwrap().len(), 3);
    assert!(v["candidates"]
        .as_array()
        .unwrap()
        .iter()
        .any(|c| c["sequence"] == "RPR"));
    // The experiment goal, typed with negative components as a user would.
    let (code, out, err) = graspless(&[
        "stable-push",
        "--goal",
        "-2.3,-2.7,5.497787143782138",
        "--start",
        "0,0,0",
        "--radius",
        "0.15",
        "--omega",
        "1",
        "--speed",
        "0.15",
    ]);
    assert_eq!(code, 0, "{err}");
    let v = json_of(&out);
    assert_eq!(v["sequence"], "RPR");
    let fp = &v["final_pose"];
    assert!(
        (fp["x"].as_f64().unwrap() + 2.3).abs() < 1e-9
            && (fp["y"].as_f64().unwrap() + 2.7).abs() < 1e-9
    );
    let (code, _, err) = graspless(&["stable-push", "--goal", "1,1,1", "--speed", "0"]);
    assert_eq!(code, 2);
    assert_eq!(err.lines().count(), 1);
}

#[test]
fn simulate_slide_pure_translation_stops_at_v2_over_2_mu_g() {
    let f = temp_file(
        "slide-disk.json",
        r#"{"disk": {"radius": 0.03}, "areal_density": 8.1, "support": {"mu": 0.2}}"#,
    );
    let (code, out, err) = graspless(&[
        "simulate-slide",
        "--part",
        &f,
        "--velocity",
        "-0.5,0,0",
        "--start",
        "1,2,0.3",
    ]);
    assert_eq!(code, 0, "{err}");
    let v = json_of(&out);
    let d = 0.25 / (2.0 * 0.2 * 9.8);
    let fp = &v["final_pose"];
    assert!((fp["x"].as_f64().unwrap() - (1.0 - d)).abs() < 1e-9, "{fp}");
    assert!((fp["y"].as_f64().unwrap() - 2.0).abs() < 1e-12);
    assert!((v["travel_time"].as_f64().unwrap() - 0.5 / (0.2 * 9.8)).abs() < 1e-9);
}

/// `slide` plans, and an independent `simulate-slide` of its release velocity lands on the goal.
#[test]
fn slide_plan_checked_by_simulate_slide() {
    let part = "docs/data/parts/curved.json";
    let (code, out, err) = graspless(&[
        "slide",
        "--part",
        part,
        "--goal",
        "0.16,-0.057,-1.6572",
        "--start",
        "0.1,0.2,0.5",
    ]);
    assert_eq!(code, 0, "{err}");
    let v = json_of(&out);
    assert_eq!(v["status"], "converged");
    let rv: Vec<f64> = ["vx", "vy", "omega"]
        .iter()
        .map(|k| v["release_velocity"][k].as_f64().unwrap())
        .collect();
    let vel = format!("{},{},{}", rv[0], rv[1], rv[2]);
    let (code, out, err) = graspless(&[
        "simulate-slide",
        "--part",
        part,
        "--velocity",
        &vel,
        "--start",
        "0.1,0.2,0.5",
    ]);
    assert_eq!(code, 0, "{err}");
    let fp = &json_of(&out)["final_pose"];
    for (k, goal) in ["x", "y", "theta"].iter().zip([0.16, -0.057, -1.6572]) {
        assert!((fp[k].as_f64().unwrap() - goal).abs() < 1e-6, "{fp}");
    }
}

#[test]
fn slide_that_misses_prints_its_answer_and_exits_1() {
    let (code, out, err) = graspless(&[
        "slide",
        "--part",
        "docs/data/parts/curved.json",
        "--goal",
        "0.3,0.3,-40",
        "--method",
        "basic-shooting",
        "--guess",
        "10,-10,100",
    ]);
    assert_eq!(code, 1, "{err}");
    assert_ne!(json_of(&out)["status"], "converged");
    assert_eq!(err.trim_end().lines().count(), 1);
    assert!(err.starts_with("graspless: slide did not reach the goal"));
    let (code, _, err) = graspless(&[
        "slide",
        "--part",
        "docs/data/parts/curved.json",
        "--goal",
        "0.1,0,0",
        "--method",
        "magic",
    ]);
    assert_eq!(code, 2);
    assert_eq!(err.trim_end().lines().count(), 1);
}

#[test]
fn a_closed_stdout_pipe_is_not_a_panic() {
    use std::process::Stdio;
    let mut child = Command::new(env!("CARGO_BIN_EXE_graspless"))
        .args([
            "simulate-slide",
            "--part",
            "docs/data/parts/rectangle.json",
            "--velocity",
            "0.6,0.3,4",
        ])
        .current_dir(graspless_thesis_data::data_dir().join("../.."))
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take()); // the reader goes away at once
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!err.contains("panicked"), "{err}");
    assert!(out.status.success(), "{err}");
}

/// `push`: a rectangle pushed at the middle of a side translates with the finger; the
/// answer has the final pose, the trajectory with modes and the events; a part file
/// without friction is fine; bad paths exit 2 with one line.
#[test]
fn push_translates_a_rectangle_pushed_at_the_middle_of_a_side() {
    let part = temp_file(
        "push_rect.json",
        r#"{"polygon": [[-0.04, -0.025], [0.04, -0.025], [0.04, 0.025], [-0.04, 0.025]], "areal_density": 27}"#,
    );
    let (code, out, err) = graspless(&[
        "push",
        "--part",
        &part,
        "--pusher",
        "0,-0.06:0,0",
        "--finger-radius",
        "0.005",
        "--finger-friction",
        "0.25",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let f = &v["final_pose"];
    // Contact after 6 − 2.5 − 0.5 = 3 cm; then 3 cm with the finger.
    assert!(f["x"].as_f64().unwrap().abs() < 1e-9, "{f}");
    assert!((f["y"].as_f64().unwrap() - 0.03).abs() < 1e-8, "{f}");
    assert!(f["theta"].as_f64().unwrap().abs() < 1e-9, "{f}");
    assert!((v["first_contact"].as_f64().unwrap() - 0.03).abs() < 1e-8);
    let traj = v["trajectory"].as_array().unwrap();
    assert!(traj.len() > 5);
    assert_eq!(traj.last().unwrap()["modes"][0], "stick");
    assert_eq!(v["events"][0]["made"], true);
    for bad in ["0,0", "0,0:1", "0,0:nan,1", "0,0:1,1:x"] {
        let (code, out, err) = graspless(&["push", "--part", &part, "--pusher", bad]);
        assert_eq!(code, 2, "{bad}: {out}");
        assert_eq!(err.lines().count(), 1, "{bad}: {err}");
    }
    let (code, _, err) = graspless(&[
        "push",
        "--part",
        &part,
        "--pusher",
        "0,-0.06:0,0",
        "--finger-radius",
        "-1",
    ]);
    assert_eq!((code, err.lines().count()), (2, 1), "{err}");
}
