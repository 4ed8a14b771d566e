//! `cargo xtask figures`: every reproduced thesis figure and the thesis-vs-ours report.
//!
//! Each chapter module draws its figures with plotters (SVG) and appends report rows.

mod ch2;
mod ch3;
mod ch3_fence;
mod ch4;
mod ch5;
mod ch6;
pub mod plot;
mod stage3;
mod transfer;

use crate::DynResult;
use serde::Serialize;
use std::fmt::Write as _;
use std::path::Path;

/// What a report row is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Verdict {
    /// Ours within the stated tolerance of the thesis's number.
    Match,
    /// Ours differs from the thesis's; the note says why (an erratum, a reading of a plot…).
    Differs,
    /// An input we chose so that a thesis number is reproduced.
    Fitted,
    /// A given of the problem, not a result.
    Input,
    /// The thesis only plots this (or states it in words): ours is the value of our
    /// reproduction of the figure, with no printed number to compare it with.
    Plot,
    /// No thesis number: ours against a closed form, an independent computation or an
    /// acceptance bound, named in the thesis column; `figures` fails when it does not hold.
    Check,
    /// A result of ours beyond the thesis (it computes nothing to compare with); the note
    /// says how it was obtained.
    Beyond,
}

/// One reproduced thesis quantity.
#[derive(Debug, Clone, Serialize)]
pub struct Row {
    /// Figure, table or section (`"Fig. 3.14"`).
    pub item: String,
    /// What is measured.
    pub quantity: String,
    /// The thesis's value as printed (text, since some are ranges or words).
    pub thesis: String,
    /// Our value.
    pub ours: String,
    /// Unit.
    pub unit: String,
    /// What the row is.
    pub verdict: Verdict,
    /// For `match` rows: the absolute tolerance the comparison used (in `unit`).
    pub tolerance: Option<f64>,
    /// Why they differ, or how ours was obtained.
    pub note: String,
}

/// The report: rows in the order they were added.
#[derive(Debug, Default, Serialize)]
pub struct Report {
    /// The rows.
    pub rows: Vec<Row>,
    /// `match` rows that did not match, and rows that reported a failure: `figures` fails
    /// when this is not empty.
    pub failures: Vec<String>,
}

/// `x` with `sig` significant digits (no exponent for ordinary magnitudes).
pub fn sig(x: f64, sig: usize) -> String {
    if !x.is_finite() {
        return format!("{x}");
    }
    if x == 0.0 {
        return "0".into();
    }
    let mag = x.abs().log10().floor() as i32;
    let decimals = (sig as i32 - 1 - mag).max(0) as usize;
    format!("{x:.decimals$}")
}

/// A whole number as such (a count: `5`), any other value as [`sig`].
fn count_or_sig(x: f64, digits: usize) -> String {
    if x.fract() == 0.0 && x.abs() < 1e9 {
        format!("{x}")
    } else {
        sig(x, digits)
    }
}

impl Report {
    /// A `match` row: ours must be within `tolerance` (absolute, in `unit`) of the thesis's
    /// `thesis`; otherwise the row is recorded as a failure (and `figures` fails).
    #[allow(clippy::too_many_arguments)]
    pub fn matches(
        &mut self,
        item: &str,
        quantity: &str,
        thesis: f64,
        ours: f64,
        tolerance: f64,
        unit: &str,
        note: &str,
    ) {
        self.compared(
            Verdict::Match,
            "thesis",
            item,
            quantity,
            thesis,
            ours,
            tolerance,
            unit,
            note,
        );
    }

    /// A `match` row for a word or a set (a sequence name, "yes"/"no"): ours must equal the
    /// thesis's text exactly; otherwise the row is recorded as a failure.
    pub fn matches_text(
        &mut self,
        item: &str,
        quantity: &str,
        thesis: &str,
        ours: &str,
        note: &str,
    ) {
        if thesis != ours {
            self.failures.push(format!(
                "{item} {quantity}: ours {ours:?} vs thesis {thesis:?}"
            ));
        }
        self.rows.push(Row {
            item: item.into(),
            quantity: quantity.into(),
            thesis: thesis.into(),
            ours: ours.into(),
            unit: String::new(),
            verdict: Verdict::Match,
            tolerance: None,
            note: note.into(),
        });
    }

    /// A `check` row: ours must be within `tolerance` (absolute, in `unit`) of `reference`,
    /// which is not a thesis number; `what` names it in the thesis column (`"closed form"`,
    /// `"Farkas et al. 2003"`). Out of tolerance, the row is recorded as a failure (and `figures` fails).
    #[allow(clippy::too_many_arguments)]
    pub fn checks(
        &mut self,
        item: &str,
        quantity: &str,
        what: &str,
        reference: f64,
        ours: f64,
        tolerance: f64,
        unit: &str,
        note: &str,
    ) {
        self.compared(
            Verdict::Check,
            what,
            item,
            quantity,
            reference,
            ours,
            tolerance,
            unit,
            note,
        );
    }

