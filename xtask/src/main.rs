//! `cargo xtask`: project automation (the rust-analyzer pattern).
//!
//! - `cargo xtask figures [--out DIR]` regenerates every reproduced thesis figure (SVG) and
//!   `report.md` / `report.json` (thesis value beside ours), default `target/figures`.
//! - `cargo xtask proptest [--cases N]` runs the property suites with more cases.
//! - `cargo xtask sliding-bench [--goals N]` runs the chapter 4 robustness benchmark.
//! - `cargo xtask measured-pushes [--data DIR] [--out DIR] [--subset N] [--check FILE]`
//!   predicts the measured pushes of `../shared/data/mit-push` (docs/measured-pushes.md).

mod figures;
mod measured_pushes;
mod proptest;
mod sliding_bench;

use std::path::PathBuf;

type DynResult<T> = Result<T, Box<dyn std::error::Error>>;

fn usage() -> ! {
    eprintln!(
        "usage: cargo xtask <figures [--out DIR] | proptest [--cases N] | sliding-bench [--goals N] [--out DIR] | measured-pushes [--data DIR] [--out DIR] [--subset N] [--check FILE] [--step-mm S] [--exact]>"
    );
    std::process::exit(2);
}

fn flag_value(args: &[String], name: &str) -> Option<String> {
    args.iter()
        .position(|a| a == name)
        .and_then(|i| args.get(i + 1).cloned())
        .or_else(|| {
            let prefix = format!("{name}=");
            args.iter()
                .find_map(|a| a.strip_prefix(&prefix).map(str::to_string))
        })
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some(cmd) = args.first() else { usage() };
    let rest = &args[1..];
    let result: DynResult<()> = match cmd.as_str() {
        "figures" => {
            let out =
                PathBuf::from(flag_value(rest, "--out").unwrap_or_else(|| "target/figures".into()));
            figures::run(&out)
        }
        "proptest" => {
            let cases = flag_value(rest, "--cases").unwrap_or_else(|| "2000".into());
            proptest::run(&cases)
        }
        "sliding-bench" => {
            let goals = flag_value(rest, "--goals")
                .map(|g| g.parse::<usize>())
                .transpose()
                .unwrap_or_else(|_| usage())
                .unwrap_or(1000);
            let out =
                PathBuf::from(flag_value(rest, "--out").unwrap_or_else(|| "target/figures".into()));
            sliding_bench::run(goals, &out)
        }
        "measured-pushes" => measured_pushes::run(&measured_pushes::Options {
            data: flag_value(rest, "--data")
                .map_or_else(measured_pushes::default_data_dir, PathBuf::from),
            out: PathBuf::from(
                flag_value(rest, "--out").unwrap_or_else(|| "target/measured-pushes".into()),
            ),
            subset: flag_value(rest, "--subset")
                .map(|g| g.parse::<usize>())
                .transpose()
                .unwrap_or_else(|_| usage()),
            check: flag_value(rest, "--check").map(PathBuf::from),
            step: flag_value(rest, "--step-mm")
                .map(|g| g.parse::<f64>())
                .transpose()
                .unwrap_or_else(|_| usage())
                .map_or(measured_pushes::MAX_STEP, |mm| mm * 1e-3),
            exact: rest.iter().any(|a| a == "--exact"),
        }),
        _ => usage(),
    };
    if let Err(e) = result {
        eprintln!("xtask {cmd}: {e}");
        std::process::exit(1);
    }
}

#[cfg(test)]
mod tests {
    use serde_json::Value;

    fn num(r: &Value, k: &str) -> f64 {
        r[k].as_str()
            .and_then(|s| s.parse().ok())
            .unwrap_or_else(|| panic!("{k} of {r} is not a number"))
    }

