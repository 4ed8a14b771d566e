//! Fuzz-style property test of every subcommand through the library entry point
//! [`graspless_cli::run`] (no subprocess per case; a few hostile cases per subcommand also
//! through the binary, where a panic is exit 101): arbitrary arguments, part, scenario and
//! task files — huge (1e300), tiny (1e-300), zero, negative, non-numbers, missing and unknown
//! keys, wrong types — must give exit 0 with finite JSON, 1 with a planner status, 2 with
//! one line on stderr, or 3 (exactly the refusals of work beyond a ceiling, asserted where a
//! drawn input certainly exceeds one): never a panic, a JSON `null` standing for a number, or
//! an answer slower than [`WALL_CEILING`] (the commands' work ceilings are listed in
//! `docs/cli.md`, "Work ceilings"). Inputs are drawn so that a case is cheap where the work
//! is the user's to choose (the scenario files are cut to half a second, transfer tasks ask
//! for at most one Monte Carlo run, rates stay low) but not where the command must bound it
//! itself: transfer goals anywhere (within the reach too) and any reach. Also the specific
//! inputs that once printed `null` answers with exit 0.

use graspless_cli::TOO_MUCH_WORK_EXIT_CODE;
use graspless_core_types::strategies::cases;
use proptest::prelude::*;
use serde_json::{json, Value};
use std::time::{Duration, Instant};

/// The longest any one case may take, wall clock: generous for a loaded 2-core machine (the
/// costliest input drawn here takes about 3 s there; the ceilings of `docs/cli.md` bound
/// every command to seconds).
const WALL_CEILING: Duration = Duration::from_secs(20);

fn data(rel: &str) -> String {
    graspless_thesis_data::data_path(rel)
        .to_string_lossy()
        .into_owned()
}

/// A temporary file holding `text`, named after its content (a shrunk case names the file
/// that failed, not the last one written).
fn temp_file(name: &str, text: &str) -> String {
    use std::hash::{Hash, Hasher};
    let mut h = std::collections::hash_map::DefaultHasher::new();
    text.hash(&mut h);
    let p = std::env::temp_dir().join(format!(
        "graspless-fuzz-{}-{:016x}-{name}",
        std::process::id(),
        h.finish()
    ));
    std::fs::write(&p, text).unwrap();
    p.to_string_lossy().into_owned()
}

/// Numbers as a user might type them: ordinary ones more than half of the time, and each
/// hostile one (huge, tiny, subnormal, zero, negative zero, not finite, not a number, empty).
fn number() -> impl Strategy<Value = String> {
    prop_oneof![
        12 => (-10.0f64..10.0).prop_map(|x| format!("{x}")),
        4 => (-1e3f64..1e3).prop_map(|x| format!("{x:e}")),
        12 => prop::sample::select(vec![
            "0", "-0", "1e308", "-1e308", "1e-320", "1e300", "-1e300", "1e-300", "NaN", "inf",
            "x", "",
        ])
        .prop_map(String::from),
    ]
}

/// A number in `lo..hi` mostly (a value the command can answer for), any number sometimes.
fn sane(lo: f64, hi: f64) -> impl Strategy<Value = String> {
    prop_oneof![
        3 => (lo..hi).prop_map(|x| format!("{x}")),
        1 => number(),
    ]
}

fn vector(n: usize) -> impl Strategy<Value = String> {
    prop_oneof![
        3 => proptest::collection::vec((-2.0f64..2.0).prop_map(|x| format!("{x}")), n)
            .prop_map(|v| v.join(",")),
        3 => proptest::collection::vec(number(), n).prop_map(|v| v.join(",")),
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
    // Random valid parts beyond the shipped ones: convex polygons on a circle.
    let convex = (
        proptest::collection::vec(0.0f64..1.0, 3..8),
        0.02f64..0.2,
        sane(1.0, 500.0),
        proptest::option::of(sane(0.05, 1.0)),
    )
        .prop_map(|(cuts, r, rho, mu)| {
            let total: f64 = cuts.iter().map(|c| 0.2 + c).sum();
            let mut a = 0.0;
            let pts: Vec<String> = cuts
                .iter()
                .map(|c| {
                    a += (0.2 + c) / total * std::f64::consts::TAU;
                    format!("[{},{}]", r * a.cos(), r * a.sin())
                })
                .collect();
            let mu = mu.map_or(String::new(), |m| format!(", \"support\": {{\"mu\": {m}}}"));
            format!(
                "{{\"polygon\": [{}], \"areal_density\": {rho}{mu}}}",
                pts.join(",")
            )
        });
    let junk = "[ -~]{0,40}";
    prop_oneof![
        6 => shipped,
        2 => convex.prop_map(|t| temp_file("convex.json", &t)),
        2 => polygon.prop_map(|t| temp_file(&format!("p{}.json", t.len() % 7), &t)),
        1 => disk.prop_map(|t| temp_file(&format!("d{}.json", t.len() % 5), &t)),
        1 => junk.prop_map(|t| temp_file("junk.json", &t)),
        1 => Just("/nonexistent/part.json".to_string()),
    ]
}

/// Small lengths (m) mostly, any number sometimes: pushes and goals stay cheap.
fn coord() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => (-0.3f64..0.3).prop_map(|x| format!("{x}")),
        1 => number(),
    ]
}

