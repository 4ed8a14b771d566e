//! End-to-end tests of the `graspless` binary: JSON out, one-line errors with exit code 2.

use std::process::Command;

fn graspless(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_graspless"))
        .args(args)
        .current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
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
    assert!(eq
        .iter()
        .any(|e| (e["theta"].as_f64().unwrap().to_degrees() - 53.0).abs() < 0.5));
}

#[test]
fn disk_part_file_form() {
    let f = temp_file(
        "disk.json",
        r#"{"disk": {"radius": 0.1}, "areal_density": 2.0, "friction": 0.3}"#,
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
        r#"{"disk": {"radius": 0.1}, "areal_density": 2.0, "friction": 0.3}"#,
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
    assert!((v["force"][0].as_f64().unwrap() - 0.5 * m * 10.0).abs() < 1e-12);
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