    /// A `match` (against the thesis) or `check` (against `what`) row within `tolerance`.
    #[allow(clippy::too_many_arguments)]
    fn compared(
        &mut self,
        verdict: Verdict,
        what: &str,
        item: &str,
        quantity: &str,
        reference: f64,
        ours: f64,
        tolerance: f64,
        unit: &str,
        note: &str,
    ) {
        // Written so that a NaN fails.
        if !((ours - reference).abs() <= tolerance) {
            self.failures.push(format!(
                "{item} {quantity}: ours {ours} vs {what} {reference} (tolerance {tolerance} {unit})"
            ));
        }
        let thesis = match verdict {
            Verdict::Match => sig(reference, 6),
            _ => format!("{what}: {}", sig(reference, 6)),
        };
        self.rows.push(Row {
            item: item.into(),
            quantity: quantity.into(),
            thesis,
            ours: sig(ours, 6),
            unit: unit.into(),
            verdict,
            tolerance: Some(tolerance),
            note: note.into(),
        });
    }

    /// A `check` row of an upper bound: ours must not exceed `bound` (named in the thesis
    /// column as `≤ bound`); above it, the row is recorded as a failure.
    #[allow(clippy::too_many_arguments)]
    pub fn checks_at_most(
        &mut self,
        item: &str,
        quantity: &str,
        bound: f64,
        ours: f64,
        unit: &str,
        note: &str,
    ) {
        // Written so that a NaN fails.
        if !(ours <= bound) {
            self.failures.push(format!(
                "{item} {quantity}: ours {ours} above the bound {bound} {unit}"
            ));
        }
        self.rows.push(Row {
            item: item.into(),
            quantity: quantity.into(),
            thesis: format!("bound: ≤ {}", count_or_sig(bound, 4)),
            ours: count_or_sig(ours, 6),
            unit: unit.into(),
            verdict: Verdict::Check,
            tolerance: None,
            note: note.into(),
        });
    }

    /// A row with a verdict other than `match` (`differs` must give the reason in `note`;
    /// `check` rows are made by [`Report::checks`] and [`Report::checks_at_most`]).
    #[allow(clippy::too_many_arguments)]
    pub fn row(
        &mut self,
        verdict: Verdict,
        item: &str,
        quantity: &str,
        thesis: impl ToString,
        ours: impl ToString,
        unit: &str,
        note: &str,
    ) {
        if verdict == Verdict::Differs && note.trim().is_empty() {
            self.failures
                .push(format!("{item} {quantity}: a differs row must say why"));
        }
        if matches!(verdict, Verdict::Match | Verdict::Check) {
            self.failures.push(format!(
                "{item} {quantity}: a {verdict:?} row needs a comparison (matches/checks)"
            ));
        }
        self.rows.push(Row {
            item: item.into(),
            quantity: quantity.into(),
            thesis: thesis.to_string(),
            ours: ours.to_string(),
            unit: unit.into(),
            verdict,
            tolerance: None,
            note: note.into(),
        });
    }

    /// Records a failure (a plan that missed, a check that did not hold) without a row.
    pub fn fail(&mut self, what: impl Into<String>) {
        self.failures.push(what.into());
    }

    fn to_markdown(&self) -> String {
        let mut s = String::from(
            "# Thesis values vs ours\n\nRegenerated by `cargo xtask figures`.\n\n\
             | item | quantity | thesis | ours | unit | verdict | note |\n|---|---|---|---|---|---|---|\n",
        );
        for r in &self.rows {
            let esc = |t: &str| t.replace('|', "\\|");
            let _ = writeln!(
                s,
                "| {} | {} | {} | {} | {} | {} | {} |",
                esc(&r.item),
                esc(&r.quantity),
                esc(&r.thesis),
                esc(&r.ours),
                esc(&r.unit),
                verdict_word(r.verdict, r.tolerance),
                esc(&r.note)
            );
        }
        s
    }
}

/// The verdict as the reports print it (`match (±0.01)`, `check (bound)`, `plot`…).
pub fn verdict_word(v: Verdict, tol: Option<f64>) -> String {
    match (v, tol) {
        (Verdict::Match, Some(t)) => format!("match (±{})", sig(t, 2)),
        (Verdict::Match, None) => "match (exact)".into(),
        (Verdict::Differs, _) => "differs".into(),
        (Verdict::Fitted, _) => "fitted".into(),
        (Verdict::Input, _) => "input".into(),
        (Verdict::Plot, _) => "plot".into(),
        (Verdict::Check, Some(t)) => format!("check (±{})", sig(t, 2)),
        (Verdict::Check, None) => "check (bound)".into(),
        (Verdict::Beyond, _) => "beyond".into(),
    }
}

