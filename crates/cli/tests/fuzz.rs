//! Fuzz-style property test of every subcommand through the library entry point
//! [`graspless_cli::run`] (no subprocess per case): arbitrary arguments and part files must
//! give exit 0 with finite JSON, 1 with a planner status, or 2 with one line on stderr —
//! never a panic, a hang or a JSON `null` standing for a number. Also the specific inputs
//! that once printed `null` answers with exit 0.

use graspless_core_types::strategies::cases;
use proptest::prelude::*;

fn data(rel: &str) -> String {
    graspless_thesis_data::data_path(rel)
        .to_string_lossy()
        .into_owned()
}

fn temp_file(name: &str, text: &str) -> String {
    let p = std::env::temp_dir().join(format!("graspless-fuzz-{}-{name}", std::process::id()));
    std::fs::write(&p, text).unwrap();
    p.to_string_lossy().into_owned()
}

/// Numbers as a user might type them, including the hostile ones.
fn number() -> impl Strategy<Value = String> {
    prop_oneof![
        (-10.0f64..10.0).prop_map(|x| format!("{x}")),
        (-1e3f64..1e3).prop_map(|x| format!("{x:e}")),
        Just("0".to_string()),
        Just("-0".to_string()),
        Just("1e308".to_string()),
        Just("-1e308".to_string()),
        Just("1e-320".to_string()),
        Just("1e300".to_string()),
        Just("NaN".to_string()),
        Just("inf".to_string()),
        Just("x".to_string()),
        Just("".to_string()),
    ]
}

fn vector(n: usize) -> impl Strategy<Value = String> {
    prop_oneof![
        4 => proptest::collection::vec(number(), n).prop_map(|v| v.join(",")),
        1 => proptest::collection::vec(number(), 0..5).prop_map(|v| v.join(",")),
    ]
}

/// Part files: the shipped ones, and generated JSON that may or may not be a valid part.
fn part_file() -> impl Strategy<Value = String> {
    let shipped = prop::sample::select(vec![
        "parts/ch3_triangle.json",
        "parts/rectangle.json",
        "parts/curved.json",
        "parts/slope.json",
        "parts/step.json",
    ])
    .prop_map(data);
    let polygon = (
        proptest::collection::vec((number(), number()), 0..6),
        number(),
        proptest::option::of(number()),
    )
        .prop_map(|(pts, rho, mu)| {
            let pts: Vec<String> = pts.iter().map(|(x, y)| format!("[{x},{y}]")).collect();
            let mu = mu.map_or(String::new(), |m| format!(", \"support\": {{\"mu\": {m}}}"));
            format!(
                "{{\"polygon\": [{}], \"areal_density\": {rho}{mu}}}",
                pts.join(",")
            )
        });
    let disk = (number(), number()).prop_map(|(r, rho)| {
        format!("{{\"disk\": {{\"radius\": {r}}}, \"areal_density\": {rho}, \"support\": {{\"mu\": 0.3}}}}")
    });
    let junk = "[ -~]{0,40}";
    prop_oneof![
        3 => shipped,
        2 => polygon.prop_map(|t| temp_file(&format!("p{}.json", t.len() % 7), &t)),
        1 => disk.prop_map(|t| temp_file(&format!("d{}.json", t.len() % 5), &t)),
        1 => junk.prop_map(|t| temp_file("junk.json", &t)),
        1 => Just("/nonexistent/part.json".to_string()),
    ]
}

fn command() -> impl Strategy<Value = Vec<String>> {
    let s = |v: &[&str]| v.iter().map(|x| x.to_string()).collect::<Vec<_>>();
    prop_oneof![
        (part_file(), proptest::option::of(vector(2))).prop_map(move |(p, sp)| {
            let mut a = s(&["part", &p]);
            if let Some(sp) = sp {
                a.extend(s(&["--spacing", &sp]));
            }
            a
        }),
        (part_file(), vector(3), proptest::option::of(number())).prop_map(move |(p, t, mu)| {
            let mut a = s(&["support-load", &p, "--twist", &t]);
            if let Some(mu) = mu {
                a.extend(s(&["--mu", &mu]));
            }
            a
        }),
        (
            vector(3),
            proptest::option::of(vector(3)),
            proptest::option::of(number())
        )
            .prop_map(move |(g, st, r)| {
                let mut a = s(&["stable-push", "--goal", &g]);
                if let Some(st) = st {
                    a.extend(s(&["--start", &st]));
                }
                if let Some(r) = r {
                    a.extend(s(&["--radius", &r]));
                }
                a
            }),
        (part_file(), vector(3), proptest::option::of(number())).prop_map(move |(p, v, mu)| {
            let mut a = s(&["simulate-slide", "--part", &p, "--velocity", &v]);
            if let Some(mu) = mu {
                a.extend(s(&["--mu", &mu]));
            }
            a
        }),
        (part_file(), vector(3))
            .prop_map(move |(p, g)| s(&["slide", "--part", &p, "--goal", &g, "--mu", "0.2"])),
        proptest::collection::vec("[ -~]{0,12}", 0..4),
    ]
}