fn coords(n: usize) -> impl Strategy<Value = String> {
    prop_oneof![
        4 => proptest::collection::vec(coord(), n).prop_map(|v| v.join(",")),
        1 => vector(n),
    ]
}

/// Control rates (Hz): low ones (at most 2 000 ticks of the scenarios below) and hostile ones.
fn rate() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => (1.0f64..200.0).prop_map(|x| format!("{x}")),
        1 => prop::sample::select(vec!["0", "-5", "1e-300", "1e9", "1e300", "NaN", "x", ""])
            .prop_map(String::from),
    ]
}

/// JSON values a hostile file might hold where a number, string or object belongs.
fn hostile_json() -> impl Strategy<Value = Value> {
    prop_oneof![
        prop::sample::select(vec![1e300, -1e300, 1e-300, 0.0, -1.0, 0.5, 3.0])
            .prop_map(Value::from),
        prop::sample::select(vec!["NaN", "inf", "x", ""]).prop_map(Value::from),
        Just(Value::Null),
        Just(json!([])),
        Just(json!({})),
        Just(json!(true)),
        Just(json!([1e300, -1e300, 1e-300])),
    ]
}

/// One edit of a JSON file: a key removed, an unknown key added, or a value (top level or one
/// level down) replaced by a hostile one; the key is picked by index among the present ones.
#[derive(Debug, Clone)]
enum Edit {
    None,
    Remove(usize),
    Unknown,
    Replace(usize, Option<usize>, Value),
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        2 => Just(Edit::None),
        1 => any::<usize>().prop_map(Edit::Remove),
        1 => Just(Edit::Unknown),
        3 => (any::<usize>(), proptest::option::of(any::<usize>()), hostile_json())
            .prop_map(|(a, b, v)| Edit::Replace(a, b, v)),
    ]
}

fn apply(v: &mut Value, e: &Edit) {
    let Some(obj) = v.as_object_mut() else { return };
    let keys: Vec<String> = obj.keys().cloned().collect();
    let pick = |i: usize| keys[i % keys.len()].clone();
    match e {
        Edit::None => {}
        Edit::Remove(i) => {
            obj.remove(&pick(*i));
        }
        Edit::Unknown => {
            obj.insert("frction".into(), json!(0.3));
        }
        Edit::Replace(i, inner, x) => {
            let slot = obj.get_mut(&pick(*i)).expect("a present key");
            match (inner, slot.as_object_mut()) {
                (Some(j), Some(o)) if !o.is_empty() => {
                    let k: Vec<String> = o.keys().cloned().collect();
                    o.insert(k[j % k.len()].clone(), x.clone());
                }
                _ => *slot = x.clone(),
            }
        }
    }
}

fn json_file(stem: &str, v: &Value) -> String {
    temp_file(&format!("{stem}.json"), &serde_json::to_string(v).unwrap())
}

/// The plant's step budget beyond its ceiling (`SimulationSettings::MAX_STEPS`): a scenario
/// file's `plant`, a task file's `settings.planner.simulation`.
fn steps_beyond_the_ceiling() -> Value {
    json!({ "max_steps": graspless_sliding_dynamics::SimulationSettings::MAX_STEPS + 1 })
}

/// A shipped scenario as the fuzz cuts it (half a second).
fn shipped_scenario(name: &str) -> Value {
    let text = std::fs::read_to_string(data(&format!("scenarios/{name}.json"))).unwrap();
    let mut v: Value = serde_json::from_str(&text).unwrap();
    v["settings"]["duration"] = json!(0.5);
    v
}

const FUZZED_SCENARIOS: [&str; 3] = ["ch5-two-agent", "ch5-three-agent", "ch6-three-agent"];