/// Regenerates everything under `out`.
pub fn run(out: &Path) -> DynResult<()> {
    std::fs::create_dir_all(out)?;
    let mut report = Report::default();
    let mut failures = Vec::new();
    type Chapter = fn(&Path, &mut Report) -> DynResult<()>;
    // One line per chapter module, so that chapters can be added independently.
    let chapters: &[(&str, Chapter)] = &[
        ("ch2", ch2::run),
        ("ch3", ch3::run),
        ("ch3-fence", ch3_fence::run),
        ("ch4", ch4::run),
        ("ch5", ch5::run),
        ("ch6", ch6::run),
        ("transfer", transfer::run),
        ("stage3", stage3::run),
    ];
    // The chapters are independent (own files, own rows): one thread each, the rows merged
    // in the order above.
    let results: Vec<(Report, Result<(), String>)> = std::thread::scope(|scope| {
        let handles: Vec<_> = chapters
            .iter()
            .map(|&(_, f)| {
                scope.spawn(move || {
                    let mut part = Report::default();
                    let result = f(out, &mut part).map_err(|e| e.to_string());
                    (part, result)
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|h| {
                h.join()
                    .unwrap_or_else(|_| (Report::default(), Err("panicked".to_string())))
            })
            .collect()
    });
    for (&(name, _), (part, result)) in chapters.iter().zip(results) {
        report.rows.extend(part.rows);
        report.failures.extend(part.failures);
        if let Err(e) = result {
            eprintln!("figures {name}: {e}");
            failures.push(name);
        }
    }
    std::fs::write(out.join("report.md"), report.to_markdown())?;
    std::fs::write(
        out.join("report.json"),
        serde_json::to_string_pretty(&report.rows)?,
    )?;
    println!(
        "wrote {} report rows and figures to {}",
        report.rows.len(),
        out.display()
    );
    for f in &report.failures {
        eprintln!("figures: {f}");
    }
    if !report.failures.is_empty() {
        failures.push("report");
    }
    if failures.is_empty() {
        Ok(())
    } else {
        Err(format!("chapters failed: {}", failures.join(", ")).into())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_match_row_fails_when_ours_is_perturbed_past_its_tolerance() {
        let mut r = Report::default();
        r.matches("Eq. (1)", "x", 1.0, 1.0 + 0.9e-3, 1e-3, "m", "");
        assert!(r.failures.is_empty(), "{:?}", r.failures);
        r.matches("Eq. (1)", "x", 1.0, 1.0 + 1.1e-3, 1e-3, "m", "");
        assert_eq!(r.failures.len(), 1);
        r.matches("Eq. (1)", "x", 1.0, f64::NAN, 1e-3, "m", "");
        assert_eq!(r.failures.len(), 2, "a NaN must not match");
        r.matches_text("Fig. 1", "sequence", "PRP", "RPR", "");
        assert_eq!(r.failures.len(), 3);
        assert_eq!(r.rows.len(), 4);
        assert!(r.rows.iter().all(|row| row.verdict == Verdict::Match));
    }

    #[test]
    fn a_check_row_fails_out_of_tolerance_or_above_its_bound() {
        let mut r = Report::default();
        r.checks("E", "d", "closed form", 2.0, 2.0, 1e-9, "m", "");
        r.checks_at_most("E", "e", 1e-3, 5e-4, "m", "");
        assert!(r.failures.is_empty(), "{:?}", r.failures);
        r.checks("E", "d", "closed form", 2.0, 2.0 + 1e-6, 1e-9, "m", "");
        r.checks_at_most("E", "e", 1e-3, 2e-3, "m", "");
        r.checks_at_most("E", "e", 1e-3, f64::NAN, "m", "");
        assert_eq!(r.failures.len(), 3, "{:?}", r.failures);
        assert!(r.rows[0].thesis.starts_with("closed form"));
        assert!(r.rows.iter().all(|row| row.verdict == Verdict::Check));
    }

    #[test]
    fn match_and_check_rows_cannot_be_made_without_a_comparison() {
        let mut r = Report::default();
        r.row(Verdict::Match, "E", "x", 1, 1, "", "");
        r.row(Verdict::Check, "E", "x", 1, 1, "", "");
        r.row(Verdict::Differs, "E", "x", 1, 2, "", " ");
        r.row(Verdict::Plot, "E", "x", "plot only", 2, "", "");
        assert_eq!(r.failures.len(), 3, "{:?}", r.failures);
    }

    #[test]
    fn every_verdict_has_its_word_in_markdown_and_json() {
        let all = [
            (Verdict::Match, "match"),
            (Verdict::Differs, "differs"),
            (Verdict::Fitted, "fitted"),
            (Verdict::Input, "input"),
            (Verdict::Plot, "plot"),
            (Verdict::Check, "check"),
            (Verdict::Beyond, "beyond"),
        ];
        for (v, word) in all {
            assert_eq!(serde_json::to_string(&v).unwrap(), format!("\"{word}\""));
            assert!(verdict_word(v, None).starts_with(word));
        }
    }
}
