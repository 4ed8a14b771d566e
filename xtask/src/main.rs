//! `cargo xtask`: project automation (the rust-analyzer pattern).
//!
//! - `cargo xtask figures [--out DIR]` regenerates every reproduced thesis figure (SVG) and
//!   `report.md` / `report.json` (thesis value beside ours), default `target/figures`.
//! - `cargo xtask proptest [--cases N]` runs the property suites with more cases.
//! - `cargo xtask sliding-bench [--goals N]` runs the chapter 4 robustness benchmark.

mod figures;
mod proptest;
mod sliding_bench;

use std::path::PathBuf;

type DynResult<T> = Result<T, Box<dyn std::error::Error>>;

fn usage() -> ! {
    eprintln!(
        "usage: cargo xtask <figures [--out DIR] | proptest [--cases N] | sliding-bench [--goals N] [--out DIR]>"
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
        _ => usage(),
    };
    if let Err(e) = result {
        eprintln!("xtask {cmd}: {e}");
        std::process::exit(1);
    }
}

#[cfg(test)]
mod tests {
    /// `cargo xtask figures` works end to end (into a temporary folder) and every report
    /// row names a thesis value and ours.
    #[test]
    fn figures_regenerate() {
        let out = std::env::temp_dir().join(format!("graspless-figures-{}", std::process::id()));
        crate::figures::run(&out).expect("figures");
        let rows: Vec<serde_json::Value> =
            serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap())
                .unwrap();
        assert!(!rows.is_empty());
        for r in &rows {
            for k in ["item", "quantity", "thesis", "ours", "unit", "note"] {
                assert!(r.get(k).is_some(), "row without {k}: {r}");
            }
            assert!(!r["ours"].as_str().unwrap().is_empty(), "{r}");
        }
        assert!(out.join("fig3_14_depth_function.svg").exists());
        let _ = std::fs::remove_dir_all(&out);
    }
}