/// No number in the answer is `null` unless the field is an optional one: every `null`
/// must sit under a key that the answer types make optional.
fn nulls(v: &serde_json::Value, path: &str, out: &mut Vec<String>) {
    match v {
        serde_json::Value::Null => out.push(path.to_string()),
        serde_json::Value::Array(a) => a
            .iter()
            .enumerate()
            .for_each(|(i, x)| nulls(x, &format!("{path}[{i}]"), out)),
        serde_json::Value::Object(m) => m
            .iter()
            .for_each(|(k, x)| nulls(x, &format!("{path}.{k}"), out)),
        _ => {}
    }
}

/// Fields that are `Option`s in the answer types (a `null` there means "none").
const OPTIONAL: [&str; 6] = [
    "support",
    "centre_of_rotation",
    "speed_ratio",
    "shooting_residual",
    "family",
    "pressure",
];

fn check(args: &[String]) {
    let mut argv = vec!["graspless".to_string()];
    argv.extend(args.iter().cloned());
    let out = graspless_cli::run(argv);
    match out.code {
        0 | 1 => {
            let v: serde_json::Value = serde_json::from_str(&out.stdout)
                .unwrap_or_else(|e| panic!("{args:?}: stdout is not JSON ({e}): {}", out.stdout));
            let mut found = Vec::new();
            nulls(&v, "", &mut found);
            for n in &found {
                let key = n.rsplit('.').next().unwrap_or("");
                assert!(
                    OPTIONAL.iter().any(|o| key.starts_with(o)),
                    "{args:?}: null at {n}"
                );
            }
            if out.code == 1 {
                assert!(
                    v.get("status").is_some(),
                    "{args:?}: exit 1 without a status"
                );
                assert_eq!(out.stderr.lines().count(), 1, "{args:?}");
            } else {
                assert!(out.stderr.is_empty(), "{args:?}: {}", out.stderr);
            }
        }
        2 => {
            assert!(out.stdout.is_empty(), "{args:?}");
            assert_eq!(out.stderr.lines().count(), 1, "{args:?}: {}", out.stderr);
            assert!(out.stderr.starts_with("graspless: "), "{args:?}");
        }
        c => panic!("{args:?}: exit code {c}"),
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(512)))]
    #[test]
    fn every_subcommand_answers_or_refuses_in_one_line(args in command()) {
        check(&args);
    }
}

fn run(args: &[&str]) -> graspless_cli::Outcome {
    let mut argv = vec!["graspless"];
    argv.extend_from_slice(args);
    graspless_cli::run(argv)
}

/// Once printed `null` forces with exit code 0.
#[test]
fn overflowing_twist_is_refused() {
    let tri = data("parts/ch3_triangle.json");
    let out = run(&[
        "support-load",
        &tri,
        "--twist",
        "1e308,1e308,0",
        "--mu",
        "0.3",
    ]);
    assert_eq!(out.code, 2, "{out:?}");
    assert!(out.stderr.contains("out of range"), "{}", out.stderr);
    assert_eq!(out.stderr.lines().count(), 1);
}

/// Once printed a `null` goal error with exit code 0.
#[test]
fn unresolvable_stable_push_goal_is_refused() {
    let out = run(&["stable-push", "--goal", "1e300,0,1"]);
    assert_eq!(out.code, 2, "{out:?}");
    assert!(out.stderr.contains("stable push"), "{}", out.stderr);
}

/// Errors say what was wrong: a bad spacing is not an "invalid part".
#[test]
fn errors_are_labelled_by_what_was_wrong() {
    let tri = data("parts/ch3_triangle.json");
    let out = run(&["part", &tri, "--spacing", "-0.06,0"]);
    assert_eq!(out.code, 2);
    assert!(
        out.stderr.starts_with("graspless: --spacing:"),
        "{}",
        out.stderr
    );
    let out = run(&["support-load", &tri, "--twist", "1,0,0", "--mu", "-0.3"]);
    assert_eq!(out.code, 2);
    assert!(out.stderr.contains("--mu"), "{}", out.stderr);
    let bad = temp_file(
        "nonconvex.json",
        r#"{"polygon": [[0,0],[2,0],[1,0.3],[2,2],[0,2]], "areal_density": 1}"#,
    );
    let out = run(&["part", &bad]);
    assert!(
        out.stderr.starts_with("graspless: invalid part file"),
        "{}",
        out.stderr
    );
}