/// Scenario files: a shipped one cut to half a second, with one edit, and one time in five
/// a plant step budget beyond its ceiling.
fn scenario_file() -> impl Strategy<Value = String> {
    (
        prop::sample::select(FUZZED_SCENARIOS.to_vec()),
        edit(),
        prop::bool::weighted(0.2),
    )
        .prop_map(|(name, e, beyond)| {
            let mut v = shipped_scenario(name);
            apply(&mut v, &e);
            if beyond && v.is_object() {
                v["plant"] = steps_beyond_the_ceiling();
            }
            // Keep a case cheap: at most 0.5 s of simulated time, at most 5 kHz (2 500 ticks).
            if let Some(d) = v["settings"]["duration"].as_f64() {
                if d > 0.5 {
                    v["settings"]["duration"] = json!(0.5);
                }
            }
            if let Some(r) = v["settings"]["rate"].as_f64() {
                if r > 5e3 {
                    v["settings"]["rate"] = json!(1e9);
                }
            }
            json_file("scenario", &v)
        })
}

/// Goals of a transfer task: near the shipped one (0.56 m from the start, beyond the 0.3 m
/// reach), anywhere within a metre (also within the reach, where the nearest releases leave
/// slides of a fraction of a millimetre), far away, or hostile. Every one answers within the
/// wall ceiling: the acceleration stage's duration has a ceiling (`MAX_ACCELERATION_TIME`).
fn task_goal() -> impl Strategy<Value = String> {
    prop_oneof![
        2 => (-0.05f64..0.05, -0.05f64..0.05, -0.5f64..0.5)
            .prop_map(|(x, y, t)| format!("{},{},{}", 0.55 + x, 0.12 + y, 1.2 + t)),
        3 => (0.0f64..1.0, -3.2f64..3.2, -7.0f64..7.0).prop_map(|(r, a, t)| {
            format!("{},{},{t}", r * a.cos(), r * a.sin())
        }),
        1 => (-40.0f64..40.0, -40.0f64..40.0, -40.0f64..40.0)
            .prop_map(|(x, y, t)| format!("{x},{y},{t}")),
        1 => proptest::collection::vec(
            prop::sample::select(vec!["1e300", "-1e300", "1e-300", "NaN", "x", "40", "0"]),
            3,
        )
        .prop_map(|v| v.join(",")),
    ]
}

/// The reach of a transfer task (m): within the ceiling (`MAX_REACH` = 1 m), beyond it, or
/// hostile.
fn task_reach() -> impl Strategy<Value = Value> {
    prop_oneof![
        3 => (1e-3f64..1.0).prop_map(Value::from),
        1 => Just(json!(1.0)),
        1 => prop::sample::select(vec![1.0 + 1e-9, 3.0, 1e300, 0.0, -0.3, 1e-300])
            .prop_map(Value::from),
    ]
}

/// Planner settings of a task file beyond a ceiling of the sliding crate: the release
/// planner's iterations (`MAX_PLANNER_ITERATIONS`) or the simulator's step budget.
fn task_settings_beyond_a_ceiling() -> impl Strategy<Value = Value> {
    prop_oneof![
        prop::sample::select(vec![
            graspless_sliding_dynamics::MAX_PLANNER_ITERATIONS as u64 + 1,
            1_000_000_000
        ])
        .prop_map(|n| json!({ "planner": { "max_iterations": n } })),
        Just(json!({ "planner": { "simulation": steps_beyond_the_ceiling() } })),
    ]
}

/// Transfer task files: the shipped one without Monte Carlo runs, with any goal and reach,
/// one edit, and one time in five planner settings beyond a ceiling (a drawn `runs` count
/// stays 0 or 1, or is beyond every ceiling: each run is a whole transfer).
fn task_file() -> impl Strategy<Value = String> {
    (
        edit(),
        proptest::option::of(task_goal()),
        proptest::option::of(task_reach()),
        prop_oneof![4 => Just(None), 1 => task_settings_beyond_a_ceiling().prop_map(Some)],
    )
        .prop_map(|(e, goal, reach, settings)| {
            let text = std::fs::read_to_string(data("tasks/rectangle_transfer.json")).unwrap();
            let mut v: Value = serde_json::from_str(&text).unwrap();
            v["part"] = json!(data("parts/rectangle.json"));
            v["runs"] = json!(0);
            if let Some(g) = goal {
                let g: Vec<Value> = g
                    .split(',')
                    .map(|x| x.parse::<f64>().map_or(json!(x), Value::from))
                    .collect();
                v["goal"] = Value::Array(g);
            }
            if let Some(r) = reach {
                v["reach"] = r;
            }
            apply(&mut v, &e);
            if let (Some(x), true) = (settings, v.is_object()) {
                v["settings"] = x;
            }
            if let Some(r) = v["runs"].as_f64() {
                if (2.0..1e9).contains(&r) {
                    v["runs"] = json!(1);
                }
            }
            json_file("task", &v)
        })
}

fn opt(flag: &str, v: Option<String>) -> Vec<String> {
    v.map_or(Vec::new(), |v| vec![flag.to_string(), v])
}