    fn find<'a>(rows: &'a [Value], item: &str, quantity: &str) -> &'a Value {
        rows.iter()
            .find(|r| r["item"] == item && r["quantity"].as_str().unwrap().starts_with(quantity))
            .unwrap_or_else(|| panic!("no row {item} / {quantity}"))
    }

    /// `cargo xtask figures` works end to end (into a temporary folder); every report row
    /// has a verdict, every `match` and `check` row holds, `differs`/`plot`/`beyond` rows say why, and
    /// the rows the thesis's key numbers live in are there with the values we reproduce.
    #[test]
    fn figures_regenerate() {
        let out = std::env::temp_dir().join(format!("graspless-figures-{}", std::process::id()));
        crate::figures::run(&out).expect("figures");
        let rows: Vec<Value> =
            serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap())
                .unwrap();
        assert!(rows.len() > 50, "{} rows", rows.len());
        for r in &rows {
            let verdict = r["verdict"]
                .as_str()
                .unwrap_or_else(|| panic!("no verdict: {r}"));
            match verdict {
                "match" => {
                    if let Some(tol) = r["tolerance"].as_f64() {
                        let (t, o) = (num(r, "thesis"), num(r, "ours"));
                        assert!((t - o).abs() <= tol * (1.0 + 1e-9) + 1e-12 * t.abs(), "{r}");
                    } else {
                        assert_eq!(r["thesis"], r["ours"], "exact match row: {r}");
                    }
                }
                "check" => {
                    // "closed form: 0.166976" within the tolerance, or "bound: ≤ 0.001".
                    let thesis = r["thesis"].as_str().unwrap();
                    let (_, reference) = thesis.split_once(": ").expect("named reference");
                    let o = num(r, "ours");
                    match (reference.strip_prefix("≤ "), r["tolerance"].as_f64()) {
                        (Some(bound), None) => {
                            assert!(o <= bound.parse::<f64>().unwrap(), "{r}")
                        }
                        (None, Some(tol)) => {
                            let t: f64 = reference.parse().unwrap();
                            assert!((t - o).abs() <= tol * (1.0 + 1e-9) + 1e-12 * t.abs(), "{r}");
                        }
                        _ => panic!("a check row is a bound or has a tolerance: {r}"),
                    }
                }
                "differs" | "beyond" | "plot" => {
                    assert!(!r["note"].as_str().unwrap().trim().is_empty(), "{r}")
                }
                "fitted" | "input" => {}
                other => panic!("unknown verdict {other}: {r}"),
            }
        }
        // Known rows and values.
        let r = find(&rows, "§2.4 / Fig. 2.7", "PRP total time");
        assert_eq!(r["verdict"], "match");
        assert!((num(r, "ours") - (1.0 + 1.5 * std::f64::consts::PI + 6.0)).abs() < 1e-4);
        let r = find(&rows, "§2.4 / Fig. 2.6", "RPR candidate total time");
        assert_eq!(r["verdict"], "differs");
        assert!((num(r, "ours") - 17.078).abs() < 5e-4, "{r}");
        let r = find(&rows, "Fig. 3.14", "equilibrium orientation");
        assert!((num(r, "ours") - 53.04).abs() < 0.01, "{r}");
        let r = find(&rows, "Fig. 3.14", "y_e");
        assert_eq!(r["verdict"], "differs");
        assert!((num(r, "ours") - 0.0045).abs() < 5e-5, "{r}");
        let r = find(&rows, "Eq. (4.66)", "curved part: bound on θ̇");
        assert_eq!(r["verdict"], "fitted");
        assert!((num(r, "ours") - 10.885).abs() < 0.05, "{r}");
        let r = find(&rows, "Eq. (4.66)", "curved part: bound on Ẋ");
        assert_eq!(
            (r["verdict"].as_str(), r["tolerance"].as_f64()),
            (Some("match"), Some(5e-5))
        );
        let r = find(&rows, "ERRATA 14", "sliding and spinning disk");
        assert!((num(r, "ours") - 0.653).abs() < 0.005, "{r}");
        for part in [
            "triangle",
            "rectangle",
            "pentagon",
            "curved",
            "step",
            "slope",
        ] {
            let r = find(&rows, &format!("Table 4.1 {part}"), "planned θ̇, ours");
            assert_eq!(r["verdict"], "fitted", "{r}");
            let r = find(
                &rows,
                &format!("Table 4.1 {part}"),
                "achieved displacement A, ours",
            );
            assert_eq!(r["verdict"], "differs", "{r}");
        }
        let r = find(&rows, "Figs. 6.3-6.5, 6.9 (γ = 0.1)", "peak normal force");
        assert_eq!(r["verdict"], "plot", "{r}");
        let r = find(&rows, "Fig. 1.2", "Monte Carlo final position spread");
        assert_eq!(r["verdict"], "beyond", "{r}");
        let r = find(&rows, "§5.3", "triangle inertia I₀");
        assert_eq!(
            r["thesis"], "0.00370000",
            "one source, the printed 0.0037: {r}"
        );
        assert!(out.join("fig3_14_depth_function.svg").exists());
        let _ = std::fs::remove_dir_all(&out);
    }
}