fn command() -> impl Strategy<Value = Vec<String>> {
    let s = |v: &[&str]| v.iter().map(|x| x.to_string()).collect::<Vec<_>>();
    let method = prop::sample::select(vec![
        "trust-region",
        "basic-shooting",
        "broyden",
        "line-search",
        "newton",
    ]);
    prop_oneof![
        (part_file(), proptest::option::of(vector(2))).prop_map(move |(p, sp)| {
            let mut a = s(&["part", &p]);
            a.extend(opt("--spacing", sp));
            a
        }),
        (
            part_file(),
            vector(3),
            proptest::option::of(sane(0.05, 1.0)),
            proptest::option::of(sane(1.0, 20.0))
        )
            .prop_map(move |(p, t, mu, g)| {
                let mut a = s(&["support-load", &p, "--twist", &t]);
                a.extend(opt("--mu", mu));
                a.extend(opt("--g", g));
                a
            }),
        (
            vector(3),
            proptest::option::of(vector(3)),
            proptest::option::of(sane(0.1, 5.0)),
            proptest::option::of(sane(0.1, 5.0)),
            proptest::option::of(sane(0.1, 5.0))
        )
            .prop_map(move |(g, st, r, w, v)| {
                let mut a = s(&["stable-push", "--goal", &g]);
                a.extend(opt("--start", st));
                a.extend(opt("--radius", r));
                a.extend(opt("--omega", w));
                a.extend(opt("--speed", v));
                a
            }),
        (
            part_file(),
            vector(3),
            proptest::option::of(vector(3)),
            proptest::option::of(sane(0.05, 1.0)),
            proptest::option::of(sane(1.0, 20.0))
        )
            .prop_map(move |(p, v, st, mu, g)| {
                let mut a = s(&["simulate-slide", "--part", &p, "--velocity", &v]);
                a.extend(opt("--start", st));
                a.extend(opt("--mu", mu));
                a.extend(opt("--g", g));
                a
            }),
        (
            part_file(),
            coords(3),
            proptest::option::of(coords(3)),
            proptest::option::of(method),
            proptest::option::of(vector(3)),
            sane(0.05, 1.0),
            any::<bool>()
        )
            .prop_map(move |(p, g, st, m, guess, mu, modulo)| {
                let mut a = s(&["slide", "--part", &p, "--goal", &g, "--mu", &mu]);
                a.extend(opt("--start", st));
                a.extend(opt("--method", m.map(String::from)));
                a.extend(opt("--guess", guess));
                if modulo {
                    a.push("--modulo-2pi".into());
                }
                a
            }),
        (
            part_file(),
            proptest::collection::vec(coords(2), 0..5),
            proptest::option::of(sane(0.0, 0.01)),
            proptest::option::of(sane(0.0, 0.5)),
            proptest::option::of(coords(3))
        )
            .prop_map(move |(p, path, r, f, st)| {
                let mut a = s(&["push", "--part", &p, "--pusher", &path.join(":")]);
                a.extend(opt("--finger-radius", r));
                a.extend(opt("--finger-friction", f));
                a.extend(opt("--start", st));
                a
            }),
        (
            part_file(),
            coords(3),
            proptest::option::of(coords(3)),
            proptest::option::of(prop_oneof![
                3 => (0.02f64..0.1, -0.02f64..0.02).prop_map(|(x, y)| format!("{x},{y}")),
                1 => coords(2),
            ]),
            proptest::option::of(sane(0.0, 0.01)),
            proptest::option::of(sane(0.0, 0.5))
        )
            .prop_map(move |(p, g, st, sp, r, f)| {
                let mut a = s(&["fence-push", "--part", &p, "--goal", &g]);
                a.extend(opt("--start", st));
                a.extend(opt("--spacing", sp));
                a.extend(opt("--finger-radius", r));
                a.extend(opt("--finger-friction", f));
                a
            }),
        (
            prop_oneof![
                prop::sample::select(vec![
                    "ch5-two-agent",
                    "ch5-three-agent",
                    "ch6-three-agent",
                    "ch6-two-agent",
                    "ch9",
                ])
                .prop_map(|n| vec!["--scenario".to_string(), n.to_string()]),
                scenario_file().prop_map(|f| vec!["--scenario-file".to_string(), f]),
            ],
            rate(),
            prop_oneof![3 => Just(None), 1 => sane(0.1, 10.0).prop_map(Some)],
            proptest::option::of(any::<u64>()),
            any::<bool>()
        )
            .prop_map(move |(which, rate, gamma, seed, samples)| {
                // A rate always: the ch6 scenarios' own (5 and 10 kHz) cost seconds.
                let mut a = s(&["push-control"]);
                a.extend(which);
                a.extend(s(&["--rate", &rate]));
                a.extend(opt("--gamma", gamma));
                a.extend(opt("--seed", seed.map(|x| x.to_string())));
                if samples {
                    a.push("--samples".into());
                }
                a
            }),
        prop_oneof![
            4 => task_file(),
            1 => Just("/nonexistent/task.json".to_string()),
            1 => "[ -~]{0,40}".prop_map(|t| temp_file("task-junk.json", &t)),
        ]
        .prop_map(move |t| s(&["run", &t])),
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
const OPTIONAL: [&str; 21] = [
    "support",
    "centre_of_rotation",
    "speed_ratio",
    "shooting_residual",
    // `slide`: the final pose's Jacobian, ours only (null for the thesis's methods).
    "jacobian",
    "family",
    "pressure",
    // `run` (the transfer's optional results: no runs asked, no feedback, no thesis choice).
    "slide_length",
    "refused",
    "worst_case",
    "position_spread",
    "thesis_choice",
    "sensed_run",
    "mu",
    "correction",
    "peak_force",
    "identification",
    "monte_carlo",
    "stage3",
    "platform2",
    // `push`: no contact.
    "first_contact",
];

fn check(args: &[String]) {
    let mut argv = vec!["graspless".to_string()];
    argv.extend(args.iter().cloned());
    let started = Instant::now();
    let out = graspless_cli::run(argv);
    let took = started.elapsed();
    assert!(took <= WALL_CEILING, "{args:?}: {took:?}");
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
        2 | 3 => {
            assert!(out.stdout.is_empty(), "{args:?}");
            assert_eq!(out.stderr.lines().count(), 1, "{args:?}: {}", out.stderr);
            assert!(out.stderr.starts_with("graspless: "), "{args:?}");
            // Exit 3 is exactly the refusals of work beyond a ceiling, whichever crate refused.
            assert_eq!(
                out.code == TOO_MUCH_WORK_EXIT_CODE,
                out.stderr.starts_with("graspless: too much work: "),
                "{args:?}: exit {}: {}",
                out.code,
                out.stderr
            );
        }
        c => panic!("{args:?}: exit code {c}"),
    }
    // Where a ceiling is certainly exceeded, the refusal is the ceiling's.
    if let Some(why) = beyond_a_ceiling(args) {
        assert_eq!(
            out.code, TOO_MUCH_WORK_EXIT_CODE,
            "{args:?} ({why}): {}",
            out.stderr
        );
    }
}

/// Why `args` certainly exceed a work ceiling, if they do: a built-in scenario without
/// `--gamma` at a rate whose ticks exceed `MAX_TICKS` whatever its duration (≥ 0.5 s); a scenario file as
/// shipped but for a plant step budget beyond its ceiling, at a rate that parses (the plant
/// is built before the rate is used); or an otherwise sane task file whose reach exceeds
/// `MAX_REACH`, whose `runs` exceed `MAX_RUNS`, or whose planner settings exceed a ceiling
/// of the sliding crate (checked after the request: only with a valid reach and a goal away
/// from the start).
fn beyond_a_ceiling(args: &[String]) -> Option<&'static str> {
    match args.first().map(String::as_str) {
        Some("push-control") if args.get(1).map(String::as_str) == Some("--scenario-file") => {
            let v: Value = serde_json::from_str(&std::fs::read_to_string(&args[2]).ok()?).ok()?;
            let rate = args
                .iter()
                .position(|a| a == "--rate")
                .and_then(|i| args[i + 1].parse::<f64>().ok());
            let gamma = args.iter().any(|a| a == "--gamma");
            let mut rest = v.clone();
            rest.as_object_mut()?.remove("plant");
            let as_shipped = FUZZED_SCENARIOS.iter().any(|n| {
                let mut shipped = shipped_scenario(n);
                shipped.as_object_mut().unwrap().remove("plant");
                shipped == rest
            });
            let steps = v["plant"]["max_steps"].as_u64()?;
            let beyond = steps > graspless_sliding_dynamics::SimulationSettings::MAX_STEPS as u64;
            (as_shipped && beyond && !gamma && rate.is_some_and(f64::is_finite))
                .then_some("plant steps")
        }
        Some("push-control") if args.get(1).map(String::as_str) == Some("--scenario") => {
            let known = graspless_cooperative_control::SCENARIOS.contains(&args[2].as_str());
            let rate = args
                .iter()
                .position(|a| a == "--rate")
                .and_then(|i| args[i + 1].parse::<f64>().ok());
            let max = graspless_cooperative_control::MAX_TICKS as f64;
            // A `--gamma` is refused first on a backstepping (ch. 5) scenario.
            let gamma = args.iter().any(|a| a == "--gamma");
            match rate {
                Some(r) if known && !gamma && r.is_finite() && 0.5 * r > max => Some("ticks"),
                _ => None,
            }
        }
        Some("run") => {
            let v: Value = serde_json::from_str(&std::fs::read_to_string(&args[1]).ok()?).ok()?;
            let shipped: Value = serde_json::from_str(
                &std::fs::read_to_string(data("tasks/rectangle_transfer.json")).unwrap(),
            )
            .unwrap();
            let obj = v.as_object()?;
            // Every key but goal, reach and runs as shipped (the part path aside), and a goal
            // of three moderate numbers: nothing else can be refused first.
            let settings = obj.get("settings");
            let same = obj.len() == shipped.as_object()?.len() + usize::from(settings.is_some())
                && obj.iter().all(|(k, x)| {
                    matches!(k.as_str(), "goal" | "reach" | "runs" | "part" | "settings")
                        || shipped[k] == *x
                })
                && v["part"] == json!(data("parts/rectangle.json"));
            // Moderate numbers, and away from the start (0, 0): not `GoalAtStart`.
            let goal_ok = v["goal"].as_array().is_some_and(|g| {
                g.len() == 3
                    && g.iter().all(|x| x.as_f64().is_some_and(|x| x.abs() <= 1e3))
                    && g[0].as_f64().unwrap().hypot(g[1].as_f64().unwrap())
                        >= graspless_transfer::MIN_TRANSFER_DISTANCE
            });
            let runs = v["runs"].as_u64()?;
            if !(same && goal_ok) {
                return None;
            }
            let reach = v["reach"].as_f64()?;
            if reach > graspless_transfer::MAX_REACH {
                Some("reach")
            } else if reach > 0.0 && runs > graspless_transfer::MAX_RUNS as u64 {
                Some("runs")
            } else if reach > 0.0 && settings.is_some() {
                // Only the drawn planner settings beyond a ceiling are ever added.
                Some("planner settings")
            } else {
                None
            }
        }
        _ => None,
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

/// Through the binary (where a panic is exit 101 and a hang a stuck process): hostile
/// inputs to every subcommand answer or refuse in one line, each within the wall ceiling.
#[test]
fn the_binary_answers_hostile_input_to_every_subcommand() {
    let tri = data("parts/ch3_triangle.json");
    let rect = data("parts/rectangle.json");
    let typo = temp_file(
        "bin-typo.json",
        r#"{"polygon": [[0,0],[1,0],[0,1]], "areal_density": 1, "frction": 1}"#,
    );
    let cases: Vec<Vec<&str>> = vec![
        vec!["part", &typo],
        vec!["part", &tri, "--spacing", "1e-300,1e300"],
        vec![
            "support-load",
            &tri,
            "--twist",
            "1e300,-1e-300,0",
            "--mu",
            "1e300",
        ],
        vec![
            "stable-push",
            "--goal",
            "1e300,1e-300,0",
            "--radius",
            "1e-300",
        ],
        vec!["simulate-slide", "--part", &rect, "--velocity", "1e300,0,0"],
        vec![
            "slide",
            "--part",
            &rect,
            "--goal",
            "0.1,0,1e300",
            "--mu",
            "0.2",
        ],
        vec!["push", "--part", &tri, "--pusher", "-0.1,0:1e300,0"],
        vec![
            "fence-push",
            "--part",
            &tri,
            "--goal",
            "1e300,0,0",
            "--finger-radius",
            "-0",
        ],
        vec![
            "push-control",
            "--scenario",
            "ch5-two-agent",
            "--rate",
            "1e9",
        ],
        vec!["push-control", "--scenario-file", &typo],
        vec!["run", &typo],
    ];
    for args in cases {
        let started = Instant::now();
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_graspless"))
            .args(&args)
            .output()
            .expect("run graspless");
        let took = started.elapsed();
        assert!(took <= WALL_CEILING, "{args:?}: {took:?}");
        let code = out.status.code();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(
            matches!(code, Some(0..=3)),
            "{args:?}: exit {code:?}: {stderr}"
        );
        if code != Some(0) {
            assert_eq!(stderr.lines().count(), 1, "{args:?}: {stderr}");
            assert!(stderr.starts_with("graspless: "), "{args:?}: {stderr}");
        }
    }
}

/// Every input that sets an amount of work has a ceiling with a typed refusal above it
/// (the list: `docs/cli.md`, "Work ceilings"): exit code 3, `too much work`, naming the
/// ceiling, whichever crate refused it; each refusal comes at once.
#[test]
fn work_beyond_the_ceilings_is_refused() {
    use graspless_cli::answers::{FENCE_MAX_FINGER_RADIUS, PUSH_MAX_STEPS, SLIDE_MAX_TURN};
    let tri = data("parts/ch3_triangle.json");
    let rect = data("parts/rectangle.json");
    let refused = |args: &[&str], what: &str| {
        let started = Instant::now();
        let out = run(args);
        assert!(started.elapsed() < Duration::from_secs(5), "{args:?}");
        assert_eq!(out.code, TOO_MUCH_WORK_EXIT_CODE, "{args:?}: {out:?}");
        assert!(
            out.stderr.starts_with("graspless: too much work: "),
            "{args:?}: {}",
            out.stderr
        );
        assert!(out.stderr.contains(what), "{args:?}: {}", out.stderr);
        assert_eq!(out.stderr.lines().count(), 1);
        assert!(out.stdout.is_empty());
    };
    // Closed-loop ticks (duration × rate): ch5-two-agent runs 10 s (cooperative control's
    // `ControlError::TooMuchWork`).
    refused(
        &[
            "push-control",
            "--scenario",
            "ch5-two-agent",
            "--rate",
            "1e5",
        ],
        "the ceiling is 100000",
    );
    refused(
        &[
            "push-control",
            "--scenario",
            "ch5-two-agent",
            "--rate",
            "1e9",
        ],
        "closed-loop ticks",
    );
    // ... also from a scenario file's own rate.
    let text = std::fs::read_to_string(data("scenarios/ch5-two-agent.json")).unwrap();
    let mut v: Value = serde_json::from_str(&text).unwrap();
    v["settings"]["rate"] = json!(1e9);
    let fast = json_file("fast-scenario", &v);
    refused(
        &["push-control", "--scenario-file", &fast],
        "closed-loop ticks",
    );
    // The slide planner's turn (the command line's own ceiling).
    let turn = format!("0.1,0,{}", SLIDE_MAX_TURN * 1.01);
    refused(
        &["slide", "--part", &rect, "--goal", &turn, "--mu", "0.2"],
        &format!("the ceiling is {SLIDE_MAX_TURN}"),
    );
    // ... which --modulo-2pi brings within reach.
    let out = run(&[
        "slide",
        "--part",
        &rect,
        "--goal",
        &turn,
        "--mu",
        "0.2",
        "--modulo-2pi",
    ]);
    assert!(out.code == 0 || out.code == 1, "{out:?}");
    // Pusher travel: 100 m of finger travel needs more than the push's step ceiling (the
    // pusher's `PushError::StepBudget`).
    refused(
        &["push", "--part", &tri, "--pusher", "-0.1,0:100,0"],
        &format!("push integration steps: more than the ceiling of {PUSH_MAX_STEPS}"),
    );
    // The fence's finger (its referee pushes grow costly with it).
    let radius = format!("{}", FENCE_MAX_FINGER_RADIUS * 1.01);
    refused(
        &[
            "fence-push",
            "--part",
            &tri,
            "--goal",
            "0,0,0.2",
            "--finger-radius",
            &radius,
        ],
        &format!("the ceiling is {FENCE_MAX_FINGER_RADIUS}"),
    );
    // Path points.
    let path = vec!["0,0"; 10_001].join(":");
    refused(
        &["push", "--part", &tri, "--pusher", &path],
        "10001 asked, the ceiling is 10000",
    );
    // The transfer's reach, Monte Carlo runs and settings (`TransferError::TooMuchWork`).
    let task = |edit: &dyn Fn(&mut Value)| {
        let text = std::fs::read_to_string(data("tasks/rectangle_transfer.json")).unwrap();
        let mut v: Value = serde_json::from_str(&text).unwrap();
        v["part"] = json!(rect);
        edit(&mut v);
        json_file("ceiling-task", &v)
    };
    let far = task(&|v| v["reach"] = json!(1.5));
    refused(&["run", &far], "reach: 1.5 asked, the ceiling is 1");
    let many = task(&|v| v["runs"] = json!(graspless_transfer::MAX_RUNS + 1));
    refused(&["run", &many], "runs: 10001 asked");
    let samples = task(&|v| v["settings"] = json!({"check_samples": 100_000_000}));
    refused(
        &["run", &samples],
        "check_samples: 1e8 asked, the ceiling is 100000",
    );
    let camera = task(&|v| v["sensors"] = json!({"camera_rate": 1e9}));
    refused(
        &["run", &camera],
        "sensors.camera_rate: 1e9 asked, the ceiling is 10000",
    );
    // The sliding crate's ceilings inside a transfer error (`SlidingError::TooMuchWork`,
    // once a generic setting error with exit 2).
    let iterations = task(&|v| v["settings"] = json!({"planner": {"max_iterations": 10_001}}));
    refused(
        &["run", &iterations],
        "max_iterations: 10001 asked, the ceiling is 10000",
    );
    let steps =
        task(&|v| v["settings"] = json!({"planner": {"simulation": steps_beyond_the_ceiling()}}));
    refused(
        &["run", &steps],
        "max_steps: 1.000001e6 asked, the ceiling is 1000000",
    );
    // ... and inside a control error: a scenario's plant step budget.
    let mut v = shipped_scenario("ch5-two-agent");
    v["plant"] = steps_beyond_the_ceiling();
    let plant = json_file("plant-steps-scenario", &v);
    refused(
        &["push-control", "--scenario-file", &plant, "--rate", "100"],
        "max_steps: 1.000001e6 asked, the ceiling is 1000000",
    );
}

/// A goal at the start position (turned or not) is refused as such, exit 2, naming it; it
/// was a setting error about a release `distance` the task never gives.
#[test]
fn a_goal_at_the_start_is_refused_as_such() {
    let text = std::fs::read_to_string(data("tasks/rectangle_transfer.json")).unwrap();
    let mut v: Value = serde_json::from_str(&text).unwrap();
    v["part"] = json!(data("parts/rectangle.json"));
    v["runs"] = json!(0);
    for goal in [
        json!([0.0, 0.0, 0.0]),
        json!([0.0, 0.0, 1.0]),
        json!([1e-300, 0.0, 0.0]),
    ] {
        v["goal"] = goal.clone();
        let out = run(&["run", &json_file("at-start-task", &v)]);
        assert_eq!(out.code, 2, "{goal}: {out:?}");
        assert!(
            out.stderr
                .starts_with("graspless: transfer: the goal position is the start position"),
            "{goal}: {}",
            out.stderr
        );
        assert_eq!(out.stderr.lines().count(), 1);
    }
}

/// A goal within the reach (issue 15: once 387 s of simulated tracking, 13–44 s of wall
/// time): reached, released at the goal's orientation, the acceleration stage within its
/// ceiling (the answer's `acceleration_time` and `stages`).
#[test]
fn a_goal_within_the_reach_is_reached_in_bounded_time() {
    let text = std::fs::read_to_string(data("tasks/rectangle_transfer.json")).unwrap();
    let mut v: Value = serde_json::from_str(&text).unwrap();
    v["part"] = json!(data("parts/rectangle.json"));
    v["runs"] = json!(0);
    v["goal"] = json!([0.21, 0.11, -1.84]);
    let out = run(&["run", &json_file("within-reach", &v)]);
    assert_eq!(out.code, 0, "{}", out.stderr);
    let a: Value = serde_json::from_str(&out.stdout).unwrap();
    assert_eq!(a["status"], "reached");
    assert_eq!(a["release_orientation"], "goal");
    let t = a["acceleration_time"].as_f64().unwrap();
    assert!(
        t > 0.0 && t <= graspless_transfer::MAX_ACCELERATION_TIME,
        "{t}"
    );
    assert_eq!(a["stages"][0]["name"], "accelerate");
    assert_eq!(a["stages"][0]["duration"].as_f64(), Some(t));
    assert!(a["position_error"].as_f64().unwrap() <= 1e-3);
    assert!(a["orientation_error"].as_f64().unwrap() <= 1e-2);
}

/// Error messages name the file and its kind.
#[test]
fn file_errors_name_the_file_and_its_kind() {
    let typo = temp_file(
        "kind-typo.json",
        r#"{"polygon": [[0,0],[1,0],[0,1]], "areal_density": 1, "frction": 1}"#,
    );
    for (args, start) in [
        (
            vec!["part", "/nonexistent/p.json"],
            "graspless: cannot read part file /nonexistent/p.json: ".to_string(),
        ),
        (
            vec!["part", typo.as_str()],
            format!("graspless: invalid part file {typo}: "),
        ),
        (
            vec!["push-control", "--scenario-file", "/nonexistent/s.json"],
            "graspless: cannot read scenario file /nonexistent/s.json: ".to_string(),
        ),
        (
            vec!["push-control", "--scenario-file", typo.as_str()],
            format!("graspless: invalid scenario file {typo}: "),
        ),
        (
            vec!["run", typo.as_str()],
            format!("graspless: transfer: task file {typo}: "),
        ),
    ] {
        let out = run(&args);
        assert_eq!(out.code, 2, "{args:?}");
        assert!(out.stderr.starts_with(&start), "{args:?}: {}", out.stderr);
    }
    // A task file's part file is named too (through the geometry's `Part::from_file`).
    let task = std::fs::read_to_string(data("tasks/rectangle_transfer.json")).unwrap();
    let mut v: Value = serde_json::from_str(&task).unwrap();
    v["part"] = json!(typo);
    let task = json_file("kind-task", &v);
    let out = run(&["run", &task]);
    assert_eq!(out.code, 2);
    assert!(
        out.stderr.contains(&format!("part file {typo}: ")) && out.stderr.contains("frction"),
        "{}",
        out.stderr
    );
}
